/*
 * ade_traj.c -- jerk-limited, time-synchronised joint trajectories of the two 4-DOF ADE arms.
 *
 * GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/ade_traj.c.j2).
 * Generator: derive 0.1.0 / codegen c-4
 * Model data sha256: 61b2821a3999e6abcb9506d4d99c3c561fe2b8553d27afa49975aa5cd472b551
 *
 * Per joint, from (p0, v0, a0) to (p0 + d, 0, 0) under |v| <= V, |a| <= A, |j| <= J (docs/trajectories.md):
 *   * which way the joint finishes: let Db be the distance of the time-optimal stop from (v0, a0).
 *     For d >= Db the joint finishes moving forwards ("up"), else backwards: the other case is the
 *     same problem mirrored (d, v0, a0 negated), so the code solves the up case only.
 *   * time-optimal profile (up case): push (jerk +J, acceleration capped at A) for a time u, then
 *     stop time-optimally (jerk -J, plateau at -A if reached, jerk +J). The distance D(u) grows with
 *     u; the u with D(u) = d is found by a bracketed root search. If the push would take the
 *     velocity past V, the profile is instead: reach V, cruise, stop.
 *   * every joint ends at the same time T (the slowest joint's optimum). A faster joint is planned
 *     for T: first by lowering its cruise velocity vc (reach vc time-optimally, cruise, stop: the
 *     rest-to-rest case always takes this form); where no vc fits, by finishing with a final
 *     deceleration alpha (reach (v_h, -alpha) time-optimally, hold -alpha, ramp to zero), alpha
 *     searched so that the duration is T. If neither fits the joint takes its time-optimal profile
 *     and rests at its goal until T.
 * Every profile has at most 7 pieces of constant jerk. No heap, no recursion, bounded loops.
 */
#include "ade_arm.h"

#include <math.h>
#include <stddef.h>

#ifdef ADE_SINGLE_PRECISION
#define ADE_R(x) x##f
#define ADE_SQRT sqrtf
#define ADE_CBRT cbrtf
#define ADE_FABS fabsf
#define TR_EPS ADE_R(1.1920929e-07)
#define TR_MAXIT 40
#define TR_SYNC_TOL ADE_R(1e-4)
#define TR_FTOL ADE_R(64.0)
#else
#define ADE_R(x) x
#define ADE_SQRT sqrt
#define ADE_CBRT cbrt
#define ADE_FABS fabs
#define TR_EPS ADE_R(2.220446049250313e-16)
#define TR_MAXIT 64
#define TR_SYNC_TOL ADE_R(1e-9)
#define TR_FTOL ADE_R(16.0)
#endif
#define ADE_ISFINITE(x) isfinite(x)
/* TR_FTOL: the distance tolerance of the root searches, in rounding units of the joint's distances.
 * TR_SYNC_TOL: the relative mismatch between a synchronised joint's end and the trajectory's
 * duration that is taken as synchronised (root-search resolution; the joint then rests until the end). */
/* Relative tolerance of the limit checks of an initial state (a state sampled from a previous plan
 * may sit on a limit up to rounding). */
#define TR_STATE_TOL (ADE_R(64.0) * TR_EPS)

typedef ade_real R;

/* ---- profiles: up to 7 pieces (jerk, duration) ---- */
typedef struct {
    R j[ADE_TRAJ_SEGMENTS];
    R t[ADE_TRAJ_SEGMENTS];
    R ae[ADE_TRAJ_SEGMENTS]; /* the acceleration at the piece's end, by construction (see prof_add) */
    int n;
} tr_prof;

/* One joint's limits. */
typedef struct {
    R V, A, J;
} tr_lim;

static R tr_max(R a, R b) { return a > b ? a : b; }
static R tr_min(R a, R b) { return a < b ? a : b; }

/* Appends a piece of jerk j for time t ending at acceleration ae, the value the profile is built to reach
 * there (a ramp's peak or target, a plateau's level, 0 for a cruise): a run of the profile starts each piece
 * from it, so the rounding of a + j t is not carried on (held through a long cruise, a residual of one ulp
 * of the acceleration would integrate into a velocity and position error growing with its duration). */
static void prof_add(tr_prof *p, R j, R t, R ae)
{
    if (p->n < ADE_TRAJ_SEGMENTS) {
        p->j[p->n] = j;
        p->t[p->n] = t > ADE_R(0.0) ? t : ADE_R(0.0);
        p->ae[p->n] = ae;
        p->n += 1;
    }
}

/* Runs profile p from velocity v, acceleration a: returns the displacement; *v_out, *a_out, *dur. */
static R prof_run(const tr_prof *p, R v, R a, R *v_out, R *a_out, R *dur)
{
    R x = ADE_R(0.0), T = ADE_R(0.0);
    int k;
    for (k = 0; k < p->n; ++k) {
        const R t = p->t[k], j = p->j[k];
        x += t * (v + t * (a * ADE_R(0.5) + t * j * (ADE_R(1.0) / ADE_R(6.0))));
        v += t * (a + t * j * ADE_R(0.5));
        a = p->ae[k];
        T += t;
    }
    *v_out = v;
    *a_out = a;
    *dur = T;
    return x;
}

/* One piece of constant jerk j for time t (clamped at 0, as prof_add does) run from (*x, *v): the
 * arithmetic of prof_run, for the root searches' evaluations, which need the distance and duration only
 * (building the pieces and running them cost twice as much). The acceleration after it is ae. */
static void piece_run(R j, R t, R a, R *x, R *v, R *T)
{
    t = t > ADE_R(0.0) ? t : ADE_R(0.0);
    *x += t * (*v + t * (a * ADE_R(0.5) + t * j * (ADE_R(1.0) / ADE_R(6.0))));
    *v += t * (a + t * j * ADE_R(0.5));
    *T += t;
}

/* The time-optimal change from (v, a) to (vt, at) (|a|, |at| <= A): a ramp of jerk sJ to the peak
 * ap, a plateau at ap = sA if reached, a ramp of jerk -sJ to at. s = +1 when vt lies above the
 * velocity a single ramp from a to at reaches. */
typedef struct {
    R j;  /* the first ramp's jerk, s J */
    R ap; /* the peak acceleration, signed (s ap) */
    R t1, tp, t3; /* the durations of the ramp, the plateau, the ramp */
} tr_xfer;

static void transfer_shape(R v, R a, R vt, R at, const tr_lim *L, tr_xfer *x)
{
    const R J = L->J, A = L->A;
    R vdir, s, dv, a1, at1, ap2, ap, tp = ADE_R(0.0);
    if (at >= a) {
        vdir = v + (at * at - a * a) / (ADE_R(2.0) * J);
    } else {
        vdir = v + (a * a - at * at) / (ADE_R(2.0) * J);
    }
    s = vt >= vdir ? ADE_R(1.0) : ADE_R(-1.0);
    dv = s * (vt - v);
    a1 = s * a;
    at1 = s * at;
    ap2 = J * dv + (a1 * a1 + at1 * at1) * ADE_R(0.5);
    ap = ADE_SQRT(tr_max(ap2, ADE_R(0.0)));
    /* the peak is the smaller root that is not below both ends (it is negative when both ends are
     * and the velocity change is small) */
    ap = -ap >= tr_max(a1, at1) ? -ap : tr_max(ap, tr_max(a1, at1));
    if (ap > A) {
        ap = A;
        tp = (dv - (ADE_R(2.0) * A * A - a1 * a1 - at1 * at1) / (ADE_R(2.0) * J)) / A;
    }
    x->j = s * J;
    x->ap = s * ap;
    x->t1 = (ap - a1) / J;
    x->tp = tp;
    x->t3 = (ap - at1) / J;
}

/* Appends the transfer from (v, a) to (vt, at) to p. Returns the peak acceleration (signed). */
static R transfer(R v, R a, R vt, R at, const tr_lim *L, tr_prof *p)
{
    tr_xfer x;
    transfer_shape(v, a, vt, at, L, &x);
    prof_add(p, x.j, x.t1, x.ap);
    prof_add(p, ADE_R(0.0), x.tp, x.ap);
    prof_add(p, -x.j, x.t3, at);
    return x.ap;
}

/* Runs the transfer from (*v, a) to (vt, at) without storing it: advances *x, *v (to about vt), *T;
 * *s: its shape. */
static void transfer_run(R a, R vt, R at, const tr_lim *L, R *x, R *v, R *T, tr_xfer *s)
{
    transfer_shape(*v, a, vt, at, L, s);
    piece_run(s->j, s->t1, a, x, v, T);
    piece_run(ADE_R(0.0), s->tp, s->ap, x, v, T);
    piece_run(-s->j, s->t3, s->ap, x, v, T);
}

/* The derivatives of a transfer's distance x and duration T over its target velocity vt (the start and
 * the target acceleration fixed): with ap its peak (signed: s |ap|, s its direction, where the transfer
 * is regular) and t3 its last ramp, dT/dvt = 1 / ap and dx/dvt = vt / ap + J t3^2 / (2 |ap|) (the
 * plateau, or the peak of the ramps, moves; everything after it is carried by the velocity change).
 * Returns dx/dvt - vt dT/dvt = J t3^2 / (2 |ap|), the part that does not depend on vt; 0 where the peak
 * is 0 (a degenerate transfer: the searches then bisect). */
static R xfer_dx(const tr_xfer *s)
{
    const R J = ADE_FABS(s->j);
    return s->ap != ADE_R(0.0) ? J * s->t3 * s->t3 / (ADE_R(2.0) * ADE_FABS(s->ap)) : ADE_R(0.0);
}

/* ---- bracketed root search (Anderson-Bjorck), f(lo) <= 0 <= f(hi) ----
 * One copy per function it searches (TR_ROOT), called directly: no calls through pointers, so the
 * static stack analysis bounds every path. Returns the x with the smallest |f| seen. */
#define TR_ROOT(name, F, CTX)                                                                          \
    static R name(const CTX *ctx, R a, R fa, R b, R fb, R ftol)                                       \
    {                                                                                                 \
        R best = ADE_FABS(fa) < ADE_FABS(fb) ? a : b, fbest = tr_min(ADE_FABS(fa), ADE_FABS(fb));    \
        R width = ADE_FABS(b - a);                                                                    \
        int it;                                                                                       \
        for (it = 0; it < TR_MAXIT && fbest > ftol; ++it) {                                           \
            R c, fc;                                                                                  \
            const R lo = tr_min(a, b), hi = tr_max(a, b);                                             \
            c = fb != fa ? b - fb * (b - a) / (fb - fa) : ADE_R(0.5) * (a + b);                        \
            /* bisect when the secant leaves the bracket or the bracket stopped halving */            \
            if (!(c > lo && c < hi) || (it % 4 == 3 && ADE_FABS(b - a) > ADE_R(0.5) * width)) {      \
                c = ADE_R(0.5) * (a + b);                                                             \
            }                                                                                         \
            if (it % 4 == 3) {                                                                        \
                width = ADE_FABS(b - a);                                                              \
            }                                                                                         \
            if (!(c > lo && c < hi) || hi - lo <= ADE_R(4.0) * TR_EPS * (ADE_FABS(lo) + ADE_FABS(hi))) { \
                break; /* the bracket is a few ulps wide */                                           \
            }                                                                                         \
            fc = F(ctx, c);                                                                           \
            if (ADE_FABS(fc) < fbest) {                                                               \
                best = c;                                                                             \
                fbest = ADE_FABS(fc);                                                                 \
            }                                                                                         \
            if ((fc < ADE_R(0.0)) != (fb < ADE_R(0.0))) {                                             \
                a = b;                                                                                \
                fa = fb;                                                                              \
            } else {                                                                                  \
                const R m = ADE_R(1.0) - fc / fb;                                                     \
                fa *= m > ADE_R(0.0) ? m : ADE_R(0.5);                                                \
            }                                                                                         \
            b = c;                                                                                    \
            fb = fc;                                                                                  \
        }                                                                                             \
        return best;                                                                                  \
    }

/* ---- bracketed Newton search, f(a), f(b) of opposite signs ----
 * For the functions whose derivative comes with their value (F(ctx, x, &df)): from x0 (the secant point
 * where x0 lies outside the bracket), a Newton step from the last point, a bisection where the step
 * leaves the bracket or the bracket stopped halving; the bracket is kept by the signs, so it converges
 * whatever the derivative's quality (quadratically where it is right). Returns the x with the smallest
 * |f| seen. */
#define TR_NEWTON(name, F, CTX)                                                                        \
    static R name(const CTX *ctx, R a, R fa, R b, R fb, R ftol, R x0)                                \
    {                                                                                                 \
        R best = ADE_FABS(fa) < ADE_FABS(fb) ? a : b, fbest = tr_min(ADE_FABS(fa), ADE_FABS(fb));    \
        R x = x0 > tr_min(a, b) && x0 < tr_max(a, b) ? x0 : b - fb * (b - a) / (fb - fa);           \
        R width = ADE_FABS(b - a);                                                                    \
        int it;                                                                                       \
        for (it = 0; it < TR_MAXIT && fbest > ftol; ++it) {                                           \
            const R lo = tr_min(a, b), hi = tr_max(a, b);                                             \
            R fx, dfx;                                                                                \
            if (!(x > lo && x < hi) || (it % 3 == 2 && ADE_FABS(b - a) > ADE_R(0.5) * width)) {       \
                x = ADE_R(0.5) * (a + b);                                                             \
            }                                                                                         \
            if (it % 3 == 2) {                                                                        \
                width = ADE_FABS(b - a);                                                              \
            }                                                                                         \
            if (!(x > lo && x < hi) || hi - lo <= ADE_R(4.0) * TR_EPS * (ADE_FABS(lo) + ADE_FABS(hi))) { \
                break; /* the bracket is a few ulps wide */                                           \
            }                                                                                         \
            fx = F(ctx, x, &dfx);                                                                     \
            if (ADE_FABS(fx) < fbest) {                                                               \
                best = x;                                                                             \
                fbest = ADE_FABS(fx);                                                                 \
            }                                                                                         \
            if ((fx < ADE_R(0.0)) == (fa < ADE_R(0.0))) {                                             \
                a = x;                                                                                \
                fa = fx;                                                                              \
            } else {                                                                                  \
                b = x;                                                                                \
                fb = fx;                                                                              \
            }                                                                                         \
            x = dfx != ADE_R(0.0) ? x - fx / dfx : ADE_R(0.5) * (a + b);                              \
        }                                                                                             \
        return best;                                                                                  \
    }

/* ---- one joint, up case: d >= Db ---- */
typedef struct {
    R d, v0, a0, T;     /* distance, initial velocity and acceleration, target duration */
    R alpha;            /* final deceleration of the K family */
    R ftol;             /* tolerance of the distance (root searches) */
    R *kc;              /* NULL, or (alpha, w, |T error|) of the closest K profile a search found */
    tr_lim L;
} tr_joint;

/* The push of duration u from a0: jerk +J, then a plateau at A. */
static void push(const tr_joint *c, R u, tr_prof *p)
{
    const R tr = (c->L.A - c->a0) / c->L.J;
    const R ae = u < tr ? c->a0 + c->L.J * u : c->L.A;
    prof_add(p, c->L.J, tr_min(u, tr), ae);
    prof_add(p, ADE_R(0.0), u - tr, ae);
}

/* Push u then stop: the time-optimal family. Returns the distance; *peak: the stop's peak deceleration. */
static R push_stop(const tr_joint *c, R u, tr_prof *p, R *peak)
{
    R v, a, T;
    p->n = 0;
    push(c, u, p);
    (void)prof_run(p, c->v0, c->a0, &v, &a, &T);
    *peak = -transfer(v, a, ADE_R(0.0), ADE_R(0.0), &c->L, p);
    return prof_run(p, c->v0, c->a0, &v, &a, &T);
}

static R f_push(const tr_joint *ctx, R u)
{
    const tr_joint *c = ctx;
    const R tr = (c->L.A - c->a0) / c->L.J;
    const R ae = u < tr ? c->a0 + c->L.J * u : c->L.A;
    R x = ADE_R(0.0), v = c->v0, T = ADE_R(0.0);
    piece_run(c->L.J, tr_min(u, tr), c->a0, &x, &v, &T); /* push_stop's profile, run as built */
    piece_run(ADE_R(0.0), u - tr, ae, &x, &v, &T);
    {
        tr_xfer s;
        transfer_run(ae, ADE_R(0.0), ADE_R(0.0), &c->L, &x, &v, &T, &s);
    }
    return x - c->d;
}

TR_ROOT(root_push, f_push, tr_joint)

/* Reach (vc, 0), [cruise], stop: returns the distance without cruise, *T12 its duration. */
static R cruise_prof(const tr_joint *c, R vc, tr_prof *p, R *T12)
{
    R v, a, T1, T2, x1, x2;
    tr_prof q;
    int k;
    p->n = 0;
    q.n = 0;
    (void)transfer(c->v0, c->a0, vc, ADE_R(0.0), &c->L, p);
    x1 = prof_run(p, c->v0, c->a0, &v, &a, &T1);
    (void)transfer(vc, ADE_R(0.0), ADE_R(0.0), ADE_R(0.0), &c->L, &q);
    x2 = prof_run(&q, vc, ADE_R(0.0), &v, &a, &T2);
    prof_add(p, ADE_R(0.0), ADE_R(0.0), ADE_R(0.0)); /* the cruise, at zero acceleration */
    for (k = 0; k < q.n; ++k) {
        prof_add(p, q.j[k], q.t[k], q.ae[k]);
    }
    *T12 = T1 + T2;
    return x1 + x2;
}

/* g(vc) = D12(vc) + vc (T - T12(vc)) - d: zero when the cruise at vc fills the duration T. *dg: its
 * derivative over vc, the cruise's duration plus half the two ramps next to it (xfer_dx: the reach's
 * ramp to zero acceleration gives J t3^2 / (2 |ap|) = t3 / 2, the stop's by symmetry). */
static R f_cruise_d(const tr_joint *ctx, R vc, R *dg)
{
    const tr_joint *c = ctx;
    R x1 = ADE_R(0.0), x2 = ADE_R(0.0), v = c->v0, T12 = ADE_R(0.0);
    tr_xfer s1, s2;
    transfer_run(c->a0, vc, ADE_R(0.0), &c->L, &x1, &v, &T12, &s1); /* cruise_prof's, run as built */
    v = vc;
    transfer_run(ADE_R(0.0), ADE_R(0.0), ADE_R(0.0), &c->L, &x2, &v, &T12, &s2);
    *dg = (c->T - T12) + xfer_dx(&s1) + ADE_R(0.5) * s2.t1;
    return (x1 + x2) + vc * (c->T - T12) - c->d;
}

static R f_cruise(const tr_joint *ctx, R vc)
{
    R dg;
    return f_cruise_d(ctx, vc, &dg);
}

TR_NEWTON(root_cruise, f_cruise_d, tr_joint)

/* The K family at c->alpha: reach (v_h, -alpha), v_h = alpha^2 / (2J) + alpha w, hold -alpha for w,
 * ramp to zero. Returns the distance; *T its duration, *vmax its largest velocity. */
static R k_prof(const tr_joint *c, R w, tr_prof *p, R *T, R *vmax)
{
    const R al = c->alpha, J = c->L.J;
    const R vh = al * al / (ADE_R(2.0) * J) + al * w;
    R v, a, ap, x;
    p->n = 0;
    ap = transfer(c->v0, c->a0, vh, -al, &c->L, p);
    *vmax = tr_max(c->v0, vh);
    if (ap > ADE_R(0.0)) { /* the velocity peaks where the acceleration passes zero on the way down */
        *vmax = tr_max(*vmax, vh + al * al / (ADE_R(2.0) * J));
    }
    prof_add(p, ADE_R(0.0), w, -al);
    prof_add(p, J, al / J, ADE_R(0.0));
    x = prof_run(p, c->v0, c->a0, &v, &a, T);
    return x;
}

/* The K profile's distance error at hold w (k_prof's profile, run as built); *df: its derivative over w,
 * alpha dx_tr/dvh + vh (the transfer reaches v_h(w) = alpha^2 / (2J) + alpha w, the hold carries it). */
static R f_k_dist_d(const tr_joint *ctx, R w, R *df)
{
    const tr_joint *c = ctx;
    const R al = c->alpha, J = c->L.J, vh = al * al / (ADE_R(2.0) * J) + al * w;
    R x = ADE_R(0.0), v = c->v0, T = ADE_R(0.0);
    tr_xfer s;
    transfer_run(c->a0, vh, -al, &c->L, &x, &v, &T, &s);
    piece_run(ADE_R(0.0), w, -al, &x, &v, &T);
    piece_run(J, al / J, -al, &x, &v, &T);
    *df = s.ap != ADE_R(0.0) ? al * (vh / s.ap + xfer_dx(&s)) + vh : ADE_R(0.0);
    return x - c->d;
}

static R f_k_dist(const tr_joint *ctx, R w)
{
    R df;
    return f_k_dist_d(ctx, w, &df);
}

TR_NEWTON(root_kdist, f_k_dist_d, tr_joint)

/* The K profile at c->alpha with hold w into *p: its duration, or -1 where it passes V. */
static R k_at(const tr_joint *c, R w, tr_prof *p)
{
    R T, vmax;
    (void)k_prof(c, w, p, &T, &vmax);
    return vmax > c->L.V * (ADE_R(1.0) + TR_STATE_TOL) ? ADE_R(-1.0) : T;
}

/* The K profile at alpha that travels d into *p, *w_out its hold: returns its duration (negative when
 * none exists within V). */
static R k_solve(tr_joint *c, R alpha, R ftol, tr_prof *p, R *w_out)
{
    R lo = ADE_R(0.0), hi, flo, fhi, d0, w, wV;
    int k;
    c->alpha = alpha;
    flo = f_k_dist_d(c, lo, &d0);
    if (flo > ftol) {
        return ADE_R(-1.0);
    }
    { /* the velocity limit: the hold starts at v_h = alpha^2 / (2J) + alpha w <= V, and from a0 >= 0 the
       * acceleration passes zero on its way to -alpha at a velocity >= v_h + alpha^2 / (2J) <= V: so
       * w <= wV; where the distance needs a longer hold there is no profile at this alpha (found before
       * the search, which took 5 to 15 evaluations to find a profile then refused) */
        const R vpass = c->a0 >= ADE_R(0.0) ? alpha * alpha / c->L.J : alpha * alpha / (ADE_R(2.0) * c->L.J);
        wV = (c->L.V - vpass) / alpha;
        if (!(wV >= ADE_R(0.0))) {
            return ADE_R(-1.0);
        }
    }
    if (ADE_FABS(flo) <= ftol) {
        w = lo;
    } else {
        /* a first hold: the root of f(0) + f'(0) w + alpha w^2 / 2, the hold's growth exact (its distance
         * (v_h^2 - v_s^2) / (2 alpha) is quadratic in w), the transfer's linearised; the Newton search
         * starts from the step after it (the secant of [0, hi] was far off: 5 to 8 evaluations) */
        const R r = -flo, dd = tr_max(d0, ADE_R(0.0));
        const R wg = tr_min(ADE_R(2.0) * r / (dd + ADE_SQRT(dd * dd + ADE_R(2.0) * alpha * r)), wV);
        R dg, dh;
        const R fg = f_k_dist_d(c, wg, &dg);
        R x0 = dg > ADE_R(0.0) ? wg - fg / dg : wg;
        if (ADE_FABS(fg) <= ftol) {
            w = wg;
        } else if (fg > ADE_R(0.0)) {
            w = root_kdist(c, lo, flo, wg, fg, ftol, x0);
        } else if (wg >= wV) {
            return ADE_R(-1.0);
        } else {
            lo = wg;
            flo = fg;
            /* an upper bracket: the Newton step from wg (f grows faster than its linearisation: the
             * step passes the root), else the hold alone covering the rest at its smallest velocity;
             * within wV */
            hi = tr_min(x0 > wg ? x0 : ADE_SQRT(ADE_R(2.0) * r / alpha) + c->L.A / c->L.J, wV);
            fhi = f_k_dist_d(c, hi, &dh);
            x0 = dh > ADE_R(0.0) ? hi - fhi / dh : x0; /* the search goes on from the last point */
            if (fhi < ADE_R(0.0) && hi < wV) {
                lo = hi;
                flo = fhi;
                hi = tr_min(tr_max(ADE_SQRT(ADE_R(2.0) * r / alpha) + c->L.A / c->L.J, hi), wV);
                fhi = f_k_dist(c, hi);
            }
            if (hi >= wV && fhi < -ftol) {
                return ADE_R(-1.0);
            }
            for (k = 0; k < 60 && fhi < ADE_R(0.0); ++k) {
                lo = hi;
                flo = fhi;
                hi *= ADE_R(2.0);
                fhi = f_k_dist(c, hi);
            }
            if (fhi < ADE_R(0.0)) {
                return ADE_R(-1.0);
            }
            w = ADE_FABS(fhi) <= ftol ? hi : root_kdist(c, lo, flo, hi, fhi, ftol, x0);
        }
    }
    *w_out = w;
    return k_at(c, w, p);
}

static R f_k_time(const tr_joint *ctx, R alpha)
{
    tr_joint c = *ctx;
    tr_prof p;
    R w;
    const R T = k_solve(&c, alpha, c.ftol, &p, &w);
    if (T >= ADE_R(0.0) && c.kc != NULL && ADE_FABS(T - c.T) < c.kc[2]) {
        c.kc[0] = alpha;
        c.kc[1] = w;
        c.kc[2] = ADE_FABS(T - c.T);
    }
    return T < ADE_R(0.0) ? ADE_R(-1e30) : T - c.T;
}

/* f_k_time over b = 1 / sqrt(alpha): where the hold makes most of the move, its duration grows like
 * sqrt(2 d / alpha), nearly linear in b, and the secant steps of the search land close (over alpha the
 * search took 5 to 8 evaluations). */
static R k_alpha(R b) { return ADE_R(1.0) / (b * b); }

static R f_k_time_b(const tr_joint *ctx, R b)
{
    return f_k_time(ctx, k_alpha(b));
}

TR_ROOT(root_ktime, f_k_time_b, tr_joint)


/* Rest to rest (v0 = a0 = 0), Ta(v): the time to reach v from rest (and to stop from v), ramps of
 * jerk J, a plateau at A if reached (v J >= A^2): v / A + A / J, else 2 sqrt(v / J).
 * The peak velocity of the profile without cruise over d >= 0: vp Ta(vp) = d. */
static R rest_peak(R d, const tr_lim *L)
{
    const R A = L->A, J = L->J, h = A / J;
    const R vp = ADE_R(0.5) * A * (-h + ADE_SQRT(h * h + ADE_R(4.0) * d / A));
    if (vp * J >= A * A) {
        return vp;
    }
    { /* 2 vp^(3/2) / sqrt(J) = d */
        const R c = ADE_R(0.5) * d * ADE_SQRT(J);
        return ADE_CBRT(c * c);
    }
}

/* Scale of the distance errors of a joint (for the root-search tolerances): the size of the terms
 * v t, a t^2 of its profile. It is built from the velocity the move can reach (vr: the start's, plus the
 * peak of a rest-to-rest move over d), not from V: where V or A is far out of reach (slow jerk, high
 * limits), a scale from the limits exceeded the move itself, and so did the tolerances (float: a joint
 * ended 0.67 rad off its goal with ADE_OK). */
static R dist_scale(const tr_joint *c)
{
    const R J = c->L.J, A = c->L.A;
    const R vr = tr_min(c->L.V, ADE_FABS(c->v0) + c->a0 * c->a0 / (ADE_R(2.0) * J) + rest_peak(ADE_FABS(c->d), &c->L));
    const R tau = vr * J >= A * A ? vr / A + A / J : ADE_R(2.0) * ADE_SQRT(vr / J); /* Ta(vr) */
    const R ar = tr_max(ADE_FABS(c->a0), tr_min(A, ADE_SQRT(vr * J)));
    const R tau_l = A / J + c->L.V / A; /* the bound from the limits alone: where vr overflows (NaN) */
    const R from_limits = ADE_FABS(c->d) + (ADE_FABS(c->v0) + c->L.V) * tau_l + A * tau_l * tau_l;
    return tr_min(ADE_FABS(c->d) + (ADE_FABS(c->v0) + vr) * tau + ar * tau * tau, from_limits);
}

/* Rest to rest, duration T: the cruise velocity vc <= vtop with vc (T - Ta(vc)) = d (< 0: none). */
static R rest_cruise(R d, R T, R vtop, const tr_lim *L)
{
    const R A = L->A, J = L->J, h = T - A / J, disc = h * h - ADE_R(4.0) * d / A;
    if (disc >= ADE_R(0.0)) {
        const R vc = ADE_R(2.0) * d / (h + ADE_SQRT(disc)); /* the smaller root of vc^2 / A - h vc + d */
        if (vc * J >= A * A && vc <= vtop) {
            return vc;
        }
    }
    { /* no plateau: with x = sqrt(vc / J), f(x) = J x^2 (T - 2x) - d = 0, f increasing on [0, T/3] */
        R lo = ADE_R(0.0), hi = tr_min(T / ADE_R(3.0), ADE_SQRT(vtop / J)), x;
        int k;
        if (J * hi * hi * (T - ADE_R(2.0) * hi) < d) {
            return ADE_R(-1.0);
        }
        x = tr_min(hi, ADE_SQRT(d / (J * T)));
        for (k = 0; k < TR_MAXIT; ++k) { /* Newton, kept in the bracket */
            const R f = J * x * x * (T - ADE_R(2.0) * x) - d, df = J * x * (ADE_R(2.0) * T - ADE_R(6.0) * x);
            R xn;
            if (f > ADE_R(0.0)) {
                hi = x;
            } else {
                lo = x;
            }
            xn = df > ADE_R(0.0) ? x - f / df : ADE_R(0.5) * (lo + hi);
            if (!(xn > lo && xn < hi)) {
                xn = ADE_R(0.5) * (lo + hi);
            }
            if (ADE_FABS(xn - x) <= ADE_R(2.0) * TR_EPS * x) {
                x = xn;
                break;
            }
            x = xn;
        }
        return J * x * x;
    }
}

/* Time-optimal profile of the up case into *p. *peak: its final deceleration level (the stop's
 * peak); *vtop: the velocity where its acceleration passes zero before the stop (0 when it stays
 * decelerating, V when it cruises): the top of the cruise family. */
static void optimal(const tr_joint *c, tr_prof *p, R *peak, R *vtop)
{
    const R J = c->L.J, V = c->L.V;
    tr_prof q;
    R umin = ADE_R(0.0), uV, flo, fhi, u, v1, a1, T1;
    const R vnat = c->v0 + c->a0 * ADE_FABS(c->a0) / (ADE_R(2.0) * J);
    const R ftol = TR_FTOL * TR_EPS * dist_scale(c);
    if (c->v0 == ADE_R(0.0) && c->a0 == ADE_R(0.0)) { /* rest to rest: closed form */
        const R vp = tr_min(V, rest_peak(c->d, &c->L));
        R T12, D12 = cruise_prof(c, vp, p, &T12);
        p->t[3] = vp > ADE_R(0.0) ? tr_max((c->d - D12) / vp, ADE_R(0.0)) : ADE_R(0.0);
        *peak = tr_min(c->L.A, ADE_SQRT(J * vp));
        *vtop = vp;
        return;
    }
    if (vnat < ADE_R(0.0)) { /* push at least until the velocity would come back to zero */
        q.n = 0;
        (void)transfer(c->v0, c->a0, ADE_R(0.0), ADE_R(0.0), &c->L, &q);
        umin = q.t[0] + q.t[1];
    }
    q.n = 0;
    (void)transfer(c->v0, c->a0, V, ADE_R(0.0), &c->L, &q);
    uV = tr_max(q.t[0] + q.t[1], umin);
    fhi = f_push(c, uV);
    if (fhi <= ADE_R(0.0)) { /* reach V, cruise, stop */
        R T12, D12 = cruise_prof(c, V, p, &T12);
        p->t[3] = tr_max((c->d - D12) / V, ADE_R(0.0));
        *peak = tr_min(c->L.A, ADE_SQRT(J * V));
        *vtop = V;
        return;
    }
    flo = f_push(c, umin);
    if (flo < ADE_R(0.0)) {
        /* Narrow [umin, uV] to a bracket whose ends are within a factor 2 of the root's distance from
         * umin: where V is far out of reach (uV ~ V/A), the bracket spans decades, the distance grows
         * like u^3 across it, and the search's secant steps crawl from the far end (a joint with slow
         * jerk and a high velocity limit ended 2e-3 rad off its goal). Start at the pure-jerk push of d. */
        R lo = umin, h = ADE_CBRT(ADE_FABS(c->d) / (ADE_R(2.0) * J));
        int k;
        for (k = 0; k < TR_MAXIT && h > ADE_R(0.0) && lo + h < uV; ++k) {
            const R f = f_push(c, lo + h);
            if (!(f < ADE_R(0.0))) { /* the root is passed (or f overflowed: keep the bracket) */
                if (f >= ADE_R(0.0)) {
                    uV = lo + h;
                    fhi = f;
                }
                break;
            }
            lo += h;
            flo = f;
            h *= ADE_R(2.0);
        }
        umin = lo;
    }
    u = flo >= ADE_R(0.0) ? umin : root_push(c, umin, flo, uV, fhi, ftol);
    (void)push_stop(c, u, p, peak);
    q.n = 0;
    push(c, u, &q);
    (void)prof_run(&q, c->v0, c->a0, &v1, &a1, &T1);
    *vtop = a1 >= ADE_R(0.0) ? v1 + a1 * a1 / (ADE_R(2.0) * J) : ADE_R(0.0);
}

/* 1 when profile p ends at distance d (at rest by construction) by the time c->T, within rounding. */
static int prof_ok(const tr_joint *c, const tr_prof *p, R ftol)
{
    R v, a, T;
    const R x = prof_run(p, c->v0, c->a0, &v, &a, &T);
    return ADE_FABS(x - c->d) <= ADE_R(16.0) * ftol && T <= c->T * (ADE_R(1.0) + TR_SYNC_TOL)
           && T >= c->T * (ADE_R(1.0) - TR_SYNC_TOL);
}

/* A profile of duration c->T (>= the optimum) into *p: 1 if found, 0 if none of the families fits. */
static int synchronised(tr_joint *c, R peak, R vtop, tr_prof *p)
{
    const R J = c->L.J;
    const R ftol = TR_FTOL * TR_EPS * dist_scale(c);
    const R vnat = c->v0 + c->a0 * ADE_FABS(c->a0) / (ADE_R(2.0) * J);
    const R vm = tr_max(vnat, ADE_R(0.0));
    if (c->v0 == ADE_R(0.0) && c->a0 == ADE_R(0.0)) { /* rest to rest: closed form */
        const R vc = rest_cruise(c->d, c->T, vtop, &c->L);
        if (vc > ADE_R(0.0)) {
            R T12;
            const R D12 = cruise_prof(c, vc, p, &T12);
            p->t[3] = tr_max((c->d - D12) / vc, ADE_R(0.0));
            if (prof_ok(c, p, ftol)) {
                return 1;
            }
        }
    }
    /* 1. lower the cruise velocity: vc in [max(vnat, 0), vtop], then (a start that moves towards
     * the goal: first slow down to vc, cruise, stop) in [0, vnat]. The second interval is tried even
     * where the first is empty (a start at V, vtop = vnat: before, such a joint went through every final
     * deceleration, all beyond V, and finished early); g at vm, their common end, is evaluated once. */
    if (vtop > vm || vm > ADE_R(0.0)) {
        const R gm = f_cruise(c, vm);
        int pass;
        for (pass = 0; pass < 2; ++pass) {
            const R lo = pass == 0 ? vm : ADE_R(0.0), hi = pass == 0 ? vtop : vm;
            const R glo = pass == 0 ? gm : (hi > lo ? f_cruise(c, lo) : ADE_R(1.0));
            const R ghi = pass == 1 ? gm : (hi > lo ? f_cruise(c, hi) : ADE_R(-1.0));
            if (hi > lo && glo <= ADE_R(0.0) && ghi >= ADE_R(0.0)) {
                /* g's error over vc is the duration's error: keep it within a quarter of TR_SYNC_TOL */
                const R gtol = tr_min(ftol, ADE_R(0.25) * TR_SYNC_TOL * c->T * tr_max(lo, ADE_R(1e-3) * hi));
                const R vc = ADE_FABS(ghi) <= gtol ? hi : root_cruise(c, lo, glo, hi, ghi, gtol, lo);
                if (vc > ADE_R(0.0)) {
                    R T12;
                    const R D12 = cruise_prof(c, vc, p, &T12);
                    p->t[3] = tr_max((c->d - D12) / vc, ADE_R(0.0));
                    if (prof_ok(c, p, ftol)) {
                        return 1;
                    }
                }
            }
        }
    }
    /* 2. the final deceleration alpha: T(alpha) falls from +inf (alpha -> 0) to the optimum at peak */
    if (peak > ADE_R(0.0)) {
        tr_joint ck = *c;
        R kc[3], ahi = peak, alo = ADE_R(0.0), thi, tlo = ADE_R(-1e30), al, g = ADE_R(-1.0), tg = ADE_R(-1e30);
        int k;
        kc[0] = ADE_R(-1.0);
        kc[1] = ADE_R(0.0);
        kc[2] = ADE_R(1e30);
        ck.ftol = ftol;
        ck.kc = kc;
        { /* a first alpha: after the stop from the start (distance xs, time ts), the hold covers the rest
           * of the distance in the rest of the time, its velocity falling linearly to zero:
           * alpha = 2 (d - xs) / (T - ts)^2. Where the move is mostly the hold (a joint that must creep to
           * its goal), halving from the peak took up to 17 steps to reach it; tried first, it spares the
           * peak's evaluations where the root lies below it. */
            R xs = ADE_R(0.0), vs = c->v0, ts = ADE_R(0.0);
            tr_xfer s;
            transfer_run(c->a0, ADE_R(0.0), ADE_R(0.0), &c->L, &xs, &vs, &ts, &s);
            if (c->d > xs && c->T > ts) {
                g = ADE_R(2.0) * (c->d - xs) / ((c->T - ts) * (c->T - ts));
                tg = g < peak ? f_k_time(&ck, g) : ADE_R(-1e30);
            }
        }
        if (tg <= ADE_R(0.0) && tg > ADE_R(-1e29)) { /* below g: halve from there */
            ahi = g;
            thi = tg;
        } else {
            thi = f_k_time(&ck, ahi);
            for (k = 0; k < 40 && thi < ADE_R(-1e29); ++k) {
                ahi *= ADE_R(0.75);
                thi = f_k_time(&ck, ahi);
            }
            if (thi < ADE_R(-1e29) || thi > ADE_R(0.0)) {
                return 0;
            }
            if (tg > ADE_R(0.0) && g < ahi) { /* the root lies in [g, ahi] */
                alo = g;
                tlo = tg;
            }
        }
        if (!(tlo > ADE_R(0.0))) {
            alo = ahi;
            tlo = thi;
        }
        for (k = 0; k < 80 && tlo <= ADE_R(0.0); ++k) {
            ahi = alo;
            thi = tlo;
            alo *= ADE_R(0.5);
            tlo = f_k_time(&ck, alo);
            if (tlo < ADE_R(-1e29)) {
                return 0;
            }
        }
        if (tlo <= ADE_R(0.0)) {
            return 0;
        }
        al = thi == ADE_R(0.0) ? ahi
             : k_alpha(root_ktime(&ck, ADE_R(1.0) / ADE_SQRT(ahi), thi, ADE_R(1.0) / ADE_SQRT(alo), tlo,
                                  ADE_R(0.25) * TR_SYNC_TOL * c->T));
        ck.kc = NULL;
        if (al == kc[0]) { /* the search's closest profile: not solved again */
            ck.alpha = al;
            return k_at(&ck, kc[1], p) >= ADE_R(0.0) && prof_ok(c, p, ftol);
        }
        {
            R w;
            return k_solve(&ck, al, ftol, p, &w) >= ADE_R(0.0) && prof_ok(c, p, ftol);
        }
    }
    return 0;
}

/* ---- public functions ---- */
static int finite_n(const R *x, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!ADE_ISFINITE(x[i])) {
            return 0;
        }
    }
    return 1;
}

static const ade_traj_limits TRAJ_LIMITS[2] = {
    {   /* ADE_LEFT */
        { ADE_LEFT_Q1_MIN, ADE_LEFT_Q2_MIN, ADE_LEFT_Q3_MIN, ADE_LEFT_Q4_MIN },
        { ADE_LEFT_Q1_MAX, ADE_LEFT_Q2_MAX, ADE_LEFT_Q3_MAX, ADE_LEFT_Q4_MAX },
        { ADE_LEFT_Q1_VELOCITY_MAX, ADE_LEFT_Q2_VELOCITY_MAX, ADE_LEFT_Q3_VELOCITY_MAX, ADE_LEFT_Q4_VELOCITY_MAX },
        { ADE_LEFT_Q1_ACCEL_MAX, ADE_LEFT_Q2_ACCEL_MAX, ADE_LEFT_Q3_ACCEL_MAX, ADE_LEFT_Q4_ACCEL_MAX },
        { ADE_LEFT_Q1_JERK_MAX, ADE_LEFT_Q2_JERK_MAX, ADE_LEFT_Q3_JERK_MAX, ADE_LEFT_Q4_JERK_MAX },
    },
    {   /* ADE_RIGHT */
        { ADE_RIGHT_Q1_MIN, ADE_RIGHT_Q2_MIN, ADE_RIGHT_Q3_MIN, ADE_RIGHT_Q4_MIN },
        { ADE_RIGHT_Q1_MAX, ADE_RIGHT_Q2_MAX, ADE_RIGHT_Q3_MAX, ADE_RIGHT_Q4_MAX },
        { ADE_RIGHT_Q1_VELOCITY_MAX, ADE_RIGHT_Q2_VELOCITY_MAX, ADE_RIGHT_Q3_VELOCITY_MAX, ADE_RIGHT_Q4_VELOCITY_MAX },
        { ADE_RIGHT_Q1_ACCEL_MAX, ADE_RIGHT_Q2_ACCEL_MAX, ADE_RIGHT_Q3_ACCEL_MAX, ADE_RIGHT_Q4_ACCEL_MAX },
        { ADE_RIGHT_Q1_JERK_MAX, ADE_RIGHT_Q2_JERK_MAX, ADE_RIGHT_Q3_JERK_MAX, ADE_RIGHT_Q4_JERK_MAX },
    },
};

ade_status ade_traj_limits_of(ade_arm arm, ade_traj_limits *lim)
{
    if ((arm != ADE_LEFT && arm != ADE_RIGHT) || lim == NULL) {
        return ADE_E_ARG;
    }
    *lim = TRAJ_LIMITS[arm];
    return ADE_OK;
}

/* Position extremes of profile p run from (p0, v0, a0): *lo, *hi. */
static void prof_range(const tr_prof *p, R x, R v, R a, R *lo, R *hi)
{
    int k;
    *lo = x;
    *hi = x;
    for (k = 0; k < p->n; ++k) {
        const R t = p->t[k], j = p->j[k];
        R r[2];
        int m = 0, i;
        if (j != ADE_R(0.0)) { /* v + a s + j s^2 / 2 = 0 */
            const R disc = a * a - ADE_R(2.0) * j * v;
            if (disc >= ADE_R(0.0)) {
                const R sq = ADE_SQRT(disc);
                r[m++] = (-a + sq) / j;
                r[m++] = (-a - sq) / j;
            }
        } else if (a != ADE_R(0.0)) {
            r[m++] = -v / a;
        }
        for (i = 0; i < m; ++i) {
            const R s = r[i];
            if (s > ADE_R(0.0) && s < t) {
                const R xs = x + s * (v + s * (a * ADE_R(0.5) + s * j * (ADE_R(1.0) / ADE_R(6.0))));
                *lo = tr_min(*lo, xs);
                *hi = tr_max(*hi, xs);
            }
        }
        x += t * (v + t * (a * ADE_R(0.5) + t * j * (ADE_R(1.0) / ADE_R(6.0))));
        v += t * (a + t * j * ADE_R(0.5));
        a = p->ae[k];
        *lo = tr_min(*lo, x);
        *hi = tr_max(*hi, x);
    }
}

/* Distance of the time-optimal stop from (v0, a0). */
static R stop_distance(R v0, R a0, const tr_lim *L)
{
    R x = ADE_R(0.0), T = ADE_R(0.0);
    tr_xfer s;
    transfer_run(a0, ADE_R(0.0), ADE_R(0.0), L, &x, &v0, &T, &s);
    return x;
}

ade_status ade_traj_plan(const ade_traj_limits *lim, const ade_real q0[4], const ade_real qd0[4],
                         const ade_real qdd0[4], const ade_real q_goal[4], ade_traj *traj)
{
    tr_joint c[4];
    tr_prof prof[4];
    R sign[4], peak[4], vtop[4], Topt[4], T = ADE_R(0.0);
    int i;
    if (lim == NULL || q0 == NULL || qd0 == NULL || qdd0 == NULL || q_goal == NULL || traj == NULL) {
        return ADE_E_ARG;
    }
    if (!finite_n(lim->q_min, 4) || !finite_n(lim->q_max, 4) || !finite_n(lim->vel, 4)
        || !finite_n(lim->acc, 4) || !finite_n(lim->jerk, 4) || !finite_n(q0, 4) || !finite_n(qd0, 4)
        || !finite_n(qdd0, 4) || !finite_n(q_goal, 4)) {
        return ADE_E_NONFINITE;
    }
    for (i = 0; i < 4; ++i) {
        if (!(lim->vel[i] > ADE_R(0.0)) || !(lim->acc[i] > ADE_R(0.0)) || !(lim->jerk[i] > ADE_R(0.0))
            || !(lim->q_min[i] <= lim->q_max[i])) {
            return ADE_E_ARG;
        }
    }
    for (i = 0; i < 4; ++i) {
        const R V = lim->vel[i], A = lim->acc[i], J = lim->jerk[i];
        R v0 = qd0[i], a0 = qdd0[i], vnat, d, Db;
        if (q_goal[i] < lim->q_min[i] || q_goal[i] > lim->q_max[i]) {
            return ADE_E_LIMITS;
        }
        if (ADE_FABS(a0) > A * (ADE_R(1.0) + TR_STATE_TOL) || ADE_FABS(v0) > V * (ADE_R(1.0) + TR_STATE_TOL)) {
            return ADE_E_LIMITS;
        }
        a0 = tr_max(-A, tr_min(A, a0));
        v0 = tr_max(-V, tr_min(V, v0));
        /* |a0| / J first: 2 J or a0^2 may overflow where the natural velocity itself does not (NaN: no refusal) */
        vnat = v0 + a0 * (ADE_FABS(a0) / J) * ADE_R(0.5);
        if (ADE_FABS(vnat) > V * (ADE_R(1.0) + TR_STATE_TOL)) {
            return ADE_E_LIMITS;
        }
        c[i].L.V = V;
        c[i].L.A = A;
        c[i].L.J = J;
        d = q_goal[i] - q0[i];
        Db = stop_distance(v0, a0, &c[i].L);
        sign[i] = d >= Db ? ADE_R(1.0) : ADE_R(-1.0);
        c[i].d = sign[i] * d;
        c[i].v0 = sign[i] * v0;
        c[i].a0 = sign[i] * a0;
        if (ADE_FABS(c[i].v0 + c[i].a0 * ADE_FABS(c[i].a0) / (ADE_R(2.0) * J)) > V) {
            /* rounding of a state on the velocity limit: keep the natural velocity within V */
            c[i].v0 = tr_min(c[i].v0, V - c[i].a0 * ADE_FABS(c[i].a0) / (ADE_R(2.0) * J));
        }
        c[i].alpha = ADE_R(0.0);
        c[i].ftol = ADE_R(0.0);
        c[i].kc = NULL;
        c[i].T = ADE_R(0.0);
        optimal(&c[i], &prof[i], &peak[i], &vtop[i]);
        {
            R v, a;
            (void)prof_run(&prof[i], c[i].v0, c[i].a0, &v, &a, &Topt[i]);
        }
        T = tr_max(T, Topt[i]);
    }
    for (i = 0; i < 4; ++i) {
        if (Topt[i] < T) {
            tr_prof p;
            c[i].T = T;
            p.n = 0;
            if (synchronised(&c[i], peak[i], vtop[i], &p)) {
                prof[i] = p;
            }
        }
    }
    /* un-mirror; the joint range (before anything is written) */
    for (i = 0; i < 4; ++i) {
        R lo, hi;
        int k;
        for (k = 0; k < prof[i].n; ++k) {
            prof[i].j[k] *= sign[i];
            prof[i].ae[k] *= sign[i];
        }
        prof_range(&prof[i], q0[i], sign[i] * c[i].v0, sign[i] * c[i].a0, &lo, &hi);
        if (!ADE_ISFINITE(lo) || !ADE_ISFINITE(hi)) {
            return ADE_E_NONFINITE;
        }
        if (lo < tr_min(lim->q_min[i], q0[i]) - TR_STATE_TOL * (ADE_R(1.0) + ADE_FABS(lim->q_min[i]))
            || hi > tr_max(lim->q_max[i], q0[i]) + TR_STATE_TOL * (ADE_R(1.0) + ADE_FABS(lim->q_max[i]))) {
            return ADE_E_LIMITS;
        }
    }
    /* store, integrated from the initial state */
    traj->duration = ADE_R(0.0);
    for (i = 0; i < 4; ++i) {
        ade_traj_joint *jt = &traj->joint[i];
        R x = q0[i], v = sign[i] * c[i].v0, a = sign[i] * c[i].a0, t = ADE_R(0.0);
        int k;
        for (k = 0; k < ADE_TRAJ_SEGMENTS; ++k) {
            const R dt = k < prof[i].n ? prof[i].t[k] : ADE_R(0.0), j = k < prof[i].n ? prof[i].j[k] : ADE_R(0.0);
            const R ae = k < prof[i].n ? prof[i].ae[k] : a;
            jt->t[k] = t;
            jt->j[k] = j;
            jt->p[k] = x;
            jt->v[k] = v;
            jt->a[k] = a;
            x += dt * (v + dt * (a * ADE_R(0.5) + dt * j * (ADE_R(1.0) / ADE_R(6.0))));
            v += dt * (a + dt * j * ADE_R(0.5));
            a = ae; /* the value the piece is built to reach (prof_add) */
            t += dt;
        }
        jt->t[ADE_TRAJ_SEGMENTS] = t;
        traj->duration = tr_max(traj->duration, t);
    }
    return ADE_OK;
}

/* The binary search of ade_traj_sample is written for 7 segments (starts t[1..6] to compare). */
typedef char tr_sample_search_is_for_7_segments[ADE_TRAJ_SEGMENTS == 7 ? 1 : -1];

ade_status ade_traj_sample(const ade_traj *traj, ade_real t, ade_real q[4], ade_real qd[4], ade_real qdd[4])
{
    R x[4], v[4], a[4], sum;
    int i;
    if (traj == NULL || q == NULL || qd == NULL || qdd == NULL) {
        return ADE_E_ARG;
    }
    if (!ADE_ISFINITE(t) || !ADE_ISFINITE(traj->duration)) {
        return ADE_E_NONFINITE;
    }
    if (traj->duration < ADE_R(0.0)) {
        return ADE_E_ARG;
    }
    for (i = 0; i < 4; ++i) {
        const ade_traj_joint *jt = &traj->joint[i];
        const R tend = jt->t[ADE_TRAJ_SEGMENTS];
        R tt = t < tend ? t : tend, dt, j;
        int k;
        tt = tt > ADE_R(0.0) ? tt : ADE_R(0.0);
        /* the last segment k (0..6) with t[k] <= tt: a binary search over the non-decreasing starts
         * (3 comparisons, where a linear scan took up to 6 per joint) */
        k = tt >= jt->t[4] ? 4 : 0;
        k += tt >= jt->t[k + 2] ? 2 : 0;
        k += k < ADE_TRAJ_SEGMENTS - 1 && tt >= jt->t[k + 1] ? 1 : 0;
        dt = tt - jt->t[k];
        dt = dt > ADE_R(0.0) ? dt : ADE_R(0.0);
        j = jt->j[k];
        x[i] = jt->p[k] + dt * (jt->v[k] + dt * (jt->a[k] * ADE_R(0.5) + dt * j * (ADE_R(1.0) / ADE_R(6.0))));
        v[i] = jt->v[k] + dt * (jt->a[k] + dt * j * ADE_R(0.5));
        a[i] = jt->a[k] + dt * j;
    }
    /* one test for the 12 values in the common case: a NaN or Inf among them makes their sum non-finite
     * (Inf - Inf is NaN); only when it is (a NaN, or finite values near the largest that sum past the
     * range, as from a q0 near it) are they tested one by one */
    sum = ADE_R(0.0);
    for (i = 0; i < 4; ++i) {
        sum += x[i] + v[i] + a[i];
    }
    if (!ADE_ISFINITE(sum) && !(finite_n(x, 4) && finite_n(v, 4) && finite_n(a, 4))) {
        return ADE_E_NONFINITE;
    }
    for (i = 0; i < 4; ++i) {
        q[i] = x[i];
        qd[i] = v[i];
        qdd[i] = a[i];
    }
    return ADE_OK;
}
