/*
 * ade_dynamics.c -- rigid-body dynamics of the two 4-DOF ADE arms (IntRoLab Johnny-0).
 *
 * GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/ade_dynamics.c.j2).
 * Generator: derive 0.1.0 / codegen c-2
 * Model data (derive/data/model.toml) sha256: 0c79811e5a4b12e0b03d423544722acb5afb3301eabcb04d5040612181c30314
 *
 * Bodies: the left arm's recursive Newton-Euler expressions (derive/symbolic/dynamics.py) after
 * common-subexpression elimination (t<n>: shared subexpressions, 306 in all). The right arm
 * goes through the sagittal mirror: with S = diag(-1, 1, -1, 1),
 * tau_right(q, qd, qdd) = S tau_left(S q, S qd, S qdd), M_right(q) = S M_left(S q) S.
 * See ade_arm.h for the contract of every public function; docs/dynamics.md for the model.
 */
#include "ade_arm.h"

#include <math.h>
#include <stddef.h>

#ifdef ADE_SINGLE_PRECISION
#define ADE_R(x) x##f
#define ADE_SIN sinf
#define ADE_COS cosf
#define ADE_SQRT sqrtf
#else
#define ADE_R(x) x
#define ADE_SIN sin
#define ADE_COS cos
#define ADE_SQRT sqrt
#endif
#define ADE_ISFINITE(x) isfinite(x)

/* ---- Model constants of the LEFT arm (the right arm is its mirror image) ---- */
#define ADE_DYN_D2 ADE_R(0.09471141) /* m, DH distance ('Distance entre les differents reperes', p. 32-34) */
#define ADE_DYN_D3 ADE_R(0.31623) /* m, DH distance ('Distance entre les differents reperes', p. 32-34) */
#define ADE_DYN_A3 ADE_R(0.0127) /* m, DH distance ('Distance entre les differents reperes', p. 32-34) */
#define ADE_DYN_D4 ADE_R(0.031115) /* m, DH distance ('Distance entre les differents reperes', p. 32-34) */
#define ADE_DYN_TOOL_X ADE_R(0.0) /* m, frame-4 origin of frame 'tool' (p. 33-34) */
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

static int all_finite(const ade_real *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!ADE_ISFINITE(v[i])) {
            return 0;
        }
    }
    return 1;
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

/* ---- expression bodies (left arm) ---- */
static void inverse_dynamics_left(const ade_real q[4], const ade_real qd[4], const ade_real qdd[4],
                                  ade_real payload_kg, ade_real tau[4])
{
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real dtheta1 = qd[0];
    const ade_real dtheta2 = qd[1];
    const ade_real dtheta3 = qd[2];
    const ade_real dtheta4 = qd[3];
    const ade_real ddtheta1 = qdd[0];
    const ade_real ddtheta2 = qdd[1];
    const ade_real ddtheta3 = qdd[2];
    const ade_real ddtheta4 = qdd[3];
    const ade_real m_payload = payload_kg;
    const ade_real t0 = ADE_SIN(theta2);
    const ade_real t1 = ADE_COS(theta2);
    const ade_real t2 = ADE_DYN_G*t1;
    const ade_real t3 = ddtheta1*t0;
    const ade_real t4 = ADE_DYN_D2*t3;
    const ade_real t5 = ADE_DYN_M_TILT*(-t2 + t4);
    const ade_real t6 = ADE_DYN_M_TILT*dtheta2;
    const ade_real t7 = dtheta1*t1;
    const ade_real t8 = ADE_DYN_C_TILT_Z*ADE_DYN_M_TILT;
    const ade_real t9 = ADE_COS(theta3);
    const ade_real t10 = ADE_SIN(theta3);
    const ade_real t11 = dtheta1*t0;
    const ade_real t12 = dtheta2*t9 + t10*t11;
    const ade_real t13 = -t12;
    const ade_real t14 = dtheta3 + t7;
    const ade_real t15 = ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL;
    const ade_real t16 = ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t13 - t14*t15;
    const ade_real t17 = (dtheta1*dtheta1);
    const ade_real t18 = ADE_DYN_D3*(dtheta2*dtheta2) + ADE_DYN_D3*(t0*t0)*t17 + t2 - t4;
    const ade_real t19 = ADE_DYN_M_ROLL*t18;
    const ade_real t20 = -dtheta2*t10 + t11*t9;
    const ade_real t21 = ADE_DYN_C_ROLL_X*ADE_DYN_M_ROLL;
    const ade_real t22 = ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL;
    const ade_real t23 = t14*t21 - t20*t22;
    const ade_real t24 = dtheta2*t7;
    const ade_real t25 = -t24 - t3;
    const ade_real t26 = ddtheta2*t9 + dtheta3*t20 - t10*t25;
    const ade_real t27 = -t26;
    const ade_real t28 = ADE_DYN_M_TILT*ddtheta2;
    const ade_real t29 = ADE_DYN_C_TILT_X*ADE_DYN_M_TILT;
    const ade_real t30 = ADE_DYN_C_TILT_Y*ADE_DYN_M_TILT;
    const ade_real t31 = -t11*t30 + t29*t7;
    const ade_real t32 = -ddtheta2*t10 + dtheta3*t13 - t25*t9;
    const ade_real t33 = ADE_COS(theta4);
    const ade_real t34 = ADE_DYN_TOOL_X*m_payload;
    const ade_real t35 = ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM + t34;
    const ade_real t36 = ddtheta4 + t26;
    const ade_real t37 = dtheta4 + t12;
    const ade_real t38 = ADE_DYN_C_FOREARM_Y*ADE_DYN_M_FOREARM + ADE_DYN_TOOL_Y*m_payload;
    const ade_real t39 = ADE_DYN_TOOL_Z*m_payload;
    const ade_real t40 = ADE_DYN_C_FOREARM_Z*ADE_DYN_M_FOREARM + t39;
    const ade_real t41 = ADE_SIN(theta4);
    const ade_real t42 = -t14*t33 + t20*t41;
    const ade_real t43 = -t37*t38 + t40*t42;
    const ade_real t44 = ddtheta1*t1;
    const ade_real t45 = -dtheta2*t11 + t44;
    const ade_real t46 = ddtheta3 + t45;
    const ade_real t47 = dtheta4*t42 - t32*t33 - t41*t46;
    const ade_real t48 = -t14*t41 - t20*t33;
    const ade_real t49 = -t35*t42 + t38*t48;
    const ade_real t50 = ADE_DYN_M_FOREARM + m_payload;
    const ade_real t51 = (t14*t14);
    const ade_real t52 = -ADE_DYN_A3*t13 + ADE_DYN_D4*t20;
    const ade_real t53 = ADE_DYN_D2*t44 + ADE_DYN_G*t0;
    const ade_real t54 = -ADE_DYN_D3*ddtheta2 + ADE_DYN_D3*t0*t1*t17 - t53;
    const ade_real t55 = ADE_DYN_D2*t17;
    const ade_real t56 = -ADE_DYN_D3*t24 + ADE_DYN_D3*t25 - t55;
    const ade_real t57 = t10*t56 + t54*t9;
    const ade_real t58 = -ADE_DYN_A3*t51 - ADE_DYN_D4*t46 + t13*t52 - t57;
    const ade_real t59 = ADE_DYN_A3*t14*t20 - ADE_DYN_A3*t27 + ADE_DYN_D4*t13*t14 + ADE_DYN_D4*t32 + t18;
    const ade_real t60 = -t33*t59 + t41*t58;
    const ade_real t61 = t35*t36 + t37*t43 - t40*t47 - t48*t49 + t50*t60;
    const ade_real t62 = t35*t37 - t40*t48;
    const ade_real t63 = -dtheta4*t48 + t32*t41 - t33*t46;
    const ade_real t64 = -t33*t58 - t41*t59;
    const ade_real t65 = -t36*t38 - t37*t62 + t40*t63 + t42*t49 + t50*t64;
    const ade_real t66 = t33*t61 + t41*t65;
    const ade_real t67 = -t53;
    const ade_real t68 = -t45;
    const ade_real t69 = -ADE_DYN_C_ROLL_X*ADE_DYN_M_ROLL*t13 + ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t20;
    const ade_real t70 = -t10*t54 + t56*t9;
    const ade_real t71 = -ADE_DYN_M_ROLL*t70;
    const ade_real t72 = t48*t62;
    const ade_real t73 = t38*t47;
    const ade_real t74 = -ADE_DYN_A3*t46 + ADE_DYN_D4*t51 + t20*t52 + t70;
    const ade_real t75 = t50*t74;
    const ade_real t76 = t14*t16 - t20*t69 + t21*t46 - t22*t32 + t35*t63 + t42*t43 + t71 - t72 - t73 - t75;
    const ade_real t77 = -t57;
    const ade_real t78 = ADE_DYN_M_ROLL*t77;
    const ade_real t79 = -t33*t65 + t41*t61;
    const ade_real t80 = t13*t69 - t14*t23 - t15*t46 + t22*t27 + t78 + t79;
    const ade_real t81 = -t10*t76 + t80*t9;
    const ade_real t82 = ADE_DYN_I_ROLL_ZZ*t46;
    const ade_real t83 = ADE_DYN_M_TILT*t67;
    const ade_real t84 = -ADE_DYN_I_TILT_XX*t11 - ADE_DYN_I_TILT_XY*t7 + ADE_DYN_I_TILT_XZ*dtheta2;
    const ade_real t85 = -ADE_DYN_I_TILT_XZ*t11 - ADE_DYN_I_TILT_YZ*t7 + ADE_DYN_I_TILT_ZZ*dtheta2;
    const ade_real t86 = ADE_DYN_I_ROLL_YZ*t27;
    const ade_real t87 = ADE_DYN_I_ROLL_XZ*t32;
    const ade_real t88 = ADE_DYN_I_ROLL_XX*t20 + ADE_DYN_I_ROLL_XY*t13 + ADE_DYN_I_ROLL_XZ*t14;
    const ade_real t89 = t13*t88;
    const ade_real t90 = ADE_DYN_I_ROLL_XY*t20 + ADE_DYN_I_ROLL_YY*t13 + ADE_DYN_I_ROLL_YZ*t14;
    const ade_real t91 = t20*t90;
    const ade_real t92 = ADE_DYN_C_ROLL_X*t71;
    const ade_real t93 = ADE_DYN_C_ROLL_Y*t78;
    const ade_real t94 = ADE_DYN_A3*(t35*t63 + t42*t43 - t72 - t73 - t75);
    const ade_real t95 = ADE_DYN_I_FOREARM_XZ - ADE_DYN_TOOL_Z*t34;
    const ade_real t96 = ADE_DYN_I_FOREARM_XY - ADE_DYN_TOOL_Y*t34;
    const ade_real t97 = (ADE_DYN_TOOL_Y*ADE_DYN_TOOL_Y)*m_payload;
    const ade_real t98 = (ADE_DYN_TOOL_Z*ADE_DYN_TOOL_Z)*m_payload;
    const ade_real t99 = ADE_DYN_I_FOREARM_XX + t97 + t98;
    const ade_real t100 = ADE_DYN_I_FOREARM_YZ - ADE_DYN_TOOL_Y*t39;
    const ade_real t101 = (ADE_DYN_TOOL_X*ADE_DYN_TOOL_X)*m_payload;
    const ade_real t102 = ADE_DYN_I_FOREARM_YY + t101 + t98;
    const ade_real t103 = t100*t37 + t102*t42 + t48*t96;
    const ade_real t104 = ADE_DYN_I_FOREARM_ZZ + t101 + t97;
    const ade_real t105 = t100*t42 + t104*t37 + t48*t95;
    const ade_real t106 = -t103*t37 + t105*t42 + t36*t95 + t38*t74 - t40*t60 + t47*t99 + t63*t96;
    const ade_real t107 = t106*t41;
    const ade_real t108 = t37*t95 + t42*t96 + t48*t99;
    const ade_real t109 = t100*t36 + t102*t63 - t105*t48 + t108*t37 - t35*t74 + t40*t64 + t47*t96;
    const ade_real t110 = t109*t33;
    const ade_real t111 = ADE_DYN_D4*t79;
    const ade_real t112 = -ADE_DYN_I_TILT_XY*t11 - ADE_DYN_I_TILT_YY*t7 + ADE_DYN_I_TILT_YZ*dtheta2;
    const ade_real t113 = -t66;
    const ade_real t114 = ADE_DYN_I_ROLL_XZ*t20 + ADE_DYN_I_ROLL_YZ*t13 + ADE_DYN_I_ROLL_ZZ*t14;
    const ade_real t115 = t100*t63 + t103*t48 + t104*t36 - t108*t42 + t35*t60 - t38*t64 + t47*t95;
    const ade_real t116 = -ADE_DYN_A3*t113 - ADE_DYN_C_ROLL_X*t19 + ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t77 + ADE_DYN_I_ROLL_XY*t32 + ADE_DYN_I_ROLL_YY*t27 + ADE_DYN_I_ROLL_YZ*t46 - t114*t20 - t115 + t14*t88;
    const ade_real t117 = ADE_DYN_C_ROLL_Y*t19 - ADE_DYN_C_ROLL_Z*t71 + ADE_DYN_D4*t113 + ADE_DYN_I_ROLL_XX*t32 + ADE_DYN_I_ROLL_XY*t27 + ADE_DYN_I_ROLL_XZ*t46 - t106*t33 + t109*t41 + t114*t13 - t14*t90;
    tau[0] = -ADE_DYN_D2*(-t0*(ADE_DYN_C_TILT_X*t28 + dtheta2*(-ADE_DYN_C_TILT_Y*t6 - t7*t8) + t11*t31 + t13*t16 - t15*t32 - t19 - t20*t23 + t21*t27 - t25*t8 + t5 + t66) + t1*(-ADE_DYN_C_TILT_Y*t28 + ADE_DYN_C_TILT_Z*ADE_DYN_M_TILT*t68 + ADE_DYN_M_TILT*t67 - dtheta2*(ADE_DYN_C_TILT_X*t6 + t11*t8) - t31*t7 - t81)) + ADE_DYN_I_PAN_ZZ*ddtheta1 - t0*(-ADE_DYN_C_TILT_Z*t5 + ADE_DYN_D3*(-t10*t80 - t76*t9) + ADE_DYN_I_TILT_XX*t25 + ADE_DYN_I_TILT_XY*t68 + ADE_DYN_I_TILT_XZ*ddtheta2 - dtheta2*t112 + t10*t116 - t117*t9 - t30*t55 - t7*t85) - t1*(ADE_DYN_C_TILT_Z*t83 + ADE_DYN_I_TILT_XY*t25 + ADE_DYN_I_TILT_YY*t68 + ADE_DYN_I_TILT_YZ*ddtheta2 + dtheta2*t84 + t107 + t11*t85 + t110 + t111 + t29*t55 - t82 - t86 - t87 + t89 - t91 - t92 + t93 - t94);
    tau[1] = ADE_DYN_C_TILT_X*t5 - ADE_DYN_C_TILT_Y*t83 + ADE_DYN_D3*t81 + ADE_DYN_I_TILT_XZ*t25 + ADE_DYN_I_TILT_YZ*t68 + ADE_DYN_I_TILT_ZZ*ddtheta2 - t10*t117 - t11*t112 - t116*t9 + t7*t84;
    tau[2] = -t107 - t110 - t111 + t82 + t86 + t87 - t89 + t91 + t92 - t93 + t94;
    tau[3] = t115;
}

static void bias_left(const ade_real q[4], const ade_real qd[4], ade_real payload_kg, ade_real h[4])
{
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real dtheta1 = qd[0];
    const ade_real dtheta2 = qd[1];
    const ade_real dtheta3 = qd[2];
    const ade_real dtheta4 = qd[3];
    const ade_real m_payload = payload_kg;
    const ade_real t0 = ADE_SIN(theta2);
    const ade_real t1 = ADE_DYN_M_TILT*dtheta2;
    const ade_real t2 = ADE_COS(theta2);
    const ade_real t3 = dtheta1*t2;
    const ade_real t4 = ADE_DYN_M_TILT*t3;
    const ade_real t5 = ADE_COS(theta3);
    const ade_real t6 = dtheta2*t5;
    const ade_real t7 = ADE_SIN(theta3);
    const ade_real t8 = dtheta1*t0;
    const ade_real t9 = t6 + t7*t8;
    const ade_real t10 = -t9;
    const ade_real t11 = dtheta3 + t3;
    const ade_real t12 = ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL;
    const ade_real t13 = ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t10 - t11*t12;
    const ade_real t14 = ADE_DYN_G*t2;
    const ade_real t15 = (dtheta1*dtheta1);
    const ade_real t16 = ADE_DYN_D3*t15;
    const ade_real t17 = ADE_DYN_D3*(dtheta2*dtheta2) + (t0*t0)*t16 + t14;
    const ade_real t18 = ADE_DYN_M_ROLL*t17;
    const ade_real t19 = dtheta2*t7;
    const ade_real t20 = -t19 + t5*t8;
    const ade_real t21 = ADE_DYN_C_ROLL_X*ADE_DYN_M_ROLL;
    const ade_real t22 = ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL;
    const ade_real t23 = t11*t21 - t20*t22;
    const ade_real t24 = dtheta3*t20 + t19*t3;
    const ade_real t25 = -t24;
    const ade_real t26 = ADE_DYN_M_TILT*t8;
    const ade_real t27 = ADE_DYN_C_TILT_X*t4 - ADE_DYN_C_TILT_Y*t26;
    const ade_real t28 = dtheta3*t10 + t3*t6;
    const ade_real t29 = ADE_DYN_M_TILT*t14;
    const ade_real t30 = ADE_COS(theta4);
    const ade_real t31 = ADE_DYN_TOOL_X*m_payload;
    const ade_real t32 = ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM + t31;
    const ade_real t33 = dtheta4 + t9;
    const ade_real t34 = ADE_DYN_C_FOREARM_Y*ADE_DYN_M_FOREARM + ADE_DYN_TOOL_Y*m_payload;
    const ade_real t35 = ADE_DYN_TOOL_Z*m_payload;
    const ade_real t36 = ADE_DYN_C_FOREARM_Z*ADE_DYN_M_FOREARM + t35;
    const ade_real t37 = ADE_SIN(theta4);
    const ade_real t38 = -t11*t30 + t20*t37;
    const ade_real t39 = -t33*t34 + t36*t38;
    const ade_real t40 = dtheta2*t8;
    const ade_real t41 = dtheta4*t38 - t28*t30 + t37*t40;
    const ade_real t42 = -t11*t37 - t20*t30;
    const ade_real t43 = -t32*t38 + t34*t42;
    const ade_real t44 = ADE_DYN_M_FOREARM + m_payload;
    const ade_real t45 = (t11*t11);
    const ade_real t46 = -ADE_DYN_A3*t10 + ADE_DYN_D4*t20;
    const ade_real t47 = ADE_DYN_D2*t15;
    const ade_real t48 = dtheta2*t3;
    const ade_real t49 = -ADE_R(2.0)*ADE_DYN_D3*t48 - t47;
    const ade_real t50 = ADE_DYN_G*t0;
    const ade_real t51 = t0*t16*t2 - t50;
    const ade_real t52 = t49*t7 + t5*t51;
    const ade_real t53 = -ADE_DYN_A3*t45 + ADE_DYN_D4*dtheta1*dtheta2*t0 + t10*t46 - t52;
    const ade_real t54 = ADE_DYN_A3*t11*t20 - ADE_DYN_A3*t25 + ADE_DYN_D4*t10*t11 + ADE_DYN_D4*t28 + t17;
    const ade_real t55 = -t30*t54 + t37*t53;
    const ade_real t56 = t24*t32 + t33*t39 - t36*t41 - t42*t43 + t44*t55;
    const ade_real t57 = t32*t33 - t36*t42;
    const ade_real t58 = -dtheta4*t42 + t28*t37 + t30*t40;
    const ade_real t59 = -t30*t53 - t37*t54;
    const ade_real t60 = -t24*t34 - t33*t57 + t36*t58 + t38*t43 + t44*t59;
    const ade_real t61 = t30*t56 + t37*t60;
    const ade_real t62 = ADE_DYN_M_TILT*t50;
    const ade_real t63 = -ADE_DYN_C_ROLL_X*ADE_DYN_M_ROLL*t10 + ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t20;
    const ade_real t64 = t49*t5 - t51*t7;
    const ade_real t65 = -t64;
    const ade_real t66 = ADE_DYN_A3*t40 + ADE_DYN_D4*t45 + t20*t46 + t64;
    const ade_real t67 = -t32*t58 + t34*t41 - t38*t39 + t42*t57 + t44*t66;
    const ade_real t68 = ADE_DYN_M_ROLL*t65 + t11*t13 - t20*t63 - t21*t40 - t22*t28 - t67;
    const ade_real t69 = -t52;
    const ade_real t70 = ADE_DYN_M_ROLL*t69;
    const ade_real t71 = -t30*t60 + t37*t56;
    const ade_real t72 = t10*t63 - t11*t23 + t12*t40 + t22*t25 + t70 + t71;
    const ade_real t73 = t5*t72 - t68*t7;
    const ade_real t74 = ADE_DYN_I_TILT_XY*t3;
    const ade_real t75 = -ADE_DYN_I_TILT_XX*t8 + ADE_DYN_I_TILT_XZ*dtheta2 - t74;
    const ade_real t76 = -ADE_DYN_I_TILT_XZ*t8 - ADE_DYN_I_TILT_YZ*t3 + ADE_DYN_I_TILT_ZZ*dtheta2;
    const ade_real t77 = ADE_DYN_M_TILT*t47;
    const ade_real t78 = ADE_DYN_M_ROLL*t65;
    const ade_real t79 = ADE_DYN_I_ROLL_XX*t20 + ADE_DYN_I_ROLL_XY*t10 + ADE_DYN_I_ROLL_XZ*t11;
    const ade_real t80 = ADE_DYN_I_ROLL_XY*t20 + ADE_DYN_I_ROLL_YY*t10 + ADE_DYN_I_ROLL_YZ*t11;
    const ade_real t81 = ADE_DYN_I_FOREARM_XZ - ADE_DYN_TOOL_Z*t31;
    const ade_real t82 = ADE_DYN_I_FOREARM_XY - ADE_DYN_TOOL_Y*t31;
    const ade_real t83 = (ADE_DYN_TOOL_Y*ADE_DYN_TOOL_Y)*m_payload;
    const ade_real t84 = (ADE_DYN_TOOL_Z*ADE_DYN_TOOL_Z)*m_payload;
    const ade_real t85 = ADE_DYN_I_FOREARM_XX + t83 + t84;
    const ade_real t86 = ADE_DYN_I_FOREARM_YZ - ADE_DYN_TOOL_Y*t35;
    const ade_real t87 = (ADE_DYN_TOOL_X*ADE_DYN_TOOL_X)*m_payload;
    const ade_real t88 = ADE_DYN_I_FOREARM_YY + t84 + t87;
    const ade_real t89 = t33*t86 + t38*t88 + t42*t82;
    const ade_real t90 = ADE_DYN_I_FOREARM_ZZ + t83 + t87;
    const ade_real t91 = t33*t90 + t38*t86 + t42*t81;
    const ade_real t92 = t24*t81 - t33*t89 + t34*t66 - t36*t55 + t38*t91 + t41*t85 + t58*t82;
    const ade_real t93 = t33*t81 + t38*t82 + t42*t85;
    const ade_real t94 = t24*t86 - t32*t66 + t33*t93 + t36*t59 + t41*t82 - t42*t91 + t58*t88;
    const ade_real t95 = ADE_DYN_A3*t67 - ADE_DYN_C_ROLL_X*t78 + ADE_DYN_C_ROLL_Y*t70 + ADE_DYN_D4*t71 - ADE_DYN_I_ROLL_XZ*t28 - ADE_DYN_I_ROLL_YZ*t25 + ADE_DYN_I_ROLL_ZZ*t40 + t10*t79 - t20*t80 + t30*t94 + t37*t92;
    const ade_real t96 = -ADE_DYN_I_TILT_XY*t8 - ADE_DYN_I_TILT_YY*t3 + ADE_DYN_I_TILT_YZ*dtheta2;
    const ade_real t97 = -t61;
    const ade_real t98 = ADE_DYN_I_ROLL_XZ*t20 + ADE_DYN_I_ROLL_YZ*t10 + ADE_DYN_I_ROLL_ZZ*t11;
    const ade_real t99 = t24*t90 + t32*t55 - t34*t59 - t38*t93 + t41*t81 + t42*t89 + t58*t86;
    const ade_real t100 = -ADE_DYN_A3*t97 - ADE_DYN_C_ROLL_X*t18 + ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t69 + ADE_DYN_I_ROLL_XY*t28 + ADE_DYN_I_ROLL_YY*t25 - ADE_DYN_I_ROLL_YZ*t40 + t11*t79 - t20*t98 - t99;
    const ade_real t101 = ADE_DYN_C_ROLL_Y*t18 - ADE_DYN_C_ROLL_Z*t78 + ADE_DYN_D4*t97 + ADE_DYN_I_ROLL_XX*t28 + ADE_DYN_I_ROLL_XY*t25 - ADE_DYN_I_ROLL_XZ*t40 + t10*t98 - t11*t80 - t30*t92 + t37*t94;
    h[0] = -ADE_DYN_D2*(-t0*(ADE_DYN_C_TILT_Z*t1*t3 + dtheta2*(-ADE_DYN_C_TILT_Y*t1 - ADE_DYN_C_TILT_Z*t4) + t10*t13 - t12*t28 - t18 - t20*t23 + t21*t25 + t27*t8 - t29 + t61) + t2*(ADE_DYN_C_TILT_Z*ADE_DYN_M_TILT*dtheta1*dtheta2*t0 - dtheta2*(ADE_DYN_C_TILT_X*t1 + ADE_DYN_C_TILT_Z*t26) - t27*t3 - t62 - t73)) - t0*(-ADE_DYN_C_TILT_Y*t77 + ADE_DYN_C_TILT_Z*ADE_DYN_G*ADE_DYN_M_TILT*t2 + ADE_DYN_D3*(-t5*t68 - t7*t72) - ADE_DYN_I_TILT_XX*t48 + ADE_DYN_I_TILT_XY*dtheta1*dtheta2*t0 - dtheta2*t96 + t100*t7 - t101*t5 - t3*t76) - t2*(ADE_DYN_C_TILT_X*t77 - ADE_DYN_C_TILT_Z*t62 + ADE_DYN_I_TILT_YY*t40 - dtheta2*t74 + dtheta2*t75 + t76*t8 + t95);
    h[1] = -ADE_DYN_C_TILT_X*t29 + ADE_DYN_C_TILT_Y*ADE_DYN_G*ADE_DYN_M_TILT*t0 + ADE_DYN_D3*t73 - ADE_DYN_I_TILT_XZ*dtheta2*t3 + ADE_DYN_I_TILT_YZ*dtheta1*dtheta2*t0 + dtheta1*t2*t75 - t100*t5 - t101*t7 - t8*t96;
    h[2] = -t95;
    h[3] = t99;
}

/* Lower triangle of M (row >= col), then mirrored into the upper triangle. */
static void mass_matrix_left(const ade_real q[4], ade_real payload_kg, ade_real M[16])
{
    int r, c;
    const ade_real theta2 = q[1];
    const ade_real theta3 = q[2];
    const ade_real theta4 = q[3];
    const ade_real m_payload = payload_kg;
    const ade_real t0 = ADE_SIN(theta2);
    const ade_real t1 = ADE_DYN_C_TILT_Z*ADE_DYN_M_TILT;
    const ade_real t2 = ADE_DYN_D2*t0;
    const ade_real t3 = ADE_DYN_M_ROLL*t2;
    const ade_real t4 = ADE_SIN(theta3);
    const ade_real t5 = t0*t4;
    const ade_real t6 = ADE_COS(theta3);
    const ade_real t7 = t0*t6;
    const ade_real t8 = ADE_SIN(theta4);
    const ade_real t9 = ADE_DYN_TOOL_Y*m_payload;
    const ade_real t10 = ADE_DYN_C_FOREARM_Y*ADE_DYN_M_FOREARM + t9;
    const ade_real t11 = ADE_DYN_C_FOREARM_Z*ADE_DYN_M_FOREARM + ADE_DYN_TOOL_Z*m_payload;
    const ade_real t12 = ADE_COS(theta2);
    const ade_real t13 = ADE_COS(theta4);
    const ade_real t14 = -t12*t13 + t7*t8;
    const ade_real t15 = ADE_DYN_M_FOREARM + m_payload;
    const ade_real t16 = ADE_DYN_A3*t5 + ADE_DYN_D4*t7 - t2;
    const ade_real t17 = ADE_DYN_D2*t12;
    const ade_real t18 = ADE_DYN_D3*t5 + t17*t6;
    const ade_real t19 = -ADE_DYN_D4*t12 + t18;
    const ade_real t20 = -t13*t19 - t16*t8;
    const ade_real t21 = -t10*t5 + t11*t14 + t15*t20;
    const ade_real t22 = ADE_DYN_TOOL_X*m_payload;
    const ade_real t23 = ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM + t22;
    const ade_real t24 = -t12*t8 - t13*t7;
    const ade_real t25 = -t13*t16 + t19*t8;
    const ade_real t26 = -t11*t24 + t15*t25 + t23*t5;
    const ade_real t27 = t13*t26 + t21*t8;
    const ade_real t28 = ADE_DYN_M_ROLL*t12;
    const ade_real t29 = ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL;
    const ade_real t30 = t17*t4;
    const ade_real t31 = ADE_DYN_D3*t7;
    const ade_real t32 = ADE_DYN_M_ROLL*(-t30 + t31);
    const ade_real t33 = -ADE_DYN_A3*t12 + t30 - t31;
    const ade_real t34 = t15*t33;
    const ade_real t35 = t10*t24;
    const ade_real t36 = ADE_DYN_C_ROLL_X*t28 + t14*t23 - t29*t7 + t32 - t34 - t35;
    const ade_real t37 = t13*t21 - t26*t8;
    const ade_real t38 = -ADE_DYN_C_ROLL_Y*t28 + ADE_DYN_M_ROLL*t18 - t29*t5 - t37;
    const ade_real t39 = -t36*t4 + t38*t6;
    const ade_real t40 = ADE_DYN_I_ROLL_ZZ*t12;
    const ade_real t41 = ADE_DYN_I_ROLL_XZ*t7;
    const ade_real t42 = ADE_DYN_I_ROLL_YZ*t5;
    const ade_real t43 = ADE_DYN_C_ROLL_X*t32;
    const ade_real t44 = ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t18;
    const ade_real t45 = ADE_DYN_A3*(t14*t23 - t34 - t35);
    const ade_real t46 = ADE_DYN_I_FOREARM_XZ - ADE_DYN_TOOL_Z*t22;
    const ade_real t47 = ADE_DYN_I_FOREARM_XY - ADE_DYN_TOOL_Y*t22;
    const ade_real t48 = (ADE_DYN_TOOL_Y*ADE_DYN_TOOL_Y)*m_payload;
    const ade_real t49 = (ADE_DYN_TOOL_Z*ADE_DYN_TOOL_Z)*m_payload;
    const ade_real t50 = ADE_DYN_I_FOREARM_XX + t48 + t49;
    const ade_real t51 = t10*t33 - t11*t25 + t14*t47 + t24*t50 + t46*t5;
    const ade_real t52 = t51*t8;
    const ade_real t53 = ADE_DYN_I_FOREARM_YZ - ADE_DYN_TOOL_Z*t9;
    const ade_real t54 = (ADE_DYN_TOOL_X*ADE_DYN_TOOL_X)*m_payload;
    const ade_real t55 = ADE_DYN_I_FOREARM_YY + t49 + t54;
    const ade_real t56 = t11*t20 + t14*t55 - t23*t33 + t24*t47 + t5*t53;
    const ade_real t57 = t13*t56;
    const ade_real t58 = -ADE_DYN_D4*t37;
    const ade_real t59 = -t27;
    const ade_real t60 = ADE_DYN_I_FOREARM_ZZ + t48 + t54;
    const ade_real t61 = -t10*t20 + t14*t53 + t23*t25 + t24*t46 + t5*t60;
    const ade_real t62 = -ADE_DYN_A3*t59 + ADE_DYN_C_ROLL_X*ADE_DYN_D2*ADE_DYN_M_ROLL*t0 + ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t18 + ADE_DYN_I_ROLL_XY*t0*t6 - ADE_DYN_I_ROLL_YY*t5 + ADE_DYN_I_ROLL_YZ*t12 - t61;
    const ade_real t63 = ADE_DYN_I_ROLL_XY*t4;
    const ade_real t64 = -ADE_DYN_C_ROLL_Y*t3 - ADE_DYN_C_ROLL_Z*t32 + ADE_DYN_D4*t59 + ADE_DYN_I_ROLL_XX*t0*t6 + ADE_DYN_I_ROLL_XZ*t12 - t0*t63 - t13*t51 + t56*t8;
    const ade_real t65 = ADE_DYN_M_ROLL*t4;
    const ade_real t66 = ADE_DYN_D3*t65;
    const ade_real t67 = ADE_DYN_D3*t4;
    const ade_real t68 = t4*t8;
    const ade_real t69 = t13*t4;
    const ade_real t70 = t10*t69 + t15*t67 + t23*t68;
    const ade_real t71 = t11*t13;
    const ade_real t72 = ADE_DYN_D3*t6;
    const ade_real t73 = ADE_DYN_A3*t6 - ADE_DYN_D4*t4;
    const ade_real t74 = -t13*t73 + t72*t8;
    const ade_real t75 = t15*t74 + t23*t6 - t4*t71;
    const ade_real t76 = -t13*t72 - t73*t8;
    const ade_real t77 = -t10*t6 - t11*t4*t8 + t15*t76;
    const ade_real t78 = t13*t77;
    const ade_real t79 = -t13*t75 - t77*t8;
    const ade_real t80 = -t10*t76 + t23*t74 + t46*t69 - t53*t68 + t6*t60;
    const ade_real t81 = t13*t47;
    const ade_real t82 = t11*t76 - t23*t67 + t4*t81 + t53*t6 - t55*t68;
    const ade_real t83 = t47*t8;
    const ade_real t84 = t10*t67 - t11*t74 - t4*t83 + t46*t6 + t50*t69;
    const ade_real t85 = ADE_DYN_D4*t15;
    M[0] = -ADE_DYN_D2*(-t0*(-ADE_DYN_C_ROLL_X*ADE_DYN_M_ROLL*t5 - ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t7 + ADE_DYN_M_TILT*t2 + t0*t1 + t27 + t3) + t12*(-ADE_DYN_M_TILT*t17 - t1*t12 - t39)) + ADE_DYN_I_PAN_ZZ - t0*(ADE_DYN_D3*(-t36*t6 - t38*t4) - ADE_DYN_I_TILT_XX*t0 - ADE_DYN_I_TILT_XY*t12 - t1*t2 + t4*t62 - t6*t64) - t12*(-ADE_DYN_I_TILT_XY*t0 - ADE_DYN_I_TILT_YY*t12 - t1*t17 - t40 - t41 + t42 - t43 + t44 - t45 + t52 + t57 + t58);
    M[4] = ADE_DYN_C_TILT_X*ADE_DYN_D2*ADE_DYN_M_TILT*t0 + ADE_DYN_C_TILT_Y*ADE_DYN_D2*ADE_DYN_M_TILT*t12 + ADE_DYN_D3*t39 - ADE_DYN_I_TILT_XZ*t0 - ADE_DYN_I_TILT_YZ*t12 - t4*t64 - t6*t62;
    M[5] = -ADE_DYN_D3*(t4*(ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t4 - t66 - t70) - t6*(ADE_DYN_D3*ADE_DYN_M_ROLL*t6 - t29*t6 + t75*t8 - t78)) + ADE_DYN_I_TILT_ZZ - t4*(ADE_DYN_C_ROLL_Z*ADE_DYN_D3*t65 + ADE_DYN_D4*t79 - ADE_DYN_I_ROLL_XX*t4 - ADE_DYN_I_ROLL_XY*t6 - t13*t84 + t8*t82) - t6*(-ADE_DYN_A3*t79 + ADE_DYN_C_ROLL_Z*ADE_DYN_D3*ADE_DYN_M_ROLL*t6 - ADE_DYN_I_ROLL_YY*t6 - t63 - t80);
    M[8] = t40 + t41 - t42 + t43 - t44 + t45 - t52 - t57 - t58;
    M[9] = -ADE_DYN_A3*t70 - ADE_DYN_C_ROLL_X*t66 - ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t72 - ADE_DYN_D4*(t75*t8 - t78) - ADE_DYN_I_ROLL_XZ*t4 - ADE_DYN_I_ROLL_YZ*t6 - t13*t82 - t8*t84;
    M[10] = ADE_DYN_A3*(ADE_DYN_A3*t15 + t10*t8 - t13*t23) - ADE_DYN_D4*(-t13*(t13*t85 - t71) + t8*(t11*t8 - t8*t85)) + ADE_DYN_I_ROLL_ZZ - t13*(ADE_DYN_A3*t23 + ADE_DYN_D4*t71 - t13*t55 - t83) - t8*(-ADE_DYN_A3*t10 + ADE_DYN_D4*t11*t8 - t50*t8 - t81);
    M[12] = t61;
    M[13] = t80;
    M[14] = -ADE_DYN_D4*t10*t13 - ADE_DYN_D4*t23*t8 - t13*t53 - t46*t8;
    M[15] = t60;

    for (r = 0; r < 4; ++r) {
        for (c = r + 1; c < 4; ++c) {
            M[4 * r + c] = M[4 * c + r];
        }
    }
}

/* M of ``arm`` (with payload), in the arm's own joint space: S M_left(S q) S for the right arm. */
static void mass_matrix_arm(ade_arm arm, const ade_real q[4], ade_real payload_kg, ade_real M[16])
{
    ade_real ql[4];
    to_left(arm, q, ql);
    mass_matrix_left(ql, payload_kg, M);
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
    ade_real ql[4], qdl[4], qddl[4], out[4];
    if (!arm_ok(arm) || q == NULL || qd == NULL || qdd == NULL || tau == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4) || !all_finite(qd, 4) || !all_finite(qdd, 4) || !ADE_ISFINITE(payload_kg)) {
        return ADE_E_NONFINITE;
    }
    if (payload_kg < ADE_R(0.0)) {
        return ADE_E_ARG;
    }
    to_left(arm, q, ql);
    to_left(arm, qd, qdl);
    to_left(arm, qdd, qddl);
    inverse_dynamics_left(ql, qdl, qddl, payload_kg, out);
    mirror_vec(arm, out);
    if (!all_finite(out, 4)) {
        return ADE_E_NONFINITE;
    }
    copy_n(tau, out, 4);
    return ADE_OK;
}

ade_status ade_mass_matrix(ade_arm arm, const ade_real q[4], ade_real M[16])
{
    ade_real out[16];
    if (!arm_ok(arm) || q == NULL || M == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4)) {
        return ADE_E_NONFINITE;
    }
    mass_matrix_arm(arm, q, ADE_R(0.0), out);
    copy_n(M, out, 16);
    return ADE_OK;
}

ade_status ade_bias(ade_arm arm, const ade_real q[4], const ade_real qd[4], ade_real payload_kg, ade_real h[4])
{
    ade_real ql[4], qdl[4], out[4];
    if (!arm_ok(arm) || q == NULL || qd == NULL || h == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4) || !all_finite(qd, 4) || !ADE_ISFINITE(payload_kg)) {
        return ADE_E_NONFINITE;
    }
    if (payload_kg < ADE_R(0.0)) {
        return ADE_E_ARG;
    }
    to_left(arm, q, ql);
    to_left(arm, qd, qdl);
    bias_left(ql, qdl, payload_kg, out);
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
    ade_real ql[4], qdl[4], h[4], M[16], x[4];
    int i;
    if (!arm_ok(arm) || q == NULL || qd == NULL || tau == NULL || qdd == NULL) {
        return ADE_E_ARG;
    }
    if (!all_finite(q, 4) || !all_finite(qd, 4) || !all_finite(tau, 4) || !ADE_ISFINITE(payload_kg)) {
        return ADE_E_NONFINITE;
    }
    if (payload_kg < ADE_R(0.0)) {
        return ADE_E_ARG;
    }
    to_left(arm, q, ql);
    to_left(arm, qd, qdl);
    bias_left(ql, qdl, payload_kg, h);
    mirror_vec(arm, h);
    mass_matrix_arm(arm, q, payload_kg, M);
    for (i = 0; i < 4; ++i) {
        x[i] = tau[i] - h[i];
    }
    if (!cholesky_solve(M, x) || !all_finite(x, 4)) {
        return ADE_E_NONFINITE;
    }
    copy_n(qdd, x, 4);
    return ADE_OK;
}
