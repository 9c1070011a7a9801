/*
 * ade_dynamics.c -- rigid-body dynamics of the two 4-DOF ADE arms (IntRoLab Johnny-0).
 *
 * GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/ade_dynamics.c.j2).
 * Generator: derive 0.1.0 / codegen c-3
 * Model data (derive/data/model.toml) sha256: ebaefc23cfe5b312d2d2f5c89bc836944f0d140ca80da9a9e72098f93368a729
 *
 * Bodies: the left arm's recursive Newton-Euler expressions (derive/symbolic/dynamics.py) after
 * common-subexpression elimination (t<n>: shared subexpressions, 294 in all). The right arm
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
    const ade_real t34 = ddtheta4 + t26;
    const ade_real t35 = ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM;
    const ade_real t36 = dtheta4 + t12;
    const ade_real t37 = ADE_DYN_C_FOREARM_Y*ADE_DYN_M_FOREARM + ADE_DYN_TOOL_Y*m_payload;
    const ade_real t38 = ADE_DYN_TOOL_Z*m_payload;
    const ade_real t39 = ADE_DYN_C_FOREARM_Z*ADE_DYN_M_FOREARM + t38;
    const ade_real t40 = ADE_SIN(theta4);
    const ade_real t41 = -t14*t33 + t20*t40;
    const ade_real t42 = -t36*t37 + t39*t41;
    const ade_real t43 = ddtheta1*t1;
    const ade_real t44 = -dtheta2*t11 + t43;
    const ade_real t45 = ddtheta3 + t44;
    const ade_real t46 = dtheta4*t41 - t32*t33 - t40*t45;
    const ade_real t47 = -t14*t40 - t20*t33;
    const ade_real t48 = -t35*t41 + t37*t47;
    const ade_real t49 = ADE_DYN_M_FOREARM + m_payload;
    const ade_real t50 = (t14*t14);
    const ade_real t51 = -ADE_DYN_A3*t13 + ADE_DYN_D4*t20;
    const ade_real t52 = ADE_DYN_D2*t43 + ADE_DYN_G*t0;
    const ade_real t53 = -ADE_DYN_D3*ddtheta2 + ADE_DYN_D3*t0*t1*t17 - t52;
    const ade_real t54 = ADE_DYN_D2*t17;
    const ade_real t55 = -ADE_DYN_D3*t24 + ADE_DYN_D3*t25 - t54;
    const ade_real t56 = t10*t55 + t53*t9;
    const ade_real t57 = -ADE_DYN_A3*t50 - ADE_DYN_D4*t45 + t13*t51 - t56;
    const ade_real t58 = ADE_DYN_A3*t14*t20 - ADE_DYN_A3*t27 + ADE_DYN_D4*t13*t14 + ADE_DYN_D4*t32 + t18;
    const ade_real t59 = -t33*t58 + t40*t57;
    const ade_real t60 = t34*t35 + t36*t42 - t39*t46 - t47*t48 + t49*t59;
    const ade_real t61 = t35*t36 - t39*t47;
    const ade_real t62 = -dtheta4*t47 + t32*t40 - t33*t45;
    const ade_real t63 = -t33*t57 - t40*t58;
    const ade_real t64 = -t34*t37 - t36*t61 + t39*t62 + t41*t48 + t49*t63;
    const ade_real t65 = t33*t60 + t40*t64;
    const ade_real t66 = -t52;
    const ade_real t67 = -t44;
    const ade_real t68 = -ADE_DYN_C_ROLL_X*ADE_DYN_M_ROLL*t13 + ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t20;
    const ade_real t69 = -t10*t53 + t55*t9;
    const ade_real t70 = -ADE_DYN_M_ROLL*t69;
    const ade_real t71 = t47*t61;
    const ade_real t72 = t37*t46;
    const ade_real t73 = -ADE_DYN_A3*t45 + ADE_DYN_D4*t50 + t20*t51 + t69;
    const ade_real t74 = t49*t73;
    const ade_real t75 = t14*t16 - t20*t68 + t21*t45 - t22*t32 + t35*t62 + t41*t42 + t70 - t71 - t72 - t74;
    const ade_real t76 = -t56;
    const ade_real t77 = ADE_DYN_M_ROLL*t76;
    const ade_real t78 = t33*t64;
    const ade_real t79 = t13*t68 - t14*t23 - t15*t45 + t22*t27 + t40*t60 + t77 - t78;
    const ade_real t80 = -t10*t75 + t79*t9;
    const ade_real t81 = ADE_DYN_I_ROLL_ZZ*t45;
    const ade_real t82 = ADE_DYN_M_TILT*t66;
    const ade_real t83 = -ADE_DYN_I_TILT_XX*t11 - ADE_DYN_I_TILT_XY*t7 + ADE_DYN_I_TILT_XZ*dtheta2;
    const ade_real t84 = -ADE_DYN_I_TILT_XZ*t11 - ADE_DYN_I_TILT_YZ*t7 + ADE_DYN_I_TILT_ZZ*dtheta2;
    const ade_real t85 = ADE_DYN_I_ROLL_YZ*t27;
    const ade_real t86 = ADE_DYN_I_ROLL_XZ*t32;
    const ade_real t87 = ADE_DYN_I_ROLL_XX*t20 + ADE_DYN_I_ROLL_XY*t13 + ADE_DYN_I_ROLL_XZ*t14;
    const ade_real t88 = t13*t87;
    const ade_real t89 = ADE_DYN_I_ROLL_XY*t20 + ADE_DYN_I_ROLL_YY*t13 + ADE_DYN_I_ROLL_YZ*t14;
    const ade_real t90 = t20*t89;
    const ade_real t91 = ADE_DYN_C_ROLL_X*t70;
    const ade_real t92 = ADE_DYN_C_ROLL_Y*t77;
    const ade_real t93 = ADE_DYN_A3*(ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM*t62 + t41*t42 - t71 - t72 - t74);
    const ade_real t94 = ADE_DYN_I_FOREARM_YZ - ADE_DYN_TOOL_Y*t38;
    const ade_real t95 = (ADE_DYN_TOOL_Z*ADE_DYN_TOOL_Z)*m_payload;
    const ade_real t96 = ADE_DYN_I_FOREARM_YY + t95;
    const ade_real t97 = (ADE_DYN_TOOL_Y*ADE_DYN_TOOL_Y)*m_payload;
    const ade_real t98 = ADE_DYN_I_FOREARM_XX + t95 + t97;
    const ade_real t99 = ADE_DYN_I_FOREARM_XY*t41 + ADE_DYN_I_FOREARM_XZ*t36 + t47*t98;
    const ade_real t100 = ADE_DYN_I_FOREARM_ZZ + t97;
    const ade_real t101 = ADE_DYN_I_FOREARM_XZ*t47 + t100*t36 + t41*t94;
    const ade_real t102 = ADE_DYN_I_FOREARM_XY*t46 - t101*t47 + t34*t94 - t35*t73 + t36*t99 + t39*t63 + t62*t96;
    const ade_real t103 = t102*t33;
    const ade_real t104 = ADE_DYN_I_FOREARM_XY*t47 + t36*t94 + t41*t96;
    const ade_real t105 = ADE_DYN_I_FOREARM_XY*t62 + ADE_DYN_I_FOREARM_XZ*t34 + t101*t41 - t104*t36 + t37*t73 - t39*t59 + t46*t98;
    const ade_real t106 = t105*t40;
    const ade_real t107 = ADE_DYN_D4*(t40*t60 - t78);
    const ade_real t108 = -ADE_DYN_I_TILT_XY*t11 - ADE_DYN_I_TILT_YY*t7 + ADE_DYN_I_TILT_YZ*dtheta2;
    const ade_real t109 = -t65;
    const ade_real t110 = ADE_DYN_I_ROLL_XZ*t20 + ADE_DYN_I_ROLL_YZ*t13 + ADE_DYN_I_ROLL_ZZ*t14;
    const ade_real t111 = ADE_DYN_I_FOREARM_XZ*t46 + t100*t34 + t104*t47 + t35*t59 - t37*t63 - t41*t99 + t62*t94;
    const ade_real t112 = -ADE_DYN_A3*t109 - ADE_DYN_C_ROLL_X*t19 + ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t76 + ADE_DYN_I_ROLL_XY*t32 + ADE_DYN_I_ROLL_YY*t27 + ADE_DYN_I_ROLL_YZ*t45 - t110*t20 - t111 + t14*t87;
    const ade_real t113 = ADE_DYN_C_ROLL_Y*t19 - ADE_DYN_C_ROLL_Z*t70 + ADE_DYN_D4*t109 + ADE_DYN_I_ROLL_XX*t32 + ADE_DYN_I_ROLL_XY*t27 + ADE_DYN_I_ROLL_XZ*t45 + t102*t40 - t105*t33 + t110*t13 - t14*t89;
    tau[0] = -ADE_DYN_D2*(-t0*(ADE_DYN_C_TILT_X*t28 + dtheta2*(-ADE_DYN_C_TILT_Y*t6 - t7*t8) + t11*t31 + t13*t16 - t15*t32 - t19 - t20*t23 + t21*t27 - t25*t8 + t5 + t65) + t1*(-ADE_DYN_C_TILT_Y*t28 + ADE_DYN_C_TILT_Z*ADE_DYN_M_TILT*t67 + ADE_DYN_M_TILT*t66 - dtheta2*(ADE_DYN_C_TILT_X*t6 + t11*t8) - t31*t7 - t80)) + ADE_DYN_I_PAN_ZZ*ddtheta1 - t0*(-ADE_DYN_C_TILT_Z*t5 + ADE_DYN_D3*(-t10*t79 - t75*t9) + ADE_DYN_I_TILT_XX*t25 + ADE_DYN_I_TILT_XY*t67 + ADE_DYN_I_TILT_XZ*ddtheta2 - dtheta2*t108 + t10*t112 - t113*t9 - t30*t54 - t7*t84) - t1*(ADE_DYN_C_TILT_Z*t82 + ADE_DYN_I_TILT_XY*t25 + ADE_DYN_I_TILT_YY*t67 + ADE_DYN_I_TILT_YZ*ddtheta2 + dtheta2*t83 + t103 + t106 + t107 + t11*t84 + t29*t54 - t81 - t85 - t86 + t88 - t90 - t91 + t92 - t93);
    tau[1] = ADE_DYN_C_TILT_X*t5 - ADE_DYN_C_TILT_Y*t82 + ADE_DYN_D3*t80 + ADE_DYN_I_TILT_XZ*t25 + ADE_DYN_I_TILT_YZ*t67 + ADE_DYN_I_TILT_ZZ*ddtheta2 - t10*t113 - t108*t11 - t112*t9 + t7*t83;
    tau[2] = -t103 - t106 - t107 + t81 + t85 + t86 - t88 + t90 + t91 - t92 + t93;
    tau[3] = t111;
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
    const ade_real t31 = ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM;
    const ade_real t32 = dtheta4 + t9;
    const ade_real t33 = ADE_DYN_C_FOREARM_Y*ADE_DYN_M_FOREARM + ADE_DYN_TOOL_Y*m_payload;
    const ade_real t34 = ADE_DYN_TOOL_Z*m_payload;
    const ade_real t35 = ADE_DYN_C_FOREARM_Z*ADE_DYN_M_FOREARM + t34;
    const ade_real t36 = ADE_SIN(theta4);
    const ade_real t37 = -t11*t30 + t20*t36;
    const ade_real t38 = -t32*t33 + t35*t37;
    const ade_real t39 = dtheta2*t8;
    const ade_real t40 = dtheta4*t37 - t28*t30 + t36*t39;
    const ade_real t41 = -t11*t36 - t20*t30;
    const ade_real t42 = -t31*t37 + t33*t41;
    const ade_real t43 = ADE_DYN_M_FOREARM + m_payload;
    const ade_real t44 = (t11*t11);
    const ade_real t45 = -ADE_DYN_A3*t10 + ADE_DYN_D4*t20;
    const ade_real t46 = ADE_DYN_D2*t15;
    const ade_real t47 = dtheta2*t3;
    const ade_real t48 = -ADE_R(2.0)*ADE_DYN_D3*t47 - t46;
    const ade_real t49 = ADE_DYN_G*t0;
    const ade_real t50 = t0*t16*t2 - t49;
    const ade_real t51 = t48*t7 + t5*t50;
    const ade_real t52 = -ADE_DYN_A3*t44 + ADE_DYN_D4*dtheta1*dtheta2*t0 + t10*t45 - t51;
    const ade_real t53 = ADE_DYN_A3*t11*t20 - ADE_DYN_A3*t25 + ADE_DYN_D4*t10*t11 + ADE_DYN_D4*t28 + t17;
    const ade_real t54 = -t30*t53 + t36*t52;
    const ade_real t55 = t24*t31 + t32*t38 - t35*t40 - t41*t42 + t43*t54;
    const ade_real t56 = t31*t32 - t35*t41;
    const ade_real t57 = -dtheta4*t41 + t28*t36 + t30*t39;
    const ade_real t58 = -t30*t52 - t36*t53;
    const ade_real t59 = -t24*t33 - t32*t56 + t35*t57 + t37*t42 + t43*t58;
    const ade_real t60 = t30*t55 + t36*t59;
    const ade_real t61 = ADE_DYN_M_TILT*t49;
    const ade_real t62 = -ADE_DYN_C_ROLL_X*ADE_DYN_M_ROLL*t10 + ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t20;
    const ade_real t63 = t48*t5 - t50*t7;
    const ade_real t64 = -t63;
    const ade_real t65 = ADE_DYN_A3*t39 + ADE_DYN_D4*t44 + t20*t45 + t63;
    const ade_real t66 = -ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM*t57 + t33*t40 - t37*t38 + t41*t56 + t43*t65;
    const ade_real t67 = ADE_DYN_M_ROLL*t64 + t11*t13 - t20*t62 - t21*t39 - t22*t28 - t66;
    const ade_real t68 = -t51;
    const ade_real t69 = ADE_DYN_M_ROLL*t68;
    const ade_real t70 = t30*t59;
    const ade_real t71 = t10*t62 - t11*t23 + t12*t39 + t22*t25 + t36*t55 + t69 - t70;
    const ade_real t72 = t5*t71 - t67*t7;
    const ade_real t73 = ADE_DYN_I_TILT_XY*t3;
    const ade_real t74 = -ADE_DYN_I_TILT_XX*t8 + ADE_DYN_I_TILT_XZ*dtheta2 - t73;
    const ade_real t75 = -ADE_DYN_I_TILT_XZ*t8 - ADE_DYN_I_TILT_YZ*t3 + ADE_DYN_I_TILT_ZZ*dtheta2;
    const ade_real t76 = ADE_DYN_M_TILT*t46;
    const ade_real t77 = ADE_DYN_M_ROLL*t64;
    const ade_real t78 = ADE_DYN_I_ROLL_XX*t20 + ADE_DYN_I_ROLL_XY*t10 + ADE_DYN_I_ROLL_XZ*t11;
    const ade_real t79 = ADE_DYN_I_ROLL_XY*t20 + ADE_DYN_I_ROLL_YY*t10 + ADE_DYN_I_ROLL_YZ*t11;
    const ade_real t80 = ADE_DYN_I_FOREARM_YZ - ADE_DYN_TOOL_Y*t34;
    const ade_real t81 = (ADE_DYN_TOOL_Z*ADE_DYN_TOOL_Z)*m_payload;
    const ade_real t82 = ADE_DYN_I_FOREARM_YY + t81;
    const ade_real t83 = (ADE_DYN_TOOL_Y*ADE_DYN_TOOL_Y)*m_payload;
    const ade_real t84 = ADE_DYN_I_FOREARM_XX + t81 + t83;
    const ade_real t85 = ADE_DYN_I_FOREARM_XY*t37 + ADE_DYN_I_FOREARM_XZ*t32 + t41*t84;
    const ade_real t86 = ADE_DYN_I_FOREARM_ZZ + t83;
    const ade_real t87 = ADE_DYN_I_FOREARM_XZ*t41 + t32*t86 + t37*t80;
    const ade_real t88 = ADE_DYN_I_FOREARM_XY*t40 + t24*t80 - t31*t65 + t32*t85 + t35*t58 - t41*t87 + t57*t82;
    const ade_real t89 = ADE_DYN_I_FOREARM_XY*t41 + t32*t80 + t37*t82;
    const ade_real t90 = ADE_DYN_I_FOREARM_XY*t57 + ADE_DYN_I_FOREARM_XZ*t24 - t32*t89 + t33*t65 - t35*t54 + t37*t87 + t40*t84;
    const ade_real t91 = ADE_DYN_A3*t66 - ADE_DYN_C_ROLL_X*t77 + ADE_DYN_C_ROLL_Y*t69 + ADE_DYN_D4*(t36*t55 - t70) - ADE_DYN_I_ROLL_XZ*t28 - ADE_DYN_I_ROLL_YZ*t25 + ADE_DYN_I_ROLL_ZZ*t39 + t10*t78 - t20*t79 + t30*t88 + t36*t90;
    const ade_real t92 = -ADE_DYN_I_TILT_XY*t8 - ADE_DYN_I_TILT_YY*t3 + ADE_DYN_I_TILT_YZ*dtheta2;
    const ade_real t93 = -t60;
    const ade_real t94 = ADE_DYN_I_ROLL_XZ*t20 + ADE_DYN_I_ROLL_YZ*t10 + ADE_DYN_I_ROLL_ZZ*t11;
    const ade_real t95 = ADE_DYN_I_FOREARM_XZ*t40 + t24*t86 + t31*t54 - t33*t58 - t37*t85 + t41*t89 + t57*t80;
    const ade_real t96 = -ADE_DYN_A3*t93 - ADE_DYN_C_ROLL_X*t18 + ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t68 + ADE_DYN_I_ROLL_XY*t28 + ADE_DYN_I_ROLL_YY*t25 - ADE_DYN_I_ROLL_YZ*t39 + t11*t78 - t20*t94 - t95;
    const ade_real t97 = ADE_DYN_C_ROLL_Y*t18 - ADE_DYN_C_ROLL_Z*t77 + ADE_DYN_D4*t93 + ADE_DYN_I_ROLL_XX*t28 + ADE_DYN_I_ROLL_XY*t25 - ADE_DYN_I_ROLL_XZ*t39 + t10*t94 - t11*t79 - t30*t90 + t36*t88;
    h[0] = -ADE_DYN_D2*(-t0*(ADE_DYN_C_TILT_Z*t1*t3 + dtheta2*(-ADE_DYN_C_TILT_Y*t1 - ADE_DYN_C_TILT_Z*t4) + t10*t13 - t12*t28 - t18 - t20*t23 + t21*t25 + t27*t8 - t29 + t60) + t2*(ADE_DYN_C_TILT_Z*ADE_DYN_M_TILT*dtheta1*dtheta2*t0 - dtheta2*(ADE_DYN_C_TILT_X*t1 + ADE_DYN_C_TILT_Z*t26) - t27*t3 - t61 - t72)) - t0*(-ADE_DYN_C_TILT_Y*t76 + ADE_DYN_C_TILT_Z*ADE_DYN_G*ADE_DYN_M_TILT*t2 + ADE_DYN_D3*(-t5*t67 - t7*t71) - ADE_DYN_I_TILT_XX*t47 + ADE_DYN_I_TILT_XY*dtheta1*dtheta2*t0 - dtheta2*t92 - t3*t75 - t5*t97 + t7*t96) - t2*(ADE_DYN_C_TILT_X*t76 - ADE_DYN_C_TILT_Z*t61 + ADE_DYN_I_TILT_YY*t39 - dtheta2*t73 + dtheta2*t74 + t75*t8 + t91);
    h[1] = -ADE_DYN_C_TILT_X*t29 + ADE_DYN_C_TILT_Y*ADE_DYN_G*ADE_DYN_M_TILT*t0 + ADE_DYN_D3*t72 - ADE_DYN_I_TILT_XZ*dtheta2*t3 + ADE_DYN_I_TILT_YZ*dtheta1*dtheta2*t0 + dtheta1*t2*t74 - t5*t96 - t7*t97 - t8*t92;
    h[2] = -t91;
    h[3] = t95;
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
    const ade_real t8 = ADE_COS(theta4);
    const ade_real t9 = ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM;
    const ade_real t10 = ADE_DYN_C_FOREARM_Z*ADE_DYN_M_FOREARM + ADE_DYN_TOOL_Z*m_payload;
    const ade_real t11 = ADE_SIN(theta4);
    const ade_real t12 = ADE_COS(theta2);
    const ade_real t13 = -t11*t12 - t7*t8;
    const ade_real t14 = ADE_DYN_M_FOREARM + m_payload;
    const ade_real t15 = ADE_DYN_A3*t5 + ADE_DYN_D4*t7 - t2;
    const ade_real t16 = ADE_DYN_D2*t12;
    const ade_real t17 = ADE_DYN_D3*t5 + t16*t6;
    const ade_real t18 = -ADE_DYN_D4*t12 + t17;
    const ade_real t19 = t11*t18 - t15*t8;
    const ade_real t20 = -t10*t13 + t14*t19 + t5*t9;
    const ade_real t21 = ADE_DYN_TOOL_Y*m_payload;
    const ade_real t22 = ADE_DYN_C_FOREARM_Y*ADE_DYN_M_FOREARM + t21;
    const ade_real t23 = t11*t7 - t12*t8;
    const ade_real t24 = -t11*t15 - t18*t8;
    const ade_real t25 = t10*t23 + t14*t24 - t22*t5;
    const ade_real t26 = t11*t25 + t20*t8;
    const ade_real t27 = ADE_DYN_M_ROLL*t12;
    const ade_real t28 = ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL;
    const ade_real t29 = t16*t4;
    const ade_real t30 = ADE_DYN_D3*t7;
    const ade_real t31 = ADE_DYN_M_ROLL*(-t29 + t30);
    const ade_real t32 = -ADE_DYN_A3*t12 + t29 - t30;
    const ade_real t33 = t14*t32;
    const ade_real t34 = t13*t22;
    const ade_real t35 = ADE_DYN_C_ROLL_X*t27 + t23*t9 - t28*t7 + t31 - t33 - t34;
    const ade_real t36 = -t11*t20 + t25*t8;
    const ade_real t37 = -ADE_DYN_C_ROLL_Y*t27 + ADE_DYN_M_ROLL*t17 - t28*t5 - t36;
    const ade_real t38 = -t35*t4 + t37*t6;
    const ade_real t39 = ADE_DYN_I_ROLL_ZZ*t12;
    const ade_real t40 = ADE_DYN_I_ROLL_XZ*t7;
    const ade_real t41 = ADE_DYN_I_ROLL_YZ*t5;
    const ade_real t42 = ADE_DYN_C_ROLL_X*t31;
    const ade_real t43 = ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t17;
    const ade_real t44 = ADE_DYN_A3*(ADE_DYN_C_FOREARM_X*ADE_DYN_M_FOREARM*t23 - t33 - t34);
    const ade_real t45 = ADE_DYN_I_FOREARM_YZ - ADE_DYN_TOOL_Z*t21;
    const ade_real t46 = (ADE_DYN_TOOL_Z*ADE_DYN_TOOL_Z)*m_payload;
    const ade_real t47 = ADE_DYN_I_FOREARM_YY + t46;
    const ade_real t48 = ADE_DYN_I_FOREARM_XY*t13 + t10*t24 + t23*t47 - t32*t9 + t45*t5;
    const ade_real t49 = t48*t8;
    const ade_real t50 = (ADE_DYN_TOOL_Y*ADE_DYN_TOOL_Y)*m_payload;
    const ade_real t51 = ADE_DYN_I_FOREARM_XX + t46 + t50;
    const ade_real t52 = ADE_DYN_I_FOREARM_XY*t23 + ADE_DYN_I_FOREARM_XZ*t5 - t10*t19 + t13*t51 + t22*t32;
    const ade_real t53 = t11*t52;
    const ade_real t54 = -ADE_DYN_D4*t36;
    const ade_real t55 = -t26;
    const ade_real t56 = ADE_DYN_I_FOREARM_ZZ + t50;
    const ade_real t57 = ADE_DYN_I_FOREARM_XZ*t13 + t19*t9 - t22*t24 + t23*t45 + t5*t56;
    const ade_real t58 = -ADE_DYN_A3*t55 + ADE_DYN_C_ROLL_X*ADE_DYN_D2*ADE_DYN_M_ROLL*t0 + ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t17 + ADE_DYN_I_ROLL_XY*t0*t6 - ADE_DYN_I_ROLL_YY*t5 + ADE_DYN_I_ROLL_YZ*t12 - t57;
    const ade_real t59 = ADE_DYN_I_ROLL_XY*t4;
    const ade_real t60 = -ADE_DYN_C_ROLL_Y*t3 - ADE_DYN_C_ROLL_Z*t31 + ADE_DYN_D4*t55 + ADE_DYN_I_ROLL_XX*t0*t6 + ADE_DYN_I_ROLL_XZ*t12 - t0*t59 + t11*t48 - t52*t8;
    const ade_real t61 = ADE_DYN_M_ROLL*t4;
    const ade_real t62 = ADE_DYN_D3*t61;
    const ade_real t63 = ADE_DYN_D3*t4;
    const ade_real t64 = t11*t4;
    const ade_real t65 = t4*t8;
    const ade_real t66 = t14*t63 + t22*t65 + t64*t9;
    const ade_real t67 = t10*t8;
    const ade_real t68 = ADE_DYN_D3*t6;
    const ade_real t69 = ADE_DYN_A3*t6 - ADE_DYN_D4*t4;
    const ade_real t70 = t11*t68 - t69*t8;
    const ade_real t71 = t14*t70 - t4*t67 + t6*t9;
    const ade_real t72 = -t11*t69 - t68*t8;
    const ade_real t73 = -t10*t11*t4 + t14*t72 - t22*t6;
    const ade_real t74 = -t11*t71 + t73*t8;
    const ade_real t75 = -t11*t73 - t71*t8;
    const ade_real t76 = ADE_DYN_I_FOREARM_XZ*t65 - t22*t72 - t45*t64 + t56*t6 + t70*t9;
    const ade_real t77 = ADE_DYN_I_FOREARM_XY*t8;
    const ade_real t78 = t10*t72 + t4*t77 + t45*t6 - t47*t64 - t63*t9;
    const ade_real t79 = ADE_DYN_I_FOREARM_XY*t11;
    const ade_real t80 = ADE_DYN_I_FOREARM_XZ*t6 - t10*t70 + t22*t63 - t4*t79 + t51*t65;
    const ade_real t81 = ADE_DYN_D4*t14;
    M[0] = -ADE_DYN_D2*(-t0*(-ADE_DYN_C_ROLL_X*ADE_DYN_M_ROLL*t5 - ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t7 + ADE_DYN_M_TILT*t2 + t0*t1 + t26 + t3) + t12*(-ADE_DYN_M_TILT*t16 - t1*t12 - t38)) + ADE_DYN_I_PAN_ZZ - t0*(ADE_DYN_D3*(-t35*t6 - t37*t4) - ADE_DYN_I_TILT_XX*t0 - ADE_DYN_I_TILT_XY*t12 - t1*t2 + t4*t58 - t6*t60) - t12*(-ADE_DYN_I_TILT_XY*t0 - ADE_DYN_I_TILT_YY*t12 - t1*t16 - t39 - t40 + t41 - t42 + t43 - t44 + t49 + t53 + t54);
    M[4] = ADE_DYN_C_TILT_X*ADE_DYN_D2*ADE_DYN_M_TILT*t0 + ADE_DYN_C_TILT_Y*ADE_DYN_D2*ADE_DYN_M_TILT*t12 + ADE_DYN_D3*t38 - ADE_DYN_I_TILT_XZ*t0 - ADE_DYN_I_TILT_YZ*t12 - t4*t60 - t58*t6;
    M[5] = -ADE_DYN_D3*(t4*(ADE_DYN_C_ROLL_Z*ADE_DYN_M_ROLL*t4 - t62 - t66) - t6*(ADE_DYN_D3*ADE_DYN_M_ROLL*t6 - t28*t6 - t74)) + ADE_DYN_I_TILT_ZZ - t4*(ADE_DYN_C_ROLL_Z*ADE_DYN_D3*t61 + ADE_DYN_D4*t75 - ADE_DYN_I_ROLL_XX*t4 - ADE_DYN_I_ROLL_XY*t6 + t11*t78 - t8*t80) - t6*(-ADE_DYN_A3*t75 + ADE_DYN_C_ROLL_Z*ADE_DYN_D3*ADE_DYN_M_ROLL*t6 - ADE_DYN_I_ROLL_YY*t6 - t59 - t76);
    M[8] = t39 + t40 - t41 + t42 - t43 + t44 - t49 - t53 - t54;
    M[9] = -ADE_DYN_A3*t66 - ADE_DYN_C_ROLL_X*t62 - ADE_DYN_C_ROLL_Y*ADE_DYN_M_ROLL*t68 + ADE_DYN_D4*t74 - ADE_DYN_I_ROLL_XZ*t4 - ADE_DYN_I_ROLL_YZ*t6 - t11*t80 - t78*t8;
    M[10] = ADE_DYN_A3*(ADE_DYN_A3*t14 + t11*t22 - t8*t9) - ADE_DYN_D4*(t11*(t10*t11 - t11*t81) - t8*(-t67 + t8*t81)) + ADE_DYN_I_ROLL_ZZ - t11*(-ADE_DYN_A3*t22 + ADE_DYN_D4*t10*t11 - t11*t51 - t77) - t8*(ADE_DYN_A3*t9 + ADE_DYN_D4*t67 - t47*t8 - t79);
    M[12] = t57;
    M[13] = t76;
    M[14] = -ADE_DYN_D4*t11*t9 - ADE_DYN_D4*t22*t8 - ADE_DYN_I_FOREARM_XZ*t11 - t45*t8;
    M[15] = t56;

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
