/*
 * ade_arm.c -- kinematics, gravity, pointing and IK of the two 4-DOF ADE arms (IntRoLab Johnny-0).
 *
 * GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/ade_arm.c.j2).
 * Generator: derive 0.1.0 / codegen c-2
 * Model data (derive/model/data/model.toml) sha256: ebaefc23cfe5b312d2d2f5c89bc836944f0d140ca80da9a9e72098f93368a729
 *
 * Expression bodies: the SymPy expressions of derive.symbolic.kinematics, derive.symbolic.gravity and derive.symbolic.pointing
 * after common-subexpression elimination (sympy.cse); t<n> are the shared subexpressions.
 * See ade_arm.h for the contract of every public function.
 */
#include "ade_arm.h"

#include <math.h>
#include <stddef.h>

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
#define ADE_PI ADE_R(3.14159265358979323846)

/* ---- IK tuning (bounded work; each may be overridden with -D) ---- */
#ifndef ADE_IK_SAMPLES
#define ADE_IK_SAMPLES 12   /* pan samples over [q1_min, q1_max] (plus the seed's pan) */
#endif
#ifndef ADE_IK_GOLDEN
#define ADE_IK_GOLDEN 12    /* golden-section iterations of the local pan refinement, per branch */
#endif
#ifndef ADE_IK_DENSE
#define ADE_IK_DENSE 97     /* second, denser pan sampling when the first finds no solution */
#endif
#ifndef ADE_IK_REFINE
#define ADE_IK_REFINE 2     /* branches refined by golden section (the most promising first) */
#endif
#ifndef ADE_IK_SIBLINGS
#define ADE_IK_SIBLINGS 1   /* evaluate all four branches at every refinement point */
#endif
#ifndef ADE_IK_NEWTON
#define ADE_IK_NEWTON 4     /* Newton polish steps */
#endif
#ifndef ADE_IK_LM
#define ADE_IK_LM 40        /* projected Levenberg-Marquardt iterations (unreachable / fallback) */
#endif
#define ADE_IK_BIG ADE_R(1e20)      /* objective scale of infeasible points: BIG (1 + violation) */
#define ADE_IK_COST_MAX ADE_R(1e19) /* rad^2: seed costs are capped here (below ADE_IK_BIG) */
#define ADE_IK_R3_MIN ADE_R(1e-12)  /* m: below, the theta3 equation is degenerate */
#define ADE_IK_LAMBDA0 ADE_R(1e-3)  /* m^2: initial LM damping of the fallback */
#define ADE_IK_FAR ADE_R(100.0)     /* m: farther targets are solved for their direction (see ade_ik) */
#ifdef ADE_SINGLE_PRECISION
#define ADE_REAL_MAX ADE_R(3.40282347e38)
#else
#define ADE_REAL_MAX ADE_R(1.7976931348623157e308)
#endif
#ifdef ADE_SINGLE_PRECISION
#define ADE_IK_LAMBDA_MIN ADE_R(1e-10)
#else
#define ADE_IK_LAMBDA_MIN ADE_R(1e-18)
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
#define ADE_LEFT_Q1_MIN (ADE_R(-1.5707963267948966)) /* rad, joint 1 min limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q1_MAX (ADE_R(1.5707963267948966)) /* rad, joint 1 max limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q2_MIN (ADE_R(-1.5707963267948966)) /* rad, joint 2 min limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q2_MAX (ADE_R(3.141592653589793)) /* rad, joint 2 max limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q3_MIN (ADE_R(-1.5707963267948966)) /* rad, joint 3 min limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q3_MAX (ADE_R(1.5707963267948966)) /* rad, joint 3 max limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q4_MIN (ADE_R(-0.7504915783575616)) /* rad, joint 4 min limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q4_MAX (ADE_R(1.3962634015954636)) /* rad, joint 4 max limit, 'Limitations des axes' (p. 5) */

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
#define ADE_RIGHT_Q1_MIN (ADE_R(-1.5707963267948966)) /* rad, joint 1 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q1_MAX (ADE_R(1.5707963267948966)) /* rad, joint 1 max limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q2_MIN (ADE_R(-1.5707963267948966)) /* rad, joint 2 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q2_MAX (ADE_R(3.141592653589793)) /* rad, joint 2 max limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q3_MIN (ADE_R(-1.5707963267948966)) /* rad, joint 3 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q3_MAX (ADE_R(1.5707963267948966)) /* rad, joint 3 max limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q4_MIN (ADE_R(-0.7504915783575616)) /* rad, joint 4 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q4_MAX (ADE_R(1.3962634015954636)) /* rad, joint 4 max limit, 'Limitations des axes' (p. 5) */

/* ==== Angle reduction (keeps libm's sin/cos on their fast path for any finite q) ====
 * q - 2 pi k, k = floor(q / (2 pi) + 1/2), with 2 pi split into an exact head (6.28125, 8 bits: k * head
 * is exact for |k| < 2^16 in float) and a tail (Cody-Waite); |q| beyond ADE_WRAP_BIG is first reduced
 * by fmod (at that magnitude one ulp of q exceeds 0.03 rad in float: the angle carries no information). */
#define ADE_TWO_PI ADE_R(6.283185307179586)
#define ADE_INV_TWO_PI ADE_R(0.15915494309189535)
#define ADE_TWO_PI_HI ADE_R(6.28125)
#define ADE_TWO_PI_LO ADE_R(0.0019353071795864769)
#define ADE_HALF ADE_R(0.5)
#ifdef ADE_SINGLE_PRECISION
#define ADE_WRAP_BIG ADE_R(4.0e5)
#else
#define ADE_WRAP_BIG ADE_R(1.0e13)
#endif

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

/* ==== Generated bodies, left arm ==== */

/* 0_4T(q), top three rows, row-major (derive.symbolic.kinematics.fk) */
static void fk_left(const ade_real q[4], ade_real T[12])
{
    const ade_real theta1 = q[0];
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real t0 = ADE_COS(theta4);
    const ade_real t1 = ADE_SIN(theta1);
    const ade_real t2 = ADE_SIN(theta3);
    const ade_real t3 = t1*t2;
    const ade_real t4 = ADE_SIN(theta4);
    const ade_real t5 = ADE_COS(theta1);
    const ade_real t6 = ADE_SIN(theta2);
    const ade_real t7 = t5*t6;
    const ade_real t8 = ADE_COS(theta2);
    const ade_real t9 = ADE_COS(theta3);
    const ade_real t10 = t5*t9;
    const ade_real t11 = t4*t8;
    const ade_real t12 = t1*t9;
    const ade_real t13 = t2*t5;
    const ade_real t14 = t13*t8;
    const ade_real t15 = ADE_LEFT_A3*t8;
    const ade_real t16 = t1*t6;
    const ade_real t17 = t0*t8;
    const ade_real t18 = t6*t9;
    const ade_real t19 = t2*t6;
    T[0] = -t0*t3 + t0*t5*t8*t9 - t4*t7;
    T[1] = -t0*t7 + t1*t2*t4 - t10*t11;
    T[2] = -t12 - t14;
    T[3] = ADE_LEFT_A3*t3 - ADE_LEFT_D2*t1 - ADE_LEFT_D3*t7 + ADE_LEFT_D4*t12 + ADE_LEFT_D4*t14 - t10*t15;
    T[4] = t0*t13 + t12*t17 - t16*t4;
    T[5] = -t0*t16 - t11*t12 - t13*t4;
    T[6] = -t3*t8 + t5*t9;
    T[7] = -ADE_LEFT_A3*t13 + ADE_LEFT_D2*t5 - ADE_LEFT_D3*t16 + ADE_LEFT_D4*t1*t2*t8 - ADE_LEFT_D4*t10 - t12*t15;
    T[8] = -t0*t18 - t11;
    T[9] = -t17 + t18*t4;
    T[10] = t19;
    T[11] = ADE_LEFT_A3*t6*t9 - ADE_LEFT_D3*t8 - ADE_LEFT_D4*t19;
}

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
    ade_real A[12];
    fk_left(q, A);
    tool_pos_left(A, p);
}

/* base-form Jacobian, linear rows vx vy vz (derive.symbolic.kinematics.jacobian_base) */
static void jac_v_left(const ade_real q[4], ade_real J[12])
{
    const ade_real theta1 = q[0];
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real t0 = ADE_COS(theta1);
    const ade_real t1 = ADE_SIN(theta3);
    const ade_real t2 = ADE_LEFT_A3*t1;
    const ade_real t3 = t0*t2;
    const ade_real t4 = ADE_SIN(theta1);
    const ade_real t5 = ADE_SIN(theta2);
    const ade_real t6 = ADE_LEFT_D3*t5;
    const ade_real t7 = ADE_COS(theta3);
    const ade_real t8 = t0*t7;
    const ade_real t9 = ADE_LEFT_D4*t8;
    const ade_real t10 = ADE_LEFT_TOOL_Z*t8;
    const ade_real t11 = ADE_COS(theta2);
    const ade_real t12 = t4*t7;
    const ade_real t13 = ADE_LEFT_A3*t12;
    const ade_real t14 = ADE_SIN(theta4);
    const ade_real t15 = ADE_LEFT_TOOL_X*t14;
    const ade_real t16 = t15*t5;
    const ade_real t17 = ADE_COS(theta4);
    const ade_real t18 = ADE_LEFT_TOOL_Y*t17;
    const ade_real t19 = t18*t5;
    const ade_real t20 = t0*t1;
    const ade_real t21 = ADE_LEFT_TOOL_Y*t14;
    const ade_real t22 = t1*t4;
    const ade_real t23 = ADE_LEFT_TOOL_Z*t22;
    const ade_real t24 = ADE_LEFT_D4*t22;
    const ade_real t25 = ADE_LEFT_TOOL_X*t17;
    const ade_real t26 = t11*t21;
    const ade_real t27 = t11*t25;
    const ade_real t28 = ADE_LEFT_D3*t11;
    const ade_real t29 = ADE_LEFT_D4*t20;
    const ade_real t30 = t0*t11;
    const ade_real t31 = t25*t8;
    const ade_real t32 = t12*t25;
    const ade_real t33 = t0*t5;
    const ade_real t34 = t11*t8;
    const ade_real t35 = ADE_LEFT_TOOL_Z*t12;
    const ade_real t36 = ADE_LEFT_A3*t8;
    const ade_real t37 = ADE_LEFT_TOOL_Z*t20;
    const ade_real t38 = t11*t4;
    const ade_real t39 = t11*t12;
    const ade_real t40 = t11*t7;
    const ade_real t41 = t1*t11;
    J[0] = -ADE_LEFT_D2*t0 - t10 + t11*t13 + t11*t23 - t11*t24 + t12*t26 - t12*t27 + t16*t4 + t19*t4 + t20*t21 - t20*t25 + t3 + t4*t6 + t9;
    J[1] = ADE_LEFT_A3*t0*t5*t7 + ADE_LEFT_TOOL_Y*t0*t14*t5*t7 + ADE_LEFT_TOOL_Z*t0*t1*t5 - t0*t28 - t15*t30 - t18*t30 - t29*t5 - t31*t5;
    J[2] = -t10*t11 + t11*t3 + t11*t9 + t12*t21 + t13 + t20*t26 - t20*t27 + t23 - t24 - t32;
    J[3] = t15*t22 - t15*t34 + t18*t22 - t18*t34 + t21*t33 - t25*t33;
    J[4] = ADE_LEFT_A3*t1*t4 - ADE_LEFT_D2*t4 + ADE_LEFT_D4*t0*t1*t11 + ADE_LEFT_D4*t4*t7 + ADE_LEFT_TOOL_X*t0*t11*t17*t7 + ADE_LEFT_TOOL_Y*t1*t14*t4 - t0*t16 - t0*t19 - t0*t6 - t11*t36 - t11*t37 - t22*t25 - t26*t8 - t35;
    J[5] = ADE_LEFT_A3*t4*t5*t7 + ADE_LEFT_TOOL_Y*t14*t4*t5*t7 + ADE_LEFT_TOOL_Z*t1*t4*t5 - t15*t38 - t18*t38 - t24*t5 - t28*t4 - t32*t5;
    J[6] = ADE_LEFT_D4*t11*t12 + t11*t2*t4 - t11*t35 - t21*t8 + t22*t26 - t22*t27 + t29 + t31 - t36 - t37;
    J[7] = ADE_LEFT_TOOL_Y*t14*t4*t5 - t15*t20 - t15*t39 - t18*t20 - t18*t39 - t25*t4*t5;
    J[8] = ADE_R(0.0);
    J[9] = ADE_LEFT_A3*t40 - ADE_LEFT_D4*t41 + ADE_LEFT_TOOL_Z*t41 + t16 + t19 + t21*t40 - t25*t40 + t6;
    J[10] = -ADE_LEFT_D4*t5*t7 + ADE_LEFT_TOOL_X*t1*t17*t5 + ADE_LEFT_TOOL_Z*t5*t7 - t1*t21*t5 - t2*t5;
    J[11] = t16*t7 + t19*t7 + t26 - t27;
}

/* base-form Jacobian, angular rows wx wy wz (derive.symbolic.kinematics.jacobian_base) */
static void jac_w_left(const ade_real q[4], ade_real J[12])
{
    const ade_real theta1 = q[0];
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real t0 = ADE_SIN(theta1);
    const ade_real t1 = ADE_SIN(theta2);
    const ade_real t2 = ADE_COS(theta1);
    const ade_real t3 = ADE_COS(theta3);
    const ade_real t4 = ADE_SIN(theta3);
    const ade_real t5 = ADE_COS(theta2);
    const ade_real t6 = t4*t5;
    J[0] = ADE_R(0.0);
    J[1] = -t0;
    J[2] = t1*t2;
    J[3] = -t0*t3 - t2*t6;
    J[4] = ADE_R(0.0);
    J[5] = t2;
    J[6] = t0*t1;
    J[7] = -t0*t6 + t2*t3;
    J[8] = ADE_R(1.0);
    J[9] = ADE_R(0.0);
    J[10] = t5;
    J[11] = t1*t4;
}

/* holding torque tau = dV/dq (derive.symbolic.gravity.gravity_torque) */
static void gravity_left(const ade_real q[4], ade_real payload_kg, ade_real tau[4])
{
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real m_payload = payload_kg;
    const ade_real t0 = ADE_SIN(theta2);
    const ade_real t1 = ADE_LEFT_G*t0;
    const ade_real t2 = ADE_LEFT_D3*t1;
    const ade_real t3 = ADE_LEFT_M_ROLL*t1;
    const ade_real t4 = ADE_LEFT_G*ADE_COS(theta2);
    const ade_real t5 = ADE_LEFT_M_FOREARM*t4;
    const ade_real t6 = ADE_COS(theta3);
    const ade_real t7 = ADE_LEFT_A3*t6;
    const ade_real t8 = m_payload*t4;
    const ade_real t9 = ADE_SIN(theta4);
    const ade_real t10 = ADE_LEFT_M_FOREARM*t1;
    const ade_real t11 = ADE_LEFT_C_FOREARM_X*t10*t9;
    const ade_real t12 = ADE_COS(theta4);
    const ade_real t13 = ADE_LEFT_C_FOREARM_Y*t10;
    const ade_real t14 = t12*t13;
    const ade_real t15 = ADE_SIN(theta3);
    const ade_real t16 = t15*t5;
    const ade_real t17 = ADE_LEFT_M_ROLL*t4;
    const ade_real t18 = m_payload*t1;
    const ade_real t19 = ADE_LEFT_TOOL_X*t18*t9;
    const ade_real t20 = ADE_LEFT_TOOL_Y*t18;
    const ade_real t21 = t12*t20;
    const ade_real t22 = t15*t8;
    const ade_real t23 = ADE_LEFT_C_FOREARM_Y*t5*t9;
    const ade_real t24 = ADE_LEFT_TOOL_Y*t8*t9;
    const ade_real t25 = ADE_LEFT_C_FOREARM_X*t12*t5;
    const ade_real t26 = ADE_LEFT_TOOL_X*t12*t8;
    const ade_real t27 = ADE_LEFT_A3*t15;
    const ade_real t28 = t15*t9;
    tau[0] = ADE_R(0.0);
    tau[1] = ADE_LEFT_C_FOREARM_Z*t16 + ADE_LEFT_C_ROLL_X*t17*t6 - ADE_LEFT_C_ROLL_Y*t15*t17 - ADE_LEFT_C_ROLL_Z*t3 - ADE_LEFT_C_TILT_X*ADE_LEFT_M_TILT*t4 + ADE_LEFT_C_TILT_Y*ADE_LEFT_M_TILT*t1 - ADE_LEFT_D4*t16 - ADE_LEFT_D4*t22 + ADE_LEFT_M_FOREARM*t2 + ADE_LEFT_M_ROLL*t2 + ADE_LEFT_TOOL_Z*t22 + m_payload*t2 + t11 + t14 + t19 + t21 + t23*t6 + t24*t6 - t25*t6 - t26*t6 + t5*t7 + t7*t8;
    tau[2] = ADE_LEFT_C_FOREARM_X*ADE_LEFT_G*ADE_LEFT_M_FOREARM*t0*t12*t15 + ADE_LEFT_C_FOREARM_Z*ADE_LEFT_G*ADE_LEFT_M_FOREARM*t0*t6 - ADE_LEFT_C_ROLL_X*t15*t3 - ADE_LEFT_C_ROLL_Y*t3*t6 - ADE_LEFT_D4*t10*t6 - ADE_LEFT_D4*t18*t6 + ADE_LEFT_G*ADE_LEFT_TOOL_X*m_payload*t0*t12*t15 + ADE_LEFT_G*ADE_LEFT_TOOL_Z*m_payload*t0*t6 - t10*t27 - t13*t28 - t18*t27 - t20*t28;
    tau[3] = t11*t6 + t14*t6 + t19*t6 + t21*t6 + t23 + t24 - t25 - t26;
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

static int all_finite(const ade_real *v, int n)
{
    int i;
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
static void mirror_q(ade_real q[4])
{
    q[0] = -q[0];
    q[2] = -q[2];
}

/* x reduced to about [-pi, pi] (see ADE_TWO_PI_HI) */
static ade_real wrap_angle(ade_real x)
{
    if (!(x >= -ADE_PI && x <= ADE_PI)) {
        ade_real k;
        if (ADE_FABS(x) > ADE_WRAP_BIG) {
            x = ADE_FMOD(x, ADE_TWO_PI);
        }
        k = ADE_FLOOR(x * ADE_INV_TWO_PI + ADE_HALF);
        x = (x - k * ADE_TWO_PI_HI) - k * ADE_TWO_PI_LO;
    }
    return x;
}

/* the joint angles at which the left arm's expressions are evaluated: reduced, mirrored for the right arm */
static void left_q(ade_arm arm, const ade_real q[4], ade_real ql[4])
{
    int i;
    for (i = 0; i < 4; ++i) {
        ql[i] = wrap_angle(q[i]);
    }
    if (arm == ADE_RIGHT) {
        mirror_q(ql);
    }
}

/* the bottom row (0 0 0 1) of a homogeneous transform */
static void last_row(ade_real T[16])
{
    T[12] = ADE_R(0.0);
    T[13] = ADE_R(0.0);
    T[14] = ADE_R(0.0);
    T[15] = ADE_R(1.0);
}

/* 0_4T of the arm: M 0_4T_left(s q) D_4 for the right arm */
static void fk_arm(ade_arm arm, const ade_real q[4], ade_real T[16])
{
    ade_real ql[4];
    left_q(arm, q, ql);
    fk_left(ql, T);
    if (arm == ADE_RIGHT) {
        negate(&T[4 * ADE_MIRROR_AXIS], 4, 1);
        negate(&T[2], 3, 4);
    }
    last_row(T);
}

/* 0_TT of the arm: M 0_TT_left(s q) D_T for the right arm */
static void where_arm(ade_arm arm, const ade_real q[4], ade_real T[16])
{
    ade_real ql[4], A[12];
    left_q(arm, q, ql);
    fk_left(ql, A);
    tool_left(A, T);
    if (arm == ADE_RIGHT) {
        negate(&T[4 * ADE_MIRROR_AXIS], 4, 1);
        negate(&T[1], 3, 4);
    }
    last_row(T);
}

/* base-form Jacobian of the arm: columns v_i = s_i M v_i_left, w_i = -s_i M w_i_left for the right arm */
static void jacobian_arm(ade_arm arm, const ade_real q[4], ade_real J[24])
{
    ade_real ql[4];
    left_q(arm, q, ql);
    jac_v_left(ql, J);
    jac_w_left(ql, J + 12);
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

/* The argument check shared by the functions of q: ADE_E_ARG, ADE_E_NONFINITE or ADE_OK. */
static ade_status check_q(ade_arm arm, const ade_real *q, const void *out)
{
    if (!arm_ok(arm) || q == NULL || out == NULL) {
        return ADE_E_ARG;
    }
    return all_finite(q, 4) ? ADE_OK : ADE_E_NONFINITE;
}

ade_status ade_fk(ade_arm arm, const ade_real q[4], ade_real T04[16])
{
    const ade_status st = check_q(arm, q, T04);
    if (st == ADE_OK) {
        fk_arm(arm, q, T04);
    }
    return st;
}

ade_status ade_where(ade_arm arm, const ade_real q[4], ade_real T[16])
{
    const ade_status st = check_q(arm, q, T);
    if (st == ADE_OK) {
        where_arm(arm, q, T);
    }
    return st;
}

ade_status ade_jacobian(ade_arm arm, const ade_real q[4], ade_real J[24])
{
    const ade_status st = check_q(arm, q, J);
    if (st == ADE_OK) {
        jacobian_arm(arm, q, J);
    }
    return st;
}

/* The document's tool-form Jacobian is the base Jacobian rotated into the tool frame:
 * J_tool = [R^T w; R^T v] with R the rotation of 0_TT. tests/test_c_equality.py compares it with the
 * document's own column formula (derive.symbolic.kinematics.jacobian_tool, verification id jacobian.formula). */
ade_status ade_jacobian_tool(ade_arm arm, const ade_real q[4], ade_real J[24])
{
    ade_real T[16], Jb[24];
    int r, j, k;
    const ade_status st = check_q(arm, q, J);
    if (st != ADE_OK) {
        return st;
    }
    where_arm(arm, q, T);
    jacobian_arm(arm, q, Jb);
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
    ade_real ql[4], out[4];
    if (!arm_ok(arm) || q == NULL || tau == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4) || !ADE_ISFINITE(payload_kg)) {
        return ADE_E_NONFINITE;
    }
    if (payload_kg < ADE_R(0.0)) {
        return ADE_E_ARG;
    }
    left_q(arm, q, ql);
    gravity_left(ql, payload_kg, out);
    if (arm == ADE_RIGHT) {
        mirror_q(out); /* tau = s * tau_left(s q) */
    }
    if (!all_finite(out, 4)) {
        return ADE_E_NONFINITE; /* overflow with an absurd payload */
    }
    copy_n(tau, out, 4);
    return ADE_OK;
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
    copy_n(a, target, 3);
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
    const ade_status st = check_q(arm, q, q); /* no output buffer */
    if (st != ADE_OK) {
        return st;
    }
    joint_limits(arm, lo, hi);
    for (i = 0; i < 4; ++i) {
        if (q[i] < lo[i] || q[i] > hi[i]) {
            return ADE_E_LIMITS;
        }
    }
    return ADE_OK;
}

/* ==== Inverse kinematics ====
 * For a pan angle t1 the target seen from O_2 in frame 1 is u = RotZ(-t1) target - (0, delta, 0).
 * theta4: k0 + k1 c4 + k2 s4 = |u|^2 (branch bit 0), theta3: P c3 + S s3 + R = u_y (branch bit 1),
 * theta2: (u_x, -u_z) = RotZ(theta2) (p_2x, p_2y). Each branch is exact wherever its acos arguments
 * are in [-1, 1]; the pan angle is searched (samples + golden section) for the in-limit solution
 * closest to the seed. */

/* the left arm's limits (the right arm is solved as its mirror) */
static const ade_real ik_lo[4] = {ADE_LEFT_Q1_MIN, ADE_LEFT_Q2_MIN, ADE_LEFT_Q3_MIN, ADE_LEFT_Q4_MIN};
static const ade_real ik_hi[4] = {ADE_LEFT_Q1_MAX, ADE_LEFT_Q2_MAX, ADE_LEFT_Q3_MAX, ADE_LEFT_Q4_MAX};

typedef struct {
    ade_real target[3]; /* left-arm frame (mirrored for the right arm), scaled if far */
    ade_real seed[4];   /* left-arm joints (mirrored for the right arm) */
} ik_ctx;

/* a branch's best pan angle; its q is recomputed from t1 (ik_branch) when needed */
typedef struct {
    ade_real score; /* cost (squared distance to the seed) or violation; ADE_IK_BIG: none yet */
    ade_real t1;
} ik_best;
#define IK_FOUND(b) ((b).score < ADE_IK_BIG)

static ade_real limit_excess(ade_real x, ade_real lo, ade_real hi)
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
static ade_real wrap_joint(ade_real x, ade_real lo, ade_real hi)
{
    const ade_real y = x < lo ? x + ADE_TWO_PI : x - ADE_TWO_PI;
    return limit_excess(y, lo, hi) < limit_excess(x, lo, hi) ? y : x;
}

/* Clamp *a to [-1, 1]; return the excess. */
static ade_real clamp_unit(ade_real *a)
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

/* Closed-form branch (bit 0: theta4 sign, bit 1: theta3 sign) at pan t1 (cos c1, sin s1). Writes q
 * (wrapped towards the seed, not clamped); returns the violation: 0 for an exact solution within the
 * limits, else the sum of acos-domain excesses and limit excesses (rad). cos/sin of theta4 and theta3
 * follow algebraically from the acos arguments (cos(beta -/+ alpha) with cos alpha = a). */
static ade_real ik_branch(const ik_ctx *c, ade_real t1, ade_real c1, ade_real s1, int branch, ade_real q[4])
{
    ade_real k[4];
    ik_const_left(k); /* model constants only: folded by the compiler */
    {
    const ade_real r4 = ADE_SQRT(k[1] * k[1] + k[2] * k[2]); /* |(k1, k2)| */
    const ade_real cb4 = k[1] / r4; /* cos and sin of beta4 = atan2(k2, k1) */
    const ade_real sb4 = k[2] / r4;
    const ade_real ux = c1 * c->target[0] + s1 * c->target[1];
    const ade_real uy = c1 * c->target[1] - s1 * c->target[0] - k[3];
    const ade_real uz = c->target[2];
    ade_real plane[3], p2[2];
    ade_real a4, sa, a3, r3, c3, s3, c4, s4, v;
    int i;
    a4 = (ux * ux + uy * uy + uz * uz - k[0]) / r4;
    v = clamp_unit(&a4);
    sa = ADE_SQRT(ADE_R(1.0) - a4 * a4);
    if (branch & 1) {
        sa = -sa;
    }
    c4 = cb4 * a4 - sb4 * sa;
    s4 = sb4 * a4 + cb4 * sa;
    ik_plane_left(c4, s4, plane);
    r3 = ADE_SQRT(plane[0] * plane[0] + plane[1] * plane[1]);
    if (r3 > ADE_IK_R3_MIN) {
        const ade_real cg = plane[0] / r3;
        const ade_real sg = plane[1] / r3;
        a3 = (uy - plane[2]) / r3;
        v += clamp_unit(&a3);
        sa = ADE_SQRT(ADE_R(1.0) - a3 * a3);
        if (branch & 2) {
            sa = -sa;
        }
        c3 = cg * a3 - sg * sa;
        s3 = sg * a3 + cg * sa;
    } else {
        v += ADE_FABS(uy - plane[2]);
        c3 = ADE_COS(c->seed[2]);
        s3 = ADE_SIN(c->seed[2]);
    }
    ik_p2xy_left(c3, s3, c4, s4, p2);
    /* theta2 = angle from (p_2x, p_2y) to (u_x, -u_z) */
    q[0] = t1; /* within [lo, hi] by construction */
    q[1] = wrap_joint(ADE_ATAN2(p2[0] * (-uz) - p2[1] * ux, p2[0] * ux - p2[1] * uz), ik_lo[1], ik_hi[1]);
    q[2] = wrap_joint(ADE_ATAN2(s3, c3), ik_lo[2], ik_hi[2]);
    q[3] = wrap_joint(ADE_ATAN2(s4, c4), ik_lo[3], ik_hi[3]);
    for (i = 1; i < 4; ++i) {
        v += limit_excess(q[i], ik_lo[i], ik_hi[i]);
    }
    return v;
    }
}

static ade_real seed_cost(const ik_ctx *c, const ade_real q[4])
{
    ade_real s = ADE_R(0.0);
    int i;
    for (i = 0; i < 4; ++i) {
        const ade_real d = q[i] - c->seed[i];
        s += d * d;
    }
    return s;
}

/* Evaluate branch at t1; update the branch's best feasible solution (fb) and least violating one (vb).
 * Returns the objective: the seed cost if feasible, else ADE_IK_BIG (1 + violation), which ranks every
 * infeasible point after every solution and keeps the violation resolvable (BIG + v would round to BIG). */
static ade_real ik_eval(const ik_ctx *c, ade_real t1, ade_real c1, ade_real s1, int branch, ik_best *fb, ik_best *vb)
{
    ade_real q[4];
    const ade_real v = ik_branch(c, t1, c1, s1, branch, q);
    if (v == ADE_R(0.0)) {
        ade_real cost = seed_cost(c, q);
        cost = cost < ADE_IK_COST_MAX ? cost : ADE_IK_COST_MAX; /* absurd seeds: ties, still a solution */
        if (cost < fb->score) {
            fb->score = cost;
            fb->t1 = t1;
        }
        return cost;
    }
    if (v < vb->score) {
        vb->score = v;
        vb->t1 = t1;
    }
    return ADE_IK_BIG * (ADE_R(1.0) + v);
}

/* Objective of ``branch`` at t1 (every branch for branch < 0, which returns 0); with ADE_IK_SIBLINGS,
 * the other branches are evaluated at the same pan angle too (their solutions can live in narrow pan
 * intervals next to this branch's optimum). */
static ade_real ik_eval_at(const ik_ctx *c, ade_real t1, int branch, ik_best fb[4], ik_best vb[4])
{
    const ade_real c1 = ADE_COS(t1);
    const ade_real s1 = ADE_SIN(t1);
    ade_real f = ADE_R(0.0);
    int b;
    for (b = 0; b < 4; ++b) {
        if (b == branch || branch < 0 || ADE_IK_SIBLINGS) {
            const ade_real v = ik_eval(c, t1, c1, s1, b, &fb[b], &vb[b]);
            f = (b == branch) ? v : f;
        }
    }
    return f;
}

/* Golden-section search of the branch objective over [a, b] (bounded iterations). */
static void ik_golden(const ik_ctx *c, ade_real a, ade_real b, int branch, ik_best fb[4], ik_best vb[4])
{
    const ade_real r = ADE_R(0.6180339887498949);
    ade_real x1 = b - r * (b - a);
    ade_real x2 = a + r * (b - a);
    ade_real f1 = ik_eval_at(c, x1, branch, fb, vb);
    ade_real f2 = ik_eval_at(c, x2, branch, fb, vb);
    int it;
    for (it = 0; it < ADE_IK_GOLDEN; ++it) {
        if (f1 < f2) {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - r * (b - a);
            f1 = ik_eval_at(c, x1, branch, fb, vb);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + r * (b - a);
            f2 = ik_eval_at(c, x2, branch, fb, vb);
        }
    }
}

static ade_real pos_error(const ik_ctx *c, const ade_real q[4], ade_real e[3])
{
    ade_real p[3];
    pos_left(q, p);
    e[0] = c->target[0] - p[0];
    e[1] = c->target[1] - p[1];
    e[2] = c->target[2] - p[2];
    return ADE_SQRT(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
}

/* One damped least-squares step dq = Jf^T (Jf Jf^T + lambda I)^-1 e on the free joints (a joint at a
 * limit whose gradient J^T e pushes it outwards is frozen); the 3x3 system is solved by Cholesky.
 * Returns 0 if it is not positive definite (or not finite). */
static ADE_NOINLINE int dls_step(const ade_real q[4], const ade_real e[3], ade_real lambda, ade_real dq[4])
{
    ade_real J[12], L[6], y0, y1, y2;
    int i, j, r;
    jac_v_left(q, J);
    for (j = 0; j < 4; ++j) {
        const ade_real g = J[j] * e[0] + J[4 + j] * e[1] + J[8 + j] * e[2];
        if ((q[j] <= ik_lo[j] && g < ADE_R(0.0)) || (q[j] >= ik_hi[j] && g > ADE_R(0.0))) {
            for (r = 0; r < 3; ++r) {
                J[4 * r + j] = ADE_R(0.0);
            }
        }
    }
    /* A = Jf Jf^T + lambda I, lower triangle packed row by row: a00 a10 a11 a20 a21 a22 */
    for (i = 0; i < 3; ++i) {
        for (r = 0; r <= i; ++r) {
            ade_real s = (i == r) ? lambda : ADE_R(0.0);
            for (j = 0; j < 4; ++j) {
                s += J[4 * i + j] * J[4 * r + j];
            }
            L[i * (i + 1) / 2 + r] = s;
        }
    }
    /* Cholesky A = L L^T in place (NaN fails the pivot tests), then L z = e and L^T y = z */
    if (!(L[0] > ADE_R(0.0))) {
        return 0;
    }
    L[0] = ADE_SQRT(L[0]);
    L[1] /= L[0];
    L[3] /= L[0];
    L[2] -= L[1] * L[1];
    if (!(L[2] > ADE_R(0.0))) {
        return 0;
    }
    L[2] = ADE_SQRT(L[2]);
    L[4] = (L[4] - L[3] * L[1]) / L[2];
    L[5] -= L[3] * L[3] + L[4] * L[4];
    if (!(L[5] > ADE_R(0.0))) {
        return 0;
    }
    L[5] = ADE_SQRT(L[5]);
    y0 = e[0] / L[0];
    y1 = (e[1] - L[1] * y0) / L[2];
    y2 = (e[2] - L[3] * y0 - L[4] * y1) / L[5];
    y2 /= L[5];
    y1 = (y1 - L[4] * y2) / L[2];
    y0 = (y0 - L[1] * y1 - L[3] * y2) / L[0];
    for (j = 0; j < 4; ++j) {
        dq[j] = J[j] * y0 + J[4 + j] * y1 + J[8 + j] * y2;
    }
    return all_finite(dq, 4);
}

/* Damped least squares within the box limits, from q (in place, clamped first). Accepts only steps
 * that reduce the error, so the result is never worse than the start. Returns the final error (m). */
static ade_real ik_refine(const ik_ctx *c, ade_real q[4], int iterations, ade_real lambda)
{
    ade_real e[3], trial[4], err, err_t;
    int it, j;
    for (j = 0; j < 4; ++j) {
        q[j] = q[j] < ik_lo[j] ? ik_lo[j] : (q[j] > ik_hi[j] ? ik_hi[j] : q[j]);
    }
    err = pos_error(c, q, e);
    for (it = 0; it < iterations && err > ADE_R(0.01) * ADE_IK_TOL_M; ++it) {
        if (!dls_step(q, e, lambda, trial)) { /* trial = dq */
            break;
        }
        for (j = 0; j < 4; ++j) {
            const ade_real x = q[j] + trial[j];
            trial[j] = x < ik_lo[j] ? ik_lo[j] : (x > ik_hi[j] ? ik_hi[j] : x);
        }
        err_t = pos_error(c, trial, e);
        if (err_t < err) {
            copy_n(q, trial, 4);
            err = err_t;
            lambda = lambda * ADE_R(0.1) > ADE_IK_LAMBDA_MIN ? lambda * ADE_R(0.1) : ADE_IK_LAMBDA_MIN;
        } else {
            (void)pos_error(c, q, e); /* back to q's error vector (no copy kept: stack budget) */
            lambda *= ADE_R(10.0);
        }
    }
    return err;
}

/* Branch (f1, v1) more promising than (f2, v2): a solution beats none; then lower cost / violation. */
static int ik_better(const ik_best *f1, const ik_best *v1, const ik_best *f2, const ik_best *v2)
{
    if (IK_FOUND(*f1) != IK_FOUND(*f2)) {
        return IK_FOUND(*f1);
    }
    return IK_FOUND(*f1) ? f1->score < f2->score : v1->score < v2->score;
}

/* Sample the pan range (uniform grid plus the seed's pan), then refine the
 * best branches around their best sample: the best solution if any, else the least violating point. */
static void ik_search(const ik_ctx *c, int samples, ik_best fb[4], ik_best vb[4])
{
    const ade_real lo = ik_lo[0];
    const ade_real hi = ik_hi[0];
    const ade_real h = (hi - lo) / (ade_real)(samples - 1);
    ade_real t1, a, b;
    int k, branch, done[4] = {0, 0, 0, 0};
    for (k = 0; k < samples; ++k) {
        (void)ik_eval_at(c, (k == samples - 1) ? hi : lo + (ade_real)k * h, -1, fb, vb);
    }
    (void)ik_eval_at(c, c->seed[0] < lo ? lo : (c->seed[0] > hi ? hi : c->seed[0]), -1, fb, vb);
    /* refine the ADE_IK_REFINE most promising branches: feasible ones by cost, then by violation */
    for (k = 0; k < ADE_IK_REFINE; ++k) {
        int pick = -1;
        for (branch = 0; branch < 4; ++branch) {
            if (done[branch] || (!IK_FOUND(fb[branch]) && !IK_FOUND(vb[branch]))) {
                continue;
            }
            if (pick < 0 || ik_better(&fb[branch], &vb[branch], &fb[pick], &vb[pick])) {
                pick = branch;
            }
        }
        if (pick < 0) {
            break;
        }
        done[pick] = 1;
        t1 = IK_FOUND(fb[pick]) ? fb[pick].t1 : vb[pick].t1;
        a = t1 - h < lo ? lo : t1 - h;
        b = t1 + h > hi ? hi : t1 + h;
        ik_golden(c, a, b, pick, fb, vb);
    }
}

/* |p_T(q) - target| for any finite target, without overflow (scaled norm, capped at ADE_REAL_MAX). */
static ADE_NOINLINE ade_real true_distance(const ade_real q[4], const ade_real target[3])
{
    ade_real p[3], e[3], m = ADE_R(0.0), s = ADE_R(0.0), d;
    int i;
    pos_left(q, p);
    for (i = 0; i < 3; ++i) {
        e[i] = target[i] - p[i];
        m = ADE_FABS(e[i]) > m ? ADE_FABS(e[i]) : m;
    }
    if (!(m > ADE_R(0.0)) || !ADE_ISFINITE(m)) {
        return ADE_ISFINITE(m) ? ADE_R(0.0) : ADE_REAL_MAX;
    }
    for (i = 0; i < 3; ++i) {
        s += (e[i] / m) * (e[i] / m);
    }
    d = m * ADE_SQRT(s);
    return d <= ADE_REAL_MAX ? d : ADE_REAL_MAX;
}

/* The outcome of the pan search: the branches worth refining, best first, at their pan angles. */
typedef struct {
    ade_real t1[4];
    unsigned char branch[4];
    unsigned char n;        /* number of candidates */
    unsigned char feasible; /* 1: candidate 0 is an exact in-limit solution (the one closest to the seed) */
} ik_plan;

/* Pan search (ik_search, then the dense one if it found no solution) condensed into a plan: the best
 * solution if any, else every branch's least violating point, least violating first. Kept out of line
 * so that its frame and the refinement's are never on the stack together. */
static ADE_NOINLINE void ik_plan_search(const ik_ctx *c, ik_plan *plan)
{
    ik_best fb[4], vb[4];
    int i, k;
    for (i = 0; i < 4; ++i) {
        fb[i].score = vb[i].score = ADE_IK_BIG;
        fb[i].t1 = vb[i].t1 = ADE_R(0.0);
    }
    /* one call site, so the search is inlined here (one frame less on the deepest path) */
    for (k = 0; k < 2; ++k) {
        ik_search(c, k == 0 ? ADE_IK_SAMPLES : ADE_IK_DENSE, fb, vb); /* dense: narrow feasible pan intervals */
        if (IK_FOUND(fb[0]) || IK_FOUND(fb[1]) || IK_FOUND(fb[2]) || IK_FOUND(fb[3])) {
            break;
        }
    }
    plan->n = 0;
    plan->feasible = 0;
    for (i = 0; i < 4; ++i) {
        if (IK_FOUND(fb[i]) && (!plan->feasible || fb[i].score < fb[plan->branch[0]].score)) {
            plan->feasible = 1;
            plan->n = 1;
            plan->branch[0] = (unsigned char)i;
            plan->t1[0] = fb[i].t1;
        }
    }
    while (!plan->feasible && plan->n < 4) {
        int pick = -1;
        for (k = 0; k < 4; ++k) {
            if (IK_FOUND(vb[k]) && (pick < 0 || vb[k].score < vb[pick].score)) {
                pick = k;
            }
        }
        if (pick < 0) {
            break;
        }
        vb[pick].score = ADE_IK_BIG;
        plan->branch[plan->n] = (unsigned char)pick;
        plan->t1[plan->n] = vb[pick].t1;
        ++plan->n;
    }
}

/* q of the plan's candidate i (the closed-form branch at its pan angle) */
static ADE_NOINLINE void ik_recall(const ik_ctx *c, const ik_plan *plan, int i, ade_real q[4])
{
    const ade_real t1 = plan->t1[i];
    (void)ik_branch(c, t1, ADE_COS(t1), ADE_SIN(t1), plan->branch[i], q);
}

/* The plan turned into q (left-arm joints) and its distance to the target (m): a few Newton steps on
 * the solution, or, with none, projected LM from each candidate (best first) keeping the closest (the
 * winner is recomputed rather than copied aside: the refinement is deterministic, and a copy would
 * sit on the deepest stack path). */
static ade_real ik_finish(const ik_ctx *c, const ik_plan *plan, ade_real q[4])
{
    ade_real err, e;
    int i, best = -1;
    if (plan->feasible) {
        ik_recall(c, plan, 0, q);
        return ik_refine(c, q, ADE_IK_NEWTON, ADE_IK_LAMBDA_MIN);
    }
    copy_n(q, c->seed, 4);
    err = ik_refine(c, q, 0, ADE_IK_LAMBDA0); /* the clamped seed: a finite fallback */
    for (i = 0; i < plan->n && err > ADE_IK_TOL_M; ++i) {
        ik_recall(c, plan, i, q);
        e = ik_refine(c, q, ADE_IK_LM, ADE_IK_LAMBDA0);
        if (e < err) {
            err = e;
            best = i;
        }
    }
    if (plan->n == 0) { /* unreachable in practice: every sample yields a violation or a solution */
        copy_n(q, c->seed, 4);
        return ik_refine(c, q, ADE_IK_LM, ADE_IK_LAMBDA0);
    }
    if (best < 0) {
        copy_n(q, c->seed, 4);
        return ik_refine(c, q, 0, ADE_IK_LAMBDA0);
    }
    if (best != i - 1) {
        ik_recall(c, plan, best, q);
        err = ik_refine(c, q, ADE_IK_LM, ADE_IK_LAMBDA0);
    }
    return err;
}

ade_status ade_ik(ade_arm arm, const ade_real target[3], const ade_real q_seed[4],
                  ade_real q_out[4], ade_real *pos_err_m)
{
    ik_ctx c;
    ik_plan plan;
    ade_real q[4], err, far = ADE_R(0.0);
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
    for (i = 0; i < 3; ++i) {
        const ade_real m = ADE_FABS(target[i]);
        far = m > far ? m : far;
    }
    /* a target farther than ADE_IK_FAR is solved for its direction at that distance (keeps the
     * arithmetic finite; the closest configuration is the same to within the arm's size / distance) */
    for (i = 0; i < 3; ++i) {
        c.target[i] = far > ADE_IK_FAR ? target[i] * (ADE_IK_FAR / far) : target[i];
    }
    if (arm == ADE_RIGHT) {
        c.target[ADE_MIRROR_AXIS] = -c.target[ADE_MIRROR_AXIS];
    }
    ik_plan_search(&c, &plan);
    err = ik_finish(&c, &plan, q);
    if (far > ADE_IK_FAR) {
        ade_real a[3];
        copy_n(a, target, 3);
        if (arm == ADE_RIGHT) {
            a[ADE_MIRROR_AXIS] = -a[ADE_MIRROR_AXIS];
        }
        err = true_distance(q, a);
    }
    if (arm == ADE_RIGHT) {
        mirror_q(q);
    }
    copy_n(q_out, q, 4);
    *pos_err_m = err;
    return (far <= ADE_IK_FAR && err <= ADE_IK_TOL_M) ? ADE_OK : ADE_E_UNREACHABLE;
}
