/*
 * ade_arm.c -- kinematics, gravity, pointing and IK of the two 4-DOF ADE arms (IntRoLab Johnny-0).
 *
 * GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/ade_arm.c.j2).
 * Generator: derive 0.1.0 / codegen c-1
 * Model data (derive/data/model.toml) sha256: ffb94c59b046a0016622553d69adf421c99191975847c8ef89e58809682821e4
 *
 * Expression bodies: the SymPy expressions of derive.kinematics, derive.gravity and derive.pointing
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
#else
#define ADE_R(x) x
#define ADE_SIN sin
#define ADE_COS cos
#define ADE_ATAN2 atan2
#define ADE_ACOS acos
#define ADE_SQRT sqrt
#define ADE_FABS fabs
#endif
#define ADE_ISFINITE(x) isfinite(x)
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
#define ADE_IK_BIG ADE_R(1e30)      /* objective offset of infeasible points */
#define ADE_IK_R3_MIN ADE_R(1e-12)  /* m: below, the theta3 equation is degenerate */
#define ADE_IK_LAMBDA0 ADE_R(1e-3)  /* m^2: initial LM damping of the fallback */
#ifdef ADE_SINGLE_PRECISION
#define ADE_IK_LAMBDA_MIN ADE_R(1e-10)
#else
#define ADE_IK_LAMBDA_MIN ADE_R(1e-18)
#endif

/* ==== Model constants, left arm (SI units; source: derive/data/model.toml) ==== */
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

/* ==== Model constants, right arm (SI units; source: derive/data/model.toml) ==== */
#define ADE_RIGHT_D2 (ADE_R(0.09471141)) /* m, 'Distance entre le repere 1 et le repere 2' (p. 32-34) */
#define ADE_RIGHT_D3 (ADE_R(0.31623)) /* m, 'Distance entre le repere 2 et le repere 3' (p. 32-34) */
#define ADE_RIGHT_A3 (ADE_R(0.0127)) /* m, 'Distance entre le repere 3 et le repere 4' (p. 32-34) */
#define ADE_RIGHT_D4 (ADE_R(0.031115)) /* m, 'Distance entre le repere 3 et le repere 4' (p. 32-34) */
#define ADE_RIGHT_TOOL_X (ADE_R(0.0)) /* m, frame-4 origin of frame 'tool', 'Distance entre le repere 4 et le repere Outil' (p. 34) -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_TOOL_Y (ADE_R(0.2686564)) /* m, frame-4 origin of frame 'tool', 'Distance entre le repere 4 et le repere Outil' (p. 34) -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_TOOL_Z (ADE_R(-0.007977)) /* m, frame-4 origin of frame 'tool', 'Distance entre le repere 4 et le repere Outil' (p. 34) -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_FINGER_UPPER_X (ADE_R(0.0254)) /* m, frame-4 origin of frame 'finger_upper', 'Distance entre le repere 4 et le repere de la pince du haut' (p. 33) -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_FINGER_UPPER_Y (ADE_R(0.21844)) /* m, frame-4 origin of frame 'finger_upper', 'Distance entre le repere 4 et le repere de la pince du haut' (p. 33) -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_FINGER_UPPER_Z (ADE_R(-0.01039)) /* m, frame-4 origin of frame 'finger_upper', 'Distance entre le repere 4 et le repere de la pince du haut' (p. 33) -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_FINGER_LOWER_X (ADE_R(-0.0254)) /* m, frame-4 origin of frame 'finger_lower', 'Distance entre le repere 4 et le repere de la pince du bas' (p. 34) -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_FINGER_LOWER_Y (ADE_R(0.21844)) /* m, frame-4 origin of frame 'finger_lower', 'Distance entre le repere 4 et le repere de la pince du bas' (p. 34) -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_FINGER_LOWER_Z (ADE_R(-0.01039)) /* m, frame-4 origin of frame 'finger_lower', 'Distance entre le repere 4 et le repere de la pince du bas' (p. 34) -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_M_PAN (ADE_R(1.50209103)) /* kg, 'Proprietes de masse', pan link, p. 23 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_PAN_X (ADE_R(-4.58e-06)) /* m, COM of the pan link in its frame, 'Proprietes de masse' p. 23 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_PAN_Y (ADE_R(-0.03120604)) /* m, COM of the pan link in its frame, 'Proprietes de masse' p. 23 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_PAN_Z (ADE_R(-0.02992782)) /* m, COM of the pan link in its frame, 'Proprietes de masse' p. 23 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_M_TILT (ADE_R(1.77083411)) /* kg, 'Proprietes de masse', tilt link, p. 24 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_TILT_X (ADE_R(-0.00690346)) /* m, COM of the tilt link in its frame, 'Proprietes de masse' p. 24 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_TILT_Y (ADE_R(0.03925534)) /* m, COM of the tilt link in its frame, 'Proprietes de masse' p. 24 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_TILT_Z (ADE_R(0.00828557)) /* m, COM of the tilt link in its frame, 'Proprietes de masse' p. 24 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_M_ROLL (ADE_R(3.18827858)) /* kg, 'Proprietes de masse', roll link, p. 25 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_ROLL_X (ADE_R(0.01378839)) /* m, COM of the roll link in its frame, 'Proprietes de masse' p. 25 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_ROLL_Y (ADE_R(0.00550664)) /* m, COM of the roll link in its frame, 'Proprietes de masse' p. 25 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_ROLL_Z (ADE_R(0.1017805)) /* m, COM of the roll link in its frame, 'Proprietes de masse' p. 25 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_M_FOREARM (ADE_R(1.75776037)) /* kg, 'Proprietes de masse', forearm link, 'Avant bras (avec la pince)' p. 27 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_FOREARM_X (ADE_R(0.00100141)) /* m, COM of the forearm link in its frame, 'Proprietes de masse' 'Avant bras (avec la pince)' p. 27 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_FOREARM_Y (ADE_R(0.16211087)) /* m, COM of the forearm link in its frame, 'Proprietes de masse' 'Avant bras (avec la pince)' p. 27 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_C_FOREARM_Z (ADE_R(-0.00670877)) /* m, COM of the forearm link in its frame, 'Proprietes de masse' 'Avant bras (avec la pince)' p. 27 -- right arm: sagittal mirror of the left value (derive/mirror.py) */
#define ADE_RIGHT_G (ADE_R(9.81)) /* m/s^2, 'Compensation de gravite' (p. 17) */
#define ADE_RIGHT_Q1_MIN (ADE_R(-1.5707963267948966)) /* rad, joint 1 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q1_MAX (ADE_R(1.5707963267948966)) /* rad, joint 1 max limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q2_MIN (ADE_R(-1.5707963267948966)) /* rad, joint 2 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q2_MAX (ADE_R(3.141592653589793)) /* rad, joint 2 max limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q3_MIN (ADE_R(-1.5707963267948966)) /* rad, joint 3 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q3_MAX (ADE_R(1.5707963267948966)) /* rad, joint 3 max limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q4_MIN (ADE_R(-0.7504915783575616)) /* rad, joint 4 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q4_MAX (ADE_R(1.3962634015954636)) /* rad, joint 4 max limit, 'Limitations des axes' (p. 5) */

/* ==== Generated bodies, left arm ==== */

/* 0_4T(q), row-major (derive.kinematics.fk) */
static void fk_left(const ade_real q[4], ade_real T[16])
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
    T[12] = ADE_R(0.0);
    T[13] = ADE_R(0.0);
    T[14] = ADE_R(0.0);
    T[15] = ADE_R(1.0);
}

/* 0_TT(q) = 0_4T 4_TT, row-major (derive.kinematics.where) */
static void where_left(const ade_real q[4], ade_real T[16])
{
    const ade_real theta1 = q[0];
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real t0 = ADE_COS(theta4);
    const ade_real t1 = ADE_COS(theta1);
    const ade_real t2 = ADE_SIN(theta2);
    const ade_real t3 = t1*t2;
    const ade_real t4 = t0*t3;
    const ade_real t5 = ADE_SIN(theta1);
    const ade_real t6 = ADE_SIN(theta3);
    const ade_real t7 = ADE_SIN(theta4);
    const ade_real t8 = ADE_COS(theta3);
    const ade_real t9 = t1*t8;
    const ade_real t10 = ADE_COS(theta2);
    const ade_real t11 = t10*t7;
    const ade_real t12 = t11*t9;
    const ade_real t13 = t5*t8;
    const ade_real t14 = t1*t6;
    const ade_real t15 = t10*t14;
    const ade_real t16 = t5*t6;
    const ade_real t17 = t0*t16;
    const ade_real t18 = t3*t7;
    const ade_real t19 = ADE_LEFT_A3*t10;
    const ade_real t20 = t2*t5;
    const ade_real t21 = t0*t20;
    const ade_real t22 = t14*t7;
    const ade_real t23 = t11*t13;
    const ade_real t24 = t10*t16;
    const ade_real t25 = t20*t7;
    const ade_real t26 = t0*t10;
    const ade_real t27 = t2*t8;
    const ade_real t28 = t2*t6;
    const ade_real t29 = t0*t27;
    T[0] = -t12 - t4 + t5*t6*t7;
    T[1] = -t13 - t15;
    T[2] = t0*t1*t10*t8 - t17 - t18;
    T[3] = ADE_LEFT_A3*t5*t6 - ADE_LEFT_D2*t5 - ADE_LEFT_D3*t3 + ADE_LEFT_D4*t1*t10*t6 + ADE_LEFT_D4*t5*t8 + ADE_LEFT_TOOL_X*t0*t1*t10*t8 - ADE_LEFT_TOOL_X*t17 - ADE_LEFT_TOOL_X*t18 - ADE_LEFT_TOOL_Y*t12 - ADE_LEFT_TOOL_Y*t4 + ADE_LEFT_TOOL_Y*t5*t6*t7 - ADE_LEFT_TOOL_Z*t13 - ADE_LEFT_TOOL_Z*t15 - t19*t9;
    T[4] = -t21 - t22 - t23;
    T[5] = t1*t8 - t24;
    T[6] = t0*t14 + t13*t26 - t25;
    T[7] = -ADE_LEFT_A3*t14 + ADE_LEFT_D2*t1 - ADE_LEFT_D3*t20 + ADE_LEFT_D4*t10*t5*t6 - ADE_LEFT_D4*t9 + ADE_LEFT_TOOL_X*t0*t1*t6 + ADE_LEFT_TOOL_X*t0*t10*t5*t8 - ADE_LEFT_TOOL_X*t25 - ADE_LEFT_TOOL_Y*t21 - ADE_LEFT_TOOL_Y*t22 - ADE_LEFT_TOOL_Y*t23 + ADE_LEFT_TOOL_Z*t1*t8 - ADE_LEFT_TOOL_Z*t24 - t13*t19;
    T[8] = -t26 + t27*t7;
    T[9] = t28;
    T[10] = -t11 - t29;
    T[11] = ADE_LEFT_A3*t2*t8 - ADE_LEFT_D3*t10 - ADE_LEFT_D4*t28 - ADE_LEFT_TOOL_X*t11 - ADE_LEFT_TOOL_X*t29 + ADE_LEFT_TOOL_Y*t2*t7*t8 - ADE_LEFT_TOOL_Y*t26 + ADE_LEFT_TOOL_Z*t2*t6;
    T[12] = ADE_R(0.0);
    T[13] = ADE_R(0.0);
    T[14] = ADE_R(0.0);
    T[15] = ADE_R(1.0);
}

/* base-form Jacobian, rows vx vy vz wx wy wz (derive.kinematics.jacobian_base) */
static void jacobian_left(const ade_real q[4], ade_real J[24])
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
    const ade_real t14 = t4*t5;
    const ade_real t15 = ADE_SIN(theta4);
    const ade_real t16 = ADE_LEFT_TOOL_X*t15;
    const ade_real t17 = ADE_COS(theta4);
    const ade_real t18 = ADE_LEFT_TOOL_Y*t17;
    const ade_real t19 = t0*t1;
    const ade_real t20 = ADE_LEFT_TOOL_Y*t15;
    const ade_real t21 = t1*t4;
    const ade_real t22 = ADE_LEFT_TOOL_Z*t21;
    const ade_real t23 = ADE_LEFT_D4*t21;
    const ade_real t24 = ADE_LEFT_TOOL_X*t17;
    const ade_real t25 = t11*t20;
    const ade_real t26 = t11*t24;
    const ade_real t27 = ADE_LEFT_D3*t11;
    const ade_real t28 = t0*t5;
    const ade_real t29 = t0*t11;
    const ade_real t30 = t24*t28;
    const ade_real t31 = t12*t24;
    const ade_real t32 = t11*t8;
    const ade_real t33 = ADE_LEFT_TOOL_Z*t12;
    const ade_real t34 = ADE_LEFT_A3*t8;
    const ade_real t35 = ADE_LEFT_TOOL_Z*t19;
    const ade_real t36 = t11*t4;
    const ade_real t37 = t11*t12;
    const ade_real t38 = t16*t5;
    const ade_real t39 = t18*t5;
    const ade_real t40 = t1*t11;
    const ade_real t41 = t1*t5;
    J[0] = -ADE_LEFT_D2*t0 - t10 + t11*t13 + t11*t22 - t11*t23 + t12*t25 - t12*t26 + t14*t16 + t14*t18 + t19*t20 - t19*t24 + t3 + t4*t6 + t9;
    J[1] = ADE_LEFT_A3*t0*t5*t7 - ADE_LEFT_D4*t1*t28 + ADE_LEFT_TOOL_Y*t0*t15*t5*t7 + ADE_LEFT_TOOL_Z*t0*t1*t5 - t0*t27 - t16*t29 - t18*t29 - t30*t7;
    J[2] = -t10*t11 + t11*t3 + t11*t9 + t12*t20 + t13 + t19*t25 - t19*t26 + t22 - t23 - t31;
    J[3] = t16*t21 - t16*t32 + t18*t21 - t18*t32 + t20*t28 - t30;
    J[4] = ADE_LEFT_A3*t1*t4 - ADE_LEFT_D2*t4 + ADE_LEFT_D4*t0*t1*t11 + ADE_LEFT_D4*t4*t7 + ADE_LEFT_TOOL_X*t0*t11*t17*t7 + ADE_LEFT_TOOL_Y*t1*t15*t4 - t0*t6 - t11*t34 - t11*t35 - t16*t28 - t18*t28 - t21*t24 - t25*t8 - t33;
    J[5] = ADE_LEFT_A3*t4*t5*t7 - ADE_LEFT_D4*t1*t14 + ADE_LEFT_TOOL_Y*t15*t4*t5*t7 + ADE_LEFT_TOOL_Z*t1*t4*t5 - t16*t36 - t18*t36 - t27*t4 - t31*t5;
    J[6] = ADE_LEFT_D4*t11*t12 + ADE_LEFT_D4*t19 + t11*t2*t4 - t11*t33 - t20*t8 + t21*t25 - t21*t26 + t24*t8 - t34 - t35;
    J[7] = ADE_LEFT_TOOL_Y*t15*t4*t5 - t14*t24 - t16*t19 - t16*t37 - t18*t19 - t18*t37;
    J[8] = ADE_R(0.0);
    J[9] = ADE_LEFT_A3*t11*t7 - ADE_LEFT_D4*t40 + ADE_LEFT_TOOL_Z*t40 + t25*t7 - t26*t7 + t38 + t39 + t6;
    J[10] = -ADE_LEFT_A3*t41 - ADE_LEFT_D4*t5*t7 + ADE_LEFT_TOOL_X*t1*t17*t5 + ADE_LEFT_TOOL_Z*t5*t7 - t20*t41;
    J[11] = t25 - t26 + t38*t7 + t39*t7;
    J[12] = ADE_R(0.0);
    J[13] = -t4;
    J[14] = t28;
    J[15] = -t11*t19 - t12;
    J[16] = ADE_R(0.0);
    J[17] = t0;
    J[18] = t14;
    J[19] = t0*t7 - t11*t21;
    J[20] = ADE_R(1.0);
    J[21] = ADE_R(0.0);
    J[22] = t11;
    J[23] = t41;
}

/* document (tool-form) Jacobian, rows wx wy wz vx vy vz in frame T (derive.kinematics.jacobian_tool) */
static void jacobian_tool_left(const ade_real q[4], ade_real J[24])
{
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real t0 = ADE_COS(theta2);
    const ade_real t1 = ADE_COS(theta4);
    const ade_real t2 = t0*t1;
    const ade_real t3 = ADE_SIN(theta4);
    const ade_real t4 = ADE_SIN(theta2);
    const ade_real t5 = ADE_COS(theta3);
    const ade_real t6 = t4*t5;
    const ade_real t7 = ADE_SIN(theta3);
    const ade_real t8 = t3*t7;
    const ade_real t9 = t4*t7;
    const ade_real t10 = t0*t3;
    const ade_real t11 = t1*t7;
    const ade_real t12 = ADE_LEFT_D2*t5;
    const ade_real t13 = t4*t8;
    const ade_real t14 = ADE_LEFT_TOOL_Z*t1;
    const ade_real t15 = t1*t9;
    const ade_real t16 = ADE_LEFT_D4*t1;
    const ade_real t17 = ADE_LEFT_TOOL_X*t5;
    const ade_real t18 = t3*t5;
    const ade_real t19 = t1*t5;
    const ade_real t20 = ADE_LEFT_D4*t3;
    const ade_real t21 = ADE_LEFT_TOOL_Y*t5;
    J[0] = -t2 + t3*t6;
    J[1] = -t8;
    J[2] = -t1;
    J[3] = ADE_R(0.0);
    J[4] = t9;
    J[5] = t5;
    J[6] = ADE_R(0.0);
    J[7] = ADE_R(1.0);
    J[8] = -t1*t6 - t10;
    J[9] = t11;
    J[10] = -t3;
    J[11] = ADE_R(0.0);
    J[12] = -ADE_LEFT_A3*t15 + ADE_LEFT_D2*t1*t4 + ADE_LEFT_D3*t13 - ADE_LEFT_D4*t10 + ADE_LEFT_TOOL_X*t9 + ADE_LEFT_TOOL_Z*t10 + t10*t12 + t14*t6 - t16*t6;
    J[13] = -ADE_LEFT_A3*t19 + ADE_LEFT_D3*t18 + ADE_LEFT_D4*t11 - ADE_LEFT_TOOL_Z*t11 + t17;
    J[14] = ADE_LEFT_TOOL_Z*t3 - t20;
    J[15] = ADE_LEFT_TOOL_X;
    J[16] = -ADE_LEFT_A3*t0 + ADE_LEFT_D2*t0*t7 - ADE_LEFT_D3*t6 + ADE_LEFT_TOOL_X*t0*t1 - ADE_LEFT_TOOL_Y*t10 - t1*t21*t4 - t17*t3*t4;
    J[17] = ADE_LEFT_D3*t7 + ADE_LEFT_TOOL_X*t8 + ADE_LEFT_TOOL_Y*t11;
    J[18] = -ADE_LEFT_A3 + ADE_LEFT_TOOL_X*t1 - ADE_LEFT_TOOL_Y*t3;
    J[19] = ADE_R(0.0);
    J[20] = -ADE_LEFT_A3*t13 + ADE_LEFT_D2*t3*t4 - ADE_LEFT_D3*t15 + ADE_LEFT_D4*t0*t1 - ADE_LEFT_TOOL_Y*t9 - ADE_LEFT_TOOL_Z*t2 + ADE_LEFT_TOOL_Z*t3*t4*t5 - t12*t2 - t20*t6;
    J[21] = -ADE_LEFT_A3*t18 - ADE_LEFT_D3*t19 + ADE_LEFT_D4*t3*t7 - ADE_LEFT_TOOL_Z*t8 - t21;
    J[22] = -t14 + t16;
    J[23] = -ADE_LEFT_TOOL_Y;
}

/* holding torque tau = dV/dq (derive.gravity.gravity_torque) */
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

/* pointing, solution 1 (derive.pointing.pointing) */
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

/* pointing, solution 2 (derive.pointing.pointing) */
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
 * (derive.codegen.ik_structure) */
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

/* ==== Generated bodies, right arm ==== */

/* 0_4T(q), row-major (derive.kinematics.fk) */
static void fk_right(const ade_real q[4], ade_real T[16])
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
    const ade_real t15 = ADE_RIGHT_A3*t8;
    const ade_real t16 = t1*t6;
    const ade_real t17 = t0*t8;
    const ade_real t18 = t3*t8;
    const ade_real t19 = t6*t9;
    const ade_real t20 = t2*t6;
    T[0] = -t0*t3 + t0*t5*t8*t9 - t4*t7;
    T[1] = -t0*t7 + t1*t2*t4 - t10*t11;
    T[2] = -t12 - t14;
    T[3] = ADE_RIGHT_A3*t1*t2 + ADE_RIGHT_D2*t1 - ADE_RIGHT_D3*t7 - ADE_RIGHT_D4*t12 - ADE_RIGHT_D4*t14 - t10*t15;
    T[4] = t0*t13 + t12*t17 - t16*t4;
    T[5] = -t0*t16 - t11*t12 - t13*t4;
    T[6] = -t18 + t5*t9;
    T[7] = -ADE_RIGHT_A3*t13 - ADE_RIGHT_D2*t5 - ADE_RIGHT_D3*t16 - ADE_RIGHT_D4*t18 + ADE_RIGHT_D4*t5*t9 - t12*t15;
    T[8] = -t0*t19 - t11;
    T[9] = -t17 + t19*t4;
    T[10] = t20;
    T[11] = ADE_RIGHT_A3*t19 - ADE_RIGHT_D3*t8 + ADE_RIGHT_D4*t20;
    T[12] = ADE_R(0.0);
    T[13] = ADE_R(0.0);
    T[14] = ADE_R(0.0);
    T[15] = ADE_R(1.0);
}

/* 0_TT(q) = 0_4T 4_TT, row-major (derive.kinematics.where) */
static void where_right(const ade_real q[4], ade_real T[16])
{
    const ade_real theta1 = q[0];
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real t0 = ADE_COS(theta4);
    const ade_real t1 = ADE_COS(theta1);
    const ade_real t2 = ADE_SIN(theta2);
    const ade_real t3 = t1*t2;
    const ade_real t4 = t0*t3;
    const ade_real t5 = ADE_SIN(theta1);
    const ade_real t6 = ADE_SIN(theta3);
    const ade_real t7 = ADE_SIN(theta4);
    const ade_real t8 = ADE_COS(theta3);
    const ade_real t9 = t1*t8;
    const ade_real t10 = ADE_COS(theta2);
    const ade_real t11 = t10*t7;
    const ade_real t12 = t11*t9;
    const ade_real t13 = t5*t8;
    const ade_real t14 = t1*t6;
    const ade_real t15 = t10*t14;
    const ade_real t16 = t5*t6;
    const ade_real t17 = t0*t16;
    const ade_real t18 = t3*t7;
    const ade_real t19 = ADE_RIGHT_A3*t10;
    const ade_real t20 = t2*t5;
    const ade_real t21 = t0*t20;
    const ade_real t22 = t14*t7;
    const ade_real t23 = t11*t13;
    const ade_real t24 = t10*t16;
    const ade_real t25 = t20*t7;
    const ade_real t26 = t0*t10;
    const ade_real t27 = t2*t8;
    const ade_real t28 = t27*t7;
    const ade_real t29 = t2*t6;
    const ade_real t30 = t0*t27;
    T[0] = -t12 - t4 + t5*t6*t7;
    T[1] = -t13 - t15;
    T[2] = t0*t1*t10*t8 - t17 - t18;
    T[3] = ADE_RIGHT_A3*t5*t6 + ADE_RIGHT_D2*t5 - ADE_RIGHT_D3*t3 - ADE_RIGHT_D4*t13 - ADE_RIGHT_D4*t15 + ADE_RIGHT_TOOL_X*t0*t1*t10*t8 - ADE_RIGHT_TOOL_X*t17 - ADE_RIGHT_TOOL_X*t18 - ADE_RIGHT_TOOL_Y*t12 - ADE_RIGHT_TOOL_Y*t4 + ADE_RIGHT_TOOL_Y*t5*t6*t7 - ADE_RIGHT_TOOL_Z*t13 - ADE_RIGHT_TOOL_Z*t15 - t19*t9;
    T[4] = -t21 - t22 - t23;
    T[5] = t1*t8 - t24;
    T[6] = t0*t14 + t13*t26 - t25;
    T[7] = -ADE_RIGHT_A3*t14 - ADE_RIGHT_D2*t1 - ADE_RIGHT_D3*t20 + ADE_RIGHT_D4*t1*t8 - ADE_RIGHT_D4*t24 + ADE_RIGHT_TOOL_X*t0*t1*t6 + ADE_RIGHT_TOOL_X*t0*t10*t5*t8 - ADE_RIGHT_TOOL_X*t25 - ADE_RIGHT_TOOL_Y*t21 - ADE_RIGHT_TOOL_Y*t22 - ADE_RIGHT_TOOL_Y*t23 + ADE_RIGHT_TOOL_Z*t1*t8 - ADE_RIGHT_TOOL_Z*t24 - t13*t19;
    T[8] = -t26 + t28;
    T[9] = t29;
    T[10] = -t11 - t30;
    T[11] = ADE_RIGHT_A3*t27 - ADE_RIGHT_D3*t10 + ADE_RIGHT_D4*t29 - ADE_RIGHT_TOOL_X*t11 - ADE_RIGHT_TOOL_X*t30 - ADE_RIGHT_TOOL_Y*t26 + ADE_RIGHT_TOOL_Y*t28 + ADE_RIGHT_TOOL_Z*t29;
    T[12] = ADE_R(0.0);
    T[13] = ADE_R(0.0);
    T[14] = ADE_R(0.0);
    T[15] = ADE_R(1.0);
}

/* base-form Jacobian, rows vx vy vz wx wy wz (derive.kinematics.jacobian_base) */
static void jacobian_right(const ade_real q[4], ade_real J[24])
{
    const ade_real theta1 = q[0];
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real t0 = ADE_COS(theta1);
    const ade_real t1 = ADE_SIN(theta3);
    const ade_real t2 = ADE_RIGHT_A3*t0*t1;
    const ade_real t3 = ADE_SIN(theta1);
    const ade_real t4 = ADE_SIN(theta2);
    const ade_real t5 = ADE_RIGHT_D3*t4;
    const ade_real t6 = ADE_COS(theta3);
    const ade_real t7 = t0*t6;
    const ade_real t8 = ADE_RIGHT_D4*t7;
    const ade_real t9 = ADE_RIGHT_TOOL_Z*t7;
    const ade_real t10 = ADE_COS(theta2);
    const ade_real t11 = t3*t6;
    const ade_real t12 = ADE_RIGHT_A3*t11;
    const ade_real t13 = t1*t3;
    const ade_real t14 = ADE_RIGHT_D4*t13;
    const ade_real t15 = t3*t4;
    const ade_real t16 = ADE_SIN(theta4);
    const ade_real t17 = ADE_RIGHT_TOOL_X*t16;
    const ade_real t18 = ADE_COS(theta4);
    const ade_real t19 = ADE_RIGHT_TOOL_Y*t18;
    const ade_real t20 = t0*t1;
    const ade_real t21 = ADE_RIGHT_TOOL_Y*t16;
    const ade_real t22 = ADE_RIGHT_TOOL_Z*t13;
    const ade_real t23 = ADE_RIGHT_TOOL_X*t18;
    const ade_real t24 = t10*t21;
    const ade_real t25 = t10*t23;
    const ade_real t26 = ADE_RIGHT_D3*t10;
    const ade_real t27 = t0*t4;
    const ade_real t28 = ADE_RIGHT_A3*t6;
    const ade_real t29 = t1*t27;
    const ade_real t30 = t0*t10;
    const ade_real t31 = t21*t27;
    const ade_real t32 = t23*t27;
    const ade_real t33 = t11*t21;
    const ade_real t34 = t11*t23;
    const ade_real t35 = t10*t7;
    const ade_real t36 = ADE_RIGHT_D4*t11;
    const ade_real t37 = ADE_RIGHT_TOOL_Z*t11;
    const ade_real t38 = ADE_RIGHT_A3*t7;
    const ade_real t39 = ADE_RIGHT_D4*t20;
    const ade_real t40 = ADE_RIGHT_TOOL_Z*t20;
    const ade_real t41 = t1*t15;
    const ade_real t42 = t10*t3;
    const ade_real t43 = t10*t11;
    const ade_real t44 = t1*t10;
    const ade_real t45 = t17*t4;
    const ade_real t46 = t19*t4;
    const ade_real t47 = t4*t6;
    const ade_real t48 = t1*t4;
    J[0] = ADE_RIGHT_D2*t0 + t10*t12 + t10*t14 + t10*t22 + t11*t24 - t11*t25 + t15*t17 + t15*t19 + t2 + t20*t21 - t20*t23 + t3*t5 - t8 - t9;
    J[1] = ADE_RIGHT_D4*t29 + ADE_RIGHT_TOOL_Z*t29 - t0*t26 - t17*t30 - t19*t30 + t27*t28 + t31*t6 - t32*t6;
    J[2] = t10*t2 - t10*t8 - t10*t9 + t12 + t14 + t20*t24 - t20*t25 + t22 + t33 - t34;
    J[3] = t13*t17 + t13*t19 - t17*t35 - t19*t35 + t31 - t32;
    J[4] = ADE_RIGHT_A3*t1*t3 + ADE_RIGHT_D2*t3 + ADE_RIGHT_TOOL_X*t0*t10*t18*t6 + ADE_RIGHT_TOOL_Y*t1*t16*t3 - t0*t5 - t10*t38 - t10*t39 - t10*t40 - t13*t23 - t17*t27 - t19*t27 - t24*t7 - t36 - t37;
    J[5] = ADE_RIGHT_D4*t41 + ADE_RIGHT_TOOL_Z*t41 + t12*t4 - t17*t42 - t19*t42 - t26*t3 + t33*t4 - t34*t4;
    J[6] = ADE_RIGHT_A3*t1*t10*t3 + ADE_RIGHT_TOOL_X*t0*t18*t6 + ADE_RIGHT_TOOL_Y*t1*t10*t16*t3 - t10*t36 - t10*t37 - t13*t25 - t21*t7 - t38 - t39 - t40;
    J[7] = ADE_RIGHT_TOOL_Y*t16*t3*t4 - t15*t23 - t17*t20 - t17*t43 - t19*t20 - t19*t43;
    J[8] = ADE_R(0.0);
    J[9] = ADE_RIGHT_D4*t44 + ADE_RIGHT_TOOL_Z*t44 + t10*t28 + t24*t6 - t25*t6 + t45 + t46 + t5;
    J[10] = -ADE_RIGHT_A3*t48 + ADE_RIGHT_D4*t47 + ADE_RIGHT_TOOL_Z*t47 - t21*t48 + t23*t48;
    J[11] = t24 - t25 + t45*t6 + t46*t6;
    J[12] = ADE_R(0.0);
    J[13] = -t3;
    J[14] = t27;
    J[15] = -t10*t20 - t11;
    J[16] = ADE_R(0.0);
    J[17] = t0;
    J[18] = t15;
    J[19] = t0*t6 - t10*t13;
    J[20] = ADE_R(1.0);
    J[21] = ADE_R(0.0);
    J[22] = t10;
    J[23] = t48;
}

/* document (tool-form) Jacobian, rows wx wy wz vx vy vz in frame T (derive.kinematics.jacobian_tool) */
static void jacobian_tool_right(const ade_real q[4], ade_real J[24])
{
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real t0 = ADE_COS(theta2);
    const ade_real t1 = ADE_COS(theta4);
    const ade_real t2 = t0*t1;
    const ade_real t3 = ADE_SIN(theta4);
    const ade_real t4 = ADE_SIN(theta2);
    const ade_real t5 = ADE_COS(theta3);
    const ade_real t6 = t4*t5;
    const ade_real t7 = ADE_SIN(theta3);
    const ade_real t8 = t3*t7;
    const ade_real t9 = t4*t7;
    const ade_real t10 = t0*t3;
    const ade_real t11 = t1*t7;
    const ade_real t12 = ADE_RIGHT_D2*t4;
    const ade_real t13 = t4*t8;
    const ade_real t14 = ADE_RIGHT_D4*t1;
    const ade_real t15 = ADE_RIGHT_TOOL_Z*t1;
    const ade_real t16 = t1*t9;
    const ade_real t17 = t1*t5;
    const ade_real t18 = ADE_RIGHT_TOOL_Y*t5;
    J[0] = -t2 + t3*t6;
    J[1] = -t8;
    J[2] = -t1;
    J[3] = ADE_R(0.0);
    J[4] = t9;
    J[5] = t5;
    J[6] = ADE_R(0.0);
    J[7] = ADE_R(1.0);
    J[8] = -t1*t6 - t10;
    J[9] = t11;
    J[10] = -t3;
    J[11] = ADE_R(0.0);
    J[12] = -ADE_RIGHT_A3*t16 - ADE_RIGHT_D2*t10*t5 + ADE_RIGHT_D3*t13 + ADE_RIGHT_D4*t10 + ADE_RIGHT_TOOL_X*t9 + ADE_RIGHT_TOOL_Z*t10 - t1*t12 + t14*t6 + t15*t6;
    J[13] = -ADE_RIGHT_A3*t17 + ADE_RIGHT_D3*t3*t5 - ADE_RIGHT_D4*t11 + ADE_RIGHT_TOOL_X*t5 - ADE_RIGHT_TOOL_Z*t11;
    J[14] = ADE_RIGHT_D4*t3 + ADE_RIGHT_TOOL_Z*t3;
    J[15] = ADE_RIGHT_TOOL_X;
    J[16] = -ADE_RIGHT_A3*t0 - ADE_RIGHT_D2*t0*t7 - ADE_RIGHT_D3*t6 + ADE_RIGHT_TOOL_X*t0*t1 - ADE_RIGHT_TOOL_X*t3*t4*t5 - ADE_RIGHT_TOOL_Y*t10 - t1*t18*t4;
    J[17] = ADE_RIGHT_D3*t7 + ADE_RIGHT_TOOL_X*t8 + ADE_RIGHT_TOOL_Y*t11;
    J[18] = -ADE_RIGHT_A3 + ADE_RIGHT_TOOL_X*t1 - ADE_RIGHT_TOOL_Y*t3;
    J[19] = ADE_R(0.0);
    J[20] = -ADE_RIGHT_A3*t13 + ADE_RIGHT_D2*t0*t1*t5 - ADE_RIGHT_D3*t16 - ADE_RIGHT_D4*t2 + ADE_RIGHT_D4*t3*t4*t5 - ADE_RIGHT_TOOL_Y*t9 - ADE_RIGHT_TOOL_Z*t2 + ADE_RIGHT_TOOL_Z*t3*t4*t5 - t12*t3;
    J[21] = -ADE_RIGHT_A3*t3*t5 - ADE_RIGHT_D3*t17 - ADE_RIGHT_D4*t8 - ADE_RIGHT_TOOL_Z*t8 - t18;
    J[22] = -t14 - t15;
    J[23] = -ADE_RIGHT_TOOL_Y;
}

/* holding torque tau = dV/dq (derive.gravity.gravity_torque) */
static void gravity_right(const ade_real q[4], ade_real payload_kg, ade_real tau[4])
{
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real m_payload = payload_kg;
    const ade_real t0 = ADE_SIN(theta2);
    const ade_real t1 = ADE_RIGHT_G*t0;
    const ade_real t2 = ADE_RIGHT_D3*t1;
    const ade_real t3 = ADE_RIGHT_M_ROLL*t1;
    const ade_real t4 = ADE_RIGHT_G*ADE_COS(theta2);
    const ade_real t5 = ADE_RIGHT_M_FOREARM*t4;
    const ade_real t6 = ADE_COS(theta3);
    const ade_real t7 = ADE_RIGHT_A3*t6;
    const ade_real t8 = m_payload*t4;
    const ade_real t9 = ADE_SIN(theta4);
    const ade_real t10 = ADE_RIGHT_M_FOREARM*t1;
    const ade_real t11 = ADE_RIGHT_C_FOREARM_X*t10*t9;
    const ade_real t12 = ADE_COS(theta4);
    const ade_real t13 = ADE_RIGHT_C_FOREARM_Y*t10;
    const ade_real t14 = t12*t13;
    const ade_real t15 = ADE_SIN(theta3);
    const ade_real t16 = t15*t5;
    const ade_real t17 = ADE_RIGHT_M_ROLL*t4;
    const ade_real t18 = t15*t8;
    const ade_real t19 = m_payload*t1;
    const ade_real t20 = ADE_RIGHT_TOOL_X*t19*t9;
    const ade_real t21 = ADE_RIGHT_TOOL_Y*t19;
    const ade_real t22 = t12*t21;
    const ade_real t23 = ADE_RIGHT_C_FOREARM_Y*t5*t9;
    const ade_real t24 = ADE_RIGHT_TOOL_Y*t8*t9;
    const ade_real t25 = ADE_RIGHT_C_FOREARM_X*t12*t5;
    const ade_real t26 = ADE_RIGHT_TOOL_X*t12*t8;
    const ade_real t27 = ADE_RIGHT_A3*t15;
    const ade_real t28 = t15*t9;
    tau[0] = ADE_R(0.0);
    tau[1] = ADE_RIGHT_C_FOREARM_Z*t16 + ADE_RIGHT_C_ROLL_X*t17*t6 - ADE_RIGHT_C_ROLL_Y*t15*t17 - ADE_RIGHT_C_ROLL_Z*t3 - ADE_RIGHT_C_TILT_X*ADE_RIGHT_M_TILT*t4 + ADE_RIGHT_C_TILT_Y*ADE_RIGHT_M_TILT*t1 + ADE_RIGHT_D4*t16 + ADE_RIGHT_D4*t18 + ADE_RIGHT_M_FOREARM*t2 + ADE_RIGHT_M_ROLL*t2 + ADE_RIGHT_TOOL_Z*t18 + m_payload*t2 + t11 + t14 + t20 + t22 + t23*t6 + t24*t6 - t25*t6 - t26*t6 + t5*t7 + t7*t8;
    tau[2] = ADE_RIGHT_C_FOREARM_X*ADE_RIGHT_G*ADE_RIGHT_M_FOREARM*t0*t12*t15 + ADE_RIGHT_C_FOREARM_Z*ADE_RIGHT_G*ADE_RIGHT_M_FOREARM*t0*t6 - ADE_RIGHT_C_ROLL_X*t15*t3 - ADE_RIGHT_C_ROLL_Y*t3*t6 + ADE_RIGHT_D4*ADE_RIGHT_G*ADE_RIGHT_M_FOREARM*t0*t6 + ADE_RIGHT_D4*ADE_RIGHT_G*m_payload*t0*t6 + ADE_RIGHT_G*ADE_RIGHT_TOOL_X*m_payload*t0*t12*t15 + ADE_RIGHT_G*ADE_RIGHT_TOOL_Z*m_payload*t0*t6 - t10*t27 - t13*t28 - t19*t27 - t21*t28;
    tau[3] = t11*t6 + t14*t6 + t20*t6 + t22*t6 + t23 + t24 - t25 - t26;
}

/* pointing, solution 1 (derive.pointing.pointing) */
static void point1_right(const ade_real target[3], ade_real out[2])
{
    const ade_real x_a = target[0];
    const ade_real y_a = target[1];
    const ade_real z_a = target[2];
    const ade_real t0 = (x_a*x_a) + (y_a*y_a);
    const ade_real t1 = ADE_ACOS(-ADE_RIGHT_D2/ADE_SQRT(t0)) - ADE_ATAN2(x_a, y_a);
    out[0] = ADE_ATAN2(ADE_SIN(t1), ADE_COS(t1));
    out[1] = ADE_ATAN2(-ADE_SQRT(-(ADE_RIGHT_D2*ADE_RIGHT_D2) + t0), -z_a);
}

/* pointing, solution 2 (derive.pointing.pointing) */
static void point2_right(const ade_real target[3], ade_real out[2])
{
    const ade_real x_a = target[0];
    const ade_real y_a = target[1];
    const ade_real z_a = target[2];
    const ade_real t0 = (x_a*x_a) + (y_a*y_a);
    const ade_real t1 = ADE_ACOS(-ADE_RIGHT_D2/ADE_SQRT(t0)) + ADE_ATAN2(x_a, y_a);
    out[0] = ADE_ATAN2(-ADE_SIN(t1), ADE_COS(t1));
    out[1] = ADE_ATAN2(ADE_SQRT(-(ADE_RIGHT_D2*ADE_RIGHT_D2) + t0), -z_a);
}

/* IK constants: |p_2|^2 = k0 + k1 cos(theta4) + k2 sin(theta4); k3 = delta, O_2 = (0, delta, 0) in frame 1
 * (derive.codegen.ik_structure) */
static void ik_const_right(ade_real k[4])
{
    const ade_real t0 = ADE_R(2.0)*ADE_RIGHT_A3;
    k[0] = (ADE_RIGHT_A3*ADE_RIGHT_A3) + (ADE_RIGHT_D3*ADE_RIGHT_D3) + (ADE_RIGHT_D4*ADE_RIGHT_D4) + ADE_R(2.0)*ADE_RIGHT_D4*ADE_RIGHT_TOOL_Z + (ADE_RIGHT_TOOL_X*ADE_RIGHT_TOOL_X) + (ADE_RIGHT_TOOL_Y*ADE_RIGHT_TOOL_Y) + (ADE_RIGHT_TOOL_Z*ADE_RIGHT_TOOL_Z);
    k[1] = ADE_R(2.0)*ADE_RIGHT_D3*ADE_RIGHT_TOOL_Y - ADE_RIGHT_TOOL_X*t0;
    k[2] = ADE_R(2.0)*ADE_RIGHT_D3*ADE_RIGHT_TOOL_X + ADE_RIGHT_TOOL_Y*t0;
    k[3] = -ADE_RIGHT_D2;
}

/* IK: p_2z = out0 cos(theta3) + out1 sin(theta3) + out2, given cos/sin of theta4 */
static void ik_plane_right(ade_real c4, ade_real s4, ade_real out[3])
{
    out[0] = ADE_RIGHT_D4 + ADE_RIGHT_TOOL_Z;
    out[1] = -ADE_RIGHT_A3 + ADE_RIGHT_TOOL_X*c4 - ADE_RIGHT_TOOL_Y*s4;
    out[2] = ADE_R(0.0);
}

/* IK: (p_2x, p_2y), the tool point in frame 2 */
static void ik_p2xy_right(ade_real c3, ade_real s3, ade_real c4, ade_real s4, ade_real out[2])
{
    out[0] = -ADE_RIGHT_A3*c3 - ADE_RIGHT_D4*s3 + ADE_RIGHT_TOOL_X*c3*c4 - ADE_RIGHT_TOOL_Y*c3*s4 - ADE_RIGHT_TOOL_Z*s3;
    out[1] = ADE_RIGHT_D3 + ADE_RIGHT_TOOL_X*s4 + ADE_RIGHT_TOOL_Y*c4;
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

ade_status ade_fk(ade_arm arm, const ade_real q[4], ade_real T04[16])
{
    if (!arm_ok(arm) || q == NULL || T04 == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4)) {
        return ADE_E_NONFINITE;
    }
    if (arm == ADE_LEFT) {
        fk_left(q, T04);
    } else {
        fk_right(q, T04);
    }
    return ADE_OK;
}

ade_status ade_where(ade_arm arm, const ade_real q[4], ade_real T[16])
{
    if (!arm_ok(arm) || q == NULL || T == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4)) {
        return ADE_E_NONFINITE;
    }
    if (arm == ADE_LEFT) {
        where_left(q, T);
    } else {
        where_right(q, T);
    }
    return ADE_OK;
}

ade_status ade_jacobian(ade_arm arm, const ade_real q[4], ade_real J[24])
{
    if (!arm_ok(arm) || q == NULL || J == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4)) {
        return ADE_E_NONFINITE;
    }
    if (arm == ADE_LEFT) {
        jacobian_left(q, J);
    } else {
        jacobian_right(q, J);
    }
    return ADE_OK;
}

ade_status ade_jacobian_tool(ade_arm arm, const ade_real q[4], ade_real J[24])
{
    if (!arm_ok(arm) || q == NULL || J == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4)) {
        return ADE_E_NONFINITE;
    }
    if (arm == ADE_LEFT) {
        jacobian_tool_left(q, J);
    } else {
        jacobian_tool_right(q, J);
    }
    return ADE_OK;
}

ade_status ade_gravity(ade_arm arm, const ade_real q[4], ade_real payload_kg, ade_real tau[4])
{
    ade_real out[4];
    if (!arm_ok(arm) || q == NULL || tau == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4) || !ADE_ISFINITE(payload_kg)) {
        return ADE_E_NONFINITE;
    }
    if (payload_kg < ADE_R(0.0)) {
        return ADE_E_ARG;
    }
    if (arm == ADE_LEFT) {
        gravity_left(q, payload_kg, out);
    } else {
        gravity_right(q, payload_kg, out);
    }
    if (!all_finite(out, 4)) {
        return ADE_E_NONFINITE; /* overflow with an absurd payload */
    }
    copy_n(tau, out, 4);
    return ADE_OK;
}

ade_status ade_point(ade_arm arm, const ade_real target[3], int solution, ade_real pan_tilt[2])
{
    ade_real out[2];
    ade_real d2;
    if (!arm_ok(arm) || target == NULL || pan_tilt == NULL || (solution != 1 && solution != 2)) {
        return ADE_E_ARG;
    }
    if (!all_finite(target, 3)) {
        return ADE_E_NONFINITE;
    }
    d2 = (arm == ADE_LEFT) ? ADE_LEFT_D2 : ADE_RIGHT_D2;
    if (!(target[0] * target[0] + target[1] * target[1] > d2 * d2)) {
        return ADE_E_UNREACHABLE;
    }
    if (arm == ADE_LEFT) {
        if (solution == 1) {
            point1_left(target, out);
        } else {
            point2_left(target, out);
        }
    } else {
        if (solution == 1) {
            point1_right(target, out);
        } else {
            point2_right(target, out);
        }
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

/* ==== Inverse kinematics ====
 * For a pan angle t1 the target seen from O_2 in frame 1 is u = RotZ(-t1) target - (0, delta, 0).
 * theta4: k0 + k1 c4 + k2 s4 = |u|^2 (branch bit 0), theta3: P c3 + S s3 + R = u_y (branch bit 1),
 * theta2: (u_x, -u_z) = RotZ(theta2) (p_2x, p_2y). Each branch is exact wherever its acos arguments
 * are in [-1, 1]; the pan angle is searched (samples + golden section) for the in-limit solution
 * closest to the seed. */

typedef struct {
    ade_arm arm;
    ade_real target[3];
    ade_real seed[4];
    ade_real lo[4];
    ade_real hi[4];
    ade_real k[4];
    ade_real r4;  /* |(k1, k2)| */
    ade_real cb4; /* cos and sin of beta4 = atan2(k2, k1) */
    ade_real sb4;
} ik_ctx;

typedef struct {
    ade_real q[4];
    ade_real score; /* cost (squared distance to the seed) or violation */
    ade_real t1;
    int found;
} ik_best;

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

/* x + 2 pi k (k = -1, 0, 1, after reduction to (-pi, pi]): the in-limit one (every joint range is
 * narrower than 2 pi, so there is at most one), else the one nearest the limits. */
static ade_real wrap_joint(ade_real x, ade_real lo, ade_real hi)
{
    const ade_real two_pi = ADE_R(2.0) * ADE_PI;
    ade_real up, down;
    if (x > ADE_PI) {
        x -= two_pi;
    } else if (x <= -ADE_PI) {
        x += two_pi;
    }
    if (x >= lo && x <= hi) {
        return x;
    }
    up = x + two_pi;
    down = x - two_pi;
    if (up <= hi) {
        return (up >= lo || limit_excess(up, lo, hi) < limit_excess(x, lo, hi)) ? up : x;
    }
    if (down >= lo) {
        return (down <= hi || limit_excess(down, lo, hi) < limit_excess(x, lo, hi)) ? down : x;
    }
    return x;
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

static void ik_plane(ade_arm arm, ade_real c4, ade_real s4, ade_real out[3])
{
    if (arm == ADE_LEFT) {
        ik_plane_left(c4, s4, out);
    } else {
        ik_plane_right(c4, s4, out);
    }
}

static void ik_p2xy(ade_arm arm, ade_real c3, ade_real s3, ade_real c4, ade_real s4, ade_real out[2])
{
    if (arm == ADE_LEFT) {
        ik_p2xy_left(c3, s3, c4, s4, out);
    } else {
        ik_p2xy_right(c3, s3, c4, s4, out);
    }
}

static void ik_where(ade_arm arm, const ade_real q[4], ade_real T[16])
{
    if (arm == ADE_LEFT) {
        where_left(q, T);
    } else {
        where_right(q, T);
    }
}

static void ik_jacobian(ade_arm arm, const ade_real q[4], ade_real J[24])
{
    if (arm == ADE_LEFT) {
        jacobian_left(q, J);
    } else {
        jacobian_right(q, J);
    }
}

/* Closed-form branch (bit 0: theta4 sign, bit 1: theta3 sign) at pan t1 (cos c1, sin s1). Writes q
 * (wrapped towards the seed, not clamped); returns the violation: 0 for an exact solution within the
 * limits, else the sum of acos-domain excesses and limit excesses (rad). cos/sin of theta4 and theta3
 * follow algebraically from the acos arguments (cos(beta -/+ alpha) with cos alpha = a). */
static ade_real ik_branch(const ik_ctx *c, ade_real t1, ade_real c1, ade_real s1, int branch, ade_real q[4])
{
    const ade_real ux = c1 * c->target[0] + s1 * c->target[1];
    const ade_real uy = c1 * c->target[1] - s1 * c->target[0] - c->k[3];
    const ade_real uz = c->target[2];
    ade_real plane[3], p2[2];
    ade_real a4, sa, a3, r3, c3, s3, c4, s4, v;
    int i;
    a4 = (ux * ux + uy * uy + uz * uz - c->k[0]) / c->r4;
    v = clamp_unit(&a4);
    sa = ADE_SQRT(ADE_R(1.0) - a4 * a4);
    if (branch & 1) {
        sa = -sa;
    }
    c4 = c->cb4 * a4 - c->sb4 * sa;
    s4 = c->sb4 * a4 + c->cb4 * sa;
    ik_plane(c->arm, c4, s4, plane);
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
    ik_p2xy(c->arm, c3, s3, c4, s4, p2);
    /* theta2 = angle from (p_2x, p_2y) to (u_x, -u_z) */
    q[0] = t1; /* within [lo, hi] by construction */
    q[1] = wrap_joint(ADE_ATAN2(p2[0] * (-uz) - p2[1] * ux, p2[0] * ux - p2[1] * uz), c->lo[1], c->hi[1]);
    q[2] = wrap_joint(ADE_ATAN2(s3, c3), c->lo[2], c->hi[2]);
    q[3] = wrap_joint(ADE_ATAN2(s4, c4), c->lo[3], c->hi[3]);
    for (i = 1; i < 4; ++i) {
        v += limit_excess(q[i], c->lo[i], c->hi[i]);
    }
    return v;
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
 * Returns the objective: the seed cost if feasible, else ADE_IK_BIG + violation. */
static ade_real ik_eval(const ik_ctx *c, ade_real t1, ade_real c1, ade_real s1, int branch, ik_best *fb, ik_best *vb)
{
    ade_real q[4];
    const ade_real v = ik_branch(c, t1, c1, s1, branch, q);
    if (v == ADE_R(0.0)) {
        const ade_real cost = seed_cost(c, q);
        if (!fb->found || cost < fb->score) {
            copy_n(fb->q, q, 4);
            fb->score = cost;
            fb->t1 = t1;
            fb->found = 1;
        }
        return cost;
    }
    if (!vb->found || v < vb->score) {
        copy_n(vb->q, q, 4);
        vb->score = v;
        vb->t1 = t1;
        vb->found = 1;
    }
    return ADE_IK_BIG + v;
}

/* Objective of ``branch`` at t1; with ADE_IK_SIBLINGS, the other branches are evaluated at the same pan
 * angle too (their solutions can live in narrow pan intervals next to this branch's optimum). */
static ade_real ik_eval_at(const ik_ctx *c, ade_real t1, int branch, ik_best fb[4], ik_best vb[4])
{
    const ade_real c1 = ADE_COS(t1);
    const ade_real s1 = ADE_SIN(t1);
#if ADE_IK_SIBLINGS
    int other;
    for (other = 0; other < 4; ++other) {
        if (other != branch) {
            (void)ik_eval(c, t1, c1, s1, other, &fb[other], &vb[other]);
        }
    }
#endif
    return ik_eval(c, t1, c1, s1, branch, &fb[branch], &vb[branch]);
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
    ade_real T[16];
    ik_where(c->arm, q, T);
    e[0] = c->target[0] - T[3];
    e[1] = c->target[1] - T[7];
    e[2] = c->target[2] - T[11];
    return ADE_SQRT(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
}

/* One damped least-squares step dq = Jf^T (Jf Jf^T + lambda I)^-1 e on the free joints (a joint at a
 * limit whose gradient J^T e pushes it outwards is frozen). Returns 0 if the 3x3 system is singular. */
static int dls_step(const ik_ctx *c, const ade_real q[4], const ade_real e[3], ade_real lambda, ade_real dq[4])
{
    ade_real J[24], A[9], inv[9], y[3], det;
    int i, j, r;
    ik_jacobian(c->arm, q, J);
    for (j = 0; j < 4; ++j) {
        const ade_real g = J[j] * e[0] + J[4 + j] * e[1] + J[8 + j] * e[2];
        if ((q[j] <= c->lo[j] && g < ADE_R(0.0)) || (q[j] >= c->hi[j] && g > ADE_R(0.0))) {
            for (r = 0; r < 3; ++r) {
                J[4 * r + j] = ADE_R(0.0);
            }
        }
    }
    for (i = 0; i < 3; ++i) {
        for (r = 0; r < 3; ++r) {
            ade_real s = (i == r) ? lambda : ADE_R(0.0);
            for (j = 0; j < 4; ++j) {
                s += J[4 * i + j] * J[4 * r + j];
            }
            A[3 * i + r] = s;
        }
    }
    inv[0] = A[4] * A[8] - A[5] * A[7];
    inv[1] = A[2] * A[7] - A[1] * A[8];
    inv[2] = A[1] * A[5] - A[2] * A[4];
    inv[3] = A[5] * A[6] - A[3] * A[8];
    inv[4] = A[0] * A[8] - A[2] * A[6];
    inv[5] = A[2] * A[3] - A[0] * A[5];
    inv[6] = A[3] * A[7] - A[4] * A[6];
    inv[7] = A[1] * A[6] - A[0] * A[7];
    inv[8] = A[0] * A[4] - A[1] * A[3];
    det = A[0] * inv[0] + A[1] * inv[3] + A[2] * inv[6];
    if (!(det > ADE_R(0.0)) || !ADE_ISFINITE(det)) {
        return 0;
    }
    for (i = 0; i < 3; ++i) {
        y[i] = (inv[3 * i] * e[0] + inv[3 * i + 1] * e[1] + inv[3 * i + 2] * e[2]) / det;
    }
    for (j = 0; j < 4; ++j) {
        dq[j] = J[j] * y[0] + J[4 + j] * y[1] + J[8 + j] * y[2];
    }
    return all_finite(dq, 4);
}

/* Damped least squares within the box limits, from q (in place, clamped first). Accepts only steps
 * that reduce the error, so the result is never worse than the start. Returns the final error (m). */
static ade_real ik_refine(const ik_ctx *c, ade_real q[4], int iterations, ade_real lambda)
{
    ade_real e[3], dq[4], trial[4], et[3], err, err_t;
    int it, j;
    for (j = 0; j < 4; ++j) {
        q[j] = q[j] < c->lo[j] ? c->lo[j] : (q[j] > c->hi[j] ? c->hi[j] : q[j]);
    }
    err = pos_error(c, q, e);
    for (it = 0; it < iterations && err > ADE_R(0.01) * ADE_IK_TOL_M; ++it) {
        if (!dls_step(c, q, e, lambda, dq)) {
            break;
        }
        for (j = 0; j < 4; ++j) {
            const ade_real x = q[j] + dq[j];
            trial[j] = x < c->lo[j] ? c->lo[j] : (x > c->hi[j] ? c->hi[j] : x);
        }
        err_t = pos_error(c, trial, et);
        if (err_t < err) {
            copy_n(q, trial, 4);
            copy_n(e, et, 3);
            err = err_t;
            lambda = lambda * ADE_R(0.1) > ADE_IK_LAMBDA_MIN ? lambda * ADE_R(0.1) : ADE_IK_LAMBDA_MIN;
        } else {
            lambda *= ADE_R(10.0);
        }
    }
    return err;
}

/* Branch (f1, v1) more promising than (f2, v2): a solution beats none; then lower cost / violation. */
static int ik_better(const ik_best *f1, const ik_best *v1, const ik_best *f2, const ik_best *v2)
{
    if (f1->found != f2->found) {
        return f1->found;
    }
    return f1->found ? f1->score < f2->score : v1->score < v2->score;
}

/* Sample the pan range (uniform grid by rotation recurrence, plus the seed's pan), then refine the
 * best branches around their best sample: the best solution if any, else the least violating point. */
static void ik_search(const ik_ctx *c, int samples, ik_best fb[4], ik_best vb[4])
{
    const ade_real lo = c->lo[0];
    const ade_real hi = c->hi[0];
    const ade_real h = (hi - lo) / (ade_real)(samples - 1);
    const ade_real ch = ADE_COS(h);
    const ade_real sh = ADE_SIN(h);
    const ade_real seed_t1 = c->seed[0] < lo ? lo : (c->seed[0] > hi ? hi : c->seed[0]);
    ade_real c1 = ADE_COS(lo), s1 = ADE_SIN(lo), t1, a, b;
    int k, branch, done[4] = {0, 0, 0, 0};
    for (k = 0; k < samples; ++k) {
        const ade_real cn = c1 * ch - s1 * sh;
        t1 = (k == samples - 1) ? hi : lo + (ade_real)k * h;
        for (branch = 0; branch < 4; ++branch) {
            (void)ik_eval(c, t1, c1, s1, branch, &fb[branch], &vb[branch]);
        }
        s1 = s1 * ch + c1 * sh;
        c1 = cn;
    }
    {
        const ade_real cs = ADE_COS(seed_t1);
        const ade_real ss = ADE_SIN(seed_t1);
        for (branch = 0; branch < 4; ++branch) {
            (void)ik_eval(c, seed_t1, cs, ss, branch, &fb[branch], &vb[branch]);
        }
    }
    /* refine the ADE_IK_REFINE most promising branches: feasible ones by cost, then by violation */
    for (k = 0; k < ADE_IK_REFINE; ++k) {
        int pick = -1;
        for (branch = 0; branch < 4; ++branch) {
            if (done[branch] || (!fb[branch].found && !vb[branch].found)) {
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
        t1 = fb[pick].found ? fb[pick].t1 : vb[pick].t1;
        a = t1 - h < lo ? lo : t1 - h;
        b = t1 + h > hi ? hi : t1 + h;
        ik_golden(c, a, b, pick, fb, vb);
    }
}

ade_status ade_ik(ade_arm arm, const ade_real target[3], const ade_real q_seed[4],
                  ade_real q_out[4], ade_real *pos_err_m)
{
    ik_ctx c;
    ik_best fb[4], vb[4];
    ade_real q[4], err;
    int i, best_f = -1, best_v = -1;
    if (!arm_ok(arm) || target == NULL || q_seed == NULL || q_out == NULL || pos_err_m == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(target, 3) || !all_finite(q_seed, 4)) {
        return ADE_E_NONFINITE;
    }
    c.arm = arm;
    copy_n(c.target, target, 3);
    copy_n(c.seed, q_seed, 4);
    joint_limits(arm, c.lo, c.hi);
    if (arm == ADE_LEFT) {
        ik_const_left(c.k);
    } else {
        ik_const_right(c.k);
    }
    c.r4 = ADE_SQRT(c.k[1] * c.k[1] + c.k[2] * c.k[2]);
    c.cb4 = c.k[1] / c.r4;
    c.sb4 = c.k[2] / c.r4;
    for (i = 0; i < 4; ++i) {
        fb[i].found = vb[i].found = 0;
        fb[i].score = vb[i].score = ADE_IK_BIG;
    }
    ik_search(&c, ADE_IK_SAMPLES, fb, vb);
    if (!fb[0].found && !fb[1].found && !fb[2].found && !fb[3].found) {
        ik_search(&c, ADE_IK_DENSE, fb, vb); /* rare: narrow feasible pan intervals */
    }
    for (i = 0; i < 4; ++i) {
        if (fb[i].found && (best_f < 0 || fb[i].score < fb[best_f].score)) {
            best_f = i;
        }
        if (vb[i].found && (best_v < 0 || vb[i].score < vb[best_v].score)) {
            best_v = i;
        }
    }
    if (best_f >= 0) {
        copy_n(q, fb[best_f].q, 4);
        err = ik_refine(&c, q, ADE_IK_NEWTON, ADE_IK_LAMBDA_MIN);
    } else {
        /* no closed-form solution within the limits: projected LM from each branch's least violating
         * point, best first; keep the closest configuration */
        ade_real qb[4];
        err = ADE_IK_BIG;
        for (i = 0; i < 4 && err > ADE_IK_TOL_M; ++i) {
            int k, pick = -1;
            for (k = 0; k < 4; ++k) {
                if (vb[k].found && (pick < 0 || vb[k].score < vb[pick].score)) {
                    pick = k;
                }
            }
            if (pick < 0) {
                break;
            }
            vb[pick].found = 0;
            copy_n(qb, vb[pick].q, 4);
            {
                const ade_real e = ik_refine(&c, qb, ADE_IK_LM, ADE_IK_LAMBDA0);
                if (e < err) {
                    err = e;
                    copy_n(q, qb, 4);
                }
            }
        }
        if (best_v < 0) { /* unreachable in practice: every sample yields a violation or a solution */
            copy_n(q, c.seed, 4);
            err = ik_refine(&c, q, ADE_IK_LM, ADE_IK_LAMBDA0);
        }
    }
    for (i = 0; i < 4; ++i) {
        q_out[i] = q[i];
    }
    *pos_err_m = err;
    return err <= ADE_IK_TOL_M ? ADE_OK : ADE_E_UNREACHABLE;
}
