/*
 * fuzz_ctrl.inc -- the harnesses of ade_ctrl.c (the joint controller, ade_arm.h "Joint controller",
 * docs/sim.md): included once by fuzz_ade.c, after fuzz_traj.inc, whose helpers they use.
 *
 * Units: rad, rad/s, rad/s^2, N*m, s. The harness's expectations come from the header's contract and the
 * model data (fuzz_model.h: joint and effort limits); the law's terms from the library's ade_inverse_dynamics
 * and ade_mass_matrix (fuzzed on their own), the sensor frames from ade_q_to_sensor / ade_sensor_to_q.
 */

#ifdef FUZZ_REFERENCE
typedef struct {
    int mode, feedforward;
    double kp[4], kd[4], ki[4], i_max[4], tau_max[4];
    double payload_kg, period_s, qd_alpha, sensor_margin_rad;
} ref_ctrl_config;
typedef struct {
    unsigned magic;
    int arm, fault, primed, have_ref, cart_prev;
    unsigned stale;
    unsigned long cycles;
    double q[4], qd[4], q_ref[4], qd_ref[4], integ[4];
} ref_ctrl_state;
typedef struct {
    double position_rad[4], torque_raw[4];
} ref_ctrl_sensors;
typedef struct {
    int kind;
    double q[4], qd[4], qdd[4], p[3], pd[3];
} ref_ctrl_ref;
typedef struct {
    double tau[4], q[4], qd[4], q_ref[4], qd_ref[4], tau_sensor[4], integral[4];
    double ik_err_m;
    unsigned flags;
} ref_ctrl_output;
ade_status fuzzref_ctrl_default_config(ade_arm arm, int mode, ref_ctrl_config *cfg);
ade_status fuzzref_ctrl_check_config(ade_arm arm, const ref_ctrl_config *cfg);
ade_status fuzzref_ctrl_init(ade_arm arm, ref_ctrl_state *st);
ade_status fuzzref_ctrl_step(ref_ctrl_state *st, const ref_ctrl_config *cfg, const ref_ctrl_sensors *in,
                             const ref_ctrl_ref *ref, ref_ctrl_output *out);
#endif

/* the configuration's reals in order: kp[4] kd[4] ki[4] i_max[4] tau_max[4] payload period qd_alpha margin */
#define FZ_CFG_REALS 24
static ade_real *fz_cfg_real(ade_ctrl_config *c, unsigned k)
{
    ade_real *per[5];
    per[0] = c->kp;
    per[1] = c->kd;
    per[2] = c->ki;
    per[3] = c->i_max;
    per[4] = c->tau_max;
    k %= FZ_CFG_REALS;
    if (k < 20u) {
        return per[k / 4u] + k % 4u;
    }
    return k == 20u ? &c->payload_kg : (k == 21u ? &c->period_s : (k == 22u ? &c->qd_alpha : &c->sensor_margin_rad));
}

static const ade_real *fz_cfg_creal(const ade_ctrl_config *c, unsigned k)
{
    return fz_cfg_real((ade_ctrl_config *)(uintptr_t)c, k);
}

/* the range bounds of real k of the configuration (ade_arm.h): the lower (0) or the upper (1) */
static ade_real fz_cfg_bound(unsigned k, int upper, int arm)
{
    k %= FZ_CFG_REALS;
    if (k >= 16u && k < 20u) {
        return upper ? fz_effort[arm][k % 4u] : FZ_R(0.0);
    }
    if (k == 20u) {
        return upper ? ADE_PAYLOAD_MAX_KG : FZ_R(0.0);
    }
    if (k == 21u || k == 22u) {
        return upper ? FZ_R(1.0) : FZ_R(0.0);
    }
    return FZ_R(0.0);
}

static int fz_int_value(unsigned b) /* a mode / feedforward / kind value: mostly 0 or 1 */
{
    static const int odd[] = {2, -1, 3, 255, 0x7fffffff, -0x7fffffff - 1, 100, 7};
    return b < 0xe0u ? (int)(b & 1u) : odd[b & 7u];
}

/* One change of the configuration: the mode or feedforward (an odd value on one input in eight), or a
 * real: decoded, or a bound of its range moved by -2..+2 ulps. */
static void fz_cfg_mutate(fz_in *in, ade_ctrl_config *c, int arm)
{
    const unsigned k = fz_byte(in) % (FZ_CFG_REALS + 2u), how = fz_byte(in);
    if (k == FZ_CFG_REALS) {
        c->mode = fz_int_value(how);
        fz_note("mode=%g ", (double)c->mode);
    } else if (k == FZ_CFG_REALS + 1u) {
        c->feedforward = fz_int_value(how);
        fz_note("feedforward=%g ", (double)c->feedforward);
    } else {
        ade_real *x = fz_cfg_real(c, k);
        if (how & 1u) {
            const int ulps = (int)((how >> 2) % 5u) - 2;
            int u;
            *x = fz_cfg_bound(k, (int)((how >> 1) & 1u), arm);
            for (u = 0; u < (ulps < 0 ? -ulps : ulps); ++u) {
                *x = FZ_NEXT(*x, ulps < 0 ? -FZ_MAX : FZ_MAX);
            }
        } else {
            *x = fz_real(in);
        }
        fz_note("cfg field %g ", (double)k);
        fz_note("= %.17g (%a) ", (double)*x);
    }
}

/* The documented status of ade_ctrl_check_config: ADE_E_ARG for an unknown arm, mode or feedforward; ADE_E_NONFINITE
 * for a NaN/Inf; ADE_E_ARG for a number out of range (gains, i_max >= 0; 0 < tau_max <= the named effort
 * limit; 0 <= payload <= ADE_PAYLOAD_MAX_KG; 0 < period <= 1; 0 < qd_alpha <= 1; margin >= 0). An unknown
 * mode beside a NaN: the header does not order them (*either: ADE_E_NONFINITE is also right). */
static ade_status fz_cfg_expected(int arm, const ade_ctrl_config *c, int *either)
{
    const int bad_int = (c->mode != 0 && c->mode != 1) || (c->feedforward != 0 && c->feedforward != 1);
    int nonfinite = 0, range = 0;
    unsigned k;
    *either = 0;
    if (!fz_arm_ok(arm)) {
        return ADE_E_ARG;
    }
    for (k = 0; k < FZ_CFG_REALS; ++k) {
        const ade_real x = *fz_cfg_creal(c, k);
        nonfinite |= !isfinite(x);
        if (k < 16u || k == 23u) {
            range |= x < 0;
        } else if (k < 20u) {
            range |= !(x > 0) || x > fz_effort[arm][k % 4u];
        } else if (k == 20u) {
            range |= x < 0 || x > ADE_PAYLOAD_MAX_KG;
        } else {
            range |= !(x > 0) || x > 1;
        }
    }
    if (bad_int) {
        *either = nonfinite;
        return ADE_E_ARG;
    }
    if (nonfinite) {
        return ADE_E_NONFINITE;
    }
    return range ? ADE_E_ARG : ADE_OK;
}

#ifdef FUZZ_REFERENCE
static void fz_widen_cfg(const ade_ctrl_config *c, ref_ctrl_config *r)
{
    r->mode = c->mode;
    r->feedforward = c->feedforward;
    fz_widen(c->kp, r->kp, 4);
    fz_widen(c->kd, r->kd, 4);
    fz_widen(c->ki, r->ki, 4);
    fz_widen(c->i_max, r->i_max, 4);
    fz_widen(c->tau_max, r->tau_max, 4);
    r->payload_kg = (double)c->payload_kg;
    r->period_s = (double)c->period_s;
    r->qd_alpha = (double)c->qd_alpha;
    r->sensor_margin_rad = (double)c->sensor_margin_rad;
}
#endif

/* Defaults: ADE_E_ARG for an unknown arm or mode or NULL (cfg untouched); else ade_ctrl_check_config accepts
 * them; the documented values (feed-forward on, period 1 ms, tau_max the named effort limits exactly,
 * payload 0, qd_alpha 1, margin 0.1 rad); the gains place the error's three poles at -ADE_CTRL_OMEGA:
 * kp = w kd, ki = w^2 kd / 3 (4 eps), kd = 3 w times 1 (computed torque) or times the nominal inertia,
 * the diagonal of ade_mass_matrix at the middle of the joint ranges to 3 significant digits (PD); i_max =
 * 30 times the same scale. In float, every field the double build's (2 eps). */
static void fuzz_ctrl_default_config(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    const int mode = fz_int_value(fz_byte(in));
    ade_ctrl_config *c = (ade_ctrl_config *)fz_alloc_bytes(sizeof *c);
    const ade_status st = ade_ctrl_default_config(FZ_ARM(arm), mode, FZ_NULL(nulls, 0, c));
    const double w = (double)ADE_CTRL_OMEGA;
    ade_real *M = fz_alloc(16), *mid = fz_alloc(4);
    int i;
    fz_note("mode=%g ", (double)mode);
    FZ_CHECK(st == (fz_expected(arm, nulls, 1, 1) != ADE_OK || (mode != 0 && mode != 1) ? ADE_E_ARG : ADE_OK));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned_bytes(c, sizeof *c));
        return;
    }
    FZ_CHECK(ade_ctrl_check_config(FZ_ARM(arm), c) == ADE_OK);
    FZ_CHECK(c->mode == mode && c->feedforward == 1 && c->payload_kg == 0 && c->period_s == FZ_R(1e-3));
    FZ_CHECK(c->qd_alpha == 1 && c->sensor_margin_rad == FZ_R(0.1));
    for (i = 0; i < 4; ++i) {
        mid[i] = (fz_lo[arm][i] + fz_hi[arm][i]) / 2;
    }
    FZ_CHECK(ade_mass_matrix(FZ_ARM(arm), mid, M) == ADE_OK);
    for (i = 0; i < 4; ++i) {
        const double kp = (double)c->kp[i], kd = (double)c->kd[i], ki = (double)c->ki[i];
        const double scale = mode == ADE_CTRL_PD ? (double)M[5 * i] : 1.0;
        FZ_CHECK(c->tau_max[i] == fz_effort[arm][i]);
        FZ_CHECK(fabs(kp - w * kd) <= 4 * FZ_EPS * kp && fabs(ki - w * w * kd / 3) <= 4 * FZ_EPS * ki);
        FZ_CHECK(fabs(kd / (3 * w) - scale) <= 5e-3 * scale); /* 3 significant digits */
        FZ_CHECK(fabs((double)c->i_max[i] - 30 * kd / (3 * w)) <= 4 * FZ_EPS * (double)c->i_max[i]);
    }
#ifdef FUZZ_REFERENCE
    {
        ref_ctrl_config r;
        const ade_ctrl_config *c2 = c;
        FZ_CHECK(fuzzref_ctrl_default_config(FZ_ARM(arm), mode, &r) == ADE_OK);
        FZ_CHECK(r.mode == c->mode && r.feedforward == c->feedforward);
        for (i = 0; i < 4; ++i) {
            FZ_CHECK(fabs((double)c2->kp[i] - r.kp[i]) <= 2 * FZ_EPS * r.kp[i]);
            FZ_CHECK(fabs((double)c2->kd[i] - r.kd[i]) <= 2 * FZ_EPS * r.kd[i]);
            FZ_CHECK(fabs((double)c2->ki[i] - r.ki[i]) <= 2 * FZ_EPS * r.ki[i]);
            FZ_CHECK(fabs((double)c2->i_max[i] - r.i_max[i]) <= 2 * FZ_EPS * r.i_max[i]);
            FZ_CHECK(fabs((double)c2->tau_max[i] - r.tau_max[i]) <= 2 * FZ_EPS * r.tau_max[i]);
        }
        FZ_CHECK(fabs((double)c->period_s - r.period_s) <= 2 * FZ_EPS * r.period_s);
    }
#endif
}

/* Check: the documented status (fz_cfg_expected) of the defaults after up to three changes; the
 * configuration const. In float, the double build gives the same status (the bounds are the same
 * numbers in both). */
static void fuzz_ctrl_check_config(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    const unsigned base = fz_byte(in), changes = fz_byte(in) % 4u;
    ade_ctrl_config *c = (ade_ctrl_config *)fz_alloc_bytes(sizeof *c), *c0;
    ade_status want, st;
    int either;
    unsigned k;
    FZ_CHECK(ade_ctrl_default_config(FZ_ARM(fz_arm_ok(arm) ? arm : 0), (int)(base & 1u), c) == ADE_OK);
    for (k = 0; k < changes; ++k) {
        fz_cfg_mutate(in, c, fz_arm_ok(arm) ? arm : 0);
    }
    c0 = (ade_ctrl_config *)fz_alloc_bytes(sizeof *c0);
    memcpy(c0, c, sizeof *c);
    want = FZ_ANY_NULL(nulls, 1) && fz_arm_ok(arm) ? ADE_E_ARG : fz_cfg_expected(arm, c, &either);
    if (FZ_ANY_NULL(nulls, 1)) {
        either = 0;
    }
    st = ade_ctrl_check_config(FZ_ARM(arm), FZ_NULL(nulls, 0, c));
    fz_note("status=%g ", (double)st);
    FZ_CHECK(st == want || (either && st == ADE_E_NONFINITE));
    FZ_CHECK(memcmp(c, c0, sizeof *c) == 0);
#ifdef FUZZ_REFERENCE
    if (fz_arm_ok(arm) && !FZ_ANY_NULL(nulls, 1)) {
        ref_ctrl_config r;
        fz_widen_cfg(c, &r);
        FZ_CHECK(fuzzref_ctrl_check_config(FZ_ARM(arm), &r) == st);
    }
#endif
}

/* ---- the controller's sequences ---- */

/* The raw frame of the arm at joint angles q (ade_q_to_sensor) and torque readings raw; ADE_OK or not. */
static ade_status fz_frame(int arm, const ade_real q[4], const ade_real raw[4], ade_ctrl_sensors *f)
{
    memcpy(f->torque_raw, raw, 4 * sizeof *raw);
    return ade_q_to_sensor(FZ_ARM(arm), q, f->position_rad);
}

/* The frame's measured pose and its validity (ade_arm.h): *valid, else the fault it raises
 * (ADE_E_NONFINITE: a NaN/Inf or overflowing reading; ADE_E_LIMITS: beyond a joint limit by more than the margin). */
static ade_status fz_frame_status(int arm, const ade_ctrl_config *cfg, const ade_ctrl_sensors *f, ade_real q[4],
                                  ade_real tau[4])
{
    int i;
    if (ade_sensor_to_q(FZ_ARM(arm), f->position_rad, q) != ADE_OK
        || ade_sensor_to_torque(FZ_ARM(arm), f->torque_raw, tau) != ADE_OK) {
        return ADE_E_NONFINITE;
    }
    for (i = 0; i < 4; ++i) {
        if (q[i] < fz_lo[arm][i] - cfg->sensor_margin_rad || q[i] > fz_hi[arm][i] + cfg->sensor_margin_rad) {
            return ADE_E_LIMITS;
        }
    }
    return ADE_OK;
}

/* The header's law, unsaturated, from ade_inverse_dynamics / ade_mass_matrix; ADE_OK or not. *scale
 * (N*m): the size of its terms (the Newton-Euler torque scale plus the feedback terms, times the inertia
 * bound in computed torque). */
static ade_status fz_law(int arm, const ade_ctrl_config *cfg, const ade_real *q, const ade_real *qd,
                         const ade_real *q_ref, const ade_real *qd_ref, const ade_real *qdd_ref,
                         const ade_real *integ, ade_real *tau, double *scale)
{
    ade_real *fb = fz_alloc(4), *v = fz_alloc(4), *M = fz_alloc(16);
    double fbs = 0.0;
    int i, j;
    for (i = 0; i < 4; ++i) {
        fb[i] = cfg->kp[i] * (q_ref[i] - q[i]) + cfg->kd[i] * (qd_ref[i] - qd[i]) + integ[i];
        v[i] = qdd_ref[i] + fb[i];
        fbs += fabs((double)cfg->kp[i] * ((double)q_ref[i] - (double)q[i])) +
               fabs((double)cfg->kd[i] * ((double)qd_ref[i] - (double)qd[i])) + fabs((double)integ[i]);
    }
    if (cfg->mode == ADE_CTRL_COMPUTED_TORQUE) {
        *scale = fz_dyn_scale(arm, cfg->payload_kg, qd, v) + 2 * (fbs + fz_absmax(qdd_ref, 4));
        if (cfg->feedforward) {
            return ade_inverse_dynamics(FZ_ARM(arm), q, qd, v, cfg->payload_kg, tau);
        }
        if (ade_mass_matrix(FZ_ARM(arm), q, M) != ADE_OK) {
            return ADE_E_NONFINITE;
        }
        for (i = 0; i < 4; ++i) {
            tau[i] = 0;
            for (j = 0; j < 4; ++j) {
                tau[i] += M[4 * i + j] * v[j];
            }
        }
        return fz_finite(tau, 4) ? ADE_OK : ADE_E_NONFINITE;
    }
    *scale = fz_dyn_scale(arm, cfg->payload_kg, qd_ref, qdd_ref) + 2 * fbs;
    if (cfg->feedforward) {
        if (ade_inverse_dynamics(FZ_ARM(arm), q, qd_ref, qdd_ref, cfg->payload_kg, tau) != ADE_OK) {
            return ADE_E_NONFINITE;
        }
    } else {
        memset(tau, 0, 4 * sizeof *tau);
    }
    for (i = 0; i < 4; ++i) {
        tau[i] += fb[i];
    }
    return fz_finite(tau, 4) ? ADE_OK : ADE_E_NONFINITE;
}

/* 1 when a finite cycle's command may overflow (so ADE_E_NONFINITE is the contract's): a velocity estimate or
 * reference velocity beyond sqrt(max) / 1e4, or law terms beyond max / 1e8 (the dynamics' bounds) */
static int fz_ctrl_may_overflow(const ade_ctrl_config *cfg, const ade_real *q, const ade_real *q_prev, double dt,
                                const ade_real *ref_q, const ade_real *ref_qd, const ade_real *ref_qdd)
{
    const double vbig = sqrt((double)FZ_MAX) / 1e4 / 4, abig = (double)FZ_MAX / 1e8 / 16;
    int i;
    for (i = 0; i < 4; ++i) {
        const double v = fabs((double)q[i] - (double)q_prev[i]) / dt;
        const double e = fabs((double)ref_q[i]) + fabs((double)q[i]), ed = fabs((double)ref_qd[i]) + v;
        if (v > vbig || fabs((double)ref_qd[i]) > vbig || fabs((double)ref_qdd[i]) > abig
            || (double)cfg->kp[i] * e > abig || (double)cfg->kd[i] * ed > abig || (double)cfg->i_max[i] > abig) {
            return 1;
        }
    }
    return 0;
}

#define FZ_CTRL_FLAGS (ADE_CTRL_F_SATURATED | ADE_CTRL_F_REF_CLAMPED | ADE_CTRL_F_HOLDING | ADE_CTRL_F_OPEN_LOOP | \
                       ADE_CTRL_F_INTEGRATOR_HELD)

static int fz_ctrl_out_finite(const ade_ctrl_output *o)
{
    return fz_finite(o->tau, 4) && fz_finite(o->q, 4) && fz_finite(o->qd, 4) && fz_finite(o->q_ref, 4)
           && fz_finite(o->qd_ref, 4) && fz_finite(o->tau_sensor, 4) && fz_finite(o->integral, 4) && isfinite(o->ik_err_m);
}

/* Init: ADE_E_ARG for an unknown arm or NULL (st untouched); else the documented state (no fault, no sample, no
 * reference, integral 0); then a step with the defaults, a consistent frame at a decoded pose within the
 * limits and that pose as the joint reference gives ADE_OK, |tau| within the named effort limits, the
 * measured q (sensor round trip, 8 eps) and qd = 0 (the first frame); a NaN frame latches ADE_E_NONFINITE, and
 * a second init clears it. */
static void fuzz_ctrl_init(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    const unsigned mode = fz_byte(in);
    ade_ctrl_state *st = (ade_ctrl_state *)fz_alloc_bytes(sizeof *st);
    ade_real *u = fz_reals(in, 4, "u"), *raw = fz_reals(in, 4, "torque_raw");
    const ade_status s = ade_ctrl_init(FZ_ARM(arm), FZ_NULL(nulls, 0, st));
    int i;
    FZ_CHECK(s == fz_expected(arm, nulls, 1, 1));
    if (s != ADE_OK) {
        FZ_CHECK(fz_poisoned_bytes(st, sizeof *st));
        return;
    }
    FZ_CHECK(st->arm == arm && st->fault == ADE_OK && st->primed == 0 && st->have_ref == 0 && st->cart_prev == 0);
    for (i = 0; i < 4; ++i) {
        FZ_CHECK(st->integ[i] == 0 && st->qd[i] == 0);
    }
    {
        ade_ctrl_config *cfg = (ade_ctrl_config *)fz_alloc_bytes(sizeof *cfg);
        ade_ctrl_sensors *f = (ade_ctrl_sensors *)fz_alloc_bytes(sizeof *f);
        ade_ctrl_ref *ref = (ade_ctrl_ref *)fz_alloc_bytes(sizeof *ref);
        ade_ctrl_output *out = (ade_ctrl_output *)fz_alloc_bytes(sizeof *out);
        ade_real *q = fz_alloc(4), *zero = fz_alloc(4);
        memset(zero, 0, 4 * sizeof *zero);
        for (i = 0; i < 4; ++i) {
            const ade_real w = isfinite(u[i]) ? fz_unit(u[i]) : FZ_R(0.5);
            q[i] = fz_lo[arm][i] + (fz_hi[arm][i] - fz_lo[arm][i]) * w;
            raw[i] = isfinite(raw[i]) && fabs((double)raw[i]) < 1e6 ? raw[i] : FZ_R(0.0);
        }
        FZ_CHECK(ade_ctrl_default_config(FZ_ARM(arm), (int)(mode & 1u), cfg) == ADE_OK);
        FZ_CHECK(fz_frame(arm, q, raw, f) == ADE_OK);
        ref->kind = ADE_CTRL_REF_JOINT;
        memcpy(ref->q, q, sizeof ref->q);
        memcpy(ref->qd, zero, sizeof ref->qd);
        memcpy(ref->qdd, zero, sizeof ref->qdd);
        FZ_CHECK(ade_ctrl_step(st, cfg, f, ref, out) == ADE_OK);
        FZ_CHECK(fz_ctrl_out_finite(out) && (out->flags & ~(unsigned)FZ_CTRL_FLAGS) == 0u);
        FZ_CHECK(!(out->flags & (ADE_CTRL_F_HOLDING | ADE_CTRL_F_OPEN_LOOP)));
        for (i = 0; i < 4; ++i) {
            FZ_CHECK(fabs((double)out->tau[i]) <= (double)fz_effort[arm][i]);
            FZ_CHECK(fabs((double)out->q[i] - (double)q[i]) <= 8 * FZ_EPS * (1 + fabs((double)q[i])));
            FZ_CHECK(out->qd[i] == 0);
        }
        f->position_rad[mode % 4u] = (ade_real)NAN;
        FZ_CHECK(ade_ctrl_step(st, cfg, f, ref, out) == ADE_E_NONFINITE);
        FZ_CHECK(fz_frame(arm, q, raw, f) == ADE_OK);
        FZ_CHECK(ade_ctrl_step(st, cfg, f, ref, out) == ADE_E_NONFINITE); /* latched */
        FZ_CHECK(ade_ctrl_init(FZ_ARM(arm), st) == ADE_OK);
        FZ_CHECK(ade_ctrl_step(st, cfg, f, ref, out) == ADE_OK);
    }
}

/* What the harness tracks of a sequence (the documented behaviour, independent of the state struct). */
typedef struct {
    ade_status fault;     /* the latched status, ADE_OK when none */
    int primed;           /* a valid frame was read */
    int have_ref;         /* a reference was accepted (or a hold pose set) */
    unsigned stale;       /* invalid frames since the last valid one */
    ade_real q[4], qd[4]; /* the last valid measured q, the velocity estimate */
    ade_real integ[4];    /* the integral term after the last cycle */
    ade_real hold[4];     /* the hold pose once holding with a pose */
    int holding_pose;     /* hold[] is set */
} fz_ctrl_track;

/* The reference of a joint cycle after the clamp (ade_arm.h): q_ref into the limits, qd_ref and qdd_ref zeroed
 * where they point outwards at a limit; returns 1 if a q was moved. */
static int fz_clamp_ref(int arm, const ade_ctrl_ref *r, ade_real *q, ade_real *qd, ade_real *qdd)
{
    int i, moved = 0;
    for (i = 0; i < 4; ++i) {
        q[i] = r->q[i];
        qd[i] = r->qd[i];
        qdd[i] = r->qdd[i];
        if (q[i] <= fz_lo[arm][i] || q[i] >= fz_hi[arm][i]) {
            const ade_real out = q[i] <= fz_lo[arm][i] ? -FZ_R(1.0) : FZ_R(1.0);
            const ade_real lim = q[i] <= fz_lo[arm][i] ? fz_lo[arm][i] : fz_hi[arm][i];
            moved |= q[i] != lim;
            q[i] = lim;
            qd[i] = qd[i] * out > 0 ? FZ_R(0.0) : qd[i];
            qdd[i] = qdd[i] * out > 0 ? FZ_R(0.0) : qdd[i];
        }
    }
    return moved;
}

/* Decodes one cycle's frame and reference. The kind byte: bits 0-2, the frame: a consistent frame at a decoded
 * pose mapped into the limits widened by 0.2 rad (0-4), at a decoded pose (5), decoded readings (6), a
 * consistent frame with one NaN/Inf reading (7); bit 3, torque readings decoded (else 0); bits 4-5, the
 * reference: joint, mapped into the limits widened by 0.5 rad (0, 1), decoded (2), Cartesian when the
 * sequence allows it, else (3) an unknown kind on one cycle in eight, a joint one otherwise. */
static void fz_ctrl_cycle(fz_in *in, int arm, int cartesian, ade_ctrl_sensors *f, ade_ctrl_ref *r)
{
    const unsigned kind = fz_byte(in), fk = kind & 7u, rk = (kind >> 4) & 3u;
    const int a = fz_arm_ok(arm) ? arm : 0;
    ade_real *x = fz_reals(in, 4, "q_frame"), *raw = fz_alloc(4);
    int i;
    if (kind & 8u) {
        memcpy(raw, fz_reals(in, 4, "torque_raw"), 4 * sizeof *raw);
    } else {
        memset(raw, 0, 4 * sizeof *raw);
    }
    memset(r, 0, sizeof *r);
    if (fk <= 4u) {
        for (i = 0; i < 4; ++i) {
            x[i] = isfinite(x[i]) ? fz_lo[a][i] - FZ_R(0.2) + (fz_hi[a][i] - fz_lo[a][i] + FZ_R(0.4)) * fz_unit(x[i]) : x[i];
        }
    }
    if (fk == 6u) {
        memcpy(f->position_rad, x, 4 * sizeof *x);
        memcpy(f->torque_raw, raw, 4 * sizeof *raw);
    } else if (fz_frame(a, x, raw, f) != ADE_OK) {
        memcpy(f->position_rad, x, 4 * sizeof *x); /* a non-finite pose: its readings */
    }
    if (fk == 7u) {
        const unsigned b = fz_byte(in);
        const ade_real bad[3] = {(ade_real)NAN, (ade_real)INFINITY, -(ade_real)INFINITY};
        (b & 4u ? f->torque_raw : f->position_rad)[b & 3u] = bad[(b >> 3) % 3u];
    }
    if (rk == 3u && cartesian) { /* the tool origin at a decoded pose in the limits, plus a decoded offset / 64 */
        ade_real *qg = fz_reals(in, 4, "q_gen"), *off = fz_reals(in, 3, "offset"), *pd = fz_reals(in, 3, "pd");
        ade_real *T = fz_alloc(16);
        r->kind = ADE_CTRL_REF_CARTESIAN;
        for (i = 0; i < 4; ++i) {
            qg[i] = isfinite(qg[i]) ? fz_lo[a][i] + (fz_hi[a][i] - fz_lo[a][i]) * fz_unit(qg[i]) : qg[i];
        }
        if (ade_where(FZ_ARM(a), qg, T) == ADE_OK) {
            for (i = 0; i < 3; ++i) {
                r->p[i] = T[4 * i + 3] + off[i] / FZ_R(64.0);
            }
        } else {
            memcpy(r->p, off, 3 * sizeof *off);
        }
        memcpy(r->pd, pd, 3 * sizeof *pd);
        return;
    }
    if (rk == 3u && (kind & 8u)) {
        r->kind = fz_int_value(fz_byte(in) | 0xe0u);
        fz_note("kind=%g ", (double)r->kind);
        return;
    }
    r->kind = ADE_CTRL_REF_JOINT;
    memcpy(r->q, fz_reals(in, 4, "ref_q"), sizeof r->q);
    memcpy(r->qd, fz_reals(in, 4, "ref_qd"), sizeof r->qd);
    memcpy(r->qdd, fz_reals(in, 4, "ref_qdd"), sizeof r->qdd);
    if (rk < 2u) {
        for (i = 0; i < 4; ++i) {
            r->q[i] = isfinite(r->q[i]) ? fz_lo[a][i] - FZ_R(0.5) + (fz_hi[a][i] - fz_lo[a][i] + FZ_R(1.0)) * fz_unit(r->q[i]) : r->q[i];
        }
    }
}

/* Corrupts one field of a state set up by ade_ctrl_init (a memory fault): every one must be refused. */
static void fz_ctrl_corrupt(ade_ctrl_state *st, unsigned b, ade_real v)
{
    switch (b % 9u) {
    case 0:
        st->magic ^= 1u << (b >> 4);
        break;
    case 1:
        st->arm = (b & 16u) ? 2 : -1;
        break;
    case 2:
        st->fault = (b & 16u) ? (int)ADE_E_ARG : 9;
        break;
    case 3:
        st->primed = 2;
        break;
    case 4:
        st->have_ref = -1;
        break;
    case 5:
        st->cart_prev = 5;
        break;
    case 6: /* the invalid-frame count saturates at 0xFFFF: a larger one is not a state the controller writes */
        st->stale = 0x10000u + (b >> 4) * 0x1000000u;
        break;
    default: { /* a non-finite real */
        ade_real *reals[5];
        reals[0] = st->q;
        reals[1] = st->qd;
        reals[2] = st->q_ref;
        reals[3] = st->qd_ref;
        reals[4] = st->integ;
        reals[(b >> 4) % 5u][(b >> 2) & 3u] = isfinite(v) ? (ade_real)NAN : v;
        break;
    }
    }
}

#ifdef FUZZ_REFERENCE
static void fz_widen_cycle(const ade_ctrl_sensors *f, const ade_ctrl_ref *r, ref_ctrl_sensors *rf, ref_ctrl_ref *rr)
{
    fz_widen(f->position_rad, rf->position_rad, 4);
    fz_widen(f->torque_raw, rf->torque_raw, 4);
    rr->kind = r->kind;
    fz_widen(r->q, rr->q, 4);
    fz_widen(r->qd, rr->qd, 4);
    fz_widen(r->qdd, rr->qdd, 4);
    fz_widen(r->p, rr->p, 3);
    fz_widen(r->pd, rr->pd, 3);
}
#endif

/* Step: a sequence of 1-6 cycles after ade_ctrl_init. The mode byte: bit 0 the mode, bits 1-2 == 3
 * feed-forward off, bits 3-4 the configuration (the defaults; gains scaled by 2^-6..2^6 and tau_max by a
 * decoded fraction; one decoded change, possibly invalid; payload, period, qd_alpha and margin decoded in
 * their ranges), bits 5-6 == 3 one state field corrupted before the last cycle, bit 7 Cartesian references
 * allowed (they call ade_ik: keep them rare). NULL pointers on the last cycle.
 * Each cycle: ADE_E_ARG (a NULL, an unset or corrupted state, a configuration the contract refuses, an unknown
 * kind) writes nothing, neither out nor the state; else the status: the latched fault if any (faults latch),
 * else the frame's (ADE_E_NONFINITE, ADE_E_LIMITS), else the reference's, else ADE_OK (ADE_E_NONFINITE where
 * the command may overflow); out finite, |tau_i| <= tau_max_i <= the named effort limit; the flags
 * (HOLDING iff a fault, OPEN_LOOP iff the frame is invalid, INTEGRATOR_HELD iff a gain ki > 0 was held); the
 * measured q and the torque readings are the sensor conversions' (bit for bit), 0 torque before any valid
 * frame; the velocity estimate the filtered backward difference; the integral term the clamped sum,
 * held on a fault, an invalid frame or a saturated cycle; the joint reference clamped into the limits
 * (REF_CLAMPED iff moved); the hold pose constant while holding; on an unsaturated ADE_OK joint cycle the
 * torque the header's law (64 eps of its terms), saturated cycles at +-tau_max where the law is beyond.
 * In float, the double build run on the same sequence: on cycles both build answer ADE_OK with a joint
 * reference, unclamped and unsaturated, the torques agree within the float rounding of the measured
 * pose carried through the gains. The inputs (config, frame, reference) const. */
static void fuzz_ctrl_step(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    const unsigned mode = fz_byte(in), ncycles = 1u + fz_byte(in) % 6u;
    const int a = fz_arm_ok(arm) ? arm : 0, corrupt = ((mode >> 5) & 3u) == 3u;
    ade_ctrl_config *cfg = (ade_ctrl_config *)fz_alloc_bytes(sizeof *cfg);
    ade_ctrl_state *st = (ade_ctrl_state *)fz_alloc_bytes(sizeof *st), *st0 = (ade_ctrl_state *)fz_alloc_bytes(sizeof *st);
    ade_ctrl_sensors *f = (ade_ctrl_sensors *)fz_alloc_bytes(sizeof *f), *f0 = (ade_ctrl_sensors *)fz_alloc_bytes(sizeof *f);
    ade_ctrl_ref *r = (ade_ctrl_ref *)fz_alloc_bytes(sizeof *r), *r0 = (ade_ctrl_ref *)fz_alloc_bytes(sizeof *r);
    ade_ctrl_output *out = (ade_ctrl_output *)fz_alloc_bytes(sizeof *out);
    ade_ctrl_config *cfg0 = (ade_ctrl_config *)fz_alloc_bytes(sizeof *cfg);
    ade_real *qm = fz_alloc(4), *taum = fz_alloc(4), *qr = fz_alloc(4), *qdr = fz_alloc(4), *qddr = fz_alloc(4);
    ade_real *tau_law = fz_alloc(4), *qd_est = fz_alloc(4), *zero4 = fz_alloc(4);
    fz_ctrl_track tk;
    int cfg_either, cfg_bad, i;
    unsigned cyc;
#ifdef FUZZ_REFERENCE
    ref_ctrl_config rcfg;
    ref_ctrl_state rst;
    ref_ctrl_sensors rf;
    ref_ctrl_ref rr;
    ref_ctrl_output rout;
    int ref_ok = 1; /* the double build's sequence agrees so far (same statuses): compare the torques */
#endif
    memset(&tk, 0, sizeof tk);
    memset(zero4, 0, 4 * sizeof *zero4);
    FZ_CHECK(ade_ctrl_default_config(FZ_ARM(a), (int)(mode & 1u), cfg) == ADE_OK);
    cfg->feedforward = ((mode >> 1) & 3u) == 3u ? 0 : 1;
    switch ((mode >> 3) & 3u) {
    case 1:
        for (i = 0; i < 4; ++i) {
            const unsigned b = fz_byte(in);
            cfg->kp[i] = (ade_real)ldexp((double)cfg->kp[i], (int)(b % 13u) - 6);
            cfg->kd[i] = (ade_real)ldexp((double)cfg->kd[i], (int)((b >> 4) % 13u) - 6);
            cfg->tau_max[i] *= FZ_R(1.0) - (ade_real)fz_byte(in) / FZ_R(256.0);
        }
        break;
    case 2:
        fz_cfg_mutate(in, cfg, a);
        break;
    case 3: {
        ade_real *x = fz_reals(in, 4, "payload_period_alpha_margin");
        cfg->payload_kg = isfinite(x[0]) ? fz_unit(x[0]) * FZ_R(2.0) : x[0];
        cfg->period_s = isfinite(x[1]) ? FZ_NEXT(FZ_R(1.0) - fz_unit(x[1]), FZ_MAX) : x[1];
        cfg->period_s = cfg->period_s > 1 ? FZ_R(1.0) : cfg->period_s;
        cfg->qd_alpha = isfinite(x[2]) ? FZ_NEXT(FZ_R(1.0) - fz_unit(x[2]), FZ_MAX) : x[2];
        cfg->qd_alpha = cfg->qd_alpha > 1 ? FZ_R(1.0) : cfg->qd_alpha;
        cfg->sensor_margin_rad = isfinite(x[3]) ? fabs(x[3]) : x[3];
        break;
    }
    default:
        break;
    }
    cfg_bad = fz_cfg_expected(arm, cfg, &cfg_either) != ADE_OK;
    memcpy(cfg0, cfg, sizeof *cfg);
    if (ade_ctrl_init(FZ_ARM(arm), st) != ADE_OK) {
        FZ_CHECK(!fz_arm_ok(arm) && fz_poisoned_bytes(st, sizeof *st)); /* never set up: every step refused */
    }
#ifdef FUZZ_REFERENCE
    fz_widen_cfg(cfg, &rcfg);
    FZ_CHECK(fuzzref_ctrl_init(FZ_ARM(a), &rst) == ADE_OK);
#endif
    for (cyc = 0; cyc < ncycles; ++cyc) {
        const int last = cyc + 1u == ncycles;
        const unsigned nl = last ? nulls : 0u;
        ade_status want_arg, s, fs;
        int valid;
        fz_note("| cycle %g: ", (double)cyc);
        fz_ctrl_cycle(in, arm, (mode & 128u) != 0u, f, r);
        if (last && corrupt && fz_arm_ok(arm)) {
            const unsigned b = fz_byte(in);
            fz_ctrl_corrupt(st, b, fz_real(in));
            fz_note("corrupt %g ", (double)b);
        }
        memcpy(st0, st, sizeof *st);
        memcpy(f0, f, sizeof *f);
        memcpy(r0, r, sizeof *r);
        memset(out, FZ_POISON, sizeof *out);
        want_arg = FZ_ANY_NULL(nl, 5) || !fz_arm_ok(arm) || (last && corrupt) || cfg_bad
                   || (r->kind != ADE_CTRL_REF_JOINT && r->kind != ADE_CTRL_REF_CARTESIAN);
        s = ade_ctrl_step(FZ_NULL(nl, 0, st), FZ_NULL(nl, 1, cfg), FZ_NULL(nl, 2, f), FZ_NULL(nl, 3, r), FZ_NULL(nl, 4, out));
        fz_note("status=%g ", (double)s);
        FZ_CHECK(memcmp(cfg, cfg0, sizeof *cfg) == 0 && memcmp(f, f0, sizeof *f) == 0 && memcmp(r, r0, sizeof *r) == 0);
        if (want_arg) {
            FZ_CHECK(s == ADE_E_ARG);
            FZ_CHECK(fz_poisoned_bytes(out, sizeof *out) && memcmp(st, st0, sizeof *st) == 0);
            continue;
        }
        FZ_CHECK(s == ADE_OK || s == ADE_E_NONFINITE || s == ADE_E_LIMITS || s == ADE_E_UNREACHABLE);
        FZ_CHECK(fz_ctrl_out_finite(out) && (out->flags & ~(unsigned)FZ_CTRL_FLAGS) == 0u);
        for (i = 0; i < 4; ++i) {
            FZ_CHECK(fabs((double)out->tau[i]) <= (double)cfg->tau_max[i] && cfg->tau_max[i] <= fz_effort[a][i]);
            FZ_CHECK(fabs((double)out->integral[i]) <= (double)cfg->i_max[i]);
        }
        FZ_CHECK(((out->flags & ADE_CTRL_F_HOLDING) != 0u) == (s != ADE_OK));
        /* the frame; a valid one whose velocity estimate overflows (a reading that jumps farther than the
         * type's range within the period: |q - q_prev| / dt) counts as invalid, ADE_E_NONFINITE: required
         * beyond 2 max, allowed from max / 2 */
        fs = fz_frame_status(a, cfg, f, qm, taum);
        if (fs == ADE_OK && tk.primed) {
            const double dt = (double)cfg->period_s * (double)(tk.stale + 1u);
            double est = 0.0;
            for (i = 0; i < 4; ++i) {
                const double e = fabs(((double)qm[i] - (double)tk.q[i]) / dt);
                est = e > est ? e : est;
            }
            FZ_CHECK(!(est > 2 * (double)FZ_MAX) || (out->flags & ADE_CTRL_F_OPEN_LOOP));
            if ((out->flags & ADE_CTRL_F_OPEN_LOOP) != 0u) {
                FZ_CHECK(est >= (double)FZ_MAX / 2);
                fs = ADE_E_NONFINITE;
            }
        }
        valid = fs == ADE_OK;
        FZ_CHECK(((out->flags & ADE_CTRL_F_OPEN_LOOP) != 0u) == !valid);
        if (tk.fault != ADE_OK) {
            FZ_CHECK(s == tk.fault); /* faults latch */
        } else if (!valid) {
            FZ_CHECK(s == fs);
        } else if (r->kind == ADE_CTRL_REF_JOINT && !(fz_finite(r->q, 4) && fz_finite(r->qd, 4) && fz_finite(r->qdd, 4))) {
            FZ_CHECK(s == ADE_E_NONFINITE);
        } else if (r->kind == ADE_CTRL_REF_CARTESIAN && !(fz_finite(r->p, 3) && fz_finite(r->pd, 3))) {
            FZ_CHECK(s == ADE_E_NONFINITE);
        } else if (r->kind == ADE_CTRL_REF_CARTESIAN) { /* NONFINITE: the velocity map, or the law (the estimate) */
            const double dt = (double)cfg->period_s * (double)(tk.stale + 1u);
            FZ_CHECK(s == ADE_OK || s == ADE_E_UNREACHABLE
                     || (s == ADE_E_NONFINITE && (!(fz_absmax(r->pd, 3) <= 10 && cfg->period_s >= FZ_R(1e-4))
                                                  /* qdd_ref: the backward difference from the previous cycle's qd_ref */
                                                  || (double)fz_absmax(st0->qd_ref, 4) / (double)cfg->period_s > (double)FZ_MAX / 4
                                                  || fz_ctrl_may_overflow(cfg, qm, tk.primed ? tk.q : qm, dt, qm, zero4, zero4))));
        } else if (s != ADE_OK) {
            const double dt = (double)cfg->period_s * (double)(tk.stale + 1u);
            FZ_CHECK(s == ADE_E_NONFINITE && fz_ctrl_may_overflow(cfg, qm, tk.primed ? tk.q : qm, dt, r->q, r->qd, r->qdd));
        }
        if (valid) {
            FZ_CHECK(fz_same(out->q, qm, 4) && fz_same(out->tau_sensor, taum, 4));
            for (i = 0; i < 4; ++i) { /* the velocity estimate (0 on the first frame) */
                const double dt = (double)cfg->period_s * (double)(tk.stale + 1u);
                const double raw = ((double)qm[i] - (double)tk.q[i]) / dt, al = (double)cfg->qd_alpha;
                const double want = tk.primed ? al * raw + (1 - al) * (double)tk.qd[i] : 0.0;
                const double tol = 8 * FZ_EPS * (al * (fabs((double)qm[i]) + fabs((double)tk.q[i])) / dt + fabs(want)
                                                 + fabs((double)tk.qd[i]));
                /* plus the subnormal spacing (a tiny qd_alpha) */
                FZ_CHECK(fabs((double)out->qd[i] - want) <= tol + 2 * (double)(FZ_MIN * (ade_real)FZ_EPS));
                qd_est[i] = out->qd[i];
            }
        } else {
            FZ_CHECK(fz_same(out->q, tk.q, 4) && fz_same(out->qd, tk.qd, 4));
            for (i = 0; i < 4; ++i) {
                FZ_CHECK(out->tau_sensor[i] == 0);
            }
        }
        if (!tk.primed && !valid) {
            for (i = 0; i < 4; ++i) {
                FZ_CHECK(out->tau[i] == 0); /* no valid frame yet: zero torque */
            }
        }
        /* the reference and the law */
        if (s == ADE_OK) {
            FZ_CHECK(valid);
            if (r->kind == ADE_CTRL_REF_JOINT) {
                const int moved = fz_clamp_ref(a, r, qr, qdr, qddr);
                double scale = 0.0;
                FZ_CHECK(fz_same(out->q_ref, qr, 4) && fz_same(out->qd_ref, qdr, 4));
                FZ_CHECK(((out->flags & ADE_CTRL_F_REF_CLAMPED) != 0u) == moved);
                FZ_CHECK(out->ik_err_m == 0);
                if (fz_law(a, cfg, qm, qd_est, qr, qdr, qddr, tk.integ, tau_law, &scale) == ADE_OK) {
                    const double tol = 64 * FZ_EPS * scale;
                    int beyond = 0, within = 1;
                    for (i = 0; i < 4; ++i) {
                        const double lim = (double)cfg->tau_max[i], t = (double)tau_law[i];
                        beyond |= fabs(t) > lim + tol;
                        within &= fabs(t) < lim - tol;
                        if (fabs(t) > lim + tol) { /* saturated at the limit, on the law's side */
                            FZ_CHECK((double)out->tau[i] == (t > 0 ? lim : -lim));
                        } else if (fabs(t) < lim - tol) {
                            FZ_CHECK(fabs((double)out->tau[i] - t) <= tol);
                        }
                    }
                    FZ_CHECK(!beyond || (out->flags & ADE_CTRL_F_SATURATED));
                    FZ_CHECK(!within || !(out->flags & ADE_CTRL_F_SATURATED));
                }
            } else {
                FZ_CHECK(out->ik_err_m >= 0 && out->ik_err_m <= ADE_IK_TOL_M);
                FZ_CHECK(fz_in_limits(a, out->q_ref) && !(out->flags & ADE_CTRL_F_REF_CLAMPED));
            }
        } else if (tk.holding_pose) { /* holding: the same pose, at rest */
            FZ_CHECK(fz_same(out->q_ref, tk.hold, 4));
        }
        if (s != ADE_OK) {
            for (i = 0; i < 4; ++i) {
                FZ_CHECK(out->qd_ref[i] == 0 && out->ik_err_m == 0);
            }
        }
        { /* the integral term: held on a fault, an invalid frame or a saturated cycle, else the clamped sum */
            const int held = s != ADE_OK || !valid || (out->flags & ADE_CTRL_F_SATURATED);
            int any_ki = 0;
            for (i = 0; i < 4; ++i) {
                any_ki |= cfg->ki[i] > 0;
                if (held || !(cfg->ki[i] > 0)) {
                    FZ_CHECK(out->integral[i] == tk.integ[i]);
                } else {
                    const double e = ((double)out->q_ref[i] - (double)qm[i]) * (double)cfg->ki[i] * (double)cfg->period_s;
                    double want = (double)tk.integ[i] + e;
                    want = want > (double)cfg->i_max[i] ? (double)cfg->i_max[i] : (want < -(double)cfg->i_max[i] ? -(double)cfg->i_max[i] : want);
                    FZ_CHECK(fabs((double)out->integral[i] - want) <= 8 * FZ_EPS * (fabs((double)tk.integ[i]) + fabs(e)) + 4 * FZ_MIN);
                }
            }
            FZ_CHECK(((out->flags & ADE_CTRL_F_INTEGRATOR_HELD) != 0u) == (any_ki && held));
        }
#ifdef FUZZ_REFERENCE
        fz_widen_cycle(f, r, &rf, &rr);
        {
            const ade_status rs = fuzzref_ctrl_step(&rst, &rcfg, &rf, &rr, &rout);
            ref_ok &= rs == s;
            if (ref_ok && s == ADE_OK && r->kind == ADE_CTRL_REF_JOINT && !(out->flags & ADE_CTRL_F_SATURATED)
                && !(rout.flags & (ADE_CTRL_F_SATURATED | ADE_CTRL_F_REF_CLAMPED)) && !(out->flags & ADE_CTRL_F_REF_CLAMPED)) {
                /* the float pose carries eps |q| (sensor conversion): through kp, and through kd over the
                 * period (the velocity estimate), plus the float kernels' 4e-6 of the torque scale */
                const double dq = 8 * FZ_EPS * (1 + fz_absmax(qm, 4)), dqd = 2 * dq / (double)cfg->period_s;
                for (i = 0; i < 4; ++i) {
                    const double tol = 2 * (fz_absmax(cfg->kp, 4) * dq + fz_absmax(cfg->kd, 4) * dqd
                                            + fz_absmax(cfg->ki, 4) * dq * (double)cfg->period_s * (cyc + 1))
                                       + 1e-4 * (fz_dyn_scale(a, cfg->payload_kg, qd_est, NULL) + fabs(rout.tau[i]) + 1);
                    FZ_CHECK(fabs((double)out->tau[i] - rout.tau[i]) <= tol);
                }
            }
        }
#endif
        /* the track for the next cycle */
        if (valid) {
            memcpy(tk.q, qm, sizeof tk.q);
            memcpy(tk.qd, out->qd, sizeof tk.qd);
            tk.primed = 1;
            tk.stale = 0u;
        } else {
            tk.stale = tk.stale < 0xFFFFu ? tk.stale + 1u : tk.stale;
        }
        if (s == ADE_OK) {
            tk.have_ref = 1;
        } else if (!tk.holding_pose && (tk.have_ref || tk.primed)) {
            memcpy(tk.hold, out->q_ref, sizeof tk.hold);
            tk.holding_pose = 1;
        }
        tk.fault = s;
        memcpy(tk.integ, out->integral, sizeof tk.integ);
    }
}
