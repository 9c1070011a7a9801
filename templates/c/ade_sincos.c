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
