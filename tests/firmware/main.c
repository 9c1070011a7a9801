/* Firmware test harness: runs every public function of the generated ADE library on every host-made
 * test vector (vectors_data.c, from tests/firmware/gen_vectors.py) on the Cortex-M4F, compares with the
 * NumPy/SymPy model within the bounds below, probes the error paths (NULL, bad arm, non-finite input:
 * status and untouched outputs) and measures each call's stack by painting. Prints, over semihosting:
 *   CHECK <name> n=<calls> fail=<failures> maxerr=<max abs error> tol=<bound>
 *   STACK <function> <in-range bytes> <worst bytes>   (deepest measured use incl. libm and the compiler
 *                                 runtime, net of the harness's thunk; worst includes the |q| >> 2 pi probes)
 *   IKQ <idx> <status> <q0> <q1> <q2> <q3> <pos_err>   (re-checked on the host with derive.where)
 *   FAIL <details>                (first failures only)
 *   SUMMARY precision=<float|double> checks=<n> failures=<n>
 * and returns 1 (the semihosting exit status) on any failure.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "ade_arm.h"
#include "vectors.h"

/* ---- bounds (absolute) --------------------------------------------------------------------------
 * double: the C-vs-model bounds of the x86-64 tests (FK/WHERE/Jacobians 1e-12, gravity 1e-10 N*m);
 *   soft double on the M4 is correctly rounded IEEE arithmetic and newlib's libm is within 1 ulp.
 * float (unit roundoff u = 6e-8): an FK/Jacobian entry is a sum of <= ~15 products of <= 5 factors
 *   (lengths <= 0.32 m, sines/cosines within 1 ulp of exact), so its rounding error is below about
 *   20 u * (sum of |terms| <= 0.7 m) = 8e-7 m: bound 2e-6 (m, or dimensionless for rotation and
 *   angular rows). Gravity: the same count over terms summing to <= ~25 N*m gives 3e-5 N*m. Pointing:
 *   acos(delta/rho) amplifies input rounding by 1/sqrt(1 - (delta/rho)^2) (~22 for the rho = 1.001
 *   |d2| vector): 1e-5 rad. These are tighter than the C issue's "around 1e-5 m, 1e-4 N*m", so that
 *   the float build also catches a model error of 1e-5 m. IK: the header's ADE_IK_TOL_M (1e-9 m in
 *   double; in float the solver's stopping test cannot beat the float FK it evaluates). */
#ifdef ADE_SINGLE_PRECISION
#define PRECISION "float"
#define TOL_KIN 2e-6
#define TOL_TAU 3e-5
#define TOL_ANG 1e-5
#define TOL_IK ((double)ADE_IK_TOL_M) /* the library's own bound (2e-5 or 1e-5 m) */
#define TOL_LIMIT 2.4e-7 /* one float ulp at pi: the float limit constants round outward by <= 1/2 ulp */
#define FMT "%.9g"
#else
#define PRECISION "double"
#define TOL_KIN 1e-12
#define TOL_TAU 1e-10
#define TOL_ANG 1e-11
#define TOL_IK ADE_IK_TOL_M
#define TOL_LIMIT 0.0
#define FMT "%.17g"
#endif

#define MAX_FAIL_LINES 30
#define PAINT_WORDS 2048u /* 8 KiB painted below the thunk's caller */
#define PAINT 0xC5A5C5A5u
#define SENTINEL 0x5Au /* byte pattern in output buffers before an error-path call */

static unsigned n_checks, n_failures, n_fail_lines;

typedef struct {
    const char *name;
    unsigned n, fail;
    double maxerr, tol;
} check_t;

static void fail_line(const char *what, unsigned idx, double err)
{
    ++n_failures;
    if (n_fail_lines++ < MAX_FAIL_LINES) {
        printf("FAIL %s #%u err=%.3g\n", what, idx, err);
    }
}

static void check_done(const check_t *c)
{
    printf("CHECK %s n=%u fail=%u maxerr=%.3e tol=%.1e\n", c->name, c->n, c->fail, c->maxerr, c->tol);
    n_checks += c->n;
}

/* max |a - b| over n entries; NaN counts as infinite */
static double max_abs_diff(const ade_real *a, const double *b, unsigned n)
{
    double m = 0.0;
    for (unsigned i = 0; i < n; ++i) {
        double d = fabs((double)a[i] - b[i]);
        if (!(d <= m)) {
            m = isnan(d) ? INFINITY : d;
        }
    }
    return m;
}

static int all_finite(const ade_real *a, unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        if (!isfinite((double)a[i])) {
            return 0;
        }
    }
    return 1;
}

static void record(check_t *c, unsigned idx, double err, int ok)
{
    ++c->n;
    if (err > c->maxerr || isnan(err)) {
        c->maxerr = isnan(err) ? INFINITY : err;
    }
    if (!ok || !(err <= c->tol)) {
        ++c->fail;
        fail_line(c->name, idx, err);
    }
}

static void load(ade_real *dst, const double *src, unsigned n)
{
    for (unsigned i = 0; i < n; ++i) {
        dst[i] = (ade_real)src[i];
    }
}

/* ---- calls through thunks, so that every call's stack is measured ----------------------------- */
typedef struct {
    ade_arm arm;
    const ade_real *q, *target, *seed;
    ade_real payload;
    int solution;
    ade_real *out;
    ade_real *err;
    ade_status status;
} call_t;

enum { F_FK, F_WHERE, F_JAC, F_JACT, F_GRAV, F_POINT, F_IK, F_LIMITS, F_COUNT, F_NOP = F_COUNT };
static const char *const fn_names[F_COUNT + 1] = {"ade_fk", "ade_where", "ade_jacobian", "ade_jacobian_tool",
                                              "ade_gravity", "ade_point", "ade_ik", "ade_check_limits", "nop"};
static uint32_t stack_max[F_COUNT + 1];   /* every call, incl. the |q| >> 2 pi probes */
static uint32_t stack_range[F_COUNT + 1]; /* calls on the in-range vectors only */
static int probing;                         /* set while running the probes */

static __attribute__((noinline)) void nop_fn(call_t *c)
{
    __asm volatile("" ::"r"(c) : "memory");
}

static __attribute__((noinline)) void thunk(int fn, call_t *c)
{
    switch (fn) {
    case F_FK: c->status = ade_fk(c->arm, c->q, c->out); break;
    case F_WHERE: c->status = ade_where(c->arm, c->q, c->out); break;
    case F_JAC: c->status = ade_jacobian(c->arm, c->q, c->out); break;
    case F_JACT: c->status = ade_jacobian_tool(c->arm, c->q, c->out); break;
    case F_GRAV: c->status = ade_gravity(c->arm, c->q, c->payload, c->out); break;
    case F_POINT: c->status = ade_point(c->arm, c->target, c->solution, c->out); break;
    case F_IK: c->status = ade_ik(c->arm, c->target, c->seed, c->out, c->err); break;
    case F_LIMITS: c->status = ade_check_limits(c->arm, c->q); break;
    default: nop_fn(c); break; /* calibration: the harness's own share of each measurement */
    }
}

/* Paint PAINT_WORDS words below this frame, call, and find the deepest word written. */
static __attribute__((noinline)) ade_status call(int fn, call_t *c)
{
    uint32_t *sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    volatile uint32_t *bottom = sp - PAINT_WORDS;
    for (volatile uint32_t *p = bottom; p < sp - 1; ++p) {
        *p = PAINT;
    }
    thunk(fn, c);
    volatile uint32_t *p = bottom;
    while (p < sp && *p == PAINT) {
        ++p;
    }
    uint32_t used = (uint32_t)((uintptr_t)sp - (uintptr_t)p);
    if (used > stack_max[fn]) {
        stack_max[fn] = used;
    }
    if (!probing && used > stack_range[fn]) {
        stack_range[fn] = used;
    }
    if (p == bottom) {
        printf("FAIL stack probe overflowed the %u-byte painted area in %s\n", 4u * PAINT_WORDS, fn_names[fn]);
        ++n_failures;
    }
    return c->status;
}

static ade_arm arm_of(int a) { return a ? ADE_RIGHT : ADE_LEFT; }

/* ---- FK, WHERE, Jacobians, gravity on every q vector --------------------------------------------- */
static void run_q_vectors(void)
{
    check_t c[5] = {{"fk", 0, 0, 0, TOL_KIN}, {"where", 0, 0, 0, TOL_KIN}, {"jacobian", 0, 0, 0, TOL_KIN},
                    {"jacobian_tool", 0, 0, 0, TOL_KIN}, {"gravity", 0, 0, 0, TOL_TAU}};
    static const int fns[5] = {F_FK, F_WHERE, F_JAC, F_JACT, F_GRAV};
    static const unsigned sizes[5] = {16, 16, 24, 24, 4};
    for (unsigned i = 0; i < fw_q_count; ++i) {
        const fw_q_vector *v = &fw_q_vectors[i];
        const double *expect[5] = {v->T04, v->T, v->J, v->Jt, v->tau};
        ade_real q[4], out[24];
        load(q, v->q, 4);
        for (int k = 0; k < 5; ++k) {
            call_t cl = {arm_of(v->arm), q, NULL, NULL, (ade_real)v->payload_kg, 0, out, NULL, ADE_OK};
            ade_status s = call(fns[k], &cl);
            int ok = s == ADE_OK && all_finite(out, sizes[k]);
            record(&c[k], i, ok ? max_abs_diff(out, expect[k], sizes[k]) : INFINITY, ok);
        }
    }
    for (int k = 0; k < 5; ++k) {
        check_done(&c[k]);
    }
}

/* |q| of hundreds to 4e4 rad: any finite q computes (docs/c-library.md), outputs finite; deep libm paths. */
static void run_probes(void)
{
    check_t c = {"probe_finite", 0, 0, 0, 0.0};
    probing = 1;
    static const int fns[5] = {F_FK, F_WHERE, F_JAC, F_JACT, F_GRAV};
    static const unsigned sizes[5] = {16, 16, 24, 24, 4};
    for (unsigned i = 0; i < fw_probe_count; ++i) {
        ade_real q[4], out[24];
        load(q, fw_probe_vectors[i].q, 4);
        for (int k = 0; k < 5; ++k) {
            call_t cl = {arm_of(fw_probe_vectors[i].arm), q, NULL, NULL, (ade_real)0.25, 0, out, NULL, ADE_OK};
            ade_status s = call(fns[k], &cl);
            record(&c, i, 0.0, s == ADE_OK && all_finite(out, sizes[k]));
        }
        call_t cl = {arm_of(fw_probe_vectors[i].arm), q, NULL, NULL, 0, 0, NULL, NULL, ADE_OK};
        record(&c, i, 0.0, call(F_LIMITS, &cl) == ADE_E_LIMITS);
    }
    probing = 0;
    check_done(&c);
}

static double wrap_pi(double a)
{
    return atan2(sin(a), cos(a));
}

static void run_point(void)
{
    check_t c = {"point", 0, 0, 0, TOL_ANG};
    for (unsigned i = 0; i < fw_point_count; ++i) {
        const fw_point_vector *v = &fw_point_vectors[i];
        ade_real x[3], out[2] = {(ade_real)7, (ade_real)7};
        load(x, v->target, 3);
        call_t cl = {arm_of(v->arm), NULL, x, NULL, 0, v->solution, out, NULL, ADE_OK};
        ade_status s = call(F_POINT, &cl);
        if (v->status != ADE_OK) {
            record(&c, i, 0.0, (int)s == v->status && out[0] == (ade_real)7 && out[1] == (ade_real)7);
            continue;
        }
        double e0 = fabs(wrap_pi((double)out[0] - v->pan_tilt[0]));
        double e1 = fabs(wrap_pi((double)out[1] - v->pan_tilt[1]));
        int ok = s == ADE_OK && all_finite(out, 2);
        record(&c, i, ok ? (e0 > e1 ? e0 : e1) : INFINITY, ok);
    }
    check_done(&c);
}

static int in_limits(int arm, const ade_real q[4])
{
    for (int j = 0; j < 4; ++j) {
        if (!((double)q[j] >= fw_q_min[arm][j] - TOL_LIMIT && (double)q[j] <= fw_q_max[arm][j] + TOL_LIMIT)) {
            return 0;
        }
    }
    return 1;
}

/* Reachable: ADE_OK, pos_err <= TOL_IK, in limits, and pos_err agrees with WHERE(q_out). Unreachable:
 * ADE_E_UNREACHABLE with an in-limit q_out and its distance. IKQ lines go to the host for an
 * independent check with derive.where. */
static void run_ik(void)
{
    check_t c = {"ik", 0, 0, 0, TOL_IK};
    check_t u = {"ik_unreachable", 0, 0, 0, TOL_KIN};
    for (unsigned i = 0; i < fw_ik_count; ++i) {
        const fw_ik_vector *v = &fw_ik_vectors[i];
        ade_real x[3], seed[4], q[4], err = (ade_real)-1, T[16];
        load(x, v->target, 3);
        load(seed, v->seed, 4);
        call_t cl = {arm_of(v->arm), NULL, x, seed, 0, 0, q, &err, ADE_OK};
        ade_status s = call(F_IK, &cl);
        printf("IKQ %u %d " FMT " " FMT " " FMT " " FMT " " FMT "\n", i, (int)s, (double)q[0], (double)q[1],
               (double)q[2], (double)q[3], (double)err);
        int ok = all_finite(q, 4) && isfinite((double)err) && in_limits(v->arm, q) &&
                 ade_where(arm_of(v->arm), q, T) == ADE_OK;
        double d = ok ? sqrt(pow((double)T[3] - v->target[0], 2) + pow((double)T[7] - v->target[1], 2) +
                             pow((double)T[11] - v->target[2], 2))
                      : INFINITY;
        if (v->reachable) {
            record(&c, i, ok ? (d > (double)err ? d : (double)err) : INFINITY, ok && s == ADE_OK);
        } else {
            /* the reported distance is the distance of the configuration returned */
            record(&u, i, ok ? fabs(d - (double)err) : INFINITY, ok && s == ADE_E_UNREACHABLE && err > 0);
        }
    }
    check_done(&c);
    check_done(&u);
}

static void run_limits(void)
{
    check_t c = {"check_limits", 0, 0, 0, 0.0};
    for (unsigned i = 0; i < fw_limits_count; ++i) {
        ade_real q[4];
        load(q, fw_limits_vectors[i].q, 4);
        call_t cl = {arm_of(fw_limits_vectors[i].arm), q, NULL, NULL, 0, 0, NULL, NULL, ADE_OK};
        record(&c, i, 0.0, (int)call(F_LIMITS, &cl) == fw_limits_vectors[i].status);
    }
    check_done(&c);
}

/* ---- error paths: status and untouched outputs ------------------------------------------------ */
static check_t errc = {"errors", 0, 0, 0, 0.0};
static unsigned err_case;

static int untouched(const void *buf, size_t n)
{
    const unsigned char *b = buf;
    for (size_t i = 0; i < n; ++i) {
        if (b[i] != SENTINEL) {
            return 0;
        }
    }
    return 1;
}

/* Call fn with the given (possibly corrupted) arguments; expect `want` and untouched outputs. */
static void expect_error(int fn, ade_arm arm, const ade_real *q, const ade_real *target, const ade_real *seed,
                         ade_real payload, int solution, int null_out, int null_err, ade_status want)
{
    ade_real out[24], err;
    memset(out, SENTINEL, sizeof out);
    memset(&err, SENTINEL, sizeof err);
    call_t cl = {arm, q, target, seed, payload, solution, null_out ? NULL : out, null_err ? NULL : &err, ADE_OK};
    ade_status s = call(fn, &cl);
    int ok = s == want && untouched(out, sizeof out) && untouched(&err, sizeof err);
    if (!ok && n_fail_lines < MAX_FAIL_LINES) {
        printf("FAIL errors: %s case %u returned %d, want %d%s\n", fn_names[fn], err_case, (int)s, (int)want,
               s == want ? " (output written)" : "");
    }
    record(&errc, err_case++, 0.0, ok);
}

static void run_errors(void)
{
    const ade_real q_ok[4] = {(ade_real)0.1, (ade_real)0.2, (ade_real)0.3, (ade_real)0.4};
    const ade_real x_ok[3] = {(ade_real)0.3, (ade_real)0.2, (ade_real)0.1};
    const ade_real bad_values[3] = {(ade_real)NAN, (ade_real)INFINITY, (ade_real)-INFINITY};
    const ade_arm bad_arms[2] = {(ade_arm)2, (ade_arm)-1};
    for (int fn = 0; fn < F_COUNT; ++fn) {
        int has_out = fn != F_LIMITS;
        int uses_q = fn != F_POINT && fn != F_IK;
        /* unknown arm, NULL inputs, NULL outputs */
        for (int b = 0; b < 2; ++b) {
            expect_error(fn, bad_arms[b], q_ok, x_ok, q_ok, 0, 1, 0, 0, ADE_E_ARG);
        }
        expect_error(fn, ADE_LEFT, uses_q ? NULL : q_ok, uses_q ? x_ok : NULL, q_ok, 0, 1, 0, 0, ADE_E_ARG);
        if (fn == F_IK) {
            expect_error(fn, ADE_LEFT, q_ok, x_ok, NULL, 0, 1, 0, 0, ADE_E_ARG);
            expect_error(fn, ADE_RIGHT, q_ok, x_ok, q_ok, 0, 1, 0, 1, ADE_E_ARG);
        }
        if (has_out) {
            expect_error(fn, ADE_RIGHT, q_ok, x_ok, q_ok, 0, 1, 1, 0, ADE_E_ARG);
        }
        /* every input element non-finite in turn */
        for (int b = 0; b < 3; ++b) {
            for (int j = 0; j < 4; ++j) {
                ade_real q[4], x[3];
                memcpy(q, q_ok, sizeof q);
                memcpy(x, x_ok, sizeof x);
                if (uses_q) {
                    q[j] = bad_values[b];
                    expect_error(fn, ADE_LEFT, q, x_ok, q_ok, 0, 1, 0, 0, ADE_E_NONFINITE);
                } else {
                    if (j < 3) {
                        x[j] = bad_values[b];
                        expect_error(fn, ADE_RIGHT, q_ok, x, q_ok, 0, 1, 0, 0, ADE_E_NONFINITE);
                    }
                    if (fn == F_IK) {
                        q[j] = bad_values[b];
                        expect_error(fn, ADE_LEFT, q_ok, x_ok, q, 0, 1, 0, 0, ADE_E_NONFINITE);
                    }
                }
            }
            if (fn == F_GRAV) {
                expect_error(fn, ADE_LEFT, q_ok, x_ok, q_ok, bad_values[b], 1, 0, 0, ADE_E_NONFINITE);
            }
        }
    }
    /* pointing solution must be 1 or 2; a negative payload is not a payload */
    expect_error(F_POINT, ADE_LEFT, q_ok, x_ok, q_ok, 0, 0, 0, 0, ADE_E_ARG);
    expect_error(F_POINT, ADE_LEFT, q_ok, x_ok, q_ok, 0, 3, 0, 0, ADE_E_ARG);
    expect_error(F_GRAV, ADE_LEFT, q_ok, x_ok, q_ok, (ade_real)-0.1, 1, 0, 0, ADE_E_ARG);
    check_done(&errc);
}

int main(void)
{
    printf("FW board=mps2-an386 cpu=cortex-m4f precision=" PRECISION " sizeof(ade_real)=%u\n",
           (unsigned)sizeof(ade_real));
    run_q_vectors();
    run_probes();
    run_point();
    run_ik();
    run_limits();
    run_errors();
    call_t nop = {ADE_LEFT, NULL, NULL, NULL, 0, 0, NULL, NULL, ADE_OK};
    call(F_NOP, &nop);
    /* net of the harness's share (the thunk frame and the call), in-range vectors / worst incl. probes */
    for (int fn = 0; fn < F_COUNT; ++fn) {
        printf("STACK %s %lu %lu\n", fn_names[fn], (unsigned long)(stack_range[fn] - stack_max[F_NOP]),
               (unsigned long)(stack_max[fn] - stack_max[F_NOP]));
    }
    printf("STACK_HARNESS %lu\n", (unsigned long)stack_max[F_NOP]);
    printf("SUMMARY precision=" PRECISION " checks=%u failures=%u\n", n_checks, n_failures);
    return n_failures ? 1 : 0;
}
