/*
 * ade_arm.c -- kinematics, gravity, pointing and IK of the two 4-DOF ADE arms (IntRoLab Johnny-0).
 *
 * GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/ade_arm.c.j2).
 * Generator: derive 0.1.0 / codegen c-4
 * Model data (derive/model/data/model.toml) sha256: 61b2821a3999e6abcb9506d4d99c3c561fe2b8553d27afa49975aa5cd472b551
 *
 * Expression bodies: the SymPy expressions of derive.symbolic.kinematics, derive.symbolic.gravity and derive.symbolic.pointing
 * after common-subexpression elimination (sympy.cse); t<n> are the shared subexpressions, s<i> / c<i>
 * the sine / cosine of joint i, computed together by one ade_sincos call (below).
 * See ade_arm.h for the contract of every public function.
 */
#include "ade_arm.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#ifdef ADE_SINGLE_PRECISION
#define ADE_R(x) x##f
#define ADE_SIN sinf
#define ADE_COS cosf
#define ADE_ATAN2 atan2f
#define ADE_ACOS acosf
#define ADE_SQRT sqrtf
#define ADE_FABS fabsf
#define ADE_FLOOR floorf
#define ADE_FMOD fmodf
#else
#define ADE_R(x) x
#define ADE_SIN sin
#define ADE_COS cos
#define ADE_ATAN2 atan2
#define ADE_ACOS acos
#define ADE_SQRT sqrt
#define ADE_FABS fabs
#define ADE_FLOOR floor
#define ADE_FMOD fmod
#endif
#define ADE_ISFINITE(x) isfinite(x)
/* Keeps the IK's search and refinement frames apart: the deepest call then needs the larger of the
 * two, not their sum (ade_ik's stack budget). Only a code-placement hint: without it the code is the same. */
#if defined(__GNUC__)
#define ADE_NOINLINE __attribute__((noinline))
#else
#define ADE_NOINLINE
#endif
/* gcc's basic-block vectorizer pairs the stores of WHERE's body at the cost of more shuffles than it
 * saves (x86-64 -O2: 40 instructions more per call, measured by bench/bench_c.py): off for that body
 * only. Only a code-generation hint: without it the results are the same. */
/* ADE_FAST_KERNELS (1 or 0): the fast kernels' paths, WHERE and the base Jacobian as bodies of their own,
 * the finiteness of a vector tested through its sum; about 0.6 KiB more .text in float -Os than their
 * size paths (fk_left + the tool product, jac_axes_left + jac_cross, one test per value), which
 * give the same values to rounding. Default: 1, 0 in size-optimised builds (the firmware's .text budget). */
#ifndef ADE_FAST_KERNELS
#if defined(__OPTIMIZE_SIZE__)
#define ADE_FAST_KERNELS 0
#else
#define ADE_FAST_KERNELS 1
#endif
#endif
#if defined(__GNUC__) && !defined(__clang__)
#define ADE_NO_SLP __attribute__((optimize("no-tree-slp-vectorize")))
#else
#define ADE_NO_SLP
#endif
#define ADE_PI ADE_R(3.14159265358979323846)
/* m: ade_point scales a target whose |x| or |y| is beyond this down to it (its direction). There
 * d2 / rho <= 1e-16 in double, 1e-9 in float, below the rounding of the angles, so the angles are the
 * same to rounding, and x^2 + y^2 <= 2 ADE_POINT_FAR^2 cannot overflow. */
#ifdef ADE_SINGLE_PRECISION
#define ADE_POINT_FAR ADE_R(1e8)
#else
#define ADE_POINT_FAR ADE_R(1e15)
#endif


/* ==== Model constants, left arm (SI units; source: derive/model/data/model.toml) ==== */
#define ADE_LEFT_D2 (ADE_R(0.09471141)) /* m, 'Distance entre le repere 1 et le repere 2' (p. 32-34) */
#define ADE_LEFT_D3 (ADE_R(0.31623)) /* m, 'Distance entre le repere 2 et le repere 3' (p. 32-34) */
#define ADE_LEFT_A3 (ADE_R(0.0127)) /* m, 'Distance entre le repere 3 et le repere 4' (p. 32-34) */
#define ADE_LEFT_D4 (ADE_R(0.031115)) /* m, 'Distance entre le repere 3 et le repere 4' (p. 32-34) */
#define ADE_LEFT_TOOL_X (ADE_R(0.0)) /* m, frame-4 origin of frame 'tool', 'Distance entre le repere 4 et le repere Outil' (p. 34) */
#define ADE_LEFT_TOOL_Y (ADE_R(0.2686564)) /* m, frame-4 origin of frame 'tool', 'Distance entre le repere 4 et le repere Outil' (p. 34) */
#define ADE_LEFT_TOOL_Z (ADE_R(0.007977)) /* m, frame-4 origin of frame 'tool', 'Distance entre le repere 4 et le repere Outil' (p. 34) */
#define ADE_LEFT_FINGER_UPPER_X (ADE_R(0.0254)) /* m, frame-4 origin of frame 'finger_upper', 'Distance entre le repere 4 et le repere de la pince du haut' (p. 33) */
#define ADE_LEFT_FINGER_UPPER_Y (ADE_R(0.21844)) /* m, frame-4 origin of frame 'finger_upper', 'Distance entre le repere 4 et le repere de la pince du haut' (p. 33) */
#define ADE_LEFT_FINGER_UPPER_Z (ADE_R(0.01039)) /* m, frame-4 origin of frame 'finger_upper', 'Distance entre le repere 4 et le repere de la pince du haut' (p. 33) */
#define ADE_LEFT_FINGER_LOWER_X (ADE_R(-0.0254)) /* m, frame-4 origin of frame 'finger_lower', 'Distance entre le repere 4 et le repere de la pince du bas' (p. 34) */
#define ADE_LEFT_FINGER_LOWER_Y (ADE_R(0.21844)) /* m, frame-4 origin of frame 'finger_lower', 'Distance entre le repere 4 et le repere de la pince du bas' (p. 34) */
#define ADE_LEFT_FINGER_LOWER_Z (ADE_R(0.01039)) /* m, frame-4 origin of frame 'finger_lower', 'Distance entre le repere 4 et le repere de la pince du bas' (p. 34) */
#define ADE_LEFT_M_PAN (ADE_R(1.50209103)) /* kg, 'Proprietes de masse', pan link, p. 23 */
#define ADE_LEFT_C_PAN_X (ADE_R(-4.58e-06)) /* m, COM of the pan link in its frame, 'Proprietes de masse' p. 23 */
#define ADE_LEFT_C_PAN_Y (ADE_R(0.03120604)) /* m, COM of the pan link in its frame, 'Proprietes de masse' p. 23 */
#define ADE_LEFT_C_PAN_Z (ADE_R(-0.02992782)) /* m, COM of the pan link in its frame, 'Proprietes de masse' p. 23 */
#define ADE_LEFT_M_TILT (ADE_R(1.77083411)) /* kg, 'Proprietes de masse', tilt link, p. 24 */
#define ADE_LEFT_C_TILT_X (ADE_R(-0.00690346)) /* m, COM of the tilt link in its frame, 'Proprietes de masse' p. 24 */
#define ADE_LEFT_C_TILT_Y (ADE_R(0.03925534)) /* m, COM of the tilt link in its frame, 'Proprietes de masse' p. 24 */
#define ADE_LEFT_C_TILT_Z (ADE_R(-0.00828557)) /* m, COM of the tilt link in its frame, 'Proprietes de masse' p. 24 */
#define ADE_LEFT_M_ROLL (ADE_R(3.18827858)) /* kg, 'Proprietes de masse', roll link, p. 25 */
#define ADE_LEFT_C_ROLL_X (ADE_R(0.01378839)) /* m, COM of the roll link in its frame, 'Proprietes de masse' p. 25 */
#define ADE_LEFT_C_ROLL_Y (ADE_R(-0.00550664)) /* m, COM of the roll link in its frame, 'Proprietes de masse' p. 25 */
#define ADE_LEFT_C_ROLL_Z (ADE_R(0.1017805)) /* m, COM of the roll link in its frame, 'Proprietes de masse' p. 25 */
#define ADE_LEFT_M_FOREARM (ADE_R(1.75776037)) /* kg, 'Proprietes de masse', forearm link, 'Avant bras (avec la pince)' p. 27 */
#define ADE_LEFT_C_FOREARM_X (ADE_R(0.00100141)) /* m, COM of the forearm link in its frame, 'Proprietes de masse' 'Avant bras (avec la pince)' p. 27 */
#define ADE_LEFT_C_FOREARM_Y (ADE_R(0.16211087)) /* m, COM of the forearm link in its frame, 'Proprietes de masse' 'Avant bras (avec la pince)' p. 27 */
#define ADE_LEFT_C_FOREARM_Z (ADE_R(0.00670877)) /* m, COM of the forearm link in its frame, 'Proprietes de masse' 'Avant bras (avec la pince)' p. 27 */
#define ADE_LEFT_G (ADE_R(9.81)) /* m/s^2, 'Compensation de gravite' (p. 17) */

/* ==== Model constants, right arm (SI units; source: derive/model/data/model.toml) ==== */
#define ADE_RIGHT_D2 (ADE_R(0.09471141)) /* m, 'Distance entre le repere 1 et le repere 2' (p. 32-34) */
#define ADE_RIGHT_D3 (ADE_R(0.31623)) /* m, 'Distance entre le repere 2 et le repere 3' (p. 32-34) */
#define ADE_RIGHT_A3 (ADE_R(0.0127)) /* m, 'Distance entre le repere 3 et le repere 4' (p. 32-34) */
#define ADE_RIGHT_D4 (ADE_R(0.031115)) /* m, 'Distance entre le repere 3 et le repere 4' (p. 32-34) */
#define ADE_RIGHT_TOOL_X (ADE_R(0.0)) /* m, frame-4 origin of frame 'tool', 'Distance entre le repere 4 et le repere Outil' (p. 34) -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_TOOL_Y (ADE_R(0.2686564)) /* m, frame-4 origin of frame 'tool', 'Distance entre le repere 4 et le repere Outil' (p. 34) -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_TOOL_Z (ADE_R(-0.007977)) /* m, frame-4 origin of frame 'tool', 'Distance entre le repere 4 et le repere Outil' (p. 34) -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_FINGER_UPPER_X (ADE_R(0.0254)) /* m, frame-4 origin of frame 'finger_upper', 'Distance entre le repere 4 et le repere de la pince du haut' (p. 33) -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_FINGER_UPPER_Y (ADE_R(0.21844)) /* m, frame-4 origin of frame 'finger_upper', 'Distance entre le repere 4 et le repere de la pince du haut' (p. 33) -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_FINGER_UPPER_Z (ADE_R(-0.01039)) /* m, frame-4 origin of frame 'finger_upper', 'Distance entre le repere 4 et le repere de la pince du haut' (p. 33) -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_FINGER_LOWER_X (ADE_R(-0.0254)) /* m, frame-4 origin of frame 'finger_lower', 'Distance entre le repere 4 et le repere de la pince du bas' (p. 34) -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_FINGER_LOWER_Y (ADE_R(0.21844)) /* m, frame-4 origin of frame 'finger_lower', 'Distance entre le repere 4 et le repere de la pince du bas' (p. 34) -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_FINGER_LOWER_Z (ADE_R(-0.01039)) /* m, frame-4 origin of frame 'finger_lower', 'Distance entre le repere 4 et le repere de la pince du bas' (p. 34) -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_M_PAN (ADE_R(1.50209103)) /* kg, 'Proprietes de masse', pan link, p. 23 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_PAN_X (ADE_R(-4.58e-06)) /* m, COM of the pan link in its frame, 'Proprietes de masse' p. 23 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_PAN_Y (ADE_R(-0.03120604)) /* m, COM of the pan link in its frame, 'Proprietes de masse' p. 23 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_PAN_Z (ADE_R(-0.02992782)) /* m, COM of the pan link in its frame, 'Proprietes de masse' p. 23 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_M_TILT (ADE_R(1.77083411)) /* kg, 'Proprietes de masse', tilt link, p. 24 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_TILT_X (ADE_R(-0.00690346)) /* m, COM of the tilt link in its frame, 'Proprietes de masse' p. 24 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_TILT_Y (ADE_R(0.03925534)) /* m, COM of the tilt link in its frame, 'Proprietes de masse' p. 24 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_TILT_Z (ADE_R(0.00828557)) /* m, COM of the tilt link in its frame, 'Proprietes de masse' p. 24 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_M_ROLL (ADE_R(3.18827858)) /* kg, 'Proprietes de masse', roll link, p. 25 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_ROLL_X (ADE_R(0.01378839)) /* m, COM of the roll link in its frame, 'Proprietes de masse' p. 25 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_ROLL_Y (ADE_R(0.00550664)) /* m, COM of the roll link in its frame, 'Proprietes de masse' p. 25 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_ROLL_Z (ADE_R(0.1017805)) /* m, COM of the roll link in its frame, 'Proprietes de masse' p. 25 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_M_FOREARM (ADE_R(1.75776037)) /* kg, 'Proprietes de masse', forearm link, 'Avant bras (avec la pince)' p. 27 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_FOREARM_X (ADE_R(0.00100141)) /* m, COM of the forearm link in its frame, 'Proprietes de masse' 'Avant bras (avec la pince)' p. 27 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_FOREARM_Y (ADE_R(0.16211087)) /* m, COM of the forearm link in its frame, 'Proprietes de masse' 'Avant bras (avec la pince)' p. 27 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_C_FOREARM_Z (ADE_R(-0.00670877)) /* m, COM of the forearm link in its frame, 'Proprietes de masse' 'Avant bras (avec la pince)' p. 27 -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py) */
#define ADE_RIGHT_G (ADE_R(9.81)) /* m/s^2, 'Compensation de gravite' (p. 17) */

/* ==== Sagittal mirror (derive/mirror.py; every relation checked at generation time against the
 * right arm's own SymPy expressions by derive.emit.codegen.mirror_spec) ====
 * Only the left arm's expressions are emitted. With M the reflection of the base frame (y -> -y),
 * s = (-1, 1, -1, 1) the joint sign map, D_4 / D_T the constant axis flips of frame 4 / the tool frame:
 *   right 0_4T(q) = M 0_4T_left(s q) D_4,   right 0_TT(q) = M 0_TT_left(s q) D_T,
 *   right Jacobian column i: v_i = s_i M v_i_left, w_i = -s_i M w_i_left (w is a pseudo-vector, det M = -1),
 *   right tau(q) = s * tau_left(s q) (gravity along z is mirror-invariant),
 *   right pointing at A = s * left pointing at M A; right IK of A = s * left IK of M A from seed s q_seed
 *   (the joint limits map onto each other). */
#define ADE_MIRROR_AXIS 1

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

/* ==== Generated bodies, left arm ==== */

/* The bodies of q take the joints' sines and cosines, sc[i] = ade_sincos(q[i]), from their caller:
 * the kernel's frame is then not stacked on the body's (the firmware's stack budget). */

/* 0_4T(q), top three rows, row-major (derive.symbolic.kinematics.fk) */
static void fk_left(const ade_sc sc[4], ade_real T[12])
{
    const ade_real s1 = sc[0].s, c1 = sc[0].c;
    const ade_real s2 = sc[1].s, c2 = sc[1].c;
    const ade_real s3 = sc[2].s, c3 = sc[2].c;
    const ade_real s4 = sc[3].s, c4 = sc[3].c;
    const ade_real t0 = s1*s3;
    const ade_real t1 = c2*c4;
    const ade_real t2 = c3*t1 - s2*s4;
    const ade_real t3 = c4*s2;
    const ade_real t4 = c2*s4;
    const ade_real t5 = -c3*t4 - t3;
    const ade_real t6 = c1*s3;
    const ade_real t7 = ADE_LEFT_A3*s3 - ADE_LEFT_D2 + ADE_LEFT_D4*c3;
    const ade_real t8 = ADE_LEFT_A3*c3 - ADE_LEFT_D4*s3;
    const ade_real t9 = -ADE_LEFT_D3*s2 - c2*t8;
    T[0] = c1*t2 - c4*t0;
    T[1] = c1*t5 + s4*t0;
    T[2] = -c2*t6 - c3*s1;
    T[3] = c1*t9 + s1*t7;
    T[4] = c4*t6 + s1*t2;
    T[5] = s1*t5 - s4*t6;
    T[6] = c1*c3 - c2*t0;
    T[7] = -c1*t7 + s1*t9;
    T[8] = -c3*t3 - t4;
    T[9] = c3*s2*s4 - t1;
    T[10] = s2*s3;
    T[11] = -ADE_LEFT_D3*c2 + s2*t8;
}

#if ADE_FAST_KERNELS
/* 0_TT(q) = 0_4T(q) 4_TT, top three rows, row-major (derive.symbolic.kinematics.where), as one body:
 * the tool's offset folded into the chain (fewer operations than fk_left and the tool product) */
static ADE_NO_SLP void where_left(const ade_sc sc[4], ade_real T[12])
{
    const ade_real s1 = sc[0].s, c1 = sc[0].c;
    const ade_real s2 = sc[1].s, c2 = sc[1].c;
    const ade_real s3 = sc[2].s, c3 = sc[2].c;
    const ade_real s4 = sc[3].s, c4 = sc[3].c;
    const ade_real t0 = s1*s3;
    const ade_real t1 = c4*s2;
    const ade_real t2 = c2*s4;
    const ade_real t3 = -c3*t2 - t1;
    const ade_real t4 = c1*s3;
    const ade_real t5 = c2*c4;
    const ade_real t6 = c3*t5 - s2*s4;
    const ade_real t7 = ADE_LEFT_D4 - ADE_LEFT_TOOL_Z;
    const ade_real t8 = ADE_LEFT_A3 - ADE_LEFT_TOOL_X*c4 + ADE_LEFT_TOOL_Y*s4;
    const ade_real t9 = -ADE_LEFT_D3 - ADE_LEFT_TOOL_X*s4 - ADE_LEFT_TOOL_Y*c4;
    const ade_real t10 = -t8;
    const ade_real t11 = c2*(c3*t10 + s3*t7) + s2*t9;
    const ade_real t12 = -t7;
    T[0] = c1*t3 + s4*t0;
    T[1] = -c2*t4 - c3*s1;
    T[2] = c1*t6 - c4*t0;
    T[3] = c1*t11 + s1*(-ADE_LEFT_D2 + c3*t7 + s3*t8);
    T[4] = s1*t3 - s4*t4;
    T[5] = c1*c3 - c2*t0;
    T[6] = c4*t4 + s1*t6;
    T[7] = c1*(ADE_LEFT_D2 + c3*t12 + s3*t10) + s1*t11;
    T[8] = c3*s2*s4 - t5;
    T[9] = s2*s3;
    T[10] = -c3*t1 - t2;
    T[11] = c2*t9 + s2*(c3*t8 + s3*t12);
}
#else
/* top rows of A 4_TT for a homogeneous A (top rows given): 0_TT = 0_4T 4_TT (derive.symbolic.kinematics.where) */
static void tool_left(const ade_real A[12], ade_real T[12])
{
    const ade_real f0 = A[0];
    const ade_real f1 = A[1];
    const ade_real f2 = A[2];
    const ade_real f3 = A[3];
    const ade_real f4 = A[4];
    const ade_real f5 = A[5];
    const ade_real f6 = A[6];
    const ade_real f7 = A[7];
    const ade_real f8 = A[8];
    const ade_real f9 = A[9];
    const ade_real f10 = A[10];
    const ade_real f11 = A[11];
    T[0] = f1;
    T[1] = f2;
    T[2] = f0;
    T[3] = ADE_LEFT_TOOL_X*f0 + ADE_LEFT_TOOL_Y*f1 + ADE_LEFT_TOOL_Z*f2 + f3;
    T[4] = f5;
    T[5] = f6;
    T[6] = f4;
    T[7] = ADE_LEFT_TOOL_X*f4 + ADE_LEFT_TOOL_Y*f5 + ADE_LEFT_TOOL_Z*f6 + f7;
    T[8] = f9;
    T[9] = f10;
    T[10] = f8;
    T[11] = ADE_LEFT_TOOL_X*f8 + ADE_LEFT_TOOL_Y*f9 + ADE_LEFT_TOOL_Z*f10 + f11;
}

/* 0_TT(q) as fk_left and the tool product (the IK's body reused: less .text) */
static void where_left(const ade_sc sc[4], ade_real T[12])
{
    ade_real A[12];
    fk_left(sc, A);
    tool_left(A, T);
}
#endif

/* translation column of A 4_TT for a homogeneous A (top rows given) */
static void tool_pos_left(const ade_real A[12], ade_real p[3])
{
    const ade_real f0 = A[0];
    const ade_real f1 = A[1];
    const ade_real f2 = A[2];
    const ade_real f3 = A[3];
    const ade_real f4 = A[4];
    const ade_real f5 = A[5];
    const ade_real f6 = A[6];
    const ade_real f7 = A[7];
    const ade_real f8 = A[8];
    const ade_real f9 = A[9];
    const ade_real f10 = A[10];
    const ade_real f11 = A[11];
    p[0] = ADE_LEFT_TOOL_X*f0 + ADE_LEFT_TOOL_Y*f1 + ADE_LEFT_TOOL_Z*f2 + f3;
    p[1] = ADE_LEFT_TOOL_X*f4 + ADE_LEFT_TOOL_Y*f5 + ADE_LEFT_TOOL_Z*f6 + f7;
    p[2] = ADE_LEFT_TOOL_X*f8 + ADE_LEFT_TOOL_Y*f9 + ADE_LEFT_TOOL_Z*f10 + f11;
}

/* tool origin in the base frame, m (translation of derive.symbolic.kinematics.where) */
static void pos_left(const ade_real q[4], ade_real p[3])
{
    ade_sc sc[4];
    ade_real A[12];
    ade_sincos4(q, sc);
    fk_left(sc, A);
    tool_pos_left(A, p);
}

/* Jacobian ingredients (derive.emit.codegen.jacobian_axes): J[4 r + i] = (p_T - o_i)_r, the tool origin
 * seen from frame i's origin, and J[12 + 4 r + i] = (z_i)_r, joint i's axis, both in the base frame */
static void jac_axes_left(const ade_sc sc[4], ade_real J[24])
{
    const ade_real s1 = sc[0].s, c1 = sc[0].c;
    const ade_real s2 = sc[1].s, c2 = sc[1].c;
    const ade_real s3 = sc[2].s, c3 = sc[2].c;
    const ade_real s4 = sc[3].s, c4 = sc[3].c;
    const ade_real t0 = ADE_LEFT_D4 - ADE_LEFT_TOOL_Z;
    const ade_real t1 = ADE_LEFT_TOOL_Y*s4;
    const ade_real t2 = ADE_LEFT_TOOL_X*c4;
    const ade_real t3 = ADE_LEFT_A3 + t1 - t2;
    const ade_real t4 = c3*t0 + s3*t3;
    const ade_real t5 = ADE_LEFT_TOOL_X*s4 + ADE_LEFT_TOOL_Y*c4;
    const ade_real t6 = -ADE_LEFT_D3 - t5;
    const ade_real t7 = -t3;
    const ade_real t8 = c2*(c3*t7 + s3*t0);
    const ade_real t9 = s2*t6 + t8;
    const ade_real t10 = c1*t9;
    const ade_real t11 = s1*t4;
    const ade_real t12 = -t5;
    const ade_real t13 = s2*t12;
    const ade_real t14 = t13 + t8;
    const ade_real t15 = ADE_LEFT_TOOL_Z*c3;
    const ade_real t16 = -t1 + t2;
    const ade_real t17 = -t16;
    const ade_real t18 = ADE_LEFT_TOOL_Z*s3;
    const ade_real t19 = c2*(c3*t16 - t18) + t13;
    const ade_real t20 = -t0;
    const ade_real t21 = c3*t20 + s3*t7;
    const ade_real t22 = s1*t9;
    const ade_real t23 = c1*t21;
    const ade_real t24 = s2*(c3*t3 + s3*t20);
    const ade_real t25 = c2*t6 + t24;
    const ade_real t26 = c2*t12;
    const ade_real t27 = c2*s3;
    J[0] = s1*(-ADE_LEFT_D2 + t4) + t10;
    J[1] = t10 + t11;
    J[2] = c1*t14 + t11;
    J[3] = c1*t19 + s1*(s3*t17 - t15);
    J[4] = c1*(ADE_LEFT_D2 + t21) + t22;
    J[5] = t22 + t23;
    J[6] = s1*t14 + t23;
    J[7] = c1*(s3*t16 + t15) + s1*t19;
    J[8] = t25;
    J[9] = t25;
    J[10] = t24 + t26;
    J[11] = s2*(c3*t17 + t18) + t26;
    J[12] = ADE_R(0.0);
    J[13] = -s1;
    J[14] = c1*s2;
    J[15] = -c1*t27 - c3*s1;
    J[16] = ADE_R(0.0);
    J[17] = c1;
    J[18] = s1*s2;
    J[19] = c1*c3 - s1*t27;
    J[20] = ADE_R(1.0);
    J[21] = ADE_R(0.0);
    J[22] = c2;
    J[23] = s2*s3;
}

/* J from jac_axes_left turned into the base-form Jacobian (derive.symbolic.kinematics.jacobian_base):
 * column i = [z_i x (p_T - o_i); z_i], the cross products formed in place */
static void jac_cross(ade_real J[24])
{
    int i;
    for (i = 0; i < 4; ++i) {
        const ade_real dx = J[i], dy = J[4 + i], dz = J[8 + i];
        const ade_real zx = J[12 + i], zy = J[16 + i], zz = J[20 + i];
        J[i] = zy * dz - zz * dy;
        J[4 + i] = zz * dx - zx * dz;
        J[8 + i] = zx * dy - zy * dx;
    }
}

/* base-form Jacobian (derive.symbolic.kinematics.jacobian_base) as one body: column i =
 * [z_i x (p_T - o_i); z_i], the cross products expanded and factored with the chain (fewer operations
 * than jac_axes_left and jac_cross, which the IK keeps: it reads p_T from the axes) */
#if ADE_FAST_KERNELS
static void jacobian_left(const ade_sc sc[4], ade_real J[24])
{
    const ade_real s1 = sc[0].s, c1 = sc[0].c;
    const ade_real s2 = sc[1].s, c2 = sc[1].c;
    const ade_real s3 = sc[2].s, c3 = sc[2].c;
    const ade_real s4 = sc[3].s, c4 = sc[3].c;
    const ade_real t0 = ADE_LEFT_D4 - ADE_LEFT_TOOL_Z;
    const ade_real t1 = ADE_LEFT_TOOL_Y*s4;
    const ade_real t2 = ADE_LEFT_TOOL_X*c4;
    const ade_real t3 = ADE_LEFT_A3 + t1 - t2;
    const ade_real t4 = c3*t0 + s3*t3;
    const ade_real t5 = -ADE_LEFT_D2 + t4;
    const ade_real t6 = ADE_LEFT_TOOL_X*s4 + ADE_LEFT_TOOL_Y*c4;
    const ade_real t7 = ADE_LEFT_D3 + t6;
    const ade_real t8 = -t0;
    const ade_real t9 = c3*t3 + s3*t8;
    const ade_real t10 = c2*t9 + s2*t7;
    const ade_real t11 = -t7;
    const ade_real t12 = c2*t11 + s2*t9;
    const ade_real t13 = c2*t4;
    const ade_real t14 = s1*s3;
    const ade_real t15 = t1 - t2;
    const ade_real t16 = -t6;
    const ade_real t17 = c2*c3*t16 + s2*t15;
    const ade_real t18 = -t3;
    const ade_real t19 = c3*t18 + s3*t0;
    const ade_real t20 = c1*s3;
    J[0] = c1*t5 + s1*t10;
    J[1] = c1*t12;
    J[2] = c1*t13 + s1*t9;
    J[3] = c1*t17 + t14*t6;
    J[4] = c1*(c2*t19 + s2*t11) + s1*t5;
    J[5] = s1*t12;
    J[6] = c1*t19 + s1*t13;
    J[7] = s1*t17 + t16*t20;
    J[8] = ADE_R(0.0);
    J[9] = t10;
    J[10] = s2*(c3*t8 + s3*t18);
    J[11] = c2*t15 + c3*s2*t6;
    J[12] = ADE_R(0.0);
    J[13] = -s1;
    J[14] = c1*s2;
    J[15] = -c2*t20 - c3*s1;
    J[16] = ADE_R(0.0);
    J[17] = c1;
    J[18] = s1*s2;
    J[19] = c1*c3 - c2*t14;
    J[20] = ADE_R(1.0);
    J[21] = ADE_R(0.0);
    J[22] = c2;
    J[23] = s2*s3;
}
#else
/* the size path: the IK's axes, then the cross products (the same Jacobian to rounding) */
static void jacobian_left(const ade_sc sc[4], ade_real J[24])
{
    jac_axes_left(sc, J);
    jac_cross(J);
}
#endif

/* holding torque tau = dV/dq (derive.symbolic.gravity.gravity_torque) */
static void gravity_left(const ade_sc sc[4], ade_real payload_kg, ade_real tau[4])
{
    const ade_real s2 = sc[1].s, c2 = sc[1].c;
    const ade_real s3 = sc[2].s, c3 = sc[2].c;
    const ade_real s4 = sc[3].s, c4 = sc[3].c;
    const ade_real m_payload = payload_kg;
    const ade_real t0 = ADE_LEFT_G*ADE_LEFT_M_TILT;
    const ade_real t1 = ADE_LEFT_G*ADE_LEFT_M_FOREARM;
    const ade_real t2 = ADE_LEFT_G*ADE_LEFT_M_ROLL;
    const ade_real t3 = ADE_LEFT_G*m_payload;
    const ade_real t4 = ADE_LEFT_C_FOREARM_Y*t1 + ADE_LEFT_TOOL_Y*t3;
    const ade_real t5 = ADE_LEFT_C_FOREARM_X*t1 + ADE_LEFT_TOOL_X*t3;
    const ade_real t6 = c4*t4 + s4*t5;
    const ade_real t7 = ADE_LEFT_D4*ADE_LEFT_G;
    const ade_real t8 = ADE_LEFT_C_FOREARM_Z*t1 - ADE_LEFT_C_ROLL_Y*t2 - ADE_LEFT_M_FOREARM*t7 + m_payload*(ADE_LEFT_G*ADE_LEFT_TOOL_Z - t7);
    const ade_real t9 = -c4*t5 + s4*t4;
    const ade_real t10 = ADE_LEFT_A3*t1 + ADE_LEFT_A3*t3 + ADE_LEFT_C_ROLL_X*t2;
    tau[0] = ADE_R(0.0);
    tau[1] = c2*(-ADE_LEFT_C_TILT_X*t0 + c3*(t10 + t9) + s3*t8) + s2*(-ADE_LEFT_C_ROLL_Z*t2 + ADE_LEFT_C_TILT_Y*t0 + ADE_LEFT_D3*t1 + ADE_LEFT_D3*t2 + ADE_LEFT_D3*t3 + t6);
    tau[2] = s2*(c3*t8 + s3*(c4*t5 - s4*t4 - t10));
    tau[3] = c2*t9 + c3*s2*t6;
}

/* pointing, solution 1 (derive.symbolic.pointing.pointing) */
static void point1_left(const ade_real target[3], ade_real out[2])
{
    const ade_real x_a = target[0];
    const ade_real y_a = target[1];
    const ade_real z_a = target[2];
    const ade_real t0 = (x_a*x_a) + (y_a*y_a);
    const ade_real t1 = ADE_ACOS(ADE_LEFT_D2/ADE_SQRT(t0)) - ADE_ATAN2(x_a, y_a);
    out[0] = ADE_ATAN2(ADE_SIN(t1), ADE_COS(t1));
    out[1] = ADE_ATAN2(-ADE_SQRT(-(ADE_LEFT_D2*ADE_LEFT_D2) + t0), -z_a);
}

/* pointing, solution 2 (derive.symbolic.pointing.pointing) */
static void point2_left(const ade_real target[3], ade_real out[2])
{
    const ade_real x_a = target[0];
    const ade_real y_a = target[1];
    const ade_real z_a = target[2];
    const ade_real t0 = (x_a*x_a) + (y_a*y_a);
    const ade_real t1 = ADE_ACOS(ADE_LEFT_D2/ADE_SQRT(t0)) + ADE_ATAN2(x_a, y_a);
    out[0] = ADE_ATAN2(-ADE_SIN(t1), ADE_COS(t1));
    out[1] = ADE_ATAN2(ADE_SQRT(-(ADE_LEFT_D2*ADE_LEFT_D2) + t0), -z_a);
}

/* IK constants: |p_2|^2 = k0 + k1 cos(theta4) + k2 sin(theta4); k3 = delta, O_2 = (0, delta, 0) in frame 1
 * (derive.emit.codegen.ik_structure) */
static void ik_const_left(ade_real k[4])
{
    const ade_real t0 = ADE_R(2.0)*ADE_LEFT_A3;
    k[0] = (ADE_LEFT_A3*ADE_LEFT_A3) + (ADE_LEFT_D3*ADE_LEFT_D3) + (ADE_LEFT_D4*ADE_LEFT_D4) - ADE_R(2.0)*ADE_LEFT_D4*ADE_LEFT_TOOL_Z + (ADE_LEFT_TOOL_X*ADE_LEFT_TOOL_X) + (ADE_LEFT_TOOL_Y*ADE_LEFT_TOOL_Y) + (ADE_LEFT_TOOL_Z*ADE_LEFT_TOOL_Z);
    k[1] = ADE_R(2.0)*ADE_LEFT_D3*ADE_LEFT_TOOL_Y - ADE_LEFT_TOOL_X*t0;
    k[2] = ADE_R(2.0)*ADE_LEFT_D3*ADE_LEFT_TOOL_X + ADE_LEFT_TOOL_Y*t0;
    k[3] = ADE_LEFT_D2;
}

/* IK: p_2z = out0 cos(theta3) + out1 sin(theta3) + out2, given cos/sin of theta4 */
static void ik_plane_left(ade_real c4, ade_real s4, ade_real out[3])
{
    out[0] = -ADE_LEFT_D4 + ADE_LEFT_TOOL_Z;
    out[1] = -ADE_LEFT_A3 + ADE_LEFT_TOOL_X*c4 - ADE_LEFT_TOOL_Y*s4;
    out[2] = ADE_R(0.0);
}

/* IK: (p_2x, p_2y), the tool point in frame 2 */
static void ik_p2xy_left(ade_real c3, ade_real s3, ade_real c4, ade_real s4, ade_real out[2])
{
    out[0] = -ADE_LEFT_A3*c3 + ADE_LEFT_D4*s3 + ADE_LEFT_TOOL_X*c3*c4 - ADE_LEFT_TOOL_Y*c3*s4 - ADE_LEFT_TOOL_Z*s3;
    out[1] = ADE_LEFT_D3 + ADE_LEFT_TOOL_X*s4 + ADE_LEFT_TOOL_Y*c4;
}

/* ==== Helpers ==== */

static int arm_ok(ade_arm arm)
{
    return arm == ADE_LEFT || arm == ADE_RIGHT;
}

/* every v[i] finite: a finite sum proves it in one test (a NaN or an infinity makes the sum NaN or
 * infinite); only a sum that is not (a non-finite term, or an overflow of finite ones) tests the terms
 * one by one */
static int all_finite(const ade_real *v, int n)
{
    int i;
#if ADE_FAST_KERNELS
    ade_real sum = ADE_R(0.0);
    for (i = 0; i < n; ++i) {
        sum += v[i];
    }
    if (ADE_ISFINITE(sum)) {
        return 1;
    }
#endif
    for (i = 0; i < n; ++i) {
        if (!ADE_ISFINITE(v[i])) {
            return 0;
        }
    }
    return 1;
}

static void copy_n(ade_real *dst, const ade_real *src, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        dst[i] = src[i];
    }
}

/* v[0], v[stride], ... v[(n - 1) stride] negated */
static void negate(ade_real *v, int n, int stride)
{
    int i;
    for (i = 0; i < n; ++i) {
        v[i * stride] = -v[i * stride];
    }
}

/* the left-arm joint vector of the mirror (s q) */
static ADE_NOINLINE void mirror_q(ade_real q[4])
{
    q[0] = -q[0];
    q[2] = -q[2];
}

/* sc[i] = sin and cos of the left arm's joint angle i (s q for the right arm; not reduced: ade_sincos
 * reduces any finite angle itself); ADE_E_NONFINITE when a q[i] is not finite (sc untouched), else
 * ADE_OK. The finiteness test rides on the range test of ade_sincos4_near: a sum of the |x[i]| within
 * ADE_SC_ARG_MAX proves every x[i] finite and within it (a NaN or an infinity fails the comparison),
 * in one test; otherwise each angle is tested (a rare path, through ade_sincos). */
static ade_status left_sc(ade_arm arm, const ade_real q[4], ade_sc sc[4])
{
    ade_real xr[4];
    const ade_real *x = q; /* the left arm's angles are the caller's: no copy */
    if (arm == ADE_RIGHT) {
        copy_n(xr, q, 4);
        mirror_q(xr);
        x = xr;
    }
#if ADE_FAST_KERNELS
    if (ADE_FABS(x[0]) + ADE_FABS(x[1]) + ADE_FABS(x[2]) + ADE_FABS(x[3]) <= ADE_SC_ARG_MAX) {
        ade_sincos4_near(x, sc);
        return ADE_OK;
    }
#endif
    if (!all_finite(x, 4)) {
        return ADE_E_NONFINITE;
    }
    ade_sincos4(x, sc);
    return ADE_OK;
}

/* the bottom row (0 0 0 1) of a homogeneous transform */
static void last_row(ade_real T[16])
{
    T[12] = ADE_R(0.0);
    T[13] = ADE_R(0.0);
    T[14] = ADE_R(0.0);
    T[15] = ADE_R(1.0);
}

/* 0_4T of the arm from left_sc's sines and cosines: M 0_4T_left(s q) D_4 for the right arm */
static void fk_arm(ade_arm arm, const ade_sc sc[4], ade_real T[16])
{
    fk_left(sc, T);
    if (arm == ADE_RIGHT) {
        negate(&T[4 * ADE_MIRROR_AXIS], 4, 1);
        negate(&T[2], 3, 4);
    }
    last_row(T);
}

/* 0_TT of the arm from left_sc's sines and cosines: M 0_TT_left(s q) D_T for the right arm */
static void where_arm(ade_arm arm, const ade_sc sc[4], ade_real T[16])
{
    where_left(sc, T);
    if (arm == ADE_RIGHT) {
        negate(&T[4 * ADE_MIRROR_AXIS], 4, 1);
        negate(&T[1], 3, 4);
    }
    last_row(T);
}

/* base-form Jacobian of the arm from left_sc's sines and cosines: columns v_i = s_i M v_i_left,
 * w_i = -s_i M w_i_left for the right arm */
static void jacobian_arm(ade_arm arm, const ade_sc sc[4], ade_real J[24])
{
    jacobian_left(sc, J);
    if (arm == ADE_RIGHT) {
        negate(&J[4 * ADE_MIRROR_AXIS], 4, 1);
        negate(&J[12 + 4 * ADE_MIRROR_AXIS], 4, 1);
        negate(&J[0], 3, 4);
        negate(&J[13], 3, 4);
        negate(&J[2], 3, 4);
        negate(&J[15], 3, 4);
    }
}

static void joint_limits(ade_arm arm, ade_real lo[4], ade_real hi[4])
{
if (arm == ADE_LEFT) {
        lo[0] = ADE_LEFT_Q1_MIN;
        hi[0] = ADE_LEFT_Q1_MAX;
        lo[1] = ADE_LEFT_Q2_MIN;
        hi[1] = ADE_LEFT_Q2_MAX;
        lo[2] = ADE_LEFT_Q3_MIN;
        hi[2] = ADE_LEFT_Q3_MAX;
        lo[3] = ADE_LEFT_Q4_MIN;
        hi[3] = ADE_LEFT_Q4_MAX;
} else if (arm == ADE_RIGHT) {
        lo[0] = ADE_RIGHT_Q1_MIN;
        hi[0] = ADE_RIGHT_Q1_MAX;
        lo[1] = ADE_RIGHT_Q2_MIN;
        hi[1] = ADE_RIGHT_Q2_MAX;
        lo[2] = ADE_RIGHT_Q3_MIN;
        hi[2] = ADE_RIGHT_Q3_MAX;
        lo[3] = ADE_RIGHT_Q4_MIN;
        hi[3] = ADE_RIGHT_Q4_MAX;
    }
}

/* ==== Public API (contract: ade_arm.h) ==== */

/* The argument check shared by the functions of q, and their sines and cosines (left_sc): ADE_E_ARG,
 * ADE_E_NONFINITE or ADE_OK (then sc holds the four joints'). */
static ade_status check_q(ade_arm arm, const ade_real *q, const void *out, ade_sc sc[4])
{
    if (!arm_ok(arm) || q == NULL || out == NULL) {
        return ADE_E_ARG;
    }
    return left_sc(arm, q, sc);
}

ade_status ade_fk(ade_arm arm, const ade_real q[4], ade_real T04[16])
{
    ade_sc sc[4];
    const ade_status st = check_q(arm, q, T04, sc);
    if (st == ADE_OK) {
        fk_arm(arm, sc, T04);
    }
    return st;
}

ade_status ade_where(ade_arm arm, const ade_real q[4], ade_real T[16])
{
    ade_sc sc[4];
    const ade_status st = check_q(arm, q, T, sc);
    if (st == ADE_OK) {
        where_arm(arm, sc, T);
    }
    return st;
}

ade_status ade_jacobian(ade_arm arm, const ade_real q[4], ade_real J[24])
{
    ade_sc sc[4];
    const ade_status st = check_q(arm, q, J, sc);
    if (st == ADE_OK) {
        jacobian_arm(arm, sc, J);
    }
    return st;
}

/* The document's tool-form Jacobian is the base Jacobian rotated into the tool frame:
 * J_tool = [R^T w; R^T v] with R the rotation of 0_TT. tests/test_c_equality.py compares it with the
 * document's own column formula (derive.symbolic.kinematics.jacobian_tool, verification id jacobian.formula). */
ade_status ade_jacobian_tool(ade_arm arm, const ade_real q[4], ade_real J[24])
{
    ade_sc sc[4];
    ade_real T[16], Jb[24];
    int r, j, k;
    const ade_status st = check_q(arm, q, J, sc);
    if (st != ADE_OK) {
        return st;
    }
    where_arm(arm, sc, T);
    jacobian_arm(arm, sc, Jb);
    for (r = 0; r < 3; ++r) {
        for (j = 0; j < 4; ++j) {
            ade_real w = ADE_R(0.0), v = ADE_R(0.0);
            for (k = 0; k < 3; ++k) {
                w += T[4 * k + r] * Jb[12 + 4 * k + j];
                v += T[4 * k + r] * Jb[4 * k + j];
            }
            J[4 * r + j] = w;
            J[12 + 4 * r + j] = v;
        }
    }
    return ADE_OK;
}

ade_status ade_gravity(ade_arm arm, const ade_real q[4], ade_real payload_kg, ade_real tau[4])
{
    ade_sc sc[4];
    ade_real out[4];
    if (!arm_ok(arm) || q == NULL || tau == NULL) {
        return ADE_E_ARG;
    }
    if (left_sc(arm, q, sc) != ADE_OK || !ADE_ISFINITE(payload_kg)) {
        return ADE_E_NONFINITE;
    }
    if (!(payload_kg >= ADE_R(0.0) && payload_kg <= ADE_PAYLOAD_MAX_KG)) {
        return ADE_E_ARG;
    }
    gravity_left(sc, payload_kg, out);
    if (arm == ADE_RIGHT) {
        mirror_q(out); /* tau = s * tau_left(s q) */
    }
    /* a finite sum proves every term finite (one test instead of four); only a non-finite sum
     * tests them one by one */
    if (!ADE_ISFINITE(out[0] + out[1] + out[2] + out[3]) && !all_finite(out, 4)) {
        return ADE_E_NONFINITE; /* not reached with a bounded payload: the contract's guard */
    }
    copy_n(tau, out, 4);
    return ADE_OK;
}

/* out = t, or t scaled down to the distance lim when the largest |coordinate| among its first n
 * exceeds lim (a far target's direction; ade_point and ade_ik); returns that largest |coordinate| */
static ADE_NOINLINE ade_real scale_far(const ade_real t[3], int n, ade_real lim, ade_real out[3])
{
    ade_real far = ADE_R(0.0);
    int i;
    for (i = 0; i < n; ++i) {
        const ade_real m = ADE_FABS(t[i]);
        far = m > far ? m : far;
    }
    for (i = 0; i < 3; ++i) {
        out[i] = far > lim ? t[i] * (lim / far) : t[i];
    }
    return far;
}

ade_status ade_point(ade_arm arm, const ade_real target[3], int solution, ade_real pan_tilt[2])
{
    ade_real out[2], a[3];
    if (!arm_ok(arm) || target == NULL || pan_tilt == NULL || (solution != 1 && solution != 2)) {
        return ADE_E_ARG;
    }
    if (!all_finite(target, 3)) {
        return ADE_E_NONFINITE;
    }
    if (!(target[0] * target[0] + target[1] * target[1] > ADE_LEFT_D2 * ADE_LEFT_D2)) {
        return ADE_E_UNREACHABLE;
    }
    (void)scale_far(target, 2, ADE_POINT_FAR, a); /* |x| or |y| beyond ADE_POINT_FAR: its direction */
    if (arm == ADE_RIGHT) {
        a[ADE_MIRROR_AXIS] = -a[ADE_MIRROR_AXIS];
        solution = (solution == 1) ? 1 : 2;
    }
    if (solution == 1) {
        point1_left(a, out);
    } else {
        point2_left(a, out);
    }
    if (arm == ADE_RIGHT) {
        out[0] = -out[0];
    }
    if (!all_finite(out, 2)) {
        return ADE_E_UNREACHABLE; /* at the edge of the domain (rounding) */
    }
    copy_n(pan_tilt, out, 2);
    return ADE_OK;
}

ade_status ade_check_limits(ade_arm arm, const ade_real q[4])
{
    ade_real lo[4], hi[4];
    int i;
    if (!arm_ok(arm) || q == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4)) {
        return ADE_E_NONFINITE;
    }
    joint_limits(arm, lo, hi);
    for (i = 0; i < 4; ++i) {
        if (q[i] < lo[i] || q[i] > hi[i]) {
            return ADE_E_LIMITS;
        }
    }
    return ADE_OK;
}

/* ==== Inverse kinematics (hand-written C: templates/c/ik_search.c, included verbatim by ade_arm.c.j2;
 * the search design is documented in docs/c-ik.md) ====
 *
 * For a pan angle t1 the target seen from O_2 in frame 1 is u = RotZ(-t1) target - (0, delta, 0).
 * theta4: k0 + k1 c4 + k2 s4 = |u|^2 (branch bit 0), theta3: P c3 + S s3 + R = u_y (branch bit 1),
 * theta2: (u_x, -u_z) = RotZ(theta2) (p_2x, p_2y). The in-limit solutions form four curves q_b(t1);
 * the one closest to the seed (sum of squared joint differences, the "cost"; the seed is first
 * clamped into the joint limits) is searched:
 *   0. the tracking start (ik_local): Gauss-Newton steps of the seed's projection onto the solution
 *      set, from the seed itself, to a local minimum of the cost, c_local; it is the answer, with no
 *      search, when ik_certify proves that no other solution lies within sqrt(c_local) of the seed
 *      (the other theta4 and theta3 branches are too far from their folds, the cost is convex along
 *      the answer's curve). ADE_IK_SMALL builds start with step 4 from the seed instead;
 *   1. the window: any q costs at least (t1 - seed_1)^2, so only pans with |t1 - seed_1| < sqrt(c0)
 *      can do better, c0 being c_local, or else the best cost at the seed's pan (a seed next to a
 *      solution searches a narrow window, sampled at its two ends);
 *   2. a pan grid over the window, the four branches of a pan evaluated together (shared theta4 and,
 *      by pairs, theta3; a branch whose theta4 or theta3 leaves the limits is not evaluated further),
 *      plus the closed-form pans where theta4 or theta3 sits exactly at a limit (isolated solutions
 *      with joints at limits live there; a limit whose (seed_j - limit)^2 is above the best cost so
 *      far is skipped) or theta4 at the edge of its domain;
 *   3. the candidates: the best sample of each branch, in cost order, while its cost is below
 *      IK_REFINE_RATIO times the best refined cost (c_local to begin with);
 *   4. each candidate polished onto the curve by Newton steps, then moved along the curve's tangent
 *      (the null vector of the position Jacobian) by Newton steps on the cost, with the curve's
 *      curvature estimated by secants; the lowest cost wins, accepted if its error is within
 *      ADE_IK_TOL_M less the rounding bound of the error itself.
 * With no in-limit solution at all, projected Levenberg-Marquardt from each branch's least violating
 * point gives the closest configuration (ADE_E_UNREACHABLE). */

/* The one choice of the search, size against speed: ADE_IK_SMALL 1 (the default of size-optimised
 * builds, -Os: GCC and Clang define __OPTIMIZE_SIZE__; the 8 KiB firmware budget) takes libm atan2 in
 * the search, evaluates every branch to its end, steps along the curve without secant curvature,
 * keeps the small helpers of the branch evaluation out of line and starts from the seed with the
 * descent of step 4 instead of the certified tracking start (ik_local): at float -Os 1.5 KiB less
 * .text than ADE_IK_SMALL 0, twice the instructions when tracking (docs/c-ik.md). ADE_IK_SMALL 0 (every other build): the fast
 * variants. Every count below is fixed: the default build is the one tested and benchmarked. */
#ifndef ADE_IK_SMALL
#if defined(__OPTIMIZE_SIZE__)
#define ADE_IK_SMALL 1
#else
#define ADE_IK_SMALL 0
#endif
#endif
#if ADE_IK_SMALL
#define IK_SMALL ADE_NOINLINE
#else
#define IK_SMALL
#endif
#if defined(__GNUC__)
#define IK_FINISH inline __attribute__((always_inline)) /* no frame of its own (the stack budget) */
#else
#define IK_FINISH
#endif
#define IK_FAST_ATAN2 (!ADE_IK_SMALL) /* polynomial atan2 in the branch evaluation (+0.2 KiB) */
#define IK_SKIP (!ADE_IK_SMALL)       /* a branch whose theta4 or theta3 leaves its limits stops there */
#define IK_SECANT_CURV (!ADE_IK_SMALL) /* the curve's curvature estimated by secants along it */
#define IK_TRACK (!ADE_IK_SMALL)      /* the certified tracking start (ik_local) */
#define IK_SAMPLES 13   /* pan grid points over the full pan range (fewer over a narrower window) */
#define IK_DENSE 97     /* pan grid points of a second pass when the first finds no in-limit point */
#define IK_REFINE 4     /* candidate branches refined at most (the most promising first) */
/* a further candidate is refined only if its best sampled cost is below this many times the best
 * refined cost (1.0: about 20 % fewer instructions from random seeds, 2.5 times as many answers
 * farther from the seed than the generating q) */
#define IK_REFINE_RATIO ADE_R(1.25)
#define IK_NEWTON 4     /* Newton polish steps */
#define IK_CLOSEST 8    /* Newton steps along the solution curve towards the seed (final closeness) */
#define IK_LM 40        /* projected Levenberg-Marquardt iterations (unreachable / fallback) */
#define ADE_IK_BIG ADE_R(1e20)      /* objective scale of infeasible points: BIG (1 + violation) */
#define ADE_IK_R3_MIN ADE_R(1e-12)  /* m: below, the theta3 equation is degenerate */
#define ADE_IK_LAMBDA0 ADE_R(1e-3)  /* m^2: initial LM damping of the fallback */
#define ADE_IK_FAR ADE_R(100.0)     /* m: farther targets are solved for their direction (see ade_ik) */
#define ADE_IK_HALF ADE_R(0.5)
#define ADE_IK_STEP_MAX ADE_R(0.2) /* rad: longest step along the solution curve's tangent */
#define ADE_IK_BACKTRACK ADE_R(0.25) /* step factor along the curve after a rejected step */
#define ADE_IK_CURV_MIN ADE_R(0.2) /* trusted range of the cost's second derivative along the curve / 2 */
#define ADE_IK_CURV_MAX ADE_R(20.0)
#ifdef ADE_SINGLE_PRECISION
#define ADE_REAL_MAX ADE_R(3.40282347e38)
#define ADE_IK_LAMBDA_MIN ADE_R(1e-10)
/* rad: a search point this close to the limits counts as in-limit (it is snapped and polished, and
 * the final error test decides). Near a fold of the acos branches an angle is only known to about
 * sqrt(unit roundoff) = 2.4e-4 rad. */
#define ADE_IK_FEAS_EPS ADE_R(3e-4)
#define ADE_IK_PAN_TOL ADE_R(1e-4) /* rad: pan resolution of the local minimisation */
#define ADE_IK_TRACK_STEP ADE_R(1e-3) /* rad: the tracking start stops after a step this short */
/* m: rounding bound of the float error |target - p_T(q)| (the FK entry bound 8e-7 m, see
 * tests/firmware/main.c, plus the subtraction and norm): ADE_OK needs err <= ADE_IK_TOL_M - this, so
 * that the true error, measured in double, is within ADE_IK_TOL_M. */
#define ADE_IK_ERR_ROUND ADE_R(1.5e-6)
#else
#define ADE_REAL_MAX ADE_R(1.7976931348623157e308)
#define ADE_IK_LAMBDA_MIN ADE_R(1e-18)
#define ADE_IK_FEAS_EPS ADE_R(1e-7)
#define ADE_IK_PAN_TOL ADE_R(1e-6)
#define ADE_IK_TRACK_STEP ADE_R(1e-4)
#define ADE_IK_ERR_ROUND ADE_R(1e-13)
#endif
#define ADE_IK_ACCEPT_M (ADE_IK_TOL_M - ADE_IK_ERR_ROUND)
#define IK_TRACK_IT 8 /* Gauss-Newton steps of the tracking start at most */

/* atan(a) ~ a P(a^2) on |a| <= tan(pi/8), P fitted (weighted least squares) on that interval; the
 * maximum error over a dense grid of the interval: 1.2e-10 rad (double: 6 terms), 1.1e-7 rad (float:
 * 4 terms, below the float rounding of the argument). docs/c-ik.md gives the fit. */
#define ADE_IK_TAN_PI_8 ADE_R(0.41421356237309503)
#define ADE_IK_PI_4 ADE_R(0.7853981633974483)
#define ADE_IK_PI_2 ADE_R(1.5707963267948966)
#ifdef ADE_SINGLE_PRECISION
#define ADE_IK_ATAN_C0 ADE_R(0.9999976177053634)
#define ADE_IK_ATAN_C1 ADE_R(-0.3331421974414847)
#define ADE_IK_ATAN_C2 ADE_R(0.19581649150484837)
#define ADE_IK_ATAN_C3 ADE_R(-0.10782237609061664)
#define ADE_IK_ATAN_POLY(z) (ADE_IK_ATAN_C0 + (z) * (ADE_IK_ATAN_C1 + (z) * (ADE_IK_ATAN_C2 + (z) * ADE_IK_ATAN_C3)))
#else
#define ADE_IK_ATAN_C0 ADE_R(0.9999999962821173)
#define ADE_IK_ATAN_C1 ADE_R(-0.33333271256756963)
#define ADE_IK_ATAN_C2 ADE_R(0.19997028550173426)
#define ADE_IK_ATAN_C3 ADE_R(-0.14224239036106023)
#define ADE_IK_ATAN_C4 ADE_R(0.1048108660986293)
#define ADE_IK_ATAN_C5 ADE_R(-0.058389005627338175)
#define ADE_IK_ATAN_POLY(z) (ADE_IK_ATAN_C0 + (z) * (ADE_IK_ATAN_C1 + (z) * (ADE_IK_ATAN_C2 + (z) * (ADE_IK_ATAN_C3 + \
                                (z) * (ADE_IK_ATAN_C4 + (z) * ADE_IK_ATAN_C5)))))
#endif

/* the left arm's limits (the right arm is solved as its mirror) */
static const ade_real ik_lo[4] = {ADE_LEFT_Q1_MIN, ADE_LEFT_Q2_MIN, ADE_LEFT_Q3_MIN, ADE_LEFT_Q4_MIN};
static const ade_real ik_hi[4] = {ADE_LEFT_Q1_MAX, ADE_LEFT_Q2_MAX, ADE_LEFT_Q3_MAX, ADE_LEFT_Q4_MAX};

typedef struct {
    ade_real target[3]; /* left-arm frame (mirrored for the right arm), scaled if far */
    ade_real seed[4];   /* left-arm joints (mirrored for the right arm) */
    ade_real lo, hi;    /* the pan window searched (within the pan limits) */
} ik_ctx;

/* the four branches at one pan angle */
typedef struct {
    ade_real q[4][3]; /* q[b]: joints 2..4 of branch b (wrapped towards the limits, not clamped) */
    ade_real v[4];    /* violation of branch b: acos-domain and limit excesses (rad), 0 if exact */
} ik_pan;

/* per branch: the point of least objective found so far (see ik_visit): the best in-limit point if
 * there is one (f < ADE_IK_BIG), else the least violating one (f = ADE_IK_BIG (1 + violation)) */
typedef struct {
    ade_real f[4];  /* objective, ADE_REAL_MAX if nothing evaluated yet */
    ade_real tf[4]; /* its pan angle */
} ik_best;

#define IK_FEASIBLE(v) ((v) <= ADE_IK_FEAS_EPS)

static IK_SMALL ade_real limit_excess(ade_real x, ade_real lo, ade_real hi)
{
    if (x < lo) {
        return lo - x;
    }
    if (x > hi) {
        return x - hi;
    }
    return ADE_R(0.0);
}

/* x (an atan2 result, in [-pi, pi]) or x -/+ 2 pi: the in-limit one (every joint range is narrower
 * than 2 pi, so there is at most one), else the one nearest the limits. */
static IK_SMALL ade_real wrap_joint(ade_real x, ade_real lo, ade_real hi)
{
    const ade_real y = x < lo ? x + ADE_TWO_PI : x - ADE_TWO_PI;
    return limit_excess(y, lo, hi) < limit_excess(x, lo, hi) ? y : x;
}

#if IK_FAST_ATAN2
/* atan2(y, x) of the search (never a returned angle: the answer is polished by Newton steps on the
 * exact kernels): octant reduction to |a| <= tan(pi/8), then the polynomial above. */
static ade_real ik_atan2(ade_real y, ade_real x)
{
    const ade_real ax = ADE_FABS(x), ay = ADE_FABS(y);
    const int swap = ay > ax;
    ade_real a, r, off = ADE_R(0.0);
    if (!(swap ? ay > ADE_R(0.0) : ax > ADE_R(0.0))) {
        return ADE_R(0.0); /* (0, 0) or NaN: as atan2's 0 (a NaN still fails every limit test below) */
    }
    a = swap ? ax / ay : ay / ax; /* in [0, 1] */
    if (a > ADE_IK_TAN_PI_8) {    /* atan a = pi/4 + atan((a - 1) / (a + 1)) */
        a = (a - ADE_R(1.0)) / (a + ADE_R(1.0));
        off = ADE_IK_PI_4;
    }
    r = off + a * ADE_IK_ATAN_POLY(a * a);
    r = swap ? ADE_IK_PI_2 - r : r;
    r = x < ADE_R(0.0) ? ADE_PI - r : r;
    return y < ADE_R(0.0) ? -r : r;
}
#else
#define ik_atan2 ADE_ATAN2 /* libm: 0.2 KiB less .text than the polynomial */
#endif

/* Clamp *a to [-1, 1]; return the excess. */
static IK_SMALL ade_real clamp_unit(ade_real *a)
{
    if (*a > ADE_R(1.0)) {
        const ade_real e = *a - ADE_R(1.0);
        *a = ADE_R(1.0);
        return e;
    }
    if (*a < ADE_R(-1.0)) {
        const ade_real e = ADE_R(-1.0) - *a;
        *a = ADE_R(-1.0);
        return e;
    }
    return ADE_R(0.0);
}

static IK_SMALL ade_real clamp_joint(ade_real x, int j)
{
    return x < ik_lo[j] ? ik_lo[j] : (x > ik_hi[j] ? ik_hi[j] : x);
}

/* p_2z = a[0] + a[1] c4 + a[2] s4 at theta3 = (c3, s3): P, S, R are affine in (c4, s4)
 * (derive.emit.codegen.ik_structure checks it), so three evaluations give the coefficients. */
static void ik_pz_affine(ade_real c3, ade_real s3, ade_real a[3])
{
    ade_real p[3];
    ik_plane_left(ADE_R(0.0), ADE_R(0.0), p);
    a[0] = p[0] * c3 + p[1] * s3 + p[2];
    ik_plane_left(ADE_R(1.0), ADE_R(0.0), p);
    a[1] = p[0] * c3 + p[1] * s3 + p[2] - a[0];
    ik_plane_left(ADE_R(0.0), ADE_R(1.0), p);
    a[2] = p[0] * c3 + p[1] * s3 + p[2] - a[0];
}

/* Branch b of a pan whose theta4 (or theta3) is out of its limits: infeasible, so the remaining
 * angles are not computed (their atan2 are most of a pan's cost); the seed's stand in for them, and
 * the violation v counts the excesses known (a lower bound, which only orders the fallback's starts). */
static void ik_skip(const ik_ctx *c, ik_pan *p, int b, ade_real th4, ade_real v)
{
    p->q[b][0] = c->seed[1];
    p->q[b][1] = c->seed[2];
    p->q[b][2] = th4;
    p->v[b] = v;
}

/* All four closed-form branches (bit 0: theta4 sign, bit 1: theta3 sign) at pan t1 (cos c1, sin s1),
 * sharing theta4 and, by pairs, theta3. cos/sin of theta4 and theta3 follow algebraically from the
 * acos arguments (cos(beta -/+ alpha) with cos alpha = a). */
static void ik_eval_pan(const ik_ctx *c, ade_real c1, ade_real s1, ik_pan *p)
{
    ade_real k[4];
    int i4, i3;
    ik_const_left(k); /* model constants only: folded by the compiler */
    {
        const ade_real r4 = ADE_SQRT(k[1] * k[1] + k[2] * k[2]); /* |(k1, k2)| */
        const ade_real cb4 = k[1] / r4; /* cos and sin of beta4 = atan2(k2, k1) */
        const ade_real sb4 = k[2] / r4;
        const ade_real ux = c1 * c->target[0] + s1 * c->target[1];
        const ade_real uy = c1 * c->target[1] - s1 * c->target[0] - k[3];
        const ade_real uz = c->target[2];
        ade_real a4 = (ux * ux + uy * uy + uz * uz - k[0]) / r4;
        const ade_real v4 = clamp_unit(&a4);
        const ade_real sa4 = ADE_SQRT(ADE_R(1.0) - a4 * a4);
        for (i4 = 0; i4 < 2; ++i4) {
            const ade_real sa = i4 ? -sa4 : sa4;
            const ade_real c4 = cb4 * a4 - sb4 * sa;
            const ade_real s4 = sb4 * a4 + cb4 * sa;
            const ade_real th4 = wrap_joint(ik_atan2(s4, c4), ik_lo[3], ik_hi[3]);
            const ade_real x4 = limit_excess(th4, ik_lo[3], ik_hi[3]);
            ade_real plane[3], a3, v3, sa3, cg = ADE_R(1.0), sg = ADE_R(0.0);
            if (IK_SKIP && !IK_FEASIBLE(x4)) { /* theta4 out of its limits: the pair is infeasible whatever theta2, theta3 */
                for (i3 = 0; i3 < 2; ++i3) {
                    ik_skip(c, p, i4 | (i3 << 1), th4, v4 + x4);
                }
                continue;
            }
            ik_plane_left(c4, s4, plane);
            {
                const ade_real r3 = ADE_SQRT(plane[0] * plane[0] + plane[1] * plane[1]);
                if (r3 > ADE_IK_R3_MIN) {
                    cg = plane[0] / r3;
                    sg = plane[1] / r3;
                    a3 = (uy - plane[2]) / r3;
                    v3 = clamp_unit(&a3);
                } else { /* degenerate: theta3 free; the seed's value, clamped into the limits */
                    v3 = ADE_FABS(uy - plane[2]);
                    a3 = ade_sincos_near(clamp_joint(c->seed[2], 2)).c;
                }
            }
            sa3 = ADE_SQRT(ADE_R(1.0) - a3 * a3);
            for (i3 = 0; i3 < 2; ++i3) {
                const int b = i4 | (i3 << 1);
                const ade_real sb = i3 ? -sa3 : sa3;
                const ade_real c3 = cg * a3 - sg * sb;
                const ade_real s3 = sg * a3 + cg * sb;
                ade_real p2[2], v = v4 + v3;
                const ade_real th3 = wrap_joint(ik_atan2(s3, c3), ik_lo[2], ik_hi[2]);
                const ade_real x3 = limit_excess(th3, ik_lo[2], ik_hi[2]);
                if (IK_SKIP && !IK_FEASIBLE(x3)) {
                    ik_skip(c, p, b, th4, v + x4 + x3);
                    p->q[b][1] = th3;
                    continue;
                }
                ik_p2xy_left(c3, s3, c4, s4, p2);
                /* theta2 = angle from (p_2x, p_2y) to (u_x, -u_z) */
                p->q[b][0] = wrap_joint(ik_atan2(p2[0] * (-uz) - p2[1] * ux, p2[0] * ux - p2[1] * uz), ik_lo[1], ik_hi[1]);
                p->q[b][1] = th3;
                p->q[b][2] = th4;
                p->v[b] = v + x4 + x3 + limit_excess(p->q[b][0], ik_lo[1], ik_hi[1]);
            }
        }
    }
}

/* squared joint distance to the seed of (t1, q3[0..2]) */
static IK_SMALL ade_real pan_cost(const ik_ctx *c, ade_real t1, const ade_real q3[3])
{
    ade_real s = (t1 - c->seed[0]) * (t1 - c->seed[0]);
    int i;
    for (i = 0; i < 3; ++i) {
        const ade_real d = q3[i] - c->seed[i + 1];
        s += d * d;
    }
    return s; /* at most the squared diagonal of the joint box (about 47 rad^2): the seed is clamped */
}

static ADE_NOINLINE ade_real seed_cost(const ik_ctx *c, const ade_real q[4])
{
    return pan_cost(c, q[0], q + 1);
}

/* Evaluate the four branches at t1 into *p and record them in *best (unless best is NULL: evaluation
 * only). Returns the objective of ``branch``:
 * its cost if in limits, else ADE_IK_BIG (1 + violation), which ranks every infeasible point after
 * every solution and keeps the violation resolvable (BIG + v would round to BIG). */
static ade_real ik_visit(const ik_ctx *c, ade_real t1, ik_best *best, ik_pan *p, int branch)
{
    ade_real obj = ADE_IK_BIG;
    int b;
    const ade_sc sc = ade_sincos_near(t1); /* a pan within the window, inside the pan limits */
    ik_eval_pan(c, sc.c, sc.s, p);
    for (b = 0; b < 4 && best != NULL; ++b) {
        const ade_real v = p->v[b];
        const ade_real o = IK_FEASIBLE(v) ? pan_cost(c, t1, p->q[b]) : ADE_IK_BIG * (ADE_R(1.0) + v);
        if (o < best->f[b]) {
            best->f[b] = o;
            best->tf[b] = t1;
        }
        obj = (b == branch) ? o : obj;
    }
    return obj;
}

/* nonzero if a solution with joint j at limit l could cost less than bound: (seed_j - l)^2 < bound */
static int ik_limit_near(const ik_ctx *c, int j, ade_real l, ade_real bound)
{
    const ade_real d = c->seed[j] - l;
    return d * d < bound;
}

#define IK_CRITICAL 16 /* critical pans, by number (see ik_critical) */

/* |p_2|^2 (theta4 fixed) of critical pan i, or -1 if it is skipped or does not exist: i in 0..3,
 * theta4 at limit i & 1; 4..7, theta4 at the edge i & 1 of its domain (|u|^2 = k0 -/+ r4: the
 * arm's reach at that pan is extremal); 8..15, theta3 at limit i & 1 (then |p_2|^2 + 2 delta p_2z =
 * |t|^2 - delta^2 is affine in (c4, s4): the root i & 4 of the two theta4). Bit 1 of i is the sign
 * of the pan (ik_critical). A solution with joint j at limit l costs at least (seed_j - l)^2, so a
 * limit whose bound is not below ``bound`` (the least cost found) is skipped. */
static ade_real ik_critical_n2(const ik_ctx *c, int i, ade_real bound)
{
    ade_real k[4];
    const int j = i < 8 ? 3 : 2; /* the joint at a limit */
    const ade_real l = (i & 1) ? ik_hi[j] : ik_lo[j];
    ade_sc sl;
    ik_const_left(k);
    if (i >= 4 && i < 8) {
        const ade_real r4 = ADE_SQRT(k[1] * k[1] + k[2] * k[2]);
        return k[0] + ((i & 1) ? r4 : -r4);
    }
    if (!ik_limit_near(c, j, l, bound)) {
        return ADE_R(-1.0);
    }
    sl = ade_sincos(l);
    if (i < 4) {
        return k[0] + k[1] * sl.c + k[2] * sl.s;
    }
    {
        const ade_real t2 = c->target[0] * c->target[0] + c->target[1] * c->target[1] + c->target[2] * c->target[2];
        const ade_real r = (i & 4) ? ADE_R(1.0) : ADE_R(-1.0);
        ade_real a[3], ca, cb, cr, n, d;
        ik_pz_affine(sl.c, sl.s, a);
        /* ca c4 + cb s4 = cr */
        ca = k[1] + ADE_R(2.0) * k[3] * a[1];
        cb = k[2] + ADE_R(2.0) * k[3] * a[2];
        cr = t2 - k[3] * k[3] - k[0] - ADE_R(2.0) * k[3] * a[0];
        n = ca * ca + cb * cb;
        d = n - cr * cr;
        if (!(n > ADE_R(0.0)) || d < ADE_R(0.0)) {
            return ADE_R(-1.0);
        }
        d = ADE_SQRT(d);
        return k[0] + (k[1] * (ca * cr - r * cb * d) + k[2] * (cb * cr + r * ca * d)) / n;
    }
}

/* The closed-form critical pan number i (0..IK_CRITICAL-1, see ik_critical_n2) within the window, in
 * *t1: solutions that are isolated points with joints at limits are exactly at these pans. The pan
 * with |p_2|^2 = n2 has c1 ty - s1 tx = w, u_y = (|t|^2 - delta^2 - n2) / (2 delta), so t1 = -psi
 * +/- acos(w / rho). Returns 0 if there is none (or it is skipped). One pan at a time, so that no
 * frame between ik_search and the evaluation holds them (the stack budget). */
static ADE_NOINLINE int ik_critical(const ik_ctx *c, int i, ade_real bound, ade_real *t1)
{
    ade_real k[4], n2, w, rho, a;
    const ade_real tx = c->target[0], ty = c->target[1], tz = c->target[2];
    ik_const_left(k);
    n2 = ik_critical_n2(c, i, bound);
    rho = ADE_SQRT(tx * tx + ty * ty);
    if (!(n2 >= ADE_R(0.0)) || !(rho > ADE_R(0.0))) {
        return 0;
    }
    w = (tx * tx + ty * ty + tz * tz - k[3] * k[3] - n2) / (ADE_R(2.0) * k[3]) + k[3];
    a = w / rho;
    if (a > ADE_R(1.0) || a < ADE_R(-1.0)) {
        return 0;
    }
    a = ((i & 2) ? ADE_ACOS(a) : -ADE_ACOS(a)) - ADE_ATAN2(tx, ty); /* in [-3 pi / 2, 3 pi / 2] */
    *t1 = a > ADE_PI ? a - ADE_TWO_PI : (a < -ADE_PI ? a + ADE_TWO_PI : a);
    return *t1 >= c->lo && *t1 <= c->hi;
}

/* The pan grid over the window [c->lo, c->hi]: at most ``samples`` points, spaced no wider than the
 * full range's grid of that many. *p is scratch. */
static ADE_NOINLINE void ik_grid(const ik_ctx *c, ik_best *best, int samples, ik_pan *p)
{
    const ade_real hmax = (ik_hi[0] - ik_lo[0]) / (ade_real)(samples - 1);
    const ade_real width = c->hi - c->lo;
    const ade_real cells = width / hmax; /* in [0, samples - 1]: the window lies within the pan limits */
    int n, k;
    ade_real h;
    /* (int)cells + 2 capped at samples, converted to int only within range (else undefined) */
    n = (cells >= ADE_R(0.0) && cells < (ade_real)(samples - 2)) ? (int)cells + 2 : samples;
    h = width / (ade_real)(n - 1);
    for (k = 0; k < n; ++k) {
        (void)ik_visit(c, (k == n - 1) ? c->hi : c->lo + (ade_real)k * h, best, p, -1);
    }
}

/* index of the branch with the least objective below ``bound`` not yet done (bit b of ``done``), or
 * -1: bound ADE_IK_BIG takes in-limit points only, ADE_REAL_MAX any point evaluated */
static int ik_least(const ik_best *best, ade_real bound, unsigned done)
{
    const ade_real *const key = best->f;
    int b, pick = -1;
    for (b = 0; b < 4; ++b) {
        if (!((done >> b) & 1u) && key[b] < bound && (pick < 0 || key[b] < key[pick])) {
            pick = b;
        }
    }
    return pick;
}

/* the least of c0 and the branches' objectives */
static ade_real ik_least_cost(const ik_best *best, ade_real c0)
{
    int b;
    for (b = 0; b < 4; ++b) {
        c0 = best->f[b] < c0 ? best->f[b] : c0;
    }
    return c0;
}

/* The whole search (see the top of this section) into *best. c_local: the cost of the local answer
 * (ik_descend from the seed), ADE_IK_BIG if there is none. */
static ADE_NOINLINE void ik_search(ik_ctx *c, ik_best *best, ade_real c_local)
{
    ik_pan p;
    ade_real s1 = c->seed[0], c0 = c_local;
    int b, k;
    for (b = 0; b < 4; ++b) {
        best->f[b] = ADE_REAL_MAX;
        best->tf[b] = ADE_R(0.0);
    }
    c->lo = ik_lo[0];
    c->hi = ik_hi[0];
    if (!(c_local < ADE_IK_BIG)) { /* no local answer: the seed's pan gives the bound */
        (void)ik_visit(c, clamp_joint(s1, 0), best, &p, -1);
        c0 = ik_least_cost(best, c0);
    }
    if (c0 < ADE_IK_BIG) { /* only pans within sqrt(c0) of the seed's can do better */
        const ade_real r = ADE_SQRT(c0);
        c->lo = s1 - r > c->lo ? s1 - r : c->lo;
        c->hi = s1 + r < c->hi ? s1 + r : c->hi;
    }
    ik_grid(c, best, IK_SAMPLES, &p);
    {
        const ade_real bound = ik_least_cost(best, c0);
        ade_real t;
        for (k = 0; k < IK_CRITICAL; ++k) {
            if (ik_critical(c, k, bound, &t)) {
                (void)ik_visit(c, t, best, &p, -1);
            }
        }
    }
    if (ik_least(best, ADE_IK_BIG, 0u) < 0) { /* no in-limit point: narrow feasible pan intervals, look closer */
        ik_grid(c, best, IK_DENSE, &p);
    }
}

/* J[0..11] = the position Jacobian at q (m/rad, row-major 3x4) and J[12..14] = e = target - p_T(q)
 * (m, left-arm base frame), from one evaluation of jac_axes_left (the rest of J is scratch). Its
 * column 0 is p_T itself, joint 1's origin being the base origin (derive.emit.codegen.jacobian_axes
 * checks it). Returns |e| (m). */
static ade_real pos_jac_error(const ik_ctx *c, const ade_real q[4], ade_real J[24])
{
    ade_real e0, e1, e2;
    ade_sc sc[4];
    ade_sincos4_near(q, sc); /* q within the joint limits (the polish clamps it) */
    jac_axes_left(sc, J);
    e0 = c->target[0] - J[0];
    e1 = c->target[1] - J[4];
    e2 = c->target[2] - J[8];
    jac_cross(J);
    J[12] = e0; /* the axis rows are no longer needed */
    J[13] = e1;
    J[14] = e2;
    return ADE_SQRT(e0 * e0 + e1 * e1 + e2 * e2);
}

/* The step dq = d + Jf^T (Jf Jf^T + lambda I)^-1 (e - Jf d) over the joints not frozen (bit j of
 * ``frozen``: dq_j = 0, its column counts as zero; J itself is left as it is, for the caller's
 * tangent), J and e as pos_jac_error leaves them: the point closest to q + d on the linearised set
 * J dq = e. d = 0 (pull 0): the damped least-squares step Jf^T (Jf Jf^T + lambda I)^-1 e of the
 * polish; d = seed - q (pull 1): a Gauss-Newton step of the seed's projection onto the solution set,
 * whose fixed points are the solutions where the cost's gradient is normal to the curve (feasibility
 * converges quadratically, the tangential part linearly, at the rate |q - seed| times the curve's
 * curvature). The 3x3 system is solved by its adjugate, in scalars (no array: ade_ik's stack budget).
 * Returns 0 if it is not positive definite (or not finite). */
static ADE_NOINLINE int ik_lsq_step(const ik_ctx *c, const ade_real q[4], const ade_real J[24], unsigned frozen,
                                    ade_real lambda, int pull, ade_real dq[4])
{
    const ade_real *const e = J + 12; /* see pos_jac_error */
    ade_real a00 = lambda, a10 = ADE_R(0.0), a11 = lambda, a20 = ADE_R(0.0), a21 = ADE_R(0.0), a22 = lambda;
    ade_real r0 = e[0], r1 = e[1], r2 = e[2], y0, y1, y2;
    int j;
    for (j = 0; j < 4; ++j) {
        const ade_real x = J[j], y = J[4 + j], z = J[8 + j];
        const ade_real d = pull ? c->seed[j] - q[j] : ADE_R(0.0);
        dq[j] = ADE_R(0.0);
        if ((frozen >> j) & 1u) {
            continue;
        }
        dq[j] = d;
        r0 -= x * d;
        r1 -= y * d;
        r2 -= z * d;
        a00 += x * x;
        a10 += y * x;
        a11 += y * y;
        a20 += z * x;
        a21 += z * y;
        a22 += z * z;
    }
    /* y = A^-1 r by the adjugate (symmetric: six cofactors); A must be positive definite, by
     * Sylvester's criterion its leading minors a00, m2 and det are > 0 (NaN fails the tests) */
    {
        const ade_real c00 = a11 * a22 - a21 * a21, c01 = a21 * a20 - a10 * a22;
        const ade_real c02 = a10 * a21 - a11 * a20, c11 = a00 * a22 - a20 * a20;
        const ade_real c12 = a10 * a20 - a00 * a21, m2 = a00 * a11 - a10 * a10;
        const ade_real det = a00 * c00 + a10 * c01 + a20 * c02;
        if (!(a00 > ADE_R(0.0)) || !(m2 > ADE_R(0.0)) || !(det > ADE_R(0.0))) {
            return 0;
        }
        y0 = (c00 * r0 + c01 * r1 + c02 * r2) / det;
        y1 = (c01 * r0 + c11 * r1 + c12 * r2) / det;
        y2 = (c02 * r0 + c12 * r1 + m2 * r2) / det;
    }
    for (j = 0; j < 4; ++j) {
        dq[j] = ((frozen >> j) & 1u) ? ADE_R(0.0) : dq[j] + J[j] * y0 + J[4 + j] * y1 + J[8 + j] * y2;
    }
    return all_finite(dq, 4);
}

/* One damped least-squares step of the polish (ik_lsq_step, d = 0) on the free joints: a joint at a
 * limit whose gradient J^T e pushes it outwards is frozen. Returns 0 if the system is not positive
 * definite (or not finite). */
static int dls_step(const ik_ctx *c, const ade_real q[4], const ade_real J[24], ade_real lambda, ade_real dq[4])
{
    const ade_real *const e = J + 12; /* see pos_jac_error */
    unsigned frozen = 0u;
    int j;
    for (j = 0; j < 4; ++j) {
        const ade_real g = J[j] * e[0] + J[4 + j] * e[1] + J[8 + j] * e[2];
        if ((q[j] <= ik_lo[j] && g < ADE_R(0.0)) || (q[j] >= ik_hi[j] && g > ADE_R(0.0))) {
            frozen |= 1u << j;
        }
    }
    return ik_lsq_step(c, q, J, frozen, lambda, 0, dq);
}

/* Damped least squares within the box limits, from q (in place, clamped first). Accepts only steps
 * that reduce the error, so the result is never worse than the start. Each trial point is evaluated
 * with its Jacobian, which the next step needs if it is accepted; on return J holds q's (see
 * pos_jac_error). iterations 0: q's error and Jacobian only. One evaluation site (a rejected step
 * re-evaluates q there), so that pos_jac_error is inlined: one frame less on ade_ik's deepest path
 * (the stack budget). Returns the final error (m). */
static ade_real ik_refine(const ik_ctx *c, ade_real q[4], int iterations, ade_real lambda, ade_real J[24])
{
    ade_real trial[4], err = ADE_REAL_MAX;
    const ade_real *x = q; /* the point evaluated next: q, or the trial step */
    int it = 0, j;
    for (j = 0; j < 4; ++j) {
        q[j] = clamp_joint(q[j], j);
    }
    for (;;) {
        const ade_real e = pos_jac_error(c, x, J);
        if (x == q) {
            err = e;
        } else if (e < err) {
            copy_n(q, trial, 4);
            err = e;
            lambda = lambda * ADE_R(0.1) > ADE_IK_LAMBDA_MIN ? lambda * ADE_R(0.1) : ADE_IK_LAMBDA_MIN;
        } else { /* back to q's error and Jacobian (no copy of J kept: the stack budget) */
            lambda *= ADE_R(10.0);
            x = q;
            continue;
        }
        if (!(it < iterations && err > ADE_R(0.01) * ADE_IK_TOL_M) || !dls_step(c, q, J, lambda, trial)) {
            return err;
        }
        for (j = 0; j < 4; ++j) {
            trial[j] = clamp_joint(q[j] + trial[j], j); /* trial held dq */
        }
        x = trial;
        ++it;
    }
}

/* |p_T(q) - target| (m) for a far target (far = its largest |coordinate| > ADE_IK_FAR), scaled into
 * c->target by ADE_IK_FAR / far: far times the norm of (target - p_T) / far, so that nothing
 * overflows (capped at ADE_REAL_MAX). Both are in the left arm's frame (the mirror keeps norms). */
static ADE_NOINLINE ade_real far_distance(const ik_ctx *c, const ade_real q[4], ade_real far)
{
    ade_real p[3], s = ADE_R(0.0), d;
    int i;
    pos_left(q, p);
    for (i = 0; i < 3; ++i) {
        const ade_real e = c->target[i] / ADE_IK_FAR - p[i] / far;
        s += e * e;
    }
    d = far * ADE_SQRT(s);
    return d <= ADE_REAL_MAX ? d : ADE_REAL_MAX;
}

/* The unit tangent n of the solution curve at the point whose position Jacobian is J (rows 0..2, see
 * pos_jac_error): the null vector n_j = (-1)^j det(J without column j), normalised. Its orientation
 * is continuous along the curve. Returns 0 where J loses rank. */
static int ik_tangent(const ade_real J[24], ade_real n[4])
{
    ade_real s = ADE_R(0.0);
    int j;
    { /* the 2x2 minors of the rows vy, vz, then the cofactor expansion along vx */
        const ade_real *const x = J, *const y = J + 4, *const z = J + 8;
        const ade_real m01 = y[0] * z[1] - y[1] * z[0], m02 = y[0] * z[2] - y[2] * z[0];
        const ade_real m03 = y[0] * z[3] - y[3] * z[0], m12 = y[1] * z[2] - y[2] * z[1];
        const ade_real m13 = y[1] * z[3] - y[3] * z[1], m23 = y[2] * z[3] - y[3] * z[2];
        n[0] = x[1] * m23 - x[2] * m13 + x[3] * m12;
        n[1] = x[2] * m03 - x[0] * m23 - x[3] * m02;
        n[2] = x[0] * m13 - x[1] * m03 + x[3] * m01;
        n[3] = x[1] * m02 - x[0] * m12 - x[2] * m01;
    }
    for (j = 0; j < 4; ++j) {
        s += n[j] * n[j];
    }
    if (!(s > ADE_R(0.0)) || !(s <= ADE_REAL_MAX)) {
        return 0;
    }
    s = ADE_R(1.0) / ADE_SQRT(s);
    for (j = 0; j < 4; ++j) {
        n[j] *= s;
    }
    return 1;
}

/* State of the steps along the solution curve (see ik_descend) */
typedef struct {
    ade_real g, g_prev; /* (seed - q).n, now and at the last accepted step */
    ade_real s_prev;    /* length of the last accepted step (0: none, or a rejection since) */
    ade_real shrink;    /* step factor, ADE_IK_BACKTRACK^k after k rejections */
} ik_curve;

/* The next trial point n along the unit tangent of the curve at q (J: q's Jacobian): the step is
 * shrink g / a, a = 1 + (q - seed).(curvature vector), the cost's second derivative along the curve
 * over 2: a = 1 after a rejection or at the start (a straight curve), else the secant of g between
 * accepted steps, trusted within [CURV_MIN, CURV_MAX]; at most STEP_MAX, stopped at the first joint
 * limit on the way. Returns the signed step length, 0 if there is none (rank loss, or a step below
 * the pan resolution: at a limit with the cost falling beyond it, the constrained minimum). */
static ADE_NOINLINE ade_real ik_curve_trial(const ik_ctx *c, const ade_real q[4], const ade_real J[24], ik_curve *st,
                                            ade_real n[4])
{
    ade_real g = ADE_R(0.0), a = ADE_R(1.0), step;
    int j;
    if (!ik_tangent(J, n)) {
        return ADE_R(0.0);
    }
    for (j = 0; j < 4; ++j) {
        g += n[j] * (c->seed[j] - q[j]);
    }
    if (IK_SECANT_CURV && st->s_prev != ADE_R(0.0)) {
        a = (st->g_prev - g) / st->s_prev;
        a = a < ADE_IK_CURV_MIN ? ADE_IK_CURV_MIN : (a > ADE_IK_CURV_MAX ? ADE_IK_CURV_MAX : a);
    }
    st->g = g;
    step = st->shrink * g / a;
    step = step > ADE_IK_STEP_MAX ? ADE_IK_STEP_MAX : (step < -ADE_IK_STEP_MAX ? -ADE_IK_STEP_MAX : step);
    for (j = 0; j < 4; ++j) {
        const ade_real x = q[j] + step * n[j];
        if (x < ik_lo[j] || x > ik_hi[j]) {
            step = ((x < ik_lo[j] ? ik_lo[j] : ik_hi[j]) - q[j]) / n[j];
        }
    }
    if (!(ADE_FABS(step) >= ADE_IK_PAN_TOL)) {
        return ADE_R(0.0);
    }
    for (j = 0; j < 4; ++j) {
        n[j] = q[j] + step * n[j];
    }
    return step;
}

/* From q (in place): the Newton polish onto the solution set, then, if it is reached, Newton steps on
 * the seed cost along the solution curve (ik_curve_trial), each trial point polished back onto the
 * curve and kept only if it stays a solution and the cost drops, else retried shorter. This makes the
 * answer a local minimum of the cost in joint space, whatever the pan search's resolution (the curve
 * can turn fast in the pan parameter, near the folds of the branches). lm: the fallback instead,
 * projected Levenberg-Marquardt from q and no curve steps. One polish call site, so that it is
 * inlined here: one frame less on ade_ik's deepest path (the stack budget). Returns the distance to
 * the target (m). */
static ADE_NOINLINE ade_real ik_descend(const ik_ctx *c, ade_real q[4], int lm)
{
    ade_real J[24], n[4], err = ADE_REAL_MAX, cost = ADE_R(0.0), step = ADE_R(0.0);
    ik_curve st = {ADE_R(0.0), ADE_R(0.0), ADE_R(0.0), ADE_R(1.0)};
    int it = -1, back = 0;
    copy_n(n, q, 4);
    for (;;) {
        /* n: q itself (at the start, or back after a rejected step: J becomes q's again), else the
         * trial point; one refine call site (see ik_refine) */
        const ade_real e = ik_refine(c, n, back ? 0 : (lm ? IK_LM : IK_NEWTON),
                                     lm ? ADE_IK_LAMBDA0 : ADE_IK_LAMBDA_MIN, J);
        if (back) {
            back = 0;
        } else if (it < 0) { /* q itself, polished */
            copy_n(q, n, 4);
            err = e;
            if (!(e <= ADE_IK_ACCEPT_M)) {
                break;
            }
            cost = seed_cost(c, q);
        } else {
            const ade_real ct = seed_cost(c, n);
            if (!(e <= ADE_IK_ACCEPT_M) || !(ct < cost)) {
                st.shrink *= ADE_IK_BACKTRACK; /* the curve turned away from its tangent: a shorter step */
                st.s_prev = ADE_R(0.0);
                copy_n(n, q, 4);
                back = 1;
                continue;
            }
            copy_n(q, n, 4);
            err = e;
            if (cost - ct < ADE_IK_PAN_TOL * ADE_IK_PAN_TOL) {
                break;
            }
            cost = ct;
            st.g_prev = st.g;
            st.s_prev = step;
            st.shrink = ADE_R(1.0);
        }
        if (++it >= (lm ? 0 : IK_CLOSEST) || (step = ik_curve_trial(c, q, J, &st, n)) == ADE_R(0.0)) {
            break;
        }
    }
    return err;
}

#if IK_TRACK
/* The Gauss-Newton step of the seed's projection from q (ik_lsq_step, pull 1; J: q's Jacobian), with
 * the joints at a limit that it pushes outwards frozen there: the step to the constrained minimum
 * (at most 4 passes). Returns 0 if the system is not positive definite (or not finite). */
static ADE_NOINLINE int ik_gn_dq(const ik_ctx *c, const ade_real q[4], const ade_real J[24], ade_real dq[4])
{
    unsigned frozen = 0u, push;
    int j;
    for (;;) {
        if (!ik_lsq_step(c, q, J, frozen, ADE_IK_LAMBDA_MIN, 1, dq)) {
            return 0;
        }
        push = 0u;
        for (j = 0; j < 4; ++j) {
            if ((q[j] <= ik_lo[j] && dq[j] < ADE_R(0.0)) || (q[j] >= ik_hi[j] && dq[j] > ADE_R(0.0))) {
                push |= 1u << j;
            }
        }
        if ((push & ~frozen) == 0u) {
            return 1;
        }
        frozen |= push;
    }
}

/* The tracking start: Gauss-Newton steps of the seed's projection (ik_lsq_step) from the seed itself,
 * in place in q; a joint at a limit that the step pushes outwards is frozen there (the constrained
 * minimum). Stops when a step below ADE_IK_TRACK_STEP follows an error within the acceptance bound,
 * or after IK_TRACK_IT steps, or when the error grows. Returns the error at q (m); *ratio: 0 if the
 * last step was at most half the one before (the tangential part contracts at about r kappa per step,
 * r = |q - seed|, kappa the curve's curvature: the cost is convex along the curve at q with a margin
 * of 2), 1 if not, ADE_REAL_MAX if it did not converge. */
static ADE_NOINLINE ade_real ik_track(const ik_ctx *c, ade_real q[4], ade_real *ratio)
{
    ade_real J[24], dq[4], err = ADE_REAL_MAX, last = ADE_REAL_MAX, prev = ADE_REAL_MAX;
    int it, j;
    *ratio = ADE_REAL_MAX;
    for (it = 0;; ++it) {
        const ade_real e = pos_jac_error(c, q, J);
        if (!(e < err || e <= ADE_IK_ACCEPT_M)) {
            return e; /* diverging: a far seed, the search takes over */
        }
        err = e;
        if ((err <= ADE_IK_ACCEPT_M && last <= ADE_IK_TRACK_STEP) || it >= IK_TRACK_IT) {
            *ratio = last <= ADE_IK_HALF * prev ? ADE_R(0.0) : ADE_R(1.0);
            return err;
        }
        if (!ik_gn_dq(c, q, J, dq)) {
            return err;
        }
        prev = last;
        last = ADE_R(0.0);
        for (j = 0; j < 4; ++j) {
            const ade_real x = clamp_joint(q[j] + dq[j], j);
            const ade_real d = ADE_FABS(x - q[j]);
            last = d > last ? d : last;
            q[j] = x;
        }
    }
}

/* (a): the other theta4 branch is at least d2 (= 2 r) from q in theta4. cos alpha4 = cos(theta4 -
 * beta4) = (k1 c4 + k2 s4) / r4; |cos alpha4| <= cos(d2) is implied by |cos alpha4| <= 1 - d2^2 / 2. */
static int ik_cert_theta4(ade_sc s4, ade_real d2)
{
    ade_real k[4], r4, a4, w;
    ik_const_left(k);
    r4 = ADE_SQRT(k[1] * k[1] + k[2] * k[2]);
    a4 = (k[1] * s4.c + k[2] * s4.s) / r4;
    w = ADE_R(1.0) - ADE_IK_HALF * d2 * d2;
    return ADE_FABS(a4) <= w;
}

/* (b): the other theta3 branch is at least d2 from q in theta3 for every theta4 within d2 of q's.
 * cos alpha3 = (P c3 + S s3) / r3 with X = (P, S) = X0 + A (c4, s4) (ik_pz_affine's structure):
 * gamma' = (X x X') / |X|^2, X' = A (-s4, c4), X'' = -A (c4, s4); over theta4 within d2 of q's, |X|
 * moves by at most d2 m and X x X' by at most d2 m (|X| + d2 m) (its derivative is X x X''), m the
 * Frobenius norm of A. */
static int ik_cert_theta3(ade_sc s4, ade_sc s3, ade_real d2)
{
    ade_real pl[3], p0[3], pc[3], ps[3], r3, a3, ds;
    ik_plane_left(s4.c, s4.s, pl);
    ik_plane_left(ADE_R(0.0), ADE_R(0.0), p0);
    ik_plane_left(ADE_R(1.0), ADE_R(0.0), pc);
    ik_plane_left(ADE_R(0.0), ADE_R(1.0), ps);
    {
        const ade_real acx = pc[0] - p0[0], acy = pc[1] - p0[1], asx = ps[0] - p0[0], asy = ps[1] - p0[1];
        const ade_real dx = asx * s4.c - acx * s4.s, dy = asy * s4.c - acy * s4.s; /* X' */
        const ade_real dm = d2 * ADE_SQRT(acx * acx + acy * acy + asx * asx + asy * asy);
        const ade_real cross = ADE_FABS(pl[0] * dy - pl[1] * dx);
        r3 = ADE_SQRT(pl[0] * pl[0] + pl[1] * pl[1]);
        if (!(r3 - dm > ADE_IK_R3_MIN)) {
            return 0;
        }
        a3 = (pl[0] * s3.c + pl[1] * s3.s) / r3;
        ds = d2 + d2 * (cross + dm * (r3 + dm)) / ((r3 - dm) * (r3 - dm)); /* 2 r (1 + L) */
    }
    return ds < ADE_R(1.0) && ADE_FABS(a3) <= ADE_R(1.0) - ADE_IK_HALF * ds * ds;
}

/* (c): ik_track's step ratio says the cost is convex along the curve at q (see ik_certify) */
static int ik_cert_convex(ade_real ratio)
{
    return ratio == ADE_R(0.0);
}

/* Nonzero if no solution can be closer to the seed than q (a local minimum of the cost on its curve,
 * cost c0; ratio as ik_track's). Every closer solution q' lies within r = sqrt(c0) of the
 * seed in each joint, so |q'_j - q_j| < 2 r:
 *   (a) the other theta4 branch is theta4 = beta4 -/+ alpha4' against beta4 +/- alpha4 here, at least
 *       min(alpha4, pi - alpha4) away (mod 2 pi): excluded if |cos alpha4| <= 1 - (2 r)^2 / 2, which
 *       implies 2 r <= alpha4 <= pi - 2 r (ik_cert_theta4);
 *   (b) the other theta3 branch is theta3 = gamma(theta4') -/+ alpha3', gamma = atan2(S, P) moving by
 *       at most 2 r L, L = |d(P, S)/d theta4| / min |(P, S)| over theta4 within 2 r: excluded if
 *       2 r (1 + L) <= alpha3 <= pi - 2 r (1 + L), by the same cosine test (ik_cert_theta3);
 *   (c) the same branch: along the curve (arc length) the cost's second derivative is
 *       2 (1 + (q - seed).q''), at least 1 where r kappa <= 1/2 (kappa the curvature): then q is the
 *       only minimum of its piece of curve within the ball. ik_track's step ratio estimates r kappa
 *       at q; across the ball it is assumed, not bounded (a bound from sigma_min(J) and the arm's
 *       reach is about 10 times too loose to pass when tracking: docs/c-ik.md).
 * ik_cert_checks: the three checks as bits 0 (a), 1 (b), 2 (c), each evaluated on its own. */
static int ik_cert_checks(const ade_real q[4], ade_real c0, ade_real ratio)
{
    const ade_real d2 = ADE_R(2.0) * ADE_SQRT(c0);
    const ade_sc s4 = ade_sincos_near(q[3]), s3 = ade_sincos_near(q[2]);
    return ik_cert_theta4(s4, d2) | (ik_cert_theta3(s4, s3, d2) << 1) | (ik_cert_convex(ratio) << 2);
}

static ADE_NOINLINE int ik_certify(const ade_real q[4], ade_real c0, ade_real ratio)
{
    return ik_cert_checks(q, c0, ratio) == 7;
}

#ifdef ADE_IK_PROBE
/* Test builds only (-DADE_IK_PROBE, tests/test_c_ik_certify.py): the tracking start (ik_track) from
 * seed (left arm, rad, taken as in limits) towards target (left-arm base frame, m) into q_out, and
 * each check of ik_certify evaluated on its own at q_out: bit 0 (a), bit 1 (b), bit 2 (c), bit 3 the
 * start's error within the acceptance bound. */
int ade_ik_probe(const ade_real target[3], const ade_real seed[4], ade_real q_out[4]);
int ade_ik_probe(const ade_real target[3], const ade_real seed[4], ade_real q_out[4])
{
    ik_ctx c;
    ade_real ratio, err;
    copy_n(c.target, target, 3);
    copy_n(c.seed, seed, 4);
    c.lo = c.hi = ADE_R(0.0);
    copy_n(q_out, seed, 4);
    err = ik_track(&c, q_out, &ratio);
    return ik_cert_checks(q_out, seed_cost(&c, q_out), ratio) | ((err <= ADE_IK_ACCEPT_M) << 3);
}
#endif

/* The tracking start from the seed (ik_track) into q; *certified: q is the answer (ik_certify), no
 * search is needed. Returns q's error (m). */
static ADE_NOINLINE ade_real ik_local(const ik_ctx *c, ade_real q[4], int *certified)
{
    ade_real ratio;
    const ade_real err = ik_track(c, q, &ratio);
    *certified = err <= ADE_IK_ACCEPT_M && ik_certify(q, seed_cost(c, q), ratio);
    return err;
}
#else
/* The small build's start (ADE_IK_SMALL): the descent of step 4 from the seed, never certified. */
static ade_real ik_local(const ik_ctx *c, ade_real q[4], int *certified)
{
    *certified = 0;
    return ik_descend(c, q, 0);
}
#endif

/* q of branch b at pan t1 (the closed-form branch, recomputed) */
static ADE_NOINLINE void ik_recall(const ik_ctx *c, ade_real t1, int b, ade_real q[4])
{
    ik_pan p;
    (void)ik_visit(c, t1, NULL, &p, -1);
    q[0] = t1;
    copy_n(q + 1, p.q[b], 3);
}

/* The search turned into q (left-arm joints) and its distance to the target (m): the IK_REFINE
 * best branches' best points, each polished by Newton steps and moved along its curve towards the
 * seed (ik_descend), the lowest cost winning; if none reaches the acceptance bound, projected LM from
 * each branch's best or least violating point, least violating first, keeping the closest. */
static IK_FINISH ade_real ik_finish(const ik_ctx *c, const ik_best *best, ade_real q[4], ade_real err)
{
    ade_real e, ct, qb[4], cb = ADE_IK_BIG;
    int k, cand;
    unsigned done = 0u;
    copy_n(qb, q, 4); /* the local answer (kept only if every pan failed to give a finite violation) */
    if (err <= ADE_IK_ACCEPT_M) {
        cb = seed_cost(c, q);
    } else {
        err = ADE_REAL_MAX;
    }
    for (k = 0; k < IK_REFINE && (cand = ik_least(best, ADE_IK_BIG, done)) >= 0; ++k) {
        if (!(best->f[cand] < IK_REFINE_RATIO * cb)) {
            break; /* the candidates come in cost order: no later one is promising either */
        }
        done |= 1u << cand;
        ik_recall(c, best->tf[cand], cand, q);
        e = ik_descend(c, q, 0);
        if (e <= ADE_IK_ACCEPT_M) {
            ct = seed_cost(c, q);
            if (ct < cb) {
                cb = ct;
                copy_n(qb, q, 4);
                err = e;
            }
        }
    }
    for (done = 0u; cb >= ADE_IK_BIG && (cand = ik_least(best, ADE_REAL_MAX, done)) >= 0;) {
        done |= 1u << cand;
        ik_recall(c, best->tf[cand], cand, q);
        e = ik_descend(c, q, 1);
        if (e < err) {
            err = e;
            copy_n(qb, q, 4);
        }
        if (e <= ADE_IK_ACCEPT_M) {
            break;
        }
    }
    copy_n(q, qb, 4);
    return err < ADE_REAL_MAX ? err : ik_descend(c, q, 1);
}

ade_status ade_ik(ade_arm arm, const ade_real target[3], const ade_real q_seed[4],
                  ade_real q_out[4], ade_real *pos_err_m)
{
    ik_ctx c;
    ik_best best;
    ade_real *const q = q_out; /* the work array (stack budget): no input is read after the copies into c */
    ade_real err, far;
    int i;
    if (!arm_ok(arm) || target == NULL || q_seed == NULL || q_out == NULL || pos_err_m == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(target, 3) || !all_finite(q_seed, 4)) {
        return ADE_E_NONFINITE;
    }
    /* the right arm is solved as the left arm's mirror: target M A, seed s q_seed, result s q */
    copy_n(c.seed, q_seed, 4);
    if (arm == ADE_RIGHT) {
        mirror_q(c.seed);
    }
    /* the seed clamped into the joint limits (ade_arm.h): costs stay below the joint box's squared
     * diagonal and the pan window around the seed's pan is never empty, for any finite seed */
    for (i = 0; i < 4; ++i) {
        c.seed[i] = clamp_joint(c.seed[i], i);
    }
    /* a target farther than ADE_IK_FAR is solved for its direction at that distance (keeps the
     * arithmetic finite; the closest configuration is the same to within the arm's size / distance) */
    far = scale_far(target, 3, ADE_IK_FAR, c.target);
    if (arm == ADE_RIGHT) {
        c.target[ADE_MIRROR_AXIS] = -c.target[ADE_MIRROR_AXIS];
    }
    copy_n(q, c.seed, 4); /* the tracking start: the local answer from the seed bounds the search */
    err = ik_local(&c, q, &i);
    if (!i) { /* not certified: the search, within the window that the local answer's cost gives */
        const ade_real c_local = err <= ADE_IK_ACCEPT_M ? seed_cost(&c, q) : ADE_IK_BIG;
        ik_search(&c, &best, c_local);
        err = ik_finish(&c, &best, q, err);
    }
    if (far > ADE_IK_FAR) {
        err = far_distance(&c, q, far);
    }
    if (arm == ADE_RIGHT) {
        mirror_q(q);
    }
    *pos_err_m = err;
    return (far <= ADE_IK_FAR && err <= ADE_IK_ACCEPT_M) ? ADE_OK : ADE_E_UNREACHABLE;
}
