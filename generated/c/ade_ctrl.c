/*
 * ade_ctrl.c -- joint controller of the two ADE arms: one call per control cycle.
 *
 * GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/ade_ctrl.c.j2).
 * Generator: derive 0.1.0 / codegen c-4
 * Model data sha256: 61b2821a3999e6abcb9506d4d99c3c561fe2b8553d27afa49975aa5cd472b551
 *
 * The contract (law, references, statuses, hold) is stated in ade_arm.h ("Joint controller"); this
 * unit is built on the library's public functions only: ade_sensor_to_q / ade_sensor_to_torque,
 * ade_ik, ade_jacobian, ade_inverse_dynamics and ade_mass_matrix. No heap, no global
 * mutable state, bounded loops.
 */
#include "ade_arm.h"

#include <math.h>
#include <stddef.h>

#ifdef ADE_SINGLE_PRECISION
#define ADE_R(x) x##f
#define ADE_SQRT sqrtf
#else
#define ADE_R(x) x
#define ADE_SQRT sqrt
#endif

#define CTRL_MAGIC 0x41444543u /* "ADEC" */
#define CTRL_STALE_MAX 0xFFFFu /* the invalid-frame count saturates here */
/* keeps the helpers' locals out of ade_ctrl_step's frame while ade_ik runs (a stack-depth hint only) */
#if defined(__GNUC__)
#define CTRL_NOINLINE __attribute__((noinline))
#else
#define CTRL_NOINLINE
#endif

/* Joint and effort limits per arm (ade_arm.h). */
static const ade_real Q_LO[2][4] = {
    { ADE_LEFT_Q1_MIN, ADE_LEFT_Q2_MIN, ADE_LEFT_Q3_MIN, ADE_LEFT_Q4_MIN },
    { ADE_RIGHT_Q1_MIN, ADE_RIGHT_Q2_MIN, ADE_RIGHT_Q3_MIN, ADE_RIGHT_Q4_MIN },
};
static const ade_real Q_HI[2][4] = {
    { ADE_LEFT_Q1_MAX, ADE_LEFT_Q2_MAX, ADE_LEFT_Q3_MAX, ADE_LEFT_Q4_MAX },
    { ADE_RIGHT_Q1_MAX, ADE_RIGHT_Q2_MAX, ADE_RIGHT_Q3_MAX, ADE_RIGHT_Q4_MAX },
};
static const ade_real EFFORT[2][4] = {
    { ADE_LEFT_Q1_EFFORT_MAX, ADE_LEFT_Q2_EFFORT_MAX, ADE_LEFT_Q3_EFFORT_MAX, ADE_LEFT_Q4_EFFORT_MAX },
    { ADE_RIGHT_Q1_EFFORT_MAX, ADE_RIGHT_Q2_EFFORT_MAX, ADE_RIGHT_Q3_EFFORT_MAX, ADE_RIGHT_Q4_EFFORT_MAX },
};
/* Nominal inertia per joint (kg*m^2): the diagonal of M at the middle of the joint ranges, which turns the
 * computed-torque gains into the PD defaults. */
static const ade_real INERTIA_NOMINAL[2][4] = {
    { ADE_R(0.428), ADE_R(0.589), ADE_R(0.0195), ADE_R(0.0639) },
    { ADE_R(0.428), ADE_R(0.589), ADE_R(0.0195), ADE_R(0.0639) },
};

static int arm_ok(int arm)
{
    return arm == (int)ADE_LEFT || arm == (int)ADE_RIGHT;
}

static int finite_n(const ade_real *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

static ade_real clamp(ade_real x, ade_real lo, ade_real hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

ade_status ade_ctrl_default_config(ade_arm arm, int mode, ade_ctrl_config *cfg)
{
    const ade_real w = ADE_CTRL_OMEGA;
    int i;
    if (!arm_ok((int)arm) || cfg == NULL || (mode != ADE_CTRL_COMPUTED_TORQUE && mode != ADE_CTRL_PD)) {
        return ADE_E_ARG;
    }
    cfg->mode = mode;
    cfg->feedforward = 1;
    for (i = 0; i < 4; ++i) {
        const ade_real scale = mode == ADE_CTRL_PD ? INERTIA_NOMINAL[arm][i] : ADE_R(1.0);
        cfg->kp[i] = ADE_R(3.0) * w * w * scale;
        cfg->kd[i] = ADE_R(3.0) * w * scale;
        cfg->ki[i] = w * w * w * scale;
        cfg->i_max[i] = ADE_R(30.0) * scale;
        cfg->tau_max[i] = EFFORT[arm][i];
    }
    cfg->payload_kg = ADE_R(0.0);
    cfg->period_s = ADE_R(1e-3);
    cfg->qd_alpha = ADE_R(1.0);
    cfg->sensor_margin_rad = ADE_R(0.1);
    return ADE_OK;
}

ade_status ade_ctrl_check_config(ade_arm arm, const ade_ctrl_config *cfg)
{
    int i;
    if (!arm_ok((int)arm) || cfg == NULL || (cfg->mode != ADE_CTRL_COMPUTED_TORQUE && cfg->mode != ADE_CTRL_PD)
        || (cfg->feedforward != 0 && cfg->feedforward != 1)) {
        return ADE_E_ARG;
    }
    if (!finite_n(cfg->kp, 4) || !finite_n(cfg->kd, 4) || !finite_n(cfg->ki, 4) || !finite_n(cfg->i_max, 4)
        || !finite_n(cfg->tau_max, 4) || !isfinite(cfg->payload_kg) || !isfinite(cfg->period_s)
        || !isfinite(cfg->qd_alpha) || !isfinite(cfg->sensor_margin_rad)) {
        return ADE_E_NONFINITE;
    }
    for (i = 0; i < 4; ++i) {
        if (cfg->kp[i] < ADE_R(0.0) || cfg->kd[i] < ADE_R(0.0) || cfg->ki[i] < ADE_R(0.0) || cfg->i_max[i] < ADE_R(0.0)
            || !(cfg->tau_max[i] > ADE_R(0.0)) || cfg->tau_max[i] > EFFORT[arm][i]) {
            return ADE_E_ARG;
        }
    }
    if (!(cfg->period_s > ADE_R(0.0)) || cfg->period_s > ADE_R(1.0) || !(cfg->qd_alpha > ADE_R(0.0))
        || cfg->qd_alpha > ADE_R(1.0) || cfg->sensor_margin_rad < ADE_R(0.0)) {
        return ADE_E_ARG;
    }
    /* the payload's range is the dynamics' (ADE_PAYLOAD_MAX_KG: the library's bound, where it has one) */
    if (cfg->payload_kg < ADE_R(0.0)) {
        return ADE_E_ARG;
    }
#ifdef ADE_PAYLOAD_MAX_KG
    if (cfg->payload_kg > ADE_PAYLOAD_MAX_KG) {
        return ADE_E_ARG;
    }
#endif
    return ADE_OK;
}

ade_status ade_ctrl_init(ade_arm arm, ade_ctrl_state *st)
{
    int i;
    if (!arm_ok((int)arm) || st == NULL) {
        return ADE_E_ARG;
    }
    st->magic = CTRL_MAGIC;
    st->arm = (int)arm;
    st->fault = (int)ADE_OK;
    st->primed = 0;
    st->have_ref = 0;
    st->cart_prev = 0;
    st->stale = 0u;
    st->cycles = 0ul;
    for (i = 0; i < 4; ++i) {
        st->q[i] = ADE_R(0.0);
        st->qd[i] = ADE_R(0.0);
        st->q_ref[i] = ADE_R(0.0);
        st->qd_ref[i] = ADE_R(0.0);
        st->integ[i] = ADE_R(0.0);
    }
    return ADE_OK;
}

/* A Cholesky pivot, kept >= the damping (rounding at a singularity must not make it zero or negative). */
static ade_real pivot(ade_real x)
{
    return x > ADE_CTRL_DAMPING_M2 ? x : ADE_CTRL_DAMPING_M2;
}

/* qd_ref = Jv^T (Jv Jv^T + damping I)^-1 pd at q_ref, qdd_ref its backward difference (0 on the first
 * Cartesian cycle). Returns ADE_OK or ADE_E_NONFINITE. */
static CTRL_NOINLINE ade_status velocity_map(const ade_ctrl_state *st, const ade_ctrl_config *cfg, const ade_real pd[3],
                                             const ade_real q_ref[4], ade_real qd_ref[4], ade_real qdd_ref[4])
{
    static const int r0[6] = {0, 0, 0, 1, 1, 2}, r1[6] = {0, 1, 2, 1, 2, 2};
    ade_real J[24], a[6], y[3], l00, l10, l20, l11, l21, l22;
    int i, k;
    if (ade_jacobian((ade_arm)st->arm, q_ref, J) != ADE_OK) {
        return ADE_E_NONFINITE;
    }
    /* A = Jv Jv^T + damping I (symmetric 3x3, packed a00 a01 a02 a11 a12 a22), solved by Cholesky */
    for (k = 0; k < 6; ++k) {
        const ade_real *u = J + 4 * r0[k], *v = J + 4 * r1[k];
        a[k] = u[0] * v[0] + u[1] * v[1] + u[2] * v[2] + u[3] * v[3] + (r0[k] == r1[k] ? ADE_CTRL_DAMPING_M2 : ADE_R(0.0));
    }
    l00 = ADE_SQRT(a[0]);
    l10 = a[1] / l00;
    l20 = a[2] / l00;
    l11 = ADE_SQRT(pivot(a[3] - l10 * l10));
    l21 = (a[4] - l20 * l10) / l11;
    l22 = ADE_SQRT(pivot(a[5] - l20 * l20 - l21 * l21));
    y[0] = pd[0] / l00;
    y[1] = (pd[1] - l10 * y[0]) / l11;
    y[2] = (pd[2] - l20 * y[0] - l21 * y[1]) / l22;
    y[2] = y[2] / l22;
    y[1] = (y[1] - l21 * y[2]) / l11;
    y[0] = (y[0] - l10 * y[1] - l20 * y[2]) / l00;
    for (i = 0; i < 4; ++i) {
        qd_ref[i] = J[i] * y[0] + J[4 + i] * y[1] + J[8 + i] * y[2];
        qdd_ref[i] = st->cart_prev ? (qd_ref[i] - st->qd_ref[i]) / cfg->period_s : ADE_R(0.0);
    }
    return finite_n(qd_ref, 4) && finite_n(qdd_ref, 4) ? ADE_OK : ADE_E_NONFINITE;
}

/* The joint reference of this cycle into q_ref, qd_ref, qdd_ref (not yet clamped); *err_m = ade_ik's
 * error for a Cartesian reference. Returns ADE_OK, ADE_E_NONFINITE or ADE_E_UNREACHABLE. */
static CTRL_NOINLINE ade_status reference(const ade_ctrl_state *st, const ade_ctrl_config *cfg, const ade_ctrl_ref *ref,
                                          const ade_real q_meas[4], ade_real q_ref[4], ade_real qd_ref[4],
                                          ade_real qdd_ref[4], ade_real *err_m)
{
    ade_status s;
    int i;
    *err_m = ADE_R(0.0);
    if (ref->kind == ADE_CTRL_REF_JOINT) {
        if (!finite_n(ref->q, 4) || !finite_n(ref->qd, 4) || !finite_n(ref->qdd, 4)) {
            return ADE_E_NONFINITE;
        }
        for (i = 0; i < 4; ++i) {
            q_ref[i] = ref->q[i];
            qd_ref[i] = ref->qd[i];
            qdd_ref[i] = ref->qdd[i];
        }
        return ADE_OK;
    }
    if (!finite_n(ref->p, 3) || !finite_n(ref->pd, 3)) {
        return ADE_E_NONFINITE;
    }
    s = ade_ik((ade_arm)st->arm, ref->p, st->have_ref ? st->q_ref : q_meas, q_ref, err_m);
    if (s != ADE_OK) {
        return s == ADE_E_UNREACHABLE ? ADE_E_UNREACHABLE : ADE_E_NONFINITE;
    }
    return velocity_map(st, cfg, ref->pd, q_ref, qd_ref, qdd_ref);
}

/* tau = the feed-forward at rest at q plus the integral term (the open-loop hold); ADE_OK or not. */
static CTRL_NOINLINE ade_status open_loop(const ade_ctrl_state *st, const ade_ctrl_config *cfg, ade_real tau[4])
{
    static const ade_real zero[4] = {ADE_R(0.0), ADE_R(0.0), ADE_R(0.0), ADE_R(0.0)};
    const ade_arm arm = (ade_arm)st->arm;
    int i;
    if (!cfg->feedforward) {
        for (i = 0; i < 4; ++i) {
            tau[i] = cfg->mode == ADE_CTRL_PD ? st->integ[i] : ADE_R(0.0);
        }
        if (cfg->mode == ADE_CTRL_COMPUTED_TORQUE) {
            ade_real M[16];
            int j;
            if (ade_mass_matrix(arm, st->q, M) != ADE_OK) {
                return ADE_E_NONFINITE;
            }
            for (i = 0; i < 4; ++i) {
                for (j = 0; j < 4; ++j) {
                    tau[i] += M[4 * i + j] * st->integ[j];
                }
            }
        }
        return ADE_OK;
    }
    if (cfg->mode == ADE_CTRL_COMPUTED_TORQUE) {
        return ade_inverse_dynamics(arm, st->q, zero, st->integ, cfg->payload_kg, tau);
    }
    if (ade_inverse_dynamics(arm, st->q, zero, zero, cfg->payload_kg, tau) != ADE_OK) {
        return ADE_E_NONFINITE;
    }
    for (i = 0; i < 4; ++i) {
        tau[i] += st->integ[i];
    }
    return ADE_OK;
}

/* The closed-loop law at the measured (q, qd) for the reference (q_ref, qd_ref, qdd_ref). */
static CTRL_NOINLINE ade_status law(const ade_ctrl_state *st, const ade_ctrl_config *cfg, const ade_real q[4], const ade_real qd[4],
                      const ade_real q_ref[4], const ade_real qd_ref[4], const ade_real qdd_ref[4], ade_real tau[4])
{
    const ade_arm arm = (ade_arm)st->arm;
    ade_real fb[4];
    int i;
    for (i = 0; i < 4; ++i) {
        fb[i] = cfg->kp[i] * (q_ref[i] - q[i]) + cfg->kd[i] * (qd_ref[i] - qd[i]) + st->integ[i];
    }
    if (cfg->mode == ADE_CTRL_COMPUTED_TORQUE) {
        for (i = 0; i < 4; ++i) {
            fb[i] += qdd_ref[i];
        }
        if (cfg->feedforward) {
            return ade_inverse_dynamics(arm, q, qd, fb, cfg->payload_kg, tau);
        }
        {
            ade_real M[16];
            int j;
            if (ade_mass_matrix(arm, q, M) != ADE_OK) {
                return ADE_E_NONFINITE;
            }
            for (i = 0; i < 4; ++i) {
                tau[i] = ADE_R(0.0);
                for (j = 0; j < 4; ++j) {
                    tau[i] += M[4 * i + j] * fb[j];
                }
            }
        }
    } else {
        if (cfg->feedforward) {
            if (ade_inverse_dynamics(arm, q, qd_ref, qdd_ref, cfg->payload_kg, tau) != ADE_OK) {
                return ADE_E_NONFINITE;
            }
        } else {
            for (i = 0; i < 4; ++i) {
                tau[i] = ADE_R(0.0);
            }
        }
        for (i = 0; i < 4; ++i) {
            tau[i] += fb[i];
        }
    }
    return finite_n(tau, 4) ? ADE_OK : ADE_E_NONFINITE;
}

/* A state ade_ctrl_init set up and nothing corrupted since: the magic, the arm, a documented fault,
 * flags 0 or 1, the invalid-frame count within its saturation (a larger one would make the velocity
 * estimate's period wrap to 0), finite numbers. */
static int state_ok(const ade_ctrl_state *st)
{
    return st->magic == CTRL_MAGIC && arm_ok(st->arm)
           && (st->fault == (int)ADE_OK || st->fault == (int)ADE_E_NONFINITE || st->fault == (int)ADE_E_LIMITS
               || st->fault == (int)ADE_E_UNREACHABLE)
           && (st->primed == 0 || st->primed == 1) && (st->have_ref == 0 || st->have_ref == 1)
           && (st->cart_prev == 0 || st->cart_prev == 1) && st->stale <= CTRL_STALE_MAX
           && finite_n(st->q, 4) && finite_n(st->qd, 4)
           && finite_n(st->q_ref, 4) && finite_n(st->qd_ref, 4) && finite_n(st->integ, 4);
}

ade_status ade_ctrl_step(ade_ctrl_state *st, const ade_ctrl_config *cfg, const ade_ctrl_sensors *in,
                         const ade_ctrl_ref *ref, ade_ctrl_output *out)
{
    ade_real q[4], tau_s[4], qd[4], q_ref[4], qd_ref[4], qdd_ref[4], tau[4], err_m = ADE_R(0.0);
    unsigned flags = 0u;
    int i, valid, arm;
    ade_status s = ADE_OK;
    if (st == NULL || cfg == NULL || in == NULL || ref == NULL || out == NULL || !state_ok(st)
        || (ref->kind != ADE_CTRL_REF_JOINT && ref->kind != ADE_CTRL_REF_CARTESIAN)
        || ade_ctrl_check_config((ade_arm)st->arm, cfg) != ADE_OK) {
        return ADE_E_ARG;
    }
    arm = st->arm;
    st->cycles += 1ul;

    /* 1. the sensor frame: converted, checked, then the velocity estimate */
    valid = ade_sensor_to_q((ade_arm)arm, in->position_rad, q) == ADE_OK
            && ade_sensor_to_torque((ade_arm)arm, in->torque_raw, tau_s) == ADE_OK;
    if (!valid) {
        s = ADE_E_NONFINITE;
    } else {
        for (i = 0; i < 4; ++i) {
            if (q[i] < Q_LO[arm][i] - cfg->sensor_margin_rad || q[i] > Q_HI[arm][i] + cfg->sensor_margin_rad) {
                valid = 0;
                s = ADE_E_LIMITS;
            }
        }
    }
    if (valid) {
        const ade_real dt = cfg->period_s * (ade_real)(st->stale + 1u);
        for (i = 0; i < 4; ++i) {
            const ade_real raw = st->primed ? (q[i] - st->q[i]) / dt : ADE_R(0.0);
            qd[i] = st->primed ? cfg->qd_alpha * raw + (ADE_R(1.0) - cfg->qd_alpha) * st->qd[i] : ADE_R(0.0);
        }
        /* a reading that jumps farther than the type's range allows within the period (a tiny period_s): the
         * estimate overflows; the frame counts as invalid, so the state keeps finite numbers */
        if (!finite_n(qd, 4)) {
            valid = 0;
            s = ADE_E_NONFINITE;
        }
    }
    if (valid) {
        for (i = 0; i < 4; ++i) {
            st->q[i] = q[i];
            st->qd[i] = qd[i];
        }
        st->primed = 1;
        st->stale = 0u;
    } else {
        st->stale = st->stale < CTRL_STALE_MAX ? st->stale + 1u : st->stale;
        flags |= ADE_CTRL_F_OPEN_LOOP;
        if (st->fault == (int)ADE_OK) {
            st->fault = (int)s;
        }
    }

    /* 2. the reference (clamped into the joint limits), or the hold pose */
    if (st->fault == (int)ADE_OK) {
        s = reference(st, cfg, ref, q, q_ref, qd_ref, qdd_ref, &err_m);
        if (s != ADE_OK) {
            st->fault = (int)s;
        }
    }
    if (st->fault != (int)ADE_OK) {
        flags |= ADE_CTRL_F_HOLDING;
        if (!st->have_ref && st->primed) {
            for (i = 0; i < 4; ++i) {
                st->q_ref[i] = st->q[i];
            }
            st->have_ref = 1;
        }
        for (i = 0; i < 4; ++i) {
            q_ref[i] = st->q_ref[i];
            qd_ref[i] = ADE_R(0.0);
            qdd_ref[i] = ADE_R(0.0);
        }
        err_m = ADE_R(0.0);
    }
    for (i = 0; i < 4; ++i) {
        if (q_ref[i] <= Q_LO[arm][i] || q_ref[i] >= Q_HI[arm][i]) {
            const ade_real lim = q_ref[i] <= Q_LO[arm][i] ? Q_LO[arm][i] : Q_HI[arm][i];
            const ade_real outward = q_ref[i] <= Q_LO[arm][i] ? ADE_R(-1.0) : ADE_R(1.0);
            if (q_ref[i] != lim) {
                flags |= ADE_CTRL_F_REF_CLAMPED;
            }
            q_ref[i] = lim;
            qd_ref[i] = qd_ref[i] * outward > ADE_R(0.0) ? ADE_R(0.0) : qd_ref[i];
            qdd_ref[i] = qdd_ref[i] * outward > ADE_R(0.0) ? ADE_R(0.0) : qdd_ref[i];
        }
    }

    /* 3. the command: closed loop on a valid frame, else the open-loop hold */
    if (!st->primed) {
        for (i = 0; i < 4; ++i) {
            tau[i] = ADE_R(0.0);
        }
    } else if (!valid || law(st, cfg, q, qd, q_ref, qd_ref, qdd_ref, tau) != ADE_OK) {
        if (valid) { /* the law overflowed: a fault, held open loop like an invalid frame */
            flags |= ADE_CTRL_F_HOLDING;
            if (st->fault == (int)ADE_OK) {
                st->fault = (int)ADE_E_NONFINITE;
                /* the reference of this cycle is not accepted: out reports the hold pose, which later
                 * cycles keep (the last accepted reference, else this valid pose) */
                if (!st->have_ref) {
                    for (i = 0; i < 4; ++i) {
                        st->q_ref[i] = st->q[i];
                    }
                    st->have_ref = 1;
                }
                for (i = 0; i < 4; ++i) {
                    q_ref[i] = clamp(st->q_ref[i], Q_LO[arm][i], Q_HI[arm][i]);
                    qd_ref[i] = ADE_R(0.0);
                    qdd_ref[i] = ADE_R(0.0);
                }
                err_m = ADE_R(0.0);
            }
        }
        if (open_loop(st, cfg, tau) != ADE_OK || !finite_n(tau, 4)) {
            for (i = 0; i < 4; ++i) {
                tau[i] = ADE_R(0.0);
            }
        }
    }

    /* 4. saturation, then the integral term (anti-windup: not integrated on a cycle that saturates) */
    for (i = 0; i < 4; ++i) {
        const ade_real sat = clamp(tau[i], -cfg->tau_max[i], cfg->tau_max[i]);
        if (sat != tau[i]) {
            flags |= ADE_CTRL_F_SATURATED;
        }
        tau[i] = sat;
    }
    for (i = 0; i < 4; ++i) {
        if (cfg->ki[i] > ADE_R(0.0)) {
            if (st->fault != (int)ADE_OK || !valid || (flags & ADE_CTRL_F_SATURATED)) {
                flags |= ADE_CTRL_F_INTEGRATOR_HELD;
            } else {
                st->integ[i] = clamp(st->integ[i] + cfg->ki[i] * (q_ref[i] - q[i]) * cfg->period_s, -cfg->i_max[i],
                                     cfg->i_max[i]);
            }
        }
    }

    /* 5. the state for the next cycle, the outputs */
    if (st->fault == (int)ADE_OK) {
        for (i = 0; i < 4; ++i) {
            st->q_ref[i] = q_ref[i];
            st->qd_ref[i] = qd_ref[i];
        }
        st->have_ref = 1;
        st->cart_prev = ref->kind == ADE_CTRL_REF_CARTESIAN;
    } else {
        st->cart_prev = 0;
    }
    for (i = 0; i < 4; ++i) {
        out->tau[i] = tau[i];
        out->q[i] = st->q[i];
        out->qd[i] = st->qd[i];
        out->q_ref[i] = q_ref[i];
        out->qd_ref[i] = qd_ref[i];
        out->tau_sensor[i] = valid ? tau_s[i] : ADE_R(0.0);
        out->integral[i] = st->integ[i];
    }
    out->ik_err_m = err_m;
    out->flags = flags;
    return (ade_status)st->fault;
}
