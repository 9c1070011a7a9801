/*
 * fuzz_traj.inc -- the harnesses of ade_traj.c (jerk-limited moves, docs/trajectories.md): included once by
 * fuzz_ade.c, whose decoding, buffer and check helpers they use.
 *
 * A case: the limits (the model's, the model's scaled by 2^-12 .. 2^12 per quantity and joint, or every
 * limit decoded), q0 and q_goal (mapped into the joint range, or decoded), and the start (at rest, a
 * decoded state, a start within the dynamic limits by a margin, or on the velocity limit). Units: rad,
 * rad/s, rad/s^2, rad/s^3, s.
 */

/* the header's named limits, slot by slot (the library's table must put each macro in its place) */
static const ade_real fz_hdr_traj[5][2][4] = {
    {{ADE_LEFT_Q1_MIN, ADE_LEFT_Q2_MIN, ADE_LEFT_Q3_MIN, ADE_LEFT_Q4_MIN},
     {ADE_RIGHT_Q1_MIN, ADE_RIGHT_Q2_MIN, ADE_RIGHT_Q3_MIN, ADE_RIGHT_Q4_MIN}},
    {{ADE_LEFT_Q1_MAX, ADE_LEFT_Q2_MAX, ADE_LEFT_Q3_MAX, ADE_LEFT_Q4_MAX},
     {ADE_RIGHT_Q1_MAX, ADE_RIGHT_Q2_MAX, ADE_RIGHT_Q3_MAX, ADE_RIGHT_Q4_MAX}},
    {{ADE_LEFT_Q1_VELOCITY_MAX, ADE_LEFT_Q2_VELOCITY_MAX, ADE_LEFT_Q3_VELOCITY_MAX, ADE_LEFT_Q4_VELOCITY_MAX},
     {ADE_RIGHT_Q1_VELOCITY_MAX, ADE_RIGHT_Q2_VELOCITY_MAX, ADE_RIGHT_Q3_VELOCITY_MAX, ADE_RIGHT_Q4_VELOCITY_MAX}},
    {{ADE_LEFT_Q1_ACCEL_MAX, ADE_LEFT_Q2_ACCEL_MAX, ADE_LEFT_Q3_ACCEL_MAX, ADE_LEFT_Q4_ACCEL_MAX},
     {ADE_RIGHT_Q1_ACCEL_MAX, ADE_RIGHT_Q2_ACCEL_MAX, ADE_RIGHT_Q3_ACCEL_MAX, ADE_RIGHT_Q4_ACCEL_MAX}},
    {{ADE_LEFT_Q1_JERK_MAX, ADE_LEFT_Q2_JERK_MAX, ADE_LEFT_Q3_JERK_MAX, ADE_LEFT_Q4_JERK_MAX},
     {ADE_RIGHT_Q1_JERK_MAX, ADE_RIGHT_Q2_JERK_MAX, ADE_RIGHT_Q3_JERK_MAX, ADE_RIGHT_Q4_JERK_MAX}},
};

#ifdef FUZZ_REFERENCE
/* the double build's structs (ade_arm.h's layout with double) */
typedef struct {
    double q_min[4], q_max[4], vel[4], acc[4], jerk[4];
} ref_traj_limits;
typedef struct {
    double t[ADE_TRAJ_SEGMENTS + 1], j[ADE_TRAJ_SEGMENTS], p[ADE_TRAJ_SEGMENTS], v[ADE_TRAJ_SEGMENTS], a[ADE_TRAJ_SEGMENTS];
} ref_traj_joint;
typedef struct {
    double duration;
    ref_traj_joint joint[4];
} ref_traj;
ade_status fuzzref_traj_plan(const ref_traj_limits *lim, const double q0[4], const double qd0[4],
                             const double qdd0[4], const double q_goal[4], ref_traj *traj);
ade_status fuzzref_traj_sample(const ref_traj *traj, double t, double q[4], double qd[4], double qdd[4]);

static void fz_widen_limits(const ade_traj_limits *l, ref_traj_limits *r)
{
    fz_widen(l->q_min, r->q_min, 4);
    fz_widen(l->q_max, r->q_max, 4);
    fz_widen(l->vel, r->vel, 4);
    fz_widen(l->acc, r->acc, 4);
    fz_widen(l->jerk, r->jerk, 4);
}
#endif

/* Limits: ADE_E_ARG for an unknown arm or NULL (lim untouched); else every field the model data's
 * (fuzz_model.h) and the header's named constant, bit for bit. */
static void fuzz_traj_limits_of(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_traj_limits *lim = (ade_traj_limits *)fz_alloc_bytes(sizeof *lim);
    const ade_status st = ade_traj_limits_of(FZ_ARM(arm), FZ_NULL(nulls, 0, lim));
    int i;
    FZ_CHECK(st == fz_expected(arm, nulls, 1, 1));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned_bytes(lim, sizeof *lim));
        return;
    }
    for (i = 0; i < 4; ++i) {
        FZ_CHECK(lim->q_min[i] == fz_lo[arm][i] && lim->q_max[i] == fz_hi[arm][i]);
        FZ_CHECK(lim->vel[i] == fz_vel[arm][i] && lim->acc[i] == fz_acc[arm][i] && lim->jerk[i] == fz_jerk[arm][i]);
        FZ_CHECK(lim->q_min[i] == fz_hdr_traj[0][arm][i] && lim->q_max[i] == fz_hdr_traj[1][arm][i]);
        FZ_CHECK(lim->vel[i] == fz_hdr_traj[2][arm][i] && lim->acc[i] == fz_hdr_traj[3][arm][i]
                 && lim->jerk[i] == fz_hdr_traj[4][arm][i]);
    }
}

/* ---- a planning case ---- */

typedef struct {
    ade_traj_limits *lim;
    ade_real *q0, *qd0, *qdd0, *goal;
    int model_limits; /* the model's limits, unscaled (the float/double comparison) */
} fz_traj_case;

/* [0, 1] from a decoded real (its fractional part); NaN and Inf pass through */
static ade_real fz_unit(ade_real x)
{
    return isfinite(x) ? x - (ade_real)floor((double)x) : x;
}

/* a state within the dynamic limits by a relative margin of 1e-3: |qdd0| <= A, |qd0| <= V and the
 * natural velocity qd0 + qdd0 |qdd0| / (2 J) within +-V (docs/trajectories.md), from u, w in [0, 1] */
static void fz_feasible_start(ade_real V, ade_real A, ade_real J, ade_real u, ade_real w, ade_real *qd, ade_real *qdd)
{
    const double m = 1.0 - 1e-3, v = (double)V * m;
    double a = (double)A * m * (2.0 * (double)u - 1.0), c = a * fabs(a) / (2.0 * (double)J), lo, hi;
    if (fabs(c) > v) {
        a *= sqrt(v / fabs(c));
        c = a * fabs(a) / (2.0 * (double)J);
    }
    lo = -v - c > -v ? -v - c : -v;
    hi = v - c < v ? v - c : v;
    *qdd = (ade_real)a;
    *qd = (ade_real)(lo + (hi - lo) * (double)w);
}

static void fz_traj_decode(fz_in *in, fz_traj_case *c)
{
    const int arm = (int)(fz_byte(in) & 1u);
    const unsigned mode = fz_byte(in);
    const unsigned lmode = mode & 3u, smode = (mode >> 2) & 3u;
    ade_traj_limits *l = (ade_traj_limits *)fz_alloc_bytes(sizeof *l);
    int i;
    for (i = 0; i < 4; ++i) {
        l->q_min[i] = fz_lo[arm][i];
        l->q_max[i] = fz_hi[arm][i];
        l->vel[i] = fz_vel[arm][i];
        l->acc[i] = fz_acc[arm][i];
        l->jerk[i] = fz_jerk[arm][i];
    }
    c->model_limits = lmode < 2u;
    if (lmode == 2u) { /* scaled by 2^k, k in [-12, 12] per quantity and joint */
        for (i = 0; i < 4; ++i) {
            l->vel[i] = (ade_real)ldexp((double)l->vel[i], (int)(fz_byte(in) % 25u) - 12);
            l->acc[i] = (ade_real)ldexp((double)l->acc[i], (int)(fz_byte(in) % 25u) - 12);
            l->jerk[i] = (ade_real)ldexp((double)l->jerk[i], (int)(fz_byte(in) % 25u) - 12);
        }
    } else if (lmode == 3u) { /* every limit decoded */
        ade_real *x = fz_reals(in, 20, "limits");
        memcpy(l, x, sizeof *l);
    }
    c->lim = l;
    if (lmode == 2u) {
        for (i = 0; i < 4; ++i) {
            fz_note("V=%.17g (%a) ", (double)l->vel[i]);
            fz_note("A=%.17g (%a) ", (double)l->acc[i]);
            fz_note("J=%.17g (%a) ", (double)l->jerk[i]);
        }
    }
    c->q0 = fz_reals(in, 4, "q0");
    c->goal = fz_reals(in, 4, "q_goal");
    c->qd0 = fz_alloc(4);
    c->qdd0 = fz_alloc(4);
    for (i = 0; i < 4; ++i) { /* mapped into the joint range unless the mode says raw */
        const ade_real span = l->q_max[i] - l->q_min[i];
        if (!(mode & 16u)) {
            c->q0[i] = l->q_min[i] + span * fz_unit(c->q0[i]);
        }
        if (!(mode & 32u)) {
            c->goal[i] = l->q_min[i] + span * fz_unit(c->goal[i]);
        }
        c->qd0[i] = c->qdd0[i] = FZ_R(0.0);
    }
    if (smode == 1u) { /* a start within the dynamic limits (margin 1e-3) */
        ade_real *u = fz_reals(in, 8, "start_u");
        for (i = 0; i < 4; ++i) {
            if (l->vel[i] > 0 && l->acc[i] > 0 && l->jerk[i] > 0 && isfinite(u[i]) && isfinite(u[4 + i])) {
                fz_feasible_start(l->vel[i], l->acc[i], l->jerk[i], fz_unit(u[i]), fz_unit(u[4 + i]), &c->qd0[i],
                                  &c->qdd0[i]);
            }
        }
    } else if (smode == 2u) { /* any decoded state */
        ade_real *v = fz_reals(in, 4, "qd0"), *a = fz_reals(in, 4, "qdd0");
        memcpy(c->qd0, v, 4 * sizeof *v);
        memcpy(c->qdd0, a, 4 * sizeof *a);
    } else if (smode == 3u) { /* on the velocity limit, at zero acceleration, towards either side */
        const unsigned s = fz_byte(in);
        for (i = 0; i < 4; ++i) {
            c->qd0[i] = ((s >> i) & 1u) ? l->vel[i] : -l->vel[i];
        }
    }
    for (i = 0; i < 4; ++i) {
        fz_note("q0'=%.17g (%a) ", (double)c->q0[i]);
    }
    for (i = 0; i < 4; ++i) {
        fz_note("goal'=%.17g (%a) ", (double)c->goal[i]);
    }
    for (i = 0; i < 4; ++i) {
        fz_note("qd0'=%.17g (%a) ", (double)c->qd0[i]);
        fz_note("qdd0'=%.17g (%a) ", (double)c->qdd0[i]);
    }
}

static int fz_traj_limits_valid(const ade_traj_limits *l)
{
    int i;
    for (i = 0; i < 4; ++i) {
        if (!(l->vel[i] > 0 && l->acc[i] > 0 && l->jerk[i] > 0 && l->q_min[i] <= l->q_max[i])) {
            return 0;
        }
    }
    return 1;
}

static int fz_traj_finite(const fz_traj_case *c)
{
    return fz_finite((const ade_real *)c->lim, 20) && fz_finite(c->q0, 4) && fz_finite(c->qd0, 4)
           && fz_finite(c->qdd0, 4) && fz_finite(c->goal, 4);
}

/* The domain where the properties are asserted (beyond it, only the status and finiteness contract):
 * every velocity, acceleration and jerk limit within 2^-12 .. 2^12 of the model's (the decoded ones
 * included), the joint ranges, q0 and q_goal within 100 rad. There nothing can overflow: a finite
 * input never gives ADE_E_NONFINITE. */
static int fz_traj_sane(const fz_traj_case *c, int arm)
{
    const double k = 4096.0 * (1 + 1e-6);
    int i;
    for (i = 0; i < 4; ++i) {
        const ade_traj_limits *l = c->lim;
        if (!(l->vel[i] >= fz_vel[arm][i] / k && l->vel[i] <= fz_vel[arm][i] * k && l->acc[i] >= fz_acc[arm][i] / k
              && l->acc[i] <= fz_acc[arm][i] * k && l->jerk[i] >= fz_jerk[arm][i] / k && l->jerk[i] <= fz_jerk[arm][i] * k
              && fabs((double)l->q_min[i]) <= 100 && fabs((double)l->q_max[i]) <= 100 && fabs((double)c->q0[i]) <= 100
              && fabs((double)c->goal[i]) <= 100)) {
            return 0;
        }
    }
    return 1;
}

/* the natural velocity of joint i (the velocity once the acceleration is ramped to zero at full jerk) */
static double fz_vnat(const fz_traj_case *c, int i)
{
    return (double)c->qd0[i] + (double)c->qdd0[i] * fabs((double)c->qdd0[i]) / (2.0 * (double)c->lim->jerk[i]);
}

/* ADE_E_LIMITS is required: a goal outside the range, or a start beyond a dynamic limit by 1e-3
 * (relative; closer, the planner's tolerance for a state sampled on a limit may accept it) */
static int fz_traj_must_refuse(const fz_traj_case *c)
{
    const double m = 1 + 1e-3;
    int i;
    for (i = 0; i < 4; ++i) {
        const ade_traj_limits *l = c->lim;
        if (c->goal[i] < l->q_min[i] || c->goal[i] > l->q_max[i] || fabs((double)c->qd0[i]) > l->vel[i] * m
            || fabs((double)c->qdd0[i]) > l->acc[i] * m
            /* the natural velocity, where the planner's qdd0^2 does not underflow (subnormal limits) */
            || ((double)c->qdd0[i] * (double)c->qdd0[i] >= 1e6 * (double)FZ_MIN && fabs(fz_vnat(c, i)) > l->vel[i] * m)) {
            return 1;
        }
    }
    return 0;
}

static int fz_traj_at_rest(const fz_traj_case *c)
{
    return fz_absmax(c->qd0, 4) == 0 && fz_absmax(c->qdd0, 4) == 0;
}

/* The tolerances of a planned joint (in units of the precision's epsilon): the distance scale of the
 * planner's root searches (|d| plus what the limits let the joint travel in a ramp time), and the
 * velocity and acceleration scales of the profile. */
typedef struct {
    double end_q, end_v, end_a; /* at the duration: |q - q_goal|, |qd|, |qdd| */
    double lim_v, lim_a;        /* above the limits, absolute */
} fz_traj_tol;

static fz_traj_tol fz_traj_tolerances(const fz_traj_case *c, int i, double T)
{
    const double V = (double)c->lim->vel[i], A = (double)c->lim->acc[i], J = (double)c->lim->jerk[i];
    const double tau = A / J + V / A, d = fabs((double)c->goal[i] - (double)c->q0[i]);
    const double dist = d + (fabs((double)c->qd0[i]) + V) * tau + A * tau * tau;
    const double vs = V + fabs((double)c->qd0[i]) + A * tau, as = A + fabs((double)c->qdd0[i]) + J * tau;
    fz_traj_tol t;
#ifdef ADE_SINGLE_PRECISION
    const double rel = 4e-5; /* float: the limits within 4e-5 relative (docs/trajectories.md: 2e-6 measured) */
#else
    const double rel = 1e-9; /* double: 1e-9 relative (measured 2e-12) */
#endif
    /* a sample's time within its segment, t - t[k], carries the rounding of t: eps T at duration T,
     * times the derivative (V, A, J) */
    t.end_q = 4096 * FZ_EPS * dist + 64 * FZ_EPS * (fabs((double)c->q0[i]) + fabs((double)c->goal[i])) + 8 * FZ_EPS * T * V;
    t.end_v = 4096 * FZ_EPS * vs + 8 * FZ_EPS * T * A;
    t.end_a = 4096 * FZ_EPS * as + 8 * FZ_EPS * T * J;
    t.lim_v = rel * V + 256 * FZ_EPS * vs + 8 * FZ_EPS * T * A;
    t.lim_a = rel * A + 256 * FZ_EPS * as + 8 * FZ_EPS * T * J;
    return t;
}

/* one sample, which must succeed */
static void fz_traj_at(const ade_traj *tr, ade_real t, ade_real *q, ade_real *qd, ade_real *qdd)
{
    FZ_CHECK(ade_traj_sample(tr, t, q, qd, qdd) == ADE_OK);
    FZ_CHECK(fz_finite(q, 4) && fz_finite(qd, 4) && fz_finite(qdd, 4));
}

/* The structure of a plan on ADE_OK, anywhere: every field finite, the duration the last joint's end,
 * each joint's segments from t = 0 in order, jerks exactly 0 or +-jerk, the stored start the start
 * state (q0 exactly; qd0 and qdd0 to the planner's clamp onto a limit, 128 eps). */
static void fz_traj_structure(const fz_traj_case *c, const ade_traj *tr)
{
    double tmax = 0.0;
    int i, k;
    FZ_CHECK(fz_finite((const ade_real *)tr, sizeof *tr / sizeof(ade_real)));
    FZ_CHECK(tr->duration >= 0);
    for (i = 0; i < 4; ++i) {
        const ade_traj_joint *jt = &tr->joint[i];
        const ade_real J = c->lim->jerk[i];
        FZ_CHECK(jt->t[0] == 0);
        for (k = 0; k < ADE_TRAJ_SEGMENTS; ++k) {
            FZ_CHECK(jt->t[k + 1] >= jt->t[k]);
            FZ_CHECK(jt->j[k] == 0 || jt->j[k] == J || jt->j[k] == -J);
        }
        tmax = (double)jt->t[ADE_TRAJ_SEGMENTS] > tmax ? (double)jt->t[ADE_TRAJ_SEGMENTS] : tmax;
        FZ_CHECK(jt->p[0] == c->q0[i]);
        FZ_CHECK(fabs((double)jt->v[0] - (double)c->qd0[i]) <= 128 * FZ_EPS * ((double)c->lim->vel[i] + fabs((double)c->qd0[i])));
        FZ_CHECK(fabs((double)jt->a[0] - (double)c->qdd0[i]) <= 128 * FZ_EPS * ((double)c->lim->acc[i] + fabs((double)c->qdd0[i])));
    }
    FZ_CHECK((double)tr->duration == tmax);
}

/* The segment scales of joint i: |p| + |v| dt + |a| dt^2 / 2 + |j| dt^3 / 6 and its derivatives' (the
 * rounding of a sample within a segment is a few eps of these). */
static void fz_traj_seg_scale(const ade_traj_joint *jt, double *sq, double *sv, double *sa)
{
    int k;
    *sq = *sv = *sa = 0.0;
    for (k = 0; k < ADE_TRAJ_SEGMENTS; ++k) {
        const double dt = (double)jt->t[k + 1] - (double)jt->t[k], j = fabs((double)jt->j[k]);
        const double p = fabs((double)jt->p[k]), v = fabs((double)jt->v[k]), a = fabs((double)jt->a[k]);
        const double q1 = p + v * dt + a * dt * dt / 2 + j * dt * dt * dt / 6, v1 = v + a * dt + j * dt * dt / 2, a1 = a + j * dt;
        *sq = q1 > *sq ? q1 : *sq;
        *sv = v1 > *sv ? v1 : *sv;
        *sa = a1 > *sa ? a1 : *sa;
    }
}

/* The sampled state at t against the limits: |qd| <= vel, |qdd| <= acc (plus tol), q within the joint
 * range or between it and q0 (a start outside may only come back). */
static void fz_traj_within(const fz_traj_case *c, double T, const ade_real *q, const ade_real *qd, const ade_real *qdd)
{
    int i;
    for (i = 0; i < 4; ++i) {
        const fz_traj_tol tol = fz_traj_tolerances(c, i, T);
        const double lo = (double)(c->q0[i] < c->lim->q_min[i] ? c->q0[i] : c->lim->q_min[i]);
        const double hi = (double)(c->q0[i] > c->lim->q_max[i] ? c->q0[i] : c->lim->q_max[i]);
        FZ_CHECK(fabs((double)qd[i]) <= (double)c->lim->vel[i] + tol.lim_v);
        FZ_CHECK(fabs((double)qdd[i]) <= (double)c->lim->acc[i] + tol.lim_a);
        FZ_CHECK((double)q[i] >= lo - tol.end_q - 64 * FZ_EPS * (1 + fabs(lo)));
        FZ_CHECK((double)q[i] <= hi + tol.end_q + 64 * FZ_EPS * (1 + fabs(hi)));
    }
}

/* The properties of a plan (sane domain): at the duration q_goal at rest; the limits at every segment
 * boundary, just before it and at the decoded times; continuity: each boundary's state equals the
 * previous segment's end (sampled one ulp before), within the segment's rounding; t < 0 gives the start
 * (q0 exactly), t > duration the sample at the duration, bit for bit. */
static void fz_traj_properties(const fz_traj_case *c, const ade_traj *tr, fz_in *in)
{
    ade_real *q = fz_alloc(4), *qd = fz_alloc(4), *qdd = fz_alloc(4);
    ade_real *q1 = fz_alloc(4), *qd1 = fz_alloc(4), *qdd1 = fz_alloc(4);
    int i, k;
    fz_traj_at(tr, tr->duration, q, qd, qdd);
    for (i = 0; i < 4; ++i) {
        const fz_traj_tol tol = fz_traj_tolerances(c, i, (double)tr->duration);
        FZ_CHECK(fabs((double)q[i] - (double)c->goal[i]) <= tol.end_q);
        FZ_CHECK(fabs((double)qd[i]) <= tol.end_v && fabs((double)qdd[i]) <= tol.end_a);
    }
    fz_traj_within(c, (double)tr->duration, q, qd, qdd);
    { /* after the end: the end, bit for bit */
        const ade_real later = tr->duration + FZ_R(1.0) + fabs(fz_real(in));
        fz_traj_at(tr, isfinite(later) ? later : FZ_MAX, q1, qd1, qdd1);
        FZ_CHECK(fz_same(q, q1, 4) && fz_same(qd, qd1, 4) && fz_same(qdd, qdd1, 4));
    }
    { /* before the start: the start */
        const ade_real before = -FZ_R(1e-3) - fabs(fz_real(in));
        fz_traj_at(tr, FZ_R(0.0), q, qd, qdd);
        fz_traj_at(tr, isfinite(before) ? before : -FZ_MAX, q1, qd1, qdd1);
        FZ_CHECK(fz_same(q, q1, 4) && fz_same(qd, qd1, 4) && fz_same(qdd, qdd1, 4));
        for (i = 0; i < 4; ++i) { /* by value: a start of -0 samples as +0 */
            FZ_CHECK(q[i] == c->q0[i]);
        }
    }
    for (i = 0; i < 4; ++i) { /* the boundaries of joint i: every joint sampled there */
        const ade_traj_joint *jt = &tr->joint[i];
        const double sub = 4 * (double)(FZ_MIN * (ade_real)FZ_EPS); /* 4 x the smallest subnormal */
        double sq, sv, sa;
        fz_traj_seg_scale(jt, &sq, &sv, &sa);
        for (k = 1; k <= ADE_TRAJ_SEGMENTS; ++k) {
            const ade_real tb = jt->t[k], tm = FZ_NEXT(tb, -FZ_MAX);
            double dt;
            if (!(tb > jt->t[k - 1])) {
                continue;
            }
            fz_traj_at(tr, tb, q, qd, qdd);
            fz_traj_at(tr, tm, q1, qd1, qdd1);
            fz_traj_within(c, (double)tr->duration, q, qd, qdd);
            fz_traj_within(c, (double)tr->duration, q1, qd1, qdd1);
            dt = (double)tb - (double)tm;
            /* plus the step of one ulp of t (and the rounding of t - t[k]: 4 eps t) times the derivative */
            dt += 4 * FZ_EPS * (double)tb;
            /* plus the subnormal spacing: below the smallest normal a sample's rounding is absolute, half
             * the smallest subnormal per operation, which 64 eps of a subnormal scale does not cover. Two
             * correctly rounded samples of an exact profile may differ by one spacing more than the
             * profile does (a ramp of 0.39 rad/s^3 from 6.9e-44 rad/s^2 in float: the sample one ulp
             * before its end is 1.4e-45, at its end 0; the exact values 7.9e-46 and 2.4e-46). */
            FZ_CHECK(fabs((double)q[i] - (double)q1[i]) <= 64 * FZ_EPS * sq + (double)c->lim->vel[i] * 2 * dt + sub);
            FZ_CHECK(fabs((double)qd[i] - (double)qd1[i]) <= 64 * FZ_EPS * sv + (double)c->lim->acc[i] * 2 * dt + sub);
            FZ_CHECK(fabs((double)qdd[i] - (double)qdd1[i]) <= 64 * FZ_EPS * sa + (double)c->lim->jerk[i] * 2 * dt + sub);
        }
    }
    for (k = 0; k < 3; ++k) { /* decoded times in [0, duration] */
        const ade_real u = fz_unit(fz_real(in));
        fz_traj_at(tr, tr->duration * (isfinite(u) ? u : FZ_R(0.5)), q, qd, qdd);
        fz_traj_within(c, (double)tr->duration, q, qd, qdd);
    }
}

/* Plan: the status contract (NULL -> ADE_E_ARG; NaN/Inf -> ADE_E_NONFINITE; a limit <= 0 or q_min >
 * q_max -> ADE_E_ARG; a goal outside the range or a start beyond a dynamic limit -> ADE_E_LIMITS; at
 * rest with the goal in range, in the sane domain, ADE_OK); traj untouched on error; the inputs const;
 * on ADE_OK the structure, and in the sane domain the properties (fz_traj_properties). In float, rest to
 * rest with the model's limits, the duration against the double build: within 1e-4 s + 1e-5 relative
 * (measured against Ruckig: 5e-6 s, docs/trajectories.md). From a moving start the duration is not
 * compared: where the goal lies within the float's distance tolerance of the natural stop (the root
 * searches' 64 eps of the limits' distance scale, 1e-5 rad with the model's limits), float and double
 * plans legitimately take different families (a 0.5 rad/s^2 start back to its own position: 0.012 s in
 * float, ending 8.6e-6 rad off, against 0.022 s). */
static void fuzz_traj_plan(fz_in *in)
{
    const unsigned nulls = fz_nulls(in);
    const int arm = (int)((in->n > 0 ? in->p[0] : 0u) & 1u); /* the case's first byte (fz_traj_decode) */
    fz_traj_case c;
    ade_traj *tr = (ade_traj *)fz_alloc_bytes(sizeof *tr);
    ade_traj_limits *l0;
    ade_real *c0, *c1, *c2, *c3;
    ade_status want, st;
    int sane;
    fz_traj_decode(in, &c);
    l0 = (ade_traj_limits *)fz_alloc_bytes(sizeof *l0);
    memcpy(l0, c.lim, sizeof *l0);
    c0 = fz_copy(c.q0, 4);
    c1 = fz_copy(c.qd0, 4);
    c2 = fz_copy(c.qdd0, 4);
    c3 = fz_copy(c.goal, 4);
    want = fz_expected(0, nulls, 6, fz_traj_finite(&c));
    if (want == ADE_OK && !fz_traj_limits_valid(c.lim)) {
        want = ADE_E_ARG;
    }
    sane = want == ADE_OK && fz_traj_sane(&c, arm);
    st = ade_traj_plan(FZ_NULL(nulls, 0, c.lim), FZ_NULL(nulls, 1, c.q0), FZ_NULL(nulls, 2, c.qd0),
                       FZ_NULL(nulls, 3, c.qdd0), FZ_NULL(nulls, 4, c.goal), FZ_NULL(nulls, 5, tr));
    fz_note("status=%g ", (double)st);
    FZ_CHECK(memcmp(l0, c.lim, sizeof *l0) == 0);
    FZ_CHECK(fz_same(c0, c.q0, 4) && fz_same(c1, c.qd0, 4) && fz_same(c2, c.qdd0, 4) && fz_same(c3, c.goal, 4));
    if (want != ADE_OK) {
        FZ_CHECK(st == want);
    } else if (fz_traj_must_refuse(&c)) { /* beyond the sane domain the planner's arithmetic may overflow first */
        FZ_CHECK(st == ADE_E_LIMITS || (!sane && st == ADE_E_NONFINITE));
    } else if (fz_traj_at_rest(&c) && sane) { /* rest to rest never overshoots: it must plan */
        FZ_CHECK(st == ADE_OK);
    } else { /* a moving start may overshoot the range; beyond the sane domain, overflow */
        FZ_CHECK(st == ADE_OK || st == ADE_E_LIMITS || (!sane && st == ADE_E_NONFINITE));
    }
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned_bytes(tr, sizeof *tr));
        return;
    }
    fz_traj_structure(&c, tr);
    if (sane) {
        fz_traj_properties(&c, tr, in);
    }
#ifdef FUZZ_REFERENCE
    if (sane && c.model_limits && fz_traj_at_rest(&c) && fz_absmax(c.q0, 4) <= 10) {
        ref_traj_limits rl;
        ref_traj rt;
        double a[4], b[4], d[4], g[4];
        fz_widen_limits(c.lim, &rl);
        fz_widen(c.q0, a, 4);
        fz_widen(c.qd0, b, 4);
        fz_widen(c.qdd0, d, 4);
        fz_widen(c.goal, g, 4);
        if (fuzzref_traj_plan(&rl, a, b, d, g, &rt) == ADE_OK) {
            FZ_CHECK(fabs((double)tr->duration - rt.duration) <= 1e-4 + 1e-5 * rt.duration);
        }
    }
#endif
}

/* Sample. The mode byte: bits 0-1 == 3, one real of the planned struct replaced by a decoded value (a
 * struct ade_traj_plan did not write); bits 2-3, t: decoded (0), u * 1.2 duration - 0.1 duration (1),
 * a segment boundary or the ulp before it (2), the duration and its neighbours (3); bits 4-5 == 3, the
 * case's start state (else at rest: the plan is the harness's cost, 5x more from a moving start).
 * Checks: NULL -> ADE_E_ARG; t or duration NaN/Inf -> ADE_E_NONFINITE; duration < 0 -> ADE_E_ARG; a
 * planned struct -> ADE_OK, a replaced field ADE_OK or ADE_E_NONFINITE; outputs untouched on error,
 * finite on ADE_OK; traj const; for a planned struct in the sane domain: within the limits, t <= 0
 * the start (bit for bit the sample at 0), t >= duration the sample at the duration; in float, the
 * float struct widened and sampled by the double build, within 64 eps of the segment scales. */
static void fuzz_traj_sample(fz_in *in)
{
    const unsigned nulls = fz_nulls(in);
    const unsigned mode = fz_byte(in);
    const int arm = (int)((in->n > 0 ? in->p[0] : 0u) & 1u);
    fz_traj_case c;
    ade_traj *tr = (ade_traj *)fz_alloc_bytes(sizeof *tr), *tr0;
    ade_real *q = fz_alloc(4), *qd = fz_alloc(4), *qdd = fz_alloc(4), *t;
    const int corrupt = (mode & 3u) == 3u;
    int planned, sane;
    ade_status want, st;
    fz_traj_decode(in, &c);
    if (((mode >> 4) & 3u) != 3u) { /* at rest on three inputs in four: a moving start's plan costs 5x more */
        memset(c.qd0, 0, 4 * sizeof *c.qd0);
        memset(c.qdd0, 0, 4 * sizeof *c.qdd0);
    }
    planned = ade_traj_plan(c.lim, c.q0, c.qd0, c.qdd0, c.goal, tr) == ADE_OK;
    if (!planned) { /* the default move of docs/trajectories.md, from the model's limits */
        static const ade_real a[4] = {FZ_R(0.0), -FZ_R(0.3), FZ_R(0.2), FZ_R(0.4)}, b[4] = {FZ_R(0.9), FZ_R(0.5), -FZ_R(0.6), FZ_R(1.1)};
        int i;
        FZ_CHECK(ade_traj_limits_of(FZ_ARM(arm), c.lim) == ADE_OK);
        for (i = 0; i < 4; ++i) {
            c.q0[i] = a[i];
            c.goal[i] = b[i];
            c.qd0[i] = c.qdd0[i] = FZ_R(0.0);
        }
        FZ_CHECK(ade_traj_plan(c.lim, c.q0, c.qd0, c.qdd0, c.goal, tr) == ADE_OK);
    }
    sane = fz_traj_sane(&c, arm);
    if (corrupt) {
        const unsigned k = fz_byte(in) % (unsigned)(sizeof *tr / sizeof(ade_real));
        ade_real *x = fz_reals(in, 1, "field");
        ((ade_real *)tr)[k] = *x;
        fz_note("field index %g ", (double)k);
    }
    switch ((mode >> 2) & 3u) {
    case 0:
        t = fz_reals(in, 1, "t");
        break;
    case 1:
        t = fz_reals(in, 1, "u");
        *t = isfinite(*t) ? tr->duration * (FZ_R(1.2) * fz_unit(*t) - FZ_R(0.1)) : *t;
        break;
    case 2: {
        const unsigned b = fz_byte(in);
        t = fz_alloc(1);
        *t = tr->joint[b & 3u].t[(b >> 2) % (ADE_TRAJ_SEGMENTS + 1)];
        *t = (b & 128u) ? FZ_NEXT(*t, -FZ_MAX) : *t;
        break;
    }
    default: {
        const unsigned b = fz_byte(in);
        t = fz_alloc(1);
        *t = (b & 1u) ? FZ_NEXT(tr->duration, (b & 2u) ? FZ_MAX : -FZ_MAX) : tr->duration;
        break;
    }
    }
    fz_note("t'=%.17g (%a) ", (double)*t);
    tr0 = (ade_traj *)fz_alloc_bytes(sizeof *tr0);
    memcpy(tr0, tr, sizeof *tr);
    want = fz_expected(0, nulls, 4, isfinite(*t) && isfinite(tr->duration));
    if (want == ADE_OK && tr->duration < 0) {
        want = ADE_E_ARG;
    }
    st = ade_traj_sample(FZ_NULL(nulls, 0, tr), *t, FZ_NULL(nulls, 1, q), FZ_NULL(nulls, 2, qd), FZ_NULL(nulls, 3, qdd));
    FZ_CHECK(memcmp(tr0, tr, sizeof *tr) == 0);
    FZ_CHECK(want != ADE_OK ? st == want : (st == ADE_OK || (corrupt && st == ADE_E_NONFINITE)));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(q, 4) && fz_poisoned(qd, 4) && fz_poisoned(qdd, 4));
        return;
    }
    FZ_CHECK(fz_finite(q, 4) && fz_finite(qd, 4) && fz_finite(qdd, 4));
    if (corrupt) {
        return;
    }
    if (sane) {
        fz_traj_within(&c, (double)tr->duration, q, qd, qdd);
    }
    if (*t <= 0 || *t >= tr->duration) { /* outside: the start or the end, bit for bit */
        ade_real *q1 = fz_alloc(4), *qd1 = fz_alloc(4), *qdd1 = fz_alloc(4);
        int i;
        fz_traj_at(tr, *t <= 0 ? FZ_R(0.0) : tr->duration, q1, qd1, qdd1);
        FZ_CHECK(fz_same(q, q1, 4) && fz_same(qd, qd1, 4) && fz_same(qdd, qdd1, 4));
        for (i = 0; i < 4; ++i) { /* by value: a start of -0 samples as +0 */
            FZ_CHECK(*t > 0 || q[i] == c.q0[i]);
        }
    }
#ifdef FUZZ_REFERENCE
    {
        ref_traj rt;
        double rq[4], rqd[4], rqdd[4];
        int i;
        rt.duration = (double)tr->duration;
        for (i = 0; i < 4; ++i) {
            fz_widen(tr->joint[i].t, rt.joint[i].t, ADE_TRAJ_SEGMENTS + 1);
            fz_widen(tr->joint[i].j, rt.joint[i].j, ADE_TRAJ_SEGMENTS);
            fz_widen(tr->joint[i].p, rt.joint[i].p, ADE_TRAJ_SEGMENTS);
            fz_widen(tr->joint[i].v, rt.joint[i].v, ADE_TRAJ_SEGMENTS);
            fz_widen(tr->joint[i].a, rt.joint[i].a, ADE_TRAJ_SEGMENTS);
        }
        FZ_CHECK(fuzzref_traj_sample(&rt, (double)*t, rq, rqd, rqdd) == ADE_OK);
        for (i = 0; i < 4; ++i) {
            double sq, sv, sa, tk = (double)*t;
            fz_traj_seg_scale(&tr->joint[i], &sq, &sv, &sa);
            /* the float time within the segment carries eps |t|: times the velocity, acceleration, jerk */
            tk = fabs(tk) < (double)tr->duration ? fabs(tk) : (double)tr->duration;
            /* plus the subnormal spacing of float, carried through up to three factors of the time */
            const double sub = 4 * (double)(FZ_MIN * (ade_real)FZ_EPS) * (1 + tk) * (1 + tk) * (1 + tk);
            FZ_CHECK(fabs((double)q[i] - rq[i]) <= 64 * FZ_EPS * sq + 4 * FZ_EPS * tk * sv + sub);
            FZ_CHECK(fabs((double)qd[i] - rqd[i]) <= 64 * FZ_EPS * sv + 4 * FZ_EPS * tk * sa + sub);
            FZ_CHECK(fabs((double)qdd[i] - rqdd[i]) <= 64 * FZ_EPS * sa + 4 * FZ_EPS * tk * fabs((double)c.lim->jerk[i]) + sub);
        }
    }
#endif
}
