/*
 * ade_dynamics.c -- rigid-body dynamics of the two 4-DOF ADE arms (IntRoLab Johnny-0).
 *
 * GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/ade_dynamics.c.j2).
 * Generator: derive 0.1.0 / codegen c-4
 * Model data (derive/data/model.toml) sha256: 61b2821a3999e6abcb9506d4d99c3c561fe2b8553d27afa49975aa5cd472b551
 *
 * Bodies: the left arm's recursive Newton-Euler (derive/symbolic/dynamics.py) after common-subexpression
 * elimination. Inverse dynamics follows the recursion (the bias is it at qdd = 0): w<i>, wd<i>, a<i>
 * (angular velocity and acceleration, origin acceleration of link i in frame i), f<i>, n<i> (force and moment on link i),
 * F<i>, N<i> (their sums from link i outwards), R<i>F (F<i> in frame i-1); the mass matrix is the
 * composed expression. t<n>: shared subexpressions (192 definitions in all); s<i> / c<i>:
 * the sine / cosine of joint i, all four from one ade_sincos4_near call (left_sc). The right arm
 * goes through the sagittal mirror: with S = diag(-1, 1, -1, 1),
 * tau_right(q, qd, qdd) = S tau_left(S q, S qd, S qdd), M_right(q) = S M_left(S q) S.
 * See ade_arm.h for the contract of every public function; docs/dynamics.md for the model.
 */
#include "ade_arm.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#ifdef ADE_SINGLE_PRECISION
#define ADE_R(x) x##f
#define ADE_SIN sinf
#define ADE_COS cosf
#define ADE_SQRT sqrtf
#define ADE_FABS fabsf
#define ADE_FLOOR floorf
#define ADE_FMOD fmodf
#else
#define ADE_R(x) x
#define ADE_SIN sin
#define ADE_COS cos
#define ADE_SQRT sqrt
#define ADE_FABS fabs
#define ADE_FLOOR floor
#define ADE_FMOD fmod
#endif
#define ADE_ISFINITE(x) isfinite(x)
/* keeps the rare path of ade_sincos out of the bodies (only a code-placement hint) */
#if defined(__GNUC__)
#define ADE_NOINLINE __attribute__((noinline))
#else
#define ADE_NOINLINE
#endif

/* ---- Model constants of the LEFT arm (the right arm is its mirror image) ---- */
#define ADE_DYN_D2 ADE_R(0.09471141) /* m, DH distance ('Distance entre les differents reperes', p. 32-34) */
#define ADE_DYN_D3 ADE_R(0.31623) /* m, DH distance ('Distance entre les differents reperes', p. 32-34) */
#define ADE_DYN_A3 ADE_R(0.0127) /* m, DH distance ('Distance entre les differents reperes', p. 32-34) */
#define ADE_DYN_D4 ADE_R(0.031115) /* m, DH distance ('Distance entre les differents reperes', p. 32-34) */
#define ADE_DYN_TOOL_Y ADE_R(0.2686564) /* m, frame-4 origin of frame 'tool' (p. 33-34) */
#define ADE_DYN_TOOL_Z ADE_R(0.007977) /* m, frame-4 origin of frame 'tool' (p. 33-34) */
#define ADE_DYN_M_TILT ADE_R(1.77083411) /* kg, mass of link 'tilt' (body tilt, 'Proprietes de masse') */
#define ADE_DYN_C_TILT_X ADE_R(-0.00690346) /* m, COM of link 'tilt' in its frame (body tilt) */
#define ADE_DYN_C_TILT_Y ADE_R(0.03925534) /* m, COM of link 'tilt' in its frame (body tilt) */
#define ADE_DYN_C_TILT_Z ADE_R(-0.00828557) /* m, COM of link 'tilt' in its frame (body tilt) */
#define ADE_DYN_M_ROLL ADE_R(3.18827858) /* kg, mass of link 'roll' (body roll, 'Proprietes de masse') */
#define ADE_DYN_C_ROLL_X ADE_R(0.01378839) /* m, COM of link 'roll' in its frame (body roll) */
#define ADE_DYN_C_ROLL_Y ADE_R(-0.00550664) /* m, COM of link 'roll' in its frame (body roll) */
#define ADE_DYN_C_ROLL_Z ADE_R(0.1017805) /* m, COM of link 'roll' in its frame (body roll) */
#define ADE_DYN_M_FOREARM ADE_R(1.75776037) /* kg, mass of link 'forearm' (body forearm_with_gripper, 'Proprietes de masse') */
#define ADE_DYN_C_FOREARM_X ADE_R(0.00100141) /* m, COM of link 'forearm' in its frame (body forearm_with_gripper) */
#define ADE_DYN_C_FOREARM_Y ADE_R(0.16211087) /* m, COM of link 'forearm' in its frame (body forearm_with_gripper) */
#define ADE_DYN_C_FOREARM_Z ADE_R(0.00670877) /* m, COM of link 'forearm' in its frame (body forearm_with_gripper) */
#define ADE_DYN_G ADE_R(9.81) /* m/s^2, gravity ('Compensation de gravite', p. 17) */
#define ADE_DYN_I_PAN_ZZ ADE_R(0.00398257) /* kg*m^2, inertia of link 'pan' about its frame origin (body pan; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_TILT_XX ADE_R(0.00924132) /* kg*m^2, inertia of link 'tilt' about its frame origin (body tilt; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_TILT_XY ADE_R(0.00169001) /* kg*m^2, inertia of link 'tilt' about its frame origin (body tilt; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_TILT_XZ ADE_R(-0.00015773) /* kg*m^2, inertia of link 'tilt' about its frame origin (body tilt; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_TILT_YY ADE_R(0.00374521) /* kg*m^2, inertia of link 'tilt' about its frame origin (body tilt; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_TILT_YZ ADE_R(-0.00027708) /* kg*m^2, inertia of link 'tilt' about its frame origin (body tilt; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_TILT_ZZ ADE_R(0.00907366) /* kg*m^2, inertia of link 'tilt' about its frame origin (body tilt; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_ROLL_XX ADE_R(0.05239362) /* kg*m^2, inertia of link 'roll' about its frame origin (body roll; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_ROLL_XY ADE_R(-1.661e-05) /* kg*m^2, inertia of link 'roll' about its frame origin (body roll; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_ROLL_XZ ADE_R(-0.00318866) /* kg*m^2, inertia of link 'roll' about its frame origin (body roll; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_ROLL_YY ADE_R(0.05298641) /* kg*m^2, inertia of link 'roll' about its frame origin (body roll; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_ROLL_YZ ADE_R(0.00060804) /* kg*m^2, inertia of link 'roll' about its frame origin (body roll; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_ROLL_ZZ ADE_R(0.00792031) /* kg*m^2, inertia of link 'roll' about its frame origin (body roll; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_FOREARM_XX ADE_R(0.06405348) /* kg*m^2, inertia of link 'forearm' about its frame origin (body forearm_with_gripper; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_FOREARM_XY ADE_R(-0.00039693) /* kg*m^2, inertia of link 'forearm' about its frame origin (body forearm_with_gripper; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_FOREARM_XZ ADE_R(6.945e-05) /* kg*m^2, inertia of link 'forearm' about its frame origin (body forearm_with_gripper; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_FOREARM_YY ADE_R(0.0020817) /* kg*m^2, inertia of link 'forearm' about its frame origin (body forearm_with_gripper; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_FOREARM_YZ ADE_R(-0.0029357) /* kg*m^2, inertia of link 'forearm' about its frame origin (body forearm_with_gripper; tensor entry = -printed product, mass.inertia_reference) */
#define ADE_DYN_I_FOREARM_ZZ ADE_R(0.06387391) /* kg*m^2, inertia of link 'forearm' about its frame origin (body forearm_with_gripper; tensor entry = -printed product, mass.inertia_reference) */

/* ---- helpers ---- */
static int arm_ok(ade_arm arm)
{
    return arm == ADE_LEFT || arm == ADE_RIGHT;
}

/* every v[i] finite: a finite sum proves it in one test (a NaN or an infinity makes the sum NaN or
 * infinite); only a sum that is not (a non-finite term, or an overflow of finite ones) tests the terms
 * one by one */
static int all_finite(const ade_real *v, size_t n)
{
    ade_real sum = ADE_R(0.0);
    size_t i;
    for (i = 0; i < n; ++i) {
        sum += v[i];
    }
    if (ADE_ISFINITE(sum)) {
        return 1;
    }
    for (i = 0; i < n; ++i) {
        if (!ADE_ISFINITE(v[i])) {
            return 0;
        }
    }
    return 1;
}

/* a[0..3], b[0..3] (b may be NULL: none) and x all finite: one test of their sum, as all_finite */
static int rates_finite(const ade_real a[4], const ade_real *b, ade_real x)
{
    ade_real sum = x + a[0] + a[1] + a[2] + a[3];
    if (b != NULL) {
        sum += b[0] + b[1] + b[2] + b[3];
    }
    if (ADE_ISFINITE(sum)) {
        return 1;
    }
    return all_finite(a, 4) && (b == NULL || all_finite(b, 4)) && ADE_ISFINITE(x);
}

static void copy_n(ade_real *dst, const ade_real *src, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        dst[i] = src[i];
    }
}

/* v -> S v for the right arm (S = mirror joint signs); identity for the left arm. */
static void mirror_vec(ade_arm arm, ade_real v[4])
{
    if (arm == ADE_RIGHT) {
        v[0] = -v[0];
        v[2] = -v[2];
    }
}

/* A copy of v in the left arm's joint space. */
static void to_left(ade_arm arm, const ade_real *src, ade_real dst[4])
{
    copy_n(dst, src, 4);
    mirror_vec(arm, dst);
}

/* ==== Fused sine and cosine (hand-written C: templates/c/ade_sincos.c, included verbatim by
 * ade_arm.c.j2 and ade_dynamics.c.j2; the error bound is proven in docs/kernels.md) ====
 *
 * ade_sincos(x) returns sin x and cos x (an ade_sc: two reals, returned in registers by the ARM
 * hard-float and x86-64 calling conventions) with one range reduction and no libm call (size-optimised
 * builds call libm sin/cos instead, below):
 *   1. quadrant k = nearest integer of x 2/pi;
 *   2. r = x - k pi/2, |r| <= pi/4 (plus a rounding sliver), with pi/2 split Cody-Waite style into
 *      parts whose products with k are exact up to ADE_SC_MAX, so r is accurate to about one ulp;
 *   3. sin r and cos r by their Taylor polynomials (terms up to r^15 / r^16 in double, r^9 / r^10
 *      in float), evaluated by Horner's rule in r^2;
 *   4. (sin x, cos x) = (sin r, cos r), (cos r, -sin r), (-sin r, -cos r), (-cos r, sin r) for
 *      k mod 4 = 0, 1, 2, 3.
 * Beyond ADE_SC_MAX, where that split is no longer exact (beyond 200 rad in size-optimised builds,
 * which call libm: ADE_SC_ARG_MAX), x is first reduced to [-pi, pi] by ade_wrap_pi (2 pi in an exact
 * head and a tail; fmod beyond ADE_WRAP_BIG), so that no call goes into libm's large-argument
 * reduction (whose stack would exceed the firmware budget).
 * Absolute error: <= 4e-16 in double, <= 2.5e-7 in float for |x| <= ADE_SC_MAX (every joint angle);
 * beyond, up to ADE_WRAP_BIG, the reduction adds <= 1e-6 rad in double and <= 2e-5 rad in float (far
 * below one ulp of such an x); beyond ADE_WRAP_BIG an angle's ulp exceeds 0.002 rad in double and
 * 0.03 rad in float, and the result is only a unit (sin, cos) pair. docs/kernels.md proves the bounds;
 * tests/test_c_sincos.py checks them. Constants only: no table, no .data/.bss. */

/* q - 2 pi k, k = floor(q / (2 pi) + 1/2), with 2 pi split into an exact head (6.28125, 8 bits: k * head
 * is exact for |k| < 2^16 in float) and a tail (Cody-Waite); |q| beyond ADE_WRAP_BIG is first reduced
 * by fmod (at that magnitude one ulp of q exceeds 0.03 rad in float: the angle carries no information). */
#define ADE_TWO_PI ADE_R(6.283185307179586)
#define ADE_INV_TWO_PI ADE_R(0.15915494309189535)
#define ADE_TWO_PI_HI ADE_R(6.28125)
#define ADE_TWO_PI_LO ADE_R(0.0019353071795864769)
#define ADE_SC_PI ADE_R(3.14159265358979323846)
#define ADE_SC_HALF ADE_R(0.5)
#ifdef ADE_SINGLE_PRECISION
#define ADE_WRAP_BIG ADE_R(4.0e5)
#else
#define ADE_WRAP_BIG ADE_R(1.0e13)
#endif

/* x reduced to about [-pi, pi] (a NaN or an infinity gives a NaN) */
static ade_real ade_wrap_pi(ade_real x)
{
    if (!(x >= -ADE_SC_PI && x <= ADE_SC_PI)) {
        ade_real k;
        if (ADE_FABS(x) > ADE_WRAP_BIG) {
            x = ADE_FMOD(x, ADE_TWO_PI);
        }
        k = ADE_FLOOR(x * ADE_INV_TWO_PI + ADE_SC_HALF);
        x = (x - k * ADE_TWO_PI_HI) - k * ADE_TWO_PI_LO;
    }
    return x;
}

#define ADE_SC_TWO_OVER_PI ADE_R(0.6366197723675814) /* 2/pi, rounded: k may be off by one only
                                                        * where |r| is pi/4 to a rounding sliver */
/* ADE_SC_ROUND(y): the nearest integer of y (ties to even), for |y| < 2^22 (|y| <= 333772 here): adding
 * and subtracting 1.5 2^52 (1.5 2^23 in float) leaves y rounded to an integer by the arithmetic itself
 * (IEEE 754, round to nearest, evaluated in the type's own precision: FLT_EVAL_METHOD 0; elsewhere,
 * the conversion to an integer, ties away from zero). No branch, so that the four-angle loop below is
 * the same instructions in every lane. */
#include <float.h>
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
#ifdef ADE_SINGLE_PRECISION
#define ADE_SC_RND ADE_R(12582912.0)
#else
#define ADE_SC_RND ADE_R(6755399441055744.0)
#endif
#define ADE_SC_ROUND(y) (((y) + ADE_SC_RND) - ADE_SC_RND)
#else
#define ADE_SC_ROUND(y) ((ade_real)(int32_t)((y) >= ADE_R(0.0) ? (y) + ADE_SC_HALF : (y) - ADE_SC_HALF))
#endif
#ifdef ADE_SINGLE_PRECISION
/* pi/2 = PIO2_1 + PIO2_2 + PIO2_3 (+5.1e-14): PIO2_1 and PIO2_2 have 8 significant bits each, so
 * k PIO2_1 and k PIO2_2 are exact for |k| < 2^16; |x| <= ADE_SC_MAX keeps |k| <= 20861. */
#define ADE_SC_MAX ADE_R(32768.0)
#define ADE_SC_PIO2_1 ADE_R(1.5703125)
#define ADE_SC_PIO2_2 ADE_R(0.0004825592041015625)
#define ADE_SC_PIO2_3 ADE_R(1.2675908465098473e-06)
#define ADE_SC_REDUCE(x, kf) ((((x) - (kf) * ADE_SC_PIO2_1) - (kf) * ADE_SC_PIO2_2) - (kf) * ADE_SC_PIO2_3)
/* Taylor coefficients (-1)^n / (2n+1)! and (-1)^n / (2n)!, rounded to float */
#define ADE_SC_S3 ADE_R(-0.16666666666666666)   /* -1/3! */
#define ADE_SC_S5 ADE_R(0.008333333333333333)   /* +1/5! */
#define ADE_SC_S7 ADE_R(-0.0001984126984126984) /* -1/7! */
#define ADE_SC_S9 ADE_R(2.7557319223985893e-06) /* +1/9!; first term left out: r^11/11! <= 2e-9 */
#define ADE_SC_C4 ADE_R(0.041666666666666664)   /* +1/4! */
#define ADE_SC_C6 ADE_R(-0.001388888888888889)  /* -1/6! */
#define ADE_SC_C8 ADE_R(2.48015873015873e-05)   /* +1/8! */
#define ADE_SC_C10 ADE_R(-2.755731922398589e-07) /* -1/10!; first term left out: r^12/12! <= 2e-10 */
/* sin r = r + r^3 SIN_POLY(r^2), cos r = 1 - r^2/2 + r^4 COS_POLY(r^2) */
#define ADE_SC_SIN_POLY(z) (ADE_SC_S3 + (z) * (ADE_SC_S5 + (z) * (ADE_SC_S7 + (z) * ADE_SC_S9)))
#define ADE_SC_COS_POLY(z) (ADE_SC_C4 + (z) * (ADE_SC_C6 + (z) * (ADE_SC_C8 + (z) * ADE_SC_C10)))
#else
/* pi/2 = PIO2_1 + PIO2_2 (+3.5e-27): PIO2_1 has 33 significant bits, so k PIO2_1 is exact for
 * |k| < 2^20; |x| <= ADE_SC_MAX keeps |k| <= 333772. */
#define ADE_SC_MAX ADE_R(524288.0)
#define ADE_SC_PIO2_1 ADE_R(1.5707963267341256)
#define ADE_SC_PIO2_2 ADE_R(6.077100506506192e-11)
#define ADE_SC_REDUCE(x, kf) (((x) - (kf) * ADE_SC_PIO2_1) - (kf) * ADE_SC_PIO2_2)
/* Taylor coefficients (-1)^n / (2n+1)! and (-1)^n / (2n)!, rounded to double */
#define ADE_SC_S3 ADE_R(-0.16666666666666666)    /* -1/3! */
#define ADE_SC_S5 ADE_R(0.008333333333333333)    /* +1/5! */
#define ADE_SC_S7 ADE_R(-0.0001984126984126984)  /* -1/7! */
#define ADE_SC_S9 ADE_R(2.7557319223985893e-06)  /* +1/9! */
#define ADE_SC_S11 ADE_R(-2.505210838544172e-08) /* -1/11! */
#define ADE_SC_S13 ADE_R(1.6059043836821613e-10) /* +1/13! */
#define ADE_SC_S15 ADE_R(-7.647163731819816e-13) /* -1/15!; first term left out: r^17/17! <= 5e-17 */
#define ADE_SC_C4 ADE_R(0.041666666666666664)    /* +1/4! */
#define ADE_SC_C6 ADE_R(-0.001388888888888889)   /* -1/6! */
#define ADE_SC_C8 ADE_R(2.48015873015873e-05)    /* +1/8! */
#define ADE_SC_C10 ADE_R(-2.755731922398589e-07) /* -1/10! */
#define ADE_SC_C12 ADE_R(2.08767569878681e-09)   /* +1/12! */
#define ADE_SC_C14 ADE_R(-1.1470745597729725e-11) /* -1/14! */
#define ADE_SC_C16 ADE_R(4.779477332387385e-14)  /* +1/16!; first term left out: r^18/18! <= 3e-18 */
#define ADE_SC_SIN_POLY(z) (ADE_SC_S3 + (z) * (ADE_SC_S5 + (z) * (ADE_SC_S7 + (z) * (ADE_SC_S9 + \
                            (z) * (ADE_SC_S11 + (z) * (ADE_SC_S13 + (z) * ADE_SC_S15))))))
#define ADE_SC_COS_POLY(z) (ADE_SC_C4 + (z) * (ADE_SC_C6 + (z) * (ADE_SC_C8 + (z) * (ADE_SC_C10 + \
                            (z) * (ADE_SC_C12 + (z) * (ADE_SC_C14 + (z) * ADE_SC_C16))))))
#endif

/* sine and cosine of one angle */
typedef struct {
    ade_real s, c;
} ade_sc;

/* sin x and cos x for |x| <= ADE_SC_MAX (the caller checks; see ade_sincos), a leaf.
 * inline: a hint that -O2 takes (each body then keeps its sines and cosines in registers, about 15
 * instructions less per call on x86-64) and -Os ignores (one copy: the firmware .text budget). */
#if defined(__OPTIMIZE_SIZE__) && !defined(ADE_SINCOS_POLY)
/* size-optimised builds (-Os) call libm instead (0.3 KiB less .text: the firmware budget) unless
 * ADE_SINCOS_POLY is defined; the argument is within ADE_SC_ARG_MAX, on libm's short reduction path */
#define ADE_SC_ARG_MAX ADE_R(200.0) /* newlib reduces beyond 2^7 pi/2 (201 rad) by __kernel_rem_pio2f,
                                     * whose stack alone is about 0.4 KiB (the firmware budget) */
#if defined(__GNUC__)
__attribute__((always_inline)) /* two calls in place: no wrapper frame on the IK's deepest path */
#endif
static inline ade_sc ade_sincos_near(ade_real x)
{
    ade_sc out;
    out.s = ADE_SIN(x);
    out.c = ADE_COS(x);
    return out;
}
#else
static inline ade_sc ade_sincos_near(ade_real x)
{
    ade_sc out;
    const ade_real kf = ADE_SC_ROUND(x * ADE_SC_TWO_OVER_PI);
    const int32_t k = (int32_t)kf; /* |k| <= 333772 fits an int32_t */
    const ade_real r = ADE_SC_REDUCE(x, kf);
    const ade_real z = r * r;
    const uint32_t quadrant = (uint32_t)k & 3u; /* k mod 4, also for k < 0 (the conversion is modular) */
    out.s = r + (r * z) * ADE_SC_SIN_POLY(z);
    out.c = (ADE_R(1.0) - ADE_SC_HALF * z) + (z * z) * ADE_SC_COS_POLY(z);
    if ((quadrant & 1u) != 0u) { /* x = r + pi/2 (mod pi): (sin, cos) = (cos r, -sin r) */
        const ade_real t = out.s;
        out.s = out.c;
        out.c = -t;
    }
    if ((quadrant & 2u) != 0u) { /* a further pi: both change sign */
        out.s = -out.s;
        out.c = -out.c;
    }
    return out;
}
#define ADE_SC_ARG_MAX ADE_SC_MAX
#endif

#if defined(__OPTIMIZE_SIZE__) && !defined(ADE_SINCOS_POLY)
/* sin x and cos x (x in rad; any x: a NaN or an infinity gives NaNs, as libm does) */
static inline ade_sc ade_sincos(ade_real x)
{
    return ade_sincos_near(ADE_FABS(x) <= ADE_SC_ARG_MAX ? x : ade_wrap_pi(x));
}
#else
/* sin x and cos x beyond ADE_SC_ARG_MAX: x reduced by 2 pi first (ade_wrap_pi); NaNs for a NaN or an
 * infinity (no conversion of a NaN to int: undefined). Out of line: a rare path, kept out of the
 * bodies. */
static ADE_NOINLINE ade_sc ade_sincos_far(ade_real x)
{
    const ade_real r = ade_wrap_pi(x);
    ade_sc out;
    if (r != r) {
        out.s = out.c = r; /* NaN */
        return out;
    }
    return ade_sincos_near(r);
}

/* sin x and cos x (x in rad; any x: a NaN or an infinity gives NaNs); one comparison on the path of
 * every joint angle */
static inline ade_sc ade_sincos(ade_real x)
{
    return ADE_FABS(x) <= ADE_SC_ARG_MAX ? ade_sincos_near(x) : ade_sincos_far(x);
}
#endif

/* The four-angle helpers below: a unit may call neither (ade_dynamics.c: its bodies read q2..q4 only),
 * which clang reports for a static inline function of the main file (-Wunused-function). */
#if defined(__GNUC__)
#define ADE_SC_MAYBE_UNUSED __attribute__((unused))
#else
#define ADE_SC_MAYBE_UNUSED
#endif

#if defined(__OPTIMIZE_SIZE__) && !defined(ADE_SINCOS_POLY)
/* sc[i] = ade_sincos_near(q[i]), i = 0..3, for |q[i]| <= ADE_SC_ARG_MAX (the IK's clamped joints) */
static inline ADE_SC_MAYBE_UNUSED void ade_sincos4_near(const ade_real *restrict q, ade_sc *restrict sc)
{
    int i;
    for (i = 0; i < 4; ++i) {
        sc[i] = ade_sincos_near(q[i]);
    }
}
#else
/* sc[i] = (sin q[i], cos q[i]), i = 0..3, for |q[i]| <= ADE_SC_MAX (the IK's clamped joints; every
 * caller checks): ade_sincos_near's steps 1-3, and step 4 without a branch, as the rotation of
 * (sin r, cos r) by k quarter turns, (sin x, cos x) = (sr C + cr S, cr C - sr S) with C = cos(k pi/2)
 * and S = sin(k pi/2) in {-1, 0, 1}: exact products and sums, so the values are ade_sincos_near's
 * to the bit. C and S come from m = k - 4 round(k / 4) in {-2, ..., 2}: C = 1 - |m|, S = m (2 - |m|).
 * The same operations on every angle, no call and no alias (restrict): a compiler can evaluate two
 * or four angles at once (gcc -O2 on x86-64 does: 2 x 2 lanes, about 40 % fewer instructions). */
#define ADE_SC_QUARTERS ADE_R(4.0)      /* quarter turns per turn: m = k mod 4, centred */
#define ADE_SC_INV_QUARTERS ADE_R(0.25) /* its inverse (exact) */
static inline ADE_SC_MAYBE_UNUSED void ade_sincos4_near(const ade_real *restrict q, ade_sc *restrict sc)
{
    int i;
    for (i = 0; i < 4; ++i) {
        const ade_real kf = ADE_SC_ROUND(q[i] * ADE_SC_TWO_OVER_PI);
        const ade_real r = ADE_SC_REDUCE(q[i], kf);
        const ade_real z = r * r;
        const ade_real sr = r + (r * z) * ADE_SC_SIN_POLY(z);
        const ade_real cr = (ADE_R(1.0) - ADE_SC_HALF * z) + (z * z) * ADE_SC_COS_POLY(z);
        const ade_real m = kf - ADE_SC_QUARTERS * ADE_SC_ROUND(kf * ADE_SC_INV_QUARTERS);
        const ade_real am = ADE_FABS(m);
        const ade_real c = ADE_R(1.0) - am, s = m * (ADE_R(2.0) - am);
        sc[i].s = sr * c + cr * s;
        sc[i].c = cr * c - sr * s;
    }
}
#endif

/* sc[i] = ade_sincos(q[i]), i = 0..3: the prologue of every generated body, one call. The bodies then
 * read their sines and cosines from sc instead of keeping them in callee-saved registers across four
 * calls (the firmware's stack budget). */
static inline ADE_SC_MAYBE_UNUSED void ade_sincos4(const ade_real *restrict q, ade_sc *restrict sc)
{
    int i;
    for (i = 0; i < 4; ++i) {
        sc[i] = ade_sincos(q[i]);
    }
}

/* sc[i] = sin and cos of the left arm's joint angle i (S q for the right arm); ADE_E_NONFINITE when a
 * q[i] is not finite (sc untouched), else ADE_OK. A sum of the |q[i]| within ADE_SC_ARG_MAX proves
 * every angle finite and in the range of ade_sincos4_near in one test; otherwise each is tested (a
 * rare path, through ade_sincos). */
static ade_status left_sc(ade_arm arm, const ade_real q[4], ade_sc sc[4])
{
    ade_real xr[4];
    const ade_real *x = q; /* the left arm's angles are the caller's: no copy */
    if (arm == ADE_RIGHT) {
        to_left(arm, q, xr);
        x = xr;
    }
    if (ADE_FABS(x[0]) + ADE_FABS(x[1]) + ADE_FABS(x[2]) + ADE_FABS(x[3]) <= ADE_SC_ARG_MAX) {
        ade_sincos4_near(x, sc);
        return ADE_OK;
    }
    if (!all_finite(x, 4)) {
        return ADE_E_NONFINITE;
    }
    ade_sincos4(x, sc);
    return ADE_OK;
}

/* v in the left arm's joint space: v itself for the left arm, else S v copied into buf */
static const ade_real *left_vec(ade_arm arm, const ade_real v[4], ade_real buf[4])
{
    if (arm != ADE_RIGHT) {
        return v;
    }
    to_left(arm, v, buf);
    return buf;
}

/* ---- expression bodies (left arm; sc from left_sc) ---- */
static void inverse_dynamics_left(const ade_sc sc[4], const ade_real qd[4], const ade_real qdd[4],
                                  ade_real payload_kg, ade_real tau[4])
{
    const ade_real s2 = sc[1].s, c2 = sc[1].c;
    const ade_real s3 = sc[2].s, c3 = sc[2].c;
    const ade_real s4 = sc[3].s, c4 = sc[3].c;
    const ade_real dtheta1 = qd[0];
    const ade_real dtheta2 = qd[1];
    const ade_real dtheta3 = qd[2];
    const ade_real dtheta4 = qd[3];
    const ade_real ddtheta1 = qdd[0];
    const ade_real ddtheta2 = qdd[1];
    const ade_real ddtheta3 = qdd[2];
    const ade_real ddtheta4 = qdd[3];
    const ade_real m_payload = payload_kg;
    const ade_real n1z = ADE_DYN_I_PAN_ZZ*ddtheta1;
    const ade_real t4 = c2*ddtheta1;
    const ade_real a2x = -ADE_DYN_D2*t4 - ADE_DYN_G*s2;
    const ade_real t5 = ddtheta1*s2;
    const ade_real a2y = ADE_DYN_D2*t5 - ADE_DYN_G*c2;
    const ade_real t1 = (dtheta1*dtheta1);
    const ade_real a2z = -ADE_DYN_D2*t1;
    const ade_real w2x = -dtheta1*s2;
    const ade_real t6 = c2*dtheta1;
    const ade_real w2y = -t6;
    const ade_real wd2x = -dtheta2*t6 - t5;
    const ade_real wd2y = dtheta1*dtheta2*s2 - t4;
    const ade_real t10 = ADE_DYN_C_TILT_X*ADE_DYN_M_TILT;
    const ade_real t11 = ADE_DYN_C_TILT_Y*ADE_DYN_M_TILT*w2x - t10*w2y;
    const ade_real t12 = -ADE_DYN_C_TILT_Z*ADE_DYN_M_TILT*w2x + dtheta2*t10;
    const ade_real t7 = ADE_DYN_M_TILT*a2x;
    const ade_real t8 = ADE_DYN_C_TILT_Z*ADE_DYN_M_TILT;
    const ade_real t9 = ADE_DYN_C_TILT_Y*ADE_DYN_M_TILT;
    const ade_real f2x = -ddtheta2*t9 - dtheta2*t12 + t11*w2y + t7 + t8*wd2y;
    const ade_real t13 = ADE_DYN_M_TILT*a2y;
    const ade_real t14 = ADE_DYN_C_TILT_Z*ADE_DYN_M_TILT*w2y - dtheta2*t9;
    const ade_real f2y = ddtheta2*t10 + dtheta2*t14 - t11*w2x + t13 - t8*wd2x;
    const ade_real t15 = ADE_DYN_M_TILT*a2z;
    const ade_real t16 = ADE_DYN_I_TILT_XZ*w2x + ADE_DYN_I_TILT_YZ*w2y + ADE_DYN_I_TILT_ZZ*dtheta2;
    const ade_real t17 = ADE_DYN_I_TILT_XY*w2x + ADE_DYN_I_TILT_YY*w2y + ADE_DYN_I_TILT_YZ*dtheta2;
    const ade_real n2x = ADE_DYN_C_TILT_Y*t15 - ADE_DYN_C_TILT_Z*t13 + ADE_DYN_I_TILT_XX*wd2x + ADE_DYN_I_TILT_XY*wd2y + ADE_DYN_I_TILT_XZ*ddtheta2 - dtheta2*t17 + t16*w2y;
    const ade_real t18 = ADE_DYN_I_TILT_XX*w2x + ADE_DYN_I_TILT_XY*w2y + ADE_DYN_I_TILT_XZ*dtheta2;
    const ade_real n2y = -ADE_DYN_C_TILT_X*t15 + ADE_DYN_C_TILT_Z*t7 + ADE_DYN_I_TILT_XY*wd2x + ADE_DYN_I_TILT_YY*wd2y + ADE_DYN_I_TILT_YZ*ddtheta2 + dtheta2*t18 - t16*w2x;
    const ade_real n2z = ADE_DYN_C_TILT_X*t13 - ADE_DYN_C_TILT_Y*t7 + ADE_DYN_I_TILT_XZ*wd2x + ADE_DYN_I_TILT_YZ*wd2y + ADE_DYN_I_TILT_ZZ*ddtheta2 + t17*w2x - t18*w2y;
    const ade_real t19 = ADE_DYN_D3*w2y;
    const ade_real t20 = ADE_DYN_D3*wd2x + a2z + dtheta2*t19;
    const ade_real t21 = -ADE_DYN_D3*ddtheta2 + a2x + t19*w2x;
    const ade_real a3x = -c3*t21 - s3*t20;
    const ade_real a3y = -c3*t20 + s3*t21;
    const ade_real a3z = ADE_DYN_D3*(dtheta2*dtheta2) + ADE_DYN_D3*(w2x*w2x) - a2y;
    const ade_real t22 = -c3*w2x - dtheta2*s3;
    const ade_real w3x = t22;
    const ade_real t23 = -c3*dtheta2 + s3*w2x;
    const ade_real w3y = t23;
    const ade_real w3z = dtheta3 - w2y;
    const ade_real wd3x = -c3*wd2x - ddtheta2*s3 + dtheta3*t23;
    const ade_real wd3y = -c3*ddtheta2 - dtheta3*t22 + s3*wd2x;
    const ade_real wd3z = ddtheta3 - wd2y;
    const ade_real t24 = ADE_DYN_M_ROLL*a3x;
    const ade_real t25 = ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL;
    const ade_real t26 = ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL;
    const ade_real t27 = ADE_DYN_C_ROLL_X*ADE_DYN_M_ROLL;
    const ade_real t28 = ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*w3x - t27*w3y;
    const ade_real t29 = -ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*w3x + t27*w3z;
    const ade_real f3x = t24 + t25*wd3y - t26*wd3z + t28*w3y - t29*w3z;
    const ade_real t30 = ADE_DYN_M_ROLL*a3y;
    const ade_real t31 = ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*w3y - t26*w3z;
    const ade_real f3y = -t25*wd3x + t27*wd3z - t28*w3x + t30 + t31*w3z;
    const ade_real t32 = ADE_DYN_M_ROLL*a3z;
    const ade_real f3z = t26*wd3x - t27*wd3y + t29*w3x - t31*w3y + t32;
    const ade_real t33 = ADE_DYN_I_ROLL_XZ*w3x + ADE_DYN_I_ROLL_YZ*w3y + ADE_DYN_I_ROLL_ZZ*w3z;
    const ade_real t34 = ADE_DYN_I_ROLL_XY*w3x + ADE_DYN_I_ROLL_YY*w3y + ADE_DYN_I_ROLL_YZ*w3z;
    const ade_real n3x = ADE_DYN_C_ROLL_Y*t32 - ADE_DYN_C_ROLL_Z*t30 + ADE_DYN_I_ROLL_XX*wd3x + ADE_DYN_I_ROLL_XY*wd3y + ADE_DYN_I_ROLL_XZ*wd3z + t33*w3y - t34*w3z;
    const ade_real t35 = ADE_DYN_I_ROLL_XX*w3x + ADE_DYN_I_ROLL_XY*w3y + ADE_DYN_I_ROLL_XZ*w3z;
    const ade_real n3y = -ADE_DYN_C_ROLL_X*t32 + ADE_DYN_C_ROLL_Z*t24 + ADE_DYN_I_ROLL_XY*wd3x + ADE_DYN_I_ROLL_YY*wd3y + ADE_DYN_I_ROLL_YZ*wd3z - t33*w3x + t35*w3z;
    const ade_real n3z = ADE_DYN_C_ROLL_X*t30 - ADE_DYN_C_ROLL_Y*t24 + ADE_DYN_I_ROLL_XZ*wd3x + ADE_DYN_I_ROLL_YZ*wd3y + ADE_DYN_I_ROLL_ZZ*wd3z + t34*w3x - t35*w3y;
    const ade_real t36 = ADE_DYN_A3*w3x*w3z - ADE_DYN_A3*wd3y + ADE_DYN_D4*w3y*w3z + ADE_DYN_D4*wd3x + a3z;
    const ade_real t37 = (w3z*w3z);
    const ade_real t38 = -ADE_DYN_A3*w3y + ADE_DYN_D4*w3x;
    const ade_real t39 = -ADE_DYN_A3*t37 - ADE_DYN_D4*wd3z + a3x + t38*w3y;
    const ade_real a4x = -c4*t39 - s4*t36;
    const ade_real a4y = -c4*t36 + s4*t39;
    const ade_real a4z = -ADE_DYN_A3*wd3z + ADE_DYN_D4*t37 - a3y + t38*w3x;
    const ade_real t40 = -c4*w3x - s4*w3z;
    const ade_real w4x = t40;
    const ade_real t41 = -c4*w3z + s4*w3x;
    const ade_real w4y = t41;
    const ade_real w4z = dtheta4 - w3y;
    const ade_real wd4x = -c4*wd3x + dtheta4*t41 - s4*wd3z;
    const ade_real wd4y = -c4*wd3z - dtheta4*t40 + s4*wd3x;
    const ade_real wd4z = ddtheta4 - wd3y;
    const ade_real t42 = ADE_DYN_M_FOREARM + m_payload;
    const ade_real t43 = ADE_DYN_C_FOREARM_Z*ADE_DYN_M_FOREARM + ADE_DYN_TOOL_Z*m_payload;
    const ade_real t44 = ADE_DYN_TOOL_Y*m_payload;
    const ade_real t45 = ADE_DYN_C_FOREARM_Y*ADE_DYN_M_FOREARM + t44;
    const ade_real t46 = ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM;
    const ade_real t47 = t45*w4x - t46*w4y;
    const ade_real t48 = -t43*w4x + t46*w4z;
    const ade_real f4x = a4x*t42 + t43*wd4y - t45*wd4z + t47*w4y - t48*w4z;
    const ade_real t49 = t43*w4y - t45*w4z;
    const ade_real f4y = a4y*t42 - t43*wd4x + t46*wd4z - t47*w4x + t49*w4z;
    const ade_real f4z = a4z*t42 + t45*wd4x - t46*wd4y + t48*w4x - t49*w4y;
    const ade_real t50 = (ADE_DYN_TOOL_Y*ADE_DYN_TOOL_Y)*m_payload;
    const ade_real t51 = (ADE_DYN_TOOL_Z*ADE_DYN_TOOL_Z)*m_payload;
    const ade_real t52 = ADE_DYN_I_FOREARM_XX + t50 + t51;
    const ade_real t53 = ADE_DYN_I_FOREARM_YZ - ADE_DYN_TOOL_Z*t44;
    const ade_real t54 = ADE_DYN_I_FOREARM_ZZ + t50;
    const ade_real t55 = ADE_DYN_I_FOREARM_XZ*w4x + t53*w4y + t54*w4z;
    const ade_real t56 = ADE_DYN_I_FOREARM_YY + t51;
    const ade_real t57 = ADE_DYN_I_FOREARM_XY*w4x + t53*w4z + t56*w4y;
    const ade_real n4x = ADE_DYN_I_FOREARM_XY*wd4y + ADE_DYN_I_FOREARM_XZ*wd4z - a4y*t43 + a4z*t45 + t52*wd4x + t55*w4y - t57*w4z;
    const ade_real t58 = ADE_DYN_I_FOREARM_XY*w4y + ADE_DYN_I_FOREARM_XZ*w4z + t52*w4x;
    const ade_real n4y = ADE_DYN_I_FOREARM_XY*wd4x + a4x*t43 - a4z*t46 + t53*wd4z - t55*w4x + t56*wd4y + t58*w4z;
    const ade_real n4z = ADE_DYN_I_FOREARM_XZ*wd4x - a4x*t45 + a4y*t46 + t53*wd4y + t54*wd4z + t57*w4x - t58*w4y;
    const ade_real R4Fx = -c4*f4x + f4y*s4;
    const ade_real R4Fz = -c4*f4y - f4x*s4;
    const ade_real N3x = ADE_DYN_D4*R4Fz - c4*n4x + n3x + n4y*s4;
    const ade_real N3y = -ADE_DYN_A3*R4Fz + n3y - n4z;
    const ade_real N3z = -ADE_DYN_A3*f4z - ADE_DYN_D4*R4Fx - c4*n4y + n3z - n4x*s4;
    const ade_real F3x = R4Fx + f3x;
    const ade_real F3y = f3y - f4z;
    const ade_real F3z = R4Fz + f3z;
    const ade_real R3Fx = -F3x*c3 + F3y*s3;
    const ade_real R3Fz = -F3x*s3 - F3y*c3;
    const ade_real N2x = ADE_DYN_D3*R3Fz - N3x*c3 + N3y*s3 + n2x;
    const ade_real N2y = -N3z + n2y;
    const ade_real N2z = -ADE_DYN_D3*R3Fx - N3x*s3 - N3y*c3 + n2z;
    const ade_real F2x = R3Fx + f2x;
    const ade_real F2y = -F3z + f2y;
    const ade_real R2Fx = F2x*c2 - F2y*s2;
    const ade_real N1z = -ADE_DYN_D2*R2Fx - N2x*s2 - N2y*c2 + n1z;
    tau[0] = N1z;
    tau[1] = N2z;
    tau[2] = N3z;
    tau[3] = n4z;
}

/* h = C(q, qd) qd + g(q): the inverse dynamics at qdd = 0 (one Newton-Euler body serves both) */
static void bias_left(const ade_sc sc[4], const ade_real qd[4], ade_real payload_kg, ade_real h[4])
{
    const ade_real zero[4] = {ADE_R(0.0), ADE_R(0.0), ADE_R(0.0), ADE_R(0.0)};
    inverse_dynamics_left(sc, qd, zero, payload_kg, h);
}

/* Lower triangle of M (row >= col), then mirrored into the upper triangle (unrolled: it is a third
 * of the call's stores). */
static void mass_matrix_left(const ade_sc sc[4], ade_real payload_kg, ade_real M[16])
{
    const ade_real s2 = sc[1].s, c2 = sc[1].c;
    const ade_real s3 = sc[2].s, c3 = sc[2].c;
    const ade_real s4 = sc[3].s, c4 = sc[3].c;
    const ade_real m_payload = payload_kg;
    const ade_real t0 = ADE_DYN_C_TILT_Z*ADE_DYN_M_TILT;
    const ade_real t1 = ADE_DYN_D2*s2;
    const ade_real t2 = ADE_DYN_M_ROLL*t1;
    const ade_real t3 = s2*s3;
    const ade_real t4 = c3*s2;
    const ade_real t5 = ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM;
    const ade_real t6 = ADE_DYN_C_FOREARM_Z*ADE_DYN_M_FOREARM + ADE_DYN_TOOL_Z*m_payload;
    const ade_real t7 = -c2*s4 - c4*t4;
    const ade_real t8 = ADE_DYN_M_FOREARM + m_payload;
    const ade_real t9 = ADE_DYN_A3*t3 + ADE_DYN_D4*t4 - t1;
    const ade_real t10 = ADE_DYN_D2*c2;
    const ade_real t11 = ADE_DYN_D3*t3 + c3*t10;
    const ade_real t12 = -ADE_DYN_D4*c2 + t11;
    const ade_real t13 = -c4*t9 + s4*t12;
    const ade_real t14 = t13*t8 + t3*t5 - t6*t7;
    const ade_real t15 = ADE_DYN_TOOL_Y*m_payload;
    const ade_real t16 = ADE_DYN_C_FOREARM_Y*ADE_DYN_M_FOREARM + t15;
    const ade_real t17 = -c2*c4 + c3*s2*s4;
    const ade_real t18 = -c4*t12 - s4*t9;
    const ade_real t19 = -t16*t3 + t17*t6 + t18*t8;
    const ade_real t20 = c4*t14 + s4*t19;
    const ade_real t21 = ADE_DYN_M_ROLL*c2;
    const ade_real t22 = ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL;
    const ade_real t23 = s3*t10;
    const ade_real t24 = ADE_DYN_D3*t4;
    const ade_real t25 = ADE_DYN_M_ROLL*(-t23 + t24);
    const ade_real t26 = -ADE_DYN_A3*c2 + t23 - t24;
    const ade_real t27 = t26*t8;
    const ade_real t28 = t16*t7;
    const ade_real t29 = ADE_DYN_C_ROLL_X*t21 + t17*t5 - t22*t4 + t25 - t27 - t28;
    const ade_real t30 = c4*t19 - s4*t14;
    const ade_real t31 = -ADE_DYN_C_ROLL_Y*t21 + ADE_DYN_M_ROLL*t11 - t22*t3 - t30;
    const ade_real t32 = c3*t31 - s3*t29;
    const ade_real t33 = ADE_DYN_I_ROLL_ZZ*c2;
    const ade_real t34 = ADE_DYN_I_ROLL_XZ*t4;
    const ade_real t35 = ADE_DYN_I_ROLL_YZ*t3;
    const ade_real t36 = ADE_DYN_C_ROLL_X*t25;
    const ade_real t37 = ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t11;
    const ade_real t38 = ADE_DYN_A3*(ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM*t17 - t27 - t28);
    const ade_real t39 = ADE_DYN_I_FOREARM_YZ - ADE_DYN_TOOL_Z*t15;
    const ade_real t40 = (ADE_DYN_TOOL_Z*ADE_DYN_TOOL_Z)*m_payload;
    const ade_real t41 = ADE_DYN_I_FOREARM_YY + t40;
    const ade_real t42 = ADE_DYN_I_FOREARM_XY*t7 + t17*t41 + t18*t6 - t26*t5 + t3*t39;
    const ade_real t43 = c4*t42;
    const ade_real t44 = (ADE_DYN_TOOL_Y*ADE_DYN_TOOL_Y)*m_payload;
    const ade_real t45 = ADE_DYN_I_FOREARM_XX + t40 + t44;
    const ade_real t46 = ADE_DYN_I_FOREARM_XY*t17 + ADE_DYN_I_FOREARM_XZ*t3 - t13*t6 + t16*t26 + t45*t7;
    const ade_real t47 = s4*t46;
    const ade_real t48 = -ADE_DYN_D4*t30;
    const ade_real t49 = -t20;
    const ade_real t50 = ADE_DYN_I_FOREARM_ZZ + t44;
    const ade_real t51 = ADE_DYN_I_FOREARM_XZ*t7 + t13*t5 - t16*t18 + t17*t39 + t3*t50;
    const ade_real t52 = -ADE_DYN_A3*t49 + ADE_DYN_C_ROLL_X*ADE_DYN_D2*ADE_DYN_M_ROLL*s2 + ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t11 + ADE_DYN_I_ROLL_XY*c3*s2 - ADE_DYN_I_ROLL_YY*t3 + ADE_DYN_I_ROLL_YZ*c2 - t51;
    const ade_real t53 = ADE_DYN_I_ROLL_XY*s3;
    const ade_real t54 = -ADE_DYN_C_ROLL_Y*t2 - ADE_DYN_C_ROLL_Z*t25 + ADE_DYN_D4*t49 + ADE_DYN_I_ROLL_XX*c3*s2 + ADE_DYN_I_ROLL_XZ*c2 - c4*t46 - s2*t53 + s4*t42;
    const ade_real t55 = ADE_DYN_M_ROLL*s3;
    const ade_real t56 = ADE_DYN_D3*t55;
    const ade_real t57 = s3*s4;
    const ade_real t58 = ADE_DYN_D3*s3;
    const ade_real t59 = c4*s3;
    const ade_real t60 = t16*t59 + t5*t57 + t58*t8;
    const ade_real t61 = c4*t6;
    const ade_real t62 = ADE_DYN_D3*c3;
    const ade_real t63 = ADE_DYN_A3*c3 - ADE_DYN_D4*s3;
    const ade_real t64 = -c4*t63 + s4*t62;
    const ade_real t65 = c3*t5 - s3*t61 + t64*t8;
    const ade_real t66 = -c4*t62 - s4*t63;
    const ade_real t67 = -c3*t16 - s3*s4*t6 + t66*t8;
    const ade_real t68 = c4*t67 - s4*t65;
    const ade_real t69 = -c4*t65 - s4*t67;
    const ade_real t70 = ADE_DYN_I_FOREARM_XZ*t59 + c3*t50 - t16*t66 - t39*t57 + t5*t64;
    const ade_real t71 = ADE_DYN_I_FOREARM_XY*c4;
    const ade_real t72 = c3*t39 + s3*t71 - t41*t57 - t5*t58 + t6*t66;
    const ade_real t73 = ADE_DYN_I_FOREARM_XY*s4;
    const ade_real t74 = ADE_DYN_I_FOREARM_XZ*c3 - s3*t73 + t16*t58 + t45*t59 - t6*t64;
    const ade_real t75 = ADE_DYN_D4*t8;
    M[0] = -ADE_DYN_D2*(c2*(-ADE_DYN_M_TILT*t10 - c2*t0 - t32) - s2*(-ADE_DYN_C_ROLL_X*ADE_DYN_M_ROLL*t3 - ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t4 + ADE_DYN_M_TILT*t1 + s2*t0 + t2 + t20)) + ADE_DYN_I_PAN_ZZ - c2*(-ADE_DYN_I_TILT_XY*s2 - ADE_DYN_I_TILT_YY*c2 - t0*t10 - t33 - t34 + t35 - t36 + t37 - t38 + t43 + t47 + t48) - s2*(ADE_DYN_D3*(-c3*t29 - s3*t31) - ADE_DYN_I_TILT_XX*s2 - ADE_DYN_I_TILT_XY*c2 - c3*t54 + s3*t52 - t0*t1);
    M[4] = ADE_DYN_C_TILT_X*ADE_DYN_D2*ADE_DYN_M_TILT*s2 + ADE_DYN_C_TILT_Y*ADE_DYN_D2*ADE_DYN_M_TILT*c2 + ADE_DYN_D3*t32 - ADE_DYN_I_TILT_XZ*s2 - ADE_DYN_I_TILT_YZ*c2 - c3*t52 - s3*t54;
    M[5] = -ADE_DYN_D3*(-c3*(ADE_DYN_D3*ADE_DYN_M_ROLL*c3 - c3*t22 - t68) + s3*(ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*s3 - t56 - t60)) + ADE_DYN_I_TILT_ZZ - c3*(-ADE_DYN_A3*t69 + ADE_DYN_C_ROLL_Z*ADE_DYN_D3*ADE_DYN_M_ROLL*c3 - ADE_DYN_I_ROLL_YY*c3 - t53 - t70) - s3*(ADE_DYN_C_ROLL_Z*ADE_DYN_D3*t55 + ADE_DYN_D4*t69 - ADE_DYN_I_ROLL_XX*s3 - ADE_DYN_I_ROLL_XY*c3 - c4*t74 + s4*t72);
    M[8] = t33 + t34 - t35 + t36 - t37 + t38 - t43 - t47 - t48;
    M[9] = -ADE_DYN_A3*t60 - ADE_DYN_C_ROLL_X*t56 - ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t62 + ADE_DYN_D4*t68 - ADE_DYN_I_ROLL_XZ*s3 - ADE_DYN_I_ROLL_YZ*c3 - c4*t72 - s4*t74;
    M[10] = ADE_DYN_A3*(ADE_DYN_A3*t8 - c4*t5 + s4*t16) - ADE_DYN_D4*(-c4*(c4*t75 - t61) + s4*(s4*t6 - s4*t75)) + ADE_DYN_I_ROLL_ZZ - c4*(ADE_DYN_A3*t5 + ADE_DYN_D4*t61 - c4*t41 - t73) - s4*(-ADE_DYN_A3*t16 + ADE_DYN_D4*s4*t6 - s4*t45 - t71);
    M[12] = t51;
    M[13] = t70;
    M[14] = -ADE_DYN_D4*c4*t16 - ADE_DYN_D4*s4*t5 - ADE_DYN_I_FOREARM_XZ*s4 - c4*t39;
    M[15] = t50;

    M[1] = M[4];
    M[2] = M[8];
    M[3] = M[12];
    M[6] = M[9];
    M[7] = M[13];
    M[11] = M[14];
}

/* M of ``arm`` (with payload), in the arm's own joint space: S M_left(S q) S for the right arm
 * (sc: left_sc's). */
static void mass_matrix_arm(ade_arm arm, const ade_sc sc[4], ade_real payload_kg, ade_real M[16])
{
    mass_matrix_left(sc, payload_kg, M);
    if (arm == ADE_RIGHT) {
        M[1] = -M[1];
        M[3] = -M[3];
        M[4] = -M[4];
        M[6] = -M[6];
        M[9] = -M[9];
        M[11] = -M[11];
        M[12] = -M[12];
        M[14] = -M[14];
    }
}

/* Solve M x = b in place (b -> x) by Cholesky M = L L^T, L in the lower triangle of M (destroyed).
 * Returns 0 when a pivot is not positive or not finite (M not numerically positive definite). */
static int cholesky_solve(ade_real M[16], ade_real b[4])
{
    int i, j, k;
    for (j = 0; j < 4; ++j) {
        ade_real d = M[4 * j + j];
        for (k = 0; k < j; ++k) {
            d -= M[4 * j + k] * M[4 * j + k];
        }
        if (!(d > ADE_R(0.0)) || !ADE_ISFINITE(d)) {
            return 0;
        }
        M[4 * j + j] = ADE_SQRT(d);
        for (i = j + 1; i < 4; ++i) {
            ade_real s = M[4 * i + j];
            for (k = 0; k < j; ++k) {
                s -= M[4 * i + k] * M[4 * j + k];
            }
            M[4 * i + j] = s / M[4 * j + j];
        }
    }
    for (i = 0; i < 4; ++i) { /* L y = b */
        for (k = 0; k < i; ++k) {
            b[i] -= M[4 * i + k] * b[k];
        }
        b[i] /= M[4 * i + i];
    }
    for (i = 3; i >= 0; --i) { /* L^T x = y */
        for (k = i + 1; k < 4; ++k) {
            b[i] -= M[4 * k + i] * b[k];
        }
        b[i] /= M[4 * i + i];
    }
    return 1;
}

/* ---- public functions ---- */
ade_status ade_inverse_dynamics(ade_arm arm, const ade_real q[4], const ade_real qd[4], const ade_real qdd[4],
                                ade_real payload_kg, ade_real tau[4])
{
    ade_sc sc[4];
    ade_real qdl[4], qddl[4], out[4];
    if (!arm_ok(arm) || q == NULL || qd == NULL || qdd == NULL || tau == NULL) {
        return ADE_E_ARG;
    }
    if (left_sc(arm, q, sc) != ADE_OK || !rates_finite(qd, qdd, payload_kg)) {
        return ADE_E_NONFINITE;
    }
    if (!(payload_kg >= ADE_R(0.0) && payload_kg <= ADE_PAYLOAD_MAX_KG)) {
        return ADE_E_ARG;
    }
    inverse_dynamics_left(sc, left_vec(arm, qd, qdl), left_vec(arm, qdd, qddl), payload_kg, out);
    mirror_vec(arm, out);
    if (!all_finite(out, 4)) {
        return ADE_E_NONFINITE;
    }
    copy_n(tau, out, 4);
    return ADE_OK;
}

ade_status ade_mass_matrix(ade_arm arm, const ade_real q[4], ade_real M[16])
{
    ade_sc sc[4];
    if (!arm_ok(arm) || q == NULL || M == NULL) {
        return ADE_E_ARG;
    }
    if (left_sc(arm, q, sc) != ADE_OK) {
        return ADE_E_NONFINITE;
    }
    /* Written in place: every argument is checked, and M is finite for any finite q (a polynomial in
     * the joints' sines and cosines, no division), so no failure can follow. */
    mass_matrix_arm(arm, sc, ADE_R(0.0), M);
    return ADE_OK;
}

ade_status ade_bias(ade_arm arm, const ade_real q[4], const ade_real qd[4], ade_real payload_kg, ade_real h[4])
{
    ade_sc sc[4];
    ade_real qdl[4], out[4];
    if (!arm_ok(arm) || q == NULL || qd == NULL || h == NULL) {
        return ADE_E_ARG;
    }
    if (left_sc(arm, q, sc) != ADE_OK || !rates_finite(qd, NULL, payload_kg)) {
        return ADE_E_NONFINITE;
    }
    if (!(payload_kg >= ADE_R(0.0) && payload_kg <= ADE_PAYLOAD_MAX_KG)) {
        return ADE_E_ARG;
    }
    bias_left(sc, left_vec(arm, qd, qdl), payload_kg, out);
    mirror_vec(arm, out);
    if (!all_finite(out, 4)) {
        return ADE_E_NONFINITE;
    }
    copy_n(h, out, 4);
    return ADE_OK;
}

ade_status ade_forward_dynamics(ade_arm arm, const ade_real q[4], const ade_real qd[4], const ade_real tau[4],
                                ade_real payload_kg, ade_real qdd[4])
{
    ade_sc sc[4];
    ade_real qdl[4], h[4], M[16], x[4];
    int i;
    if (!arm_ok(arm) || q == NULL || qd == NULL || tau == NULL || qdd == NULL) {
        return ADE_E_ARG;
    }
    if (left_sc(arm, q, sc) != ADE_OK || !rates_finite(qd, tau, payload_kg)) {
        return ADE_E_NONFINITE;
    }
    if (!(payload_kg >= ADE_R(0.0) && payload_kg <= ADE_PAYLOAD_MAX_KG)) {
        return ADE_E_ARG;
    }
    bias_left(sc, left_vec(arm, qd, qdl), payload_kg, h);
    mirror_vec(arm, h);
    mass_matrix_arm(arm, sc, payload_kg, M);
    for (i = 0; i < 4; ++i) {
        x[i] = tau[i] - h[i];
    }
    if (!cholesky_solve(M, x) || !all_finite(x, 4)) {
        return ADE_E_NONFINITE;
    }
    copy_n(qdd, x, 4);
    return ADE_OK;
}
