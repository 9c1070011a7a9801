/*
 * fuzz_ade.c -- libFuzzer harnesses of the generated C library (generated/c/ade_arm.h), one per public
 * function. Each binary links this file with entry.c built with -DFUZZ_FUNCTION=<name>: it fuzzes
 * ade_<name> (tests/fuzz/fuzz.py builds every one, in double, float and float at -Os, with
 * AddressSanitizer and UndefinedBehaviorSanitizer).
 *
 * Each input is decoded into the function's arguments (fz_real: raw bit patterns, edge values, joint
 * limits nudged by a few ulps, typical and log-uniform magnitudes; fz_arm: the two arms and unknown
 * values; fz_nulls: NULL pointers), the function is called on heap buffers of exactly the array sizes
 * the header declares (so ASan sees any access beyond them), and the harness checks:
 *   - the status: ADE_E_ARG for a NULL pointer or an unknown arm (before anything else), ADE_E_NONFINITE
 *     for a NaN/Inf input, ADE_E_ARG for an invalid option (solution, payload range), else the
 *     function's own statuses; a finite input whose result cannot overflow never gives ADE_E_NONFINITE;
 *   - the outputs: untouched on error (poison-filled before the call and compared byte for byte),
 *     all written and finite on ADE_OK; the inputs never written (const);
 *   - cheap properties of the answer, per function (tolerances in units of the precision's epsilon,
 *     stated where they are checked), against the model data of fuzz_model.h (written by fuzz.py
 *     from derive's NumPy/SymPy routes) or another function of the library;
 *   - in the float variants (FUZZ_REFERENCE): the answer against the double build of the library, linked
 *     under the names fuzzref_* (its float inputs widened exactly).
 * A breach prints "FUZZ CONTRACT" with the function, the check and the decoded arguments, then
 * aborts: libFuzzer saves the input as a crash file.
 */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ade_arm.h"

#ifdef ADE_SINGLE_PRECISION
#define FZ_R(x) x##f
#define FZ_EPS ((double)FLT_EPSILON)
#define FZ_MAX FLT_MAX
#define FZ_MIN FLT_MIN
#define FZ_NEXT nextafterf
typedef uint32_t fz_bits;
#else
#define FZ_R(x) x
#define FZ_EPS DBL_EPSILON
#define FZ_MAX DBL_MAX
#define FZ_MIN DBL_MIN
#define FZ_NEXT nextafter
typedef uint64_t fz_bits;
#endif

#include "fuzz_model.h"

#ifndef FUZZ_VARIANT
#define FUZZ_VARIANT "?" /* the build variant's name, for the report (fuzz.py) */
#endif

/* the function this binary fuzzes, without ade_ (entry.c) */
extern const char fuzz_function[];

#define FZ_PI 3.14159265358979323846

/* ==== The decoded arguments, kept for the report of a breach ==== */

static char fz_log[4096];
static size_t fz_log_len;

static void fz_note(const char *fmt, double v)
{
    if (fz_log_len < sizeof fz_log - 64) {
        fz_log_len += (size_t)snprintf(fz_log + fz_log_len, sizeof fz_log - fz_log_len, fmt, v, v);
    }
}

static void fz_fail(const char *file, int line, const char *check)
{
    const char *base = strrchr(file, '/') != NULL ? strrchr(file, '/') + 1 : file;
    fprintf(stderr, "FUZZ CONTRACT ade_%s (%s), %s:%d: %s\nargs: %s\n", fuzz_function, FUZZ_VARIANT, base,
            line, check, fz_log);
    abort();
}

/* every check of the contract: a breach aborts with the decoded arguments */
#define FZ_CHECK(cond) ((cond) ? (void)0 : fz_fail(__FILE__, __LINE__, #cond))

/* ==== Decoding the fuzzer's bytes ==== */

typedef struct {
    const uint8_t *p;
    size_t n;
} fz_in;

static unsigned fz_byte(fz_in *in) /* 0 once the input is used up */
{
    if (in->n == 0) {
        return 0u;
    }
    --in->n;
    return *in->p++;
}

static int fz_i16(fz_in *in)
{
    const unsigned lo = fz_byte(in);
    return (int16_t)(uint16_t)(lo | (fz_byte(in) << 8));
}

/* Edge values of the real type: zeros, ones, the angles of the joint ranges, the largest, smallest
 * normal and smallest subnormal magnitudes, their square roots (where squares overflow), Inf, NaN,
 * the huge seeds and payloads of past findings, and the library's own thresholds. */
static ade_real fz_edge(unsigned i)
{
    const ade_real t[] = {
        FZ_R(0.0), -FZ_R(0.0), FZ_R(1.0), -FZ_R(1.0), FZ_R(0.5), (ade_real)(FZ_PI / 2), -(ade_real)(FZ_PI / 2),
        (ade_real)FZ_PI, -(ade_real)FZ_PI, (ade_real)(2 * FZ_PI), -(ade_real)(2 * FZ_PI), FZ_MAX, -FZ_MAX,
        FZ_MIN, -FZ_MIN, FZ_MIN * (ade_real)FZ_EPS, -FZ_MIN * (ade_real)FZ_EPS, (ade_real)sqrt((double)FZ_MAX),
        -(ade_real)sqrt((double)FZ_MAX), (ade_real)INFINITY, -(ade_real)INFINITY, (ade_real)NAN, -(ade_real)NAN,
        FZ_R(5e9), -FZ_R(5e9), FZ_R(3e9), FZ_R(1e19), -FZ_R(1e19), ADE_PAYLOAD_MAX_KG,
        FZ_NEXT(ADE_PAYLOAD_MAX_KG, FZ_MAX), FZ_R(1e7), FZ_R(100.0), FZ_R(1e8), FZ_R(1e15), FZ_R(32768.0),
        FZ_R(524288.0), FZ_R(4e5), FZ_R(1e13), FZ_R(1e-30), (ade_real)FZ_EPS, FZ_R(0.09471141), FZ_R(0.7133),
    };
    return t[i % (sizeof t / sizeof t[0])];
}

/* One real: the first byte picks how the next bytes are read. */
static ade_real fz_real(fz_in *in)
{
    const unsigned tag = fz_byte(in);
    switch (tag & 7u) {
    case 0: { /* any bit pattern: every NaN payload, subnormal and magnitude */
        fz_bits b = 0;
        ade_real r;
        size_t k;
        for (k = 0; k < sizeof b; ++k) {
            b |= (fz_bits)fz_byte(in) << (8 * k);
        }
        memcpy(&r, &b, sizeof r);
        return r;
    }
    case 1:
        return fz_edge(fz_byte(in));
    case 2: { /* a joint limit of either arm, moved by -3..+4 ulps */
        const unsigned b = fz_byte(in);
        ade_real r = ((b >> 3) & 1u) ? fz_hi[b & 1u][(b >> 1) & 3u] : fz_lo[b & 1u][(b >> 1) & 3u];
        int k, ulps = (int)(b >> 4) % 8 - 3;
        for (k = 0; k < (ulps < 0 ? -ulps : ulps); ++k) {
            r = FZ_NEXT(r, ulps < 0 ? -FZ_MAX : FZ_MAX);
        }
        return r;
    }
    case 3:
    case 4: /* typical: [-4, 4) in steps of 2^-13 (angles in rad, positions in m) */
        return (ade_real)fz_i16(in) / FZ_R(8192.0);
    case 5: { /* log-uniform: a 16-bit mantissa times 2^e, e within the type's exponent range */
        const int m = fz_i16(in);
        const int e = (int)(int8_t)fz_byte(in);
#ifdef ADE_SINGLE_PRECISION
        return ldexpf((float)m / 32768.0f, e % 130);
#else
        return ldexp((double)m / 32768.0, e * 8);
#endif
    }
    case 6: /* a small integer */
        return (ade_real)(int8_t)fz_byte(in);
    default: /* typical small: [-1, 1) */
        return (ade_real)fz_i16(in) / FZ_R(32768.0);
    }
}

/* The arm: mostly ADE_LEFT / ADE_RIGHT, sometimes an unknown value. */
static int fz_arm_value(fz_in *in)
{
    static const int bad[] = {2, 3, -1, 255, 256, 7, 0x7fffffff, -0x7fffffff - 1};
    const unsigned b = fz_byte(in);
    return b < 0xf0u ? (int)(b & 1u) : bad[b & 7u];
}

static int fz_arm_ok(int arm)
{
    return arm == 0 || arm == 1;
}

/* Which pointer arguments are NULL: bit k for argument k, on about one input in eight. */
static unsigned fz_nulls(fz_in *in)
{
    const unsigned b = fz_byte(in);
    return b >= 0xe0u ? (b & 0x1fu) | 0x20u : 0u; /* bit 5: "some pointer may be NULL" marker, no argument */
}

#define FZ_NULL(mask, k, ptr) ((((mask) >> (k)) & 1u) ? NULL : (ptr))
#define FZ_ANY_NULL(mask, count) (((mask) & ((1u << (count)) - 1u)) != 0u)

/* ==== Buffers: exact sizes on the heap, outputs poisoned ==== */

#define FZ_POISON 0xff /* all-ones: a NaN in both precisions, so an output left unwritten is not finite */
#define FZ_MAX_BUFFERS 160

static void *fz_buffers[FZ_MAX_BUFFERS];
static int fz_nbuffers;

/* n bytes on the heap, poisoned (structs: the controller's and the trajectory's) */
static void *fz_alloc_bytes(size_t n)
{
    void *p = malloc(n);
    if (p == NULL || fz_nbuffers == FZ_MAX_BUFFERS) {
        abort();
    }
    fz_buffers[fz_nbuffers++] = p;
    memset(p, FZ_POISON, n);
    return p;
}

static ade_real *fz_alloc(size_t n)
{
    return (ade_real *)fz_alloc_bytes(n * sizeof(ade_real));
}

static int fz_poisoned_bytes(const void *p, size_t n) /* untouched since fz_alloc_bytes */
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; ++i) {
        if (b[i] != FZ_POISON) {
            return 0;
        }
    }
    return 1;
}

static void fz_free_all(void)
{
    while (fz_nbuffers > 0) {
        free(fz_buffers[--fz_nbuffers]);
    }
}

/* n decoded reals in a buffer of their own, each noted for the report */
static ade_real *fz_reals(fz_in *in, size_t n, const char *name)
{
    ade_real *p = fz_alloc(n);
    size_t i;
    if (fz_log_len < sizeof fz_log - 32) {
        fz_log_len += (size_t)snprintf(fz_log + fz_log_len, sizeof fz_log - fz_log_len, "%s=", name);
    }
    for (i = 0; i < n; ++i) {
        p[i] = fz_real(in);
        fz_note("%.17g (%a) ", (double)p[i]);
    }
    return p;
}

static ade_real *fz_copy(const ade_real *src, size_t n)
{
    ade_real *p = fz_alloc(n);
    memcpy(p, src, n * sizeof *p);
    return p;
}

static int fz_poisoned(const ade_real *p, size_t n) /* untouched since fz_alloc */
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n * sizeof *p; ++i) {
        if (b[i] != FZ_POISON) {
            return 0;
        }
    }
    return 1;
}

static int fz_same(const ade_real *a, const ade_real *b, size_t n) /* bit for bit */
{
    return memcmp(a, b, n * sizeof *a) == 0;
}

static int fz_finite(const ade_real *v, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

static double fz_absmax(const ade_real *v, size_t n)
{
    double m = 0.0;
    size_t i;
    for (i = 0; i < n; ++i) {
        const double a = fabs((double)v[i]);
        m = a > m ? a : m;
    }
    return m;
}

/* The status the contract requires before the function's own work: ADE_E_ARG for an unknown arm or a
 * NULL pointer, else ADE_E_NONFINITE for a non-finite input, else ADE_OK (meaning: "the function's
 * own status"). */
static ade_status fz_expected(int arm, unsigned nulls, int npointers, int finite)
{
    if (!fz_arm_ok(arm) || FZ_ANY_NULL(nulls, npointers)) {
        return ADE_E_ARG;
    }
    return finite ? ADE_OK : ADE_E_NONFINITE;
}

/* An invalid option (solution, payload range) beside a non-finite input: the header does not order
 * the two, either status is the contract's. */
static int fz_status_ok_with_option(ade_status st, ade_status pre, int option_bad)
{
    if (pre == ADE_E_ARG) {
        return st == ADE_E_ARG;
    }
    if (pre == ADE_E_NONFINITE) {
        return st == ADE_E_NONFINITE || (option_bad && st == ADE_E_ARG);
    }
    return option_bad ? st == ADE_E_ARG : 1;
}

#define FZ_ARM(a) ((ade_arm)(a))

/* ==== Small linear algebra in double (the checks) ==== */

static void fz_mat4(const double *a, const double *b, double *c) /* c = a b, 4x4 row-major */
{
    int i, j, k;
    for (i = 0; i < 4; ++i) {
        for (j = 0; j < 4; ++j) {
            double s = 0.0;
            for (k = 0; k < 4; ++k) {
                s += a[4 * i + k] * b[4 * k + j];
            }
            c[4 * i + j] = s;
        }
    }
}

static void fz_widen(const ade_real *src, double *dst, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        dst[i] = (double)src[i];
    }
}

/* A rigid transform: bottom row exactly (0, 0, 0, 1), rotation orthonormal and proper within tol. */
static void fz_check_rigid(const ade_real *T, double tol)
{
    int i, j, k;
    FZ_CHECK(T[12] == 0 && T[13] == 0 && T[14] == 0 && T[15] == 1);
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            double s = 0.0;
            for (k = 0; k < 3; ++k) {
                s += (double)T[4 * i + k] * (double)T[4 * j + k];
            }
            FZ_CHECK(fabs(s - (i == j ? 1.0 : 0.0)) <= tol);
        }
    }
    {
        const double det = (double)T[0] * ((double)T[5] * T[10] - (double)T[6] * T[9]) -
                           (double)T[1] * ((double)T[4] * T[10] - (double)T[6] * T[8]) +
                           (double)T[2] * ((double)T[4] * T[9] - (double)T[5] * T[8]);
        FZ_CHECK(fabs(det - 1.0) <= 4 * tol);
    }
}

static double fz_norm3(const double *v)
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* the largest |q_j|: the sine-cosine kernel's accuracy depends on it (docs/kernels.md) */
static double fz_angle_scale(const ade_real q[4])
{
    return fz_absmax(q, 4);
}

/* Absolute accuracy (unitless, rad or m per m) of results built from sin/cos of angles up to |q|:
 * the kernel's 4e-16 / 2.5e-7 up to 5e5 / 3.3e4 rad, its reduction's 1e-6 / 2e-5 rad up to 1e13 / 4e5
 * rad; beyond that an angle has no digits left (its ulp is 0.002 / 0.03 rad): only structure checks. */
static double fz_trig_tol(double qmax)
{
#ifdef ADE_SINGLE_PRECISION
    return qmax <= 32768.0 ? 4e-6 : (qmax <= 4e5 ? 2e-4 : -1.0);
#else
    return qmax <= 524288.0 ? 1e-13 : (qmax <= 1e13 ? 1e-5 : -1.0);
#endif
}

/* ==== The double reference of the float build (fuzzref_*: the double library under other names) ==== */

#ifdef FUZZ_REFERENCE
typedef double ref_real;
ade_status fuzzref_fk(ade_arm arm, const ref_real q[4], ref_real T04[16]);
ade_status fuzzref_where(ade_arm arm, const ref_real q[4], ref_real T[16]);
ade_status fuzzref_jacobian(ade_arm arm, const ref_real q[4], ref_real J[24]);
ade_status fuzzref_jacobian_tool(ade_arm arm, const ref_real q[4], ref_real J[24]);
ade_status fuzzref_gravity(ade_arm arm, const ref_real q[4], ref_real payload_kg, ref_real tau[4]);
ade_status fuzzref_point(ade_arm arm, const ref_real target[3], int solution, ref_real pan_tilt[2]);
ade_status fuzzref_inverse_dynamics(ade_arm arm, const ref_real q[4], const ref_real qd[4], const ref_real qdd[4],
                                    ref_real payload_kg, ref_real tau[4]);
ade_status fuzzref_mass_matrix(ade_arm arm, const ref_real q[4], ref_real M[16]);
ade_status fuzzref_sensor_to_q(ade_arm arm, const ref_real s[4], ref_real q[4]);
ade_status fuzzref_q_to_sensor(ade_arm arm, const ref_real q[4], ref_real s[4]);
ade_status fuzzref_sensor_to_torque(ade_arm arm, const ref_real raw[4], ref_real tau[4]);
ade_status fuzzref_torque_to_sensor(ade_arm arm, const ref_real tau[4], ref_real raw[4]);

/* |float result - double reference| <= tol * scale, entry by entry */
static void fz_check_near_ref(const ade_real *got, const double *ref, size_t n, double tol, double scale)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        FZ_CHECK(fabs((double)got[i] - ref[i]) <= tol * scale);
    }
}
#endif

/* ==== The harnesses: one per public function ==== */

/* the harnesses (fz_harnesses at the end names them) */
static void fuzz_fk(fz_in *in);
static void fuzz_where(fz_in *in);
static void fuzz_jacobian(fz_in *in);
static void fuzz_jacobian_tool(fz_in *in);
static void fuzz_gravity(fz_in *in);
static void fuzz_point(fz_in *in);
static void fuzz_ik(fz_in *in);
static void fuzz_check_limits(fz_in *in);
static void fuzz_sensor_to_q(fz_in *in);
static void fuzz_q_to_sensor(fz_in *in);
static void fuzz_sensor_to_torque(fz_in *in);
static void fuzz_torque_to_sensor(fz_in *in);
static void fuzz_inverse_dynamics(fz_in *in);
static void fuzz_mass_matrix(fz_in *in);
static void fuzz_bias(fz_in *in);
static void fuzz_forward_dynamics(fz_in *in);
static void fuzz_traj_limits_of(fz_in *in);
static void fuzz_traj_plan(fz_in *in);
static void fuzz_traj_sample(fz_in *in);
static void fuzz_ctrl_default_config(fz_in *in);
static void fuzz_ctrl_check_config(fz_in *in);
static void fuzz_ctrl_init(fz_in *in);
static void fuzz_ctrl_step(fz_in *in);


/* Transforms: ADE_OK for any finite q; rigid; |p| within the reach bound (m); WHERE = FK 4_TT. */
static void fuzz_kinematics(fz_in *in, int which_where)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_real *q = fz_reals(in, 4, "q");
    ade_real *q0 = fz_copy(q, 4);
    ade_real *T = fz_alloc(16);
    const ade_status want = fz_expected(arm, nulls, 2, fz_finite(q, 4));
    const ade_status st = which_where ? ade_where(FZ_ARM(arm), FZ_NULL(nulls, 0, q), FZ_NULL(nulls, 1, T))
                                      : ade_fk(FZ_ARM(arm), FZ_NULL(nulls, 0, q), FZ_NULL(nulls, 1, T));
    FZ_CHECK(st == want);
    FZ_CHECK(fz_same(q, q0, 4));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(T, 16));
        return;
    }
    FZ_CHECK(fz_finite(T, 16));
    fz_check_rigid(T, 64 * FZ_EPS);
    {
        const double p[3] = {T[3], T[7], T[11]};
        FZ_CHECK(fz_norm3(p) <= fz_reach[arm][0] * (1 + 64 * FZ_EPS));
    }
    {
        const double tol = fz_trig_tol(fz_angle_scale(q));
        double t[16], t4[16], prod[16];
        ade_real *other = fz_alloc(16);
        int i;
        /* WHERE(q) = FK(q) 4_TT (the tool frame of the model data), to rounding */
        FZ_CHECK((which_where ? ade_fk(FZ_ARM(arm), q, other) : ade_where(FZ_ARM(arm), q, other)) == ADE_OK);
        fz_widen(which_where ? other : T, t4, 16);
        fz_widen(which_where ? T : other, t, 16);
        fz_mat4(t4, fz_t4t[arm], prod);
        for (i = 0; i < 12; ++i) {
            FZ_CHECK(fabs(prod[i] - t[i]) <= 64 * FZ_EPS);
        }
#ifdef FUZZ_REFERENCE
        if (tol > 0) {
            double qd[4], ref[16];
            fz_widen(q, qd, 4);
            FZ_CHECK((which_where ? fuzzref_where(FZ_ARM(arm), qd, ref) : fuzzref_fk(FZ_ARM(arm), qd, ref)) == ADE_OK);
            fz_check_near_ref(T, ref, 16, tol, 1.0);
        }
#else
        (void)tol;
#endif
    }
}

static void fuzz_fk(fz_in *in)
{
    fuzz_kinematics(in, 0);
}

static void fuzz_where(fz_in *in)
{
    fuzz_kinematics(in, 1);
}

/* Base Jacobian: ADE_OK for any finite q; each angular column a unit joint axis, its linear column
 * orthogonal to it and within the reach bound; both against central differences of ade_where, where
 * the angles keep their digits (|q| <= 8 rad): dp/dq_j = v_j (m/rad) and dR/dq_j = [w_j]x R. */
static void fuzz_jacobian(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_real *q = fz_reals(in, 4, "q");
    ade_real *q0 = fz_copy(q, 4);
    ade_real *J = fz_alloc(24);
    const ade_status want = fz_expected(arm, nulls, 2, fz_finite(q, 4));
    const ade_status st = ade_jacobian(FZ_ARM(arm), FZ_NULL(nulls, 0, q), FZ_NULL(nulls, 1, J));
    int j, r;
    FZ_CHECK(st == want);
    FZ_CHECK(fz_same(q, q0, 4));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(J, 24));
        return;
    }
    FZ_CHECK(fz_finite(J, 24));
    for (j = 0; j < 4; ++j) {
        const double v[3] = {J[j], J[4 + j], J[8 + j]}, w[3] = {J[12 + j], J[16 + j], J[20 + j]};
        FZ_CHECK(fabs(fz_norm3(w) - 1.0) <= 64 * FZ_EPS);
        FZ_CHECK(fabs(v[0] * w[0] + v[1] * w[1] + v[2] * w[2]) <= 64 * FZ_EPS);
        FZ_CHECK(fz_norm3(v) <= fz_reach[arm][0] * (1 + 64 * FZ_EPS));
    }
    if (fz_angle_scale(q) <= 8.0) {
        /* h: truncation h^2/6 |p'''| against rounding eps |p| / h; tolerances cover both (and the float
         * kernel's 2.5e-7 over 2h) */
#ifdef ADE_SINGLE_PRECISION
        const ade_real h = FZ_R(1e-2);
        const double tol = 2e-4;
#else
        const ade_real h = FZ_R(1e-5);
        const double tol = 1e-8;
#endif
        ade_real *qp = fz_alloc(4), *qm = fz_alloc(4), *Tp = fz_alloc(16), *Tm = fz_alloc(16), *T = fz_alloc(16);
        FZ_CHECK(ade_where(FZ_ARM(arm), q, T) == ADE_OK);
        for (j = 0; j < 4; ++j) {
            double step, dR[9], R[9];
            memcpy(qp, q, 4 * sizeof *q);
            memcpy(qm, q, 4 * sizeof *q);
            qp[j] += h;
            qm[j] -= h;
            step = (double)qp[j] - (double)qm[j]; /* the step actually taken */
            FZ_CHECK(ade_where(FZ_ARM(arm), qp, Tp) == ADE_OK && ade_where(FZ_ARM(arm), qm, Tm) == ADE_OK);
            for (r = 0; r < 3; ++r) {
                FZ_CHECK(fabs(((double)Tp[4 * r + 3] - (double)Tm[4 * r + 3]) / step - (double)J[4 * r + j]) <= tol);
            }
            for (r = 0; r < 9; ++r) {
                dR[r] = ((double)Tp[4 * (r / 3) + r % 3] - (double)Tm[4 * (r / 3) + r % 3]) / step;
                R[r] = (double)T[4 * (r / 3) + r % 3];
            }
            { /* [w]x R, w = (J[12 + j], J[16 + j], J[20 + j]) */
                const double wx = J[12 + j], wy = J[16 + j], wz = J[20 + j];
                int c;
                for (c = 0; c < 3; ++c) {
                    FZ_CHECK(fabs(dR[c] - (wy * R[6 + c] - wz * R[3 + c])) <= tol);
                    FZ_CHECK(fabs(dR[3 + c] - (wz * R[c] - wx * R[6 + c])) <= tol);
                    FZ_CHECK(fabs(dR[6 + c] - (wx * R[3 + c] - wy * R[c])) <= tol);
                }
            }
        }
    }
#ifdef FUZZ_REFERENCE
    {
        const double tol = fz_trig_tol(fz_angle_scale(q));
        if (tol > 0) {
            double qd[4], ref[24];
            fz_widen(q, qd, 4);
            FZ_CHECK(fuzzref_jacobian(FZ_ARM(arm), qd, ref) == ADE_OK);
            fz_check_near_ref(J, ref, 24, tol, 1.0);
        }
    }
#endif
}

/* Tool-form Jacobian: the base form rotated into the tool frame, J_tool = [R^T w; R^T v] with R of
 * ade_where (the document's column formula is checked by the test suite). */
static void fuzz_jacobian_tool(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_real *q = fz_reals(in, 4, "q");
    ade_real *q0 = fz_copy(q, 4);
    ade_real *J = fz_alloc(24);
    const ade_status want = fz_expected(arm, nulls, 2, fz_finite(q, 4));
    const ade_status st = ade_jacobian_tool(FZ_ARM(arm), FZ_NULL(nulls, 0, q), FZ_NULL(nulls, 1, J));
    FZ_CHECK(st == want);
    FZ_CHECK(fz_same(q, q0, 4));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(J, 24));
        return;
    }
    FZ_CHECK(fz_finite(J, 24));
    {
        ade_real *Jb = fz_alloc(24), *T = fz_alloc(16);
        int r, j, k;
        FZ_CHECK(ade_jacobian(FZ_ARM(arm), q, Jb) == ADE_OK && ade_where(FZ_ARM(arm), q, T) == ADE_OK);
        for (r = 0; r < 3; ++r) {
            for (j = 0; j < 4; ++j) {
                double w = 0.0, v = 0.0;
                for (k = 0; k < 3; ++k) {
                    w += (double)T[4 * k + r] * (double)Jb[12 + 4 * k + j];
                    v += (double)T[4 * k + r] * (double)Jb[4 * k + j];
                }
                FZ_CHECK(fabs(w - (double)J[4 * r + j]) <= 16 * FZ_EPS);
                FZ_CHECK(fabs(v - (double)J[12 + 4 * r + j]) <= 16 * FZ_EPS);
            }
        }
    }
#ifdef FUZZ_REFERENCE
    {
        const double tol = fz_trig_tol(fz_angle_scale(q));
        if (tol > 0) {
            double qd[4], ref[24];
            fz_widen(q, qd, 4);
            FZ_CHECK(fuzzref_jacobian_tool(FZ_ARM(arm), qd, ref) == ADE_OK);
            fz_check_near_ref(J, ref, 24, tol, 1.0);
        }
    }
#endif
}

/* 0 <= payload_kg <= ADE_PAYLOAD_MAX_KG (a NaN is a non-finite input, not an option error) */
static int fz_payload_bad(ade_real m)
{
    return isfinite(m) && !(m >= 0 && m <= ADE_PAYLOAD_MAX_KG);
}

/* N*m: the size of a gravity torque with payload m (all mass at the reach bound) */
static double fz_gravity_scale(int arm, ade_real m)
{
    return (fz_mass[arm][0] + (double)m) * 9.81 * fz_reach[arm][0];
}

/* Gravity: ADE_OK for any finite q and payload in range (no overflow is possible there); equal to the
 * inverse dynamics at qd = qdd = 0 (a Newton-Euler body, another route than the potential's
 * gradient), within 64 eps of the torque scale. */
static void fuzz_gravity(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_real *q = fz_reals(in, 4, "q");
    ade_real *m = fz_reals(in, 1, "payload_kg");
    ade_real *q0 = fz_copy(q, 4);
    ade_real *tau = fz_alloc(4);
    const ade_status pre = fz_expected(arm, nulls, 2, fz_finite(q, 4) && isfinite(*m));
    const ade_status st = ade_gravity(FZ_ARM(arm), FZ_NULL(nulls, 0, q), *m, FZ_NULL(nulls, 1, tau));
    FZ_CHECK(fz_status_ok_with_option(st, pre, fz_payload_bad(*m)));
    FZ_CHECK(pre != ADE_OK || fz_payload_bad(*m) || st == ADE_OK);
    FZ_CHECK(fz_same(q, q0, 4));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(tau, 4));
        return;
    }
    FZ_CHECK(fz_finite(tau, 4));
    {
        ade_real *zero = fz_alloc(4), *id = fz_alloc(4);
        const double tol = 64 * FZ_EPS * fz_gravity_scale(arm, *m);
        int i;
        memset(zero, 0, 4 * sizeof *zero);
        FZ_CHECK(ade_inverse_dynamics(FZ_ARM(arm), q, zero, zero, *m, id) == ADE_OK);
        for (i = 0; i < 4; ++i) {
            FZ_CHECK(fabs((double)tau[i] - (double)id[i]) <= tol);
        }
    }
#ifdef FUZZ_REFERENCE
    {
        const double tol = fz_trig_tol(fz_angle_scale(q));
        if (tol > 0) {
            double qd[4], ref[4];
            fz_widen(q, qd, 4);
            FZ_CHECK(fuzzref_gravity(FZ_ARM(arm), qd, (double)*m, ref) == ADE_OK);
            fz_check_near_ref(tau, ref, 4, 8 * tol, fz_gravity_scale(arm, *m));
        }
    }
#endif
}

/* rho = |(x, y)| in double without overflow or underflow */
static double fz_hypot2(double x, double y)
{
    const double a = fabs(x) > fabs(y) ? fabs(x) : fabs(y);
    if (a == 0) {
        return 0.0;
    }
    return a * sqrt((x / a) * (x / a) + (y / a) * (y / a));
}

/* Pointing: ADE_E_UNREACHABLE exactly within |d2| of the pan axis (a band of relative width 1e-5
 * float / 1e-12 double around it may give either), else ADE_OK with the pan in [-pi, pi], and the y
 * axis of frame 2 (from ade_fk at (pan, tilt, 0, 0) and the model's 2_4T) a ray through the target,
 * within 1e-4 rad (float) / 1e-11 rad (double) away from the pan axis. */
static void fuzz_point(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    static const int odd_solutions[] = {1, 2, 0, 3, -1, 1000, -0x7fffffff - 1, 0x7fffffff};
    const unsigned sol_code = fz_byte(in);
    const int solution = sol_code < 0xe0u ? 1 + (int)(sol_code & 1u) : odd_solutions[sol_code & 7u];
    ade_real *t = fz_reals(in, 3, "target");
    ade_real *t0 = fz_copy(t, 3);
    ade_real *pt = fz_alloc(2);
    const int option_bad = solution != 1 && solution != 2;
    const ade_status pre = fz_expected(arm, nulls, 2, fz_finite(t, 3));
    const ade_status st = ade_point(FZ_ARM(arm), FZ_NULL(nulls, 0, t), solution, FZ_NULL(nulls, 1, pt));
#ifdef ADE_SINGLE_PRECISION
    const double band = 1e-5, tol = 1e-4;
#else
    const double band = 1e-12, tol = 1e-11;
#endif
    fz_note("solution=%g ", (double)solution);
    FZ_CHECK(fz_status_ok_with_option(st, pre, option_bad));
    FZ_CHECK(fz_same(t, t0, 3));
    if (pre == ADE_OK && !option_bad) {
        const double rho = fz_hypot2((double)t[0], (double)t[1]), d2 = fz_d2[arm][0];
        FZ_CHECK(st == ADE_OK || st == ADE_E_UNREACHABLE);
        FZ_CHECK(!(rho > d2 * (1 + band)) || st == ADE_OK);
        FZ_CHECK(!(rho < d2 * (1 - band)) || st == ADE_E_UNREACHABLE);
        if (st == ADE_OK && rho > d2 * 1.01) {
            ade_real *q = fz_alloc(4), *T = fz_alloc(16);
            double t04[16], inv24[16], t02[16], u[3], y[3], s, cx, cy, cz;
            int i;
            q[0] = pt[0];
            q[1] = pt[1];
            q[2] = q[3] = 0;
            FZ_CHECK(ade_fk(FZ_ARM(arm), q, T) == ADE_OK);
            fz_widen(T, t04, 16);
            /* 2_4T is a pure translation here (fuzz_model.h): its inverse negates it */
            memcpy(inv24, fz_t24[arm], sizeof inv24);
            for (i = 0; i < 3; ++i) {
                FZ_CHECK(fz_t24[arm][4 * i + i] == 1.0);
                inv24[4 * i + 3] = -fz_t24[arm][4 * i + 3];
            }
            fz_mat4(t04, inv24, t02);
            s = fz_absmax(t, 3); /* u = (target - o2) / s: no overflow for any target */
            for (i = 0; i < 3; ++i) {
                u[i] = (double)t[i] / s - t02[4 * i + 3] / s;
                y[i] = t02[4 * i + 1];
            }
            s = fz_norm3(u);
            cx = (u[1] * y[2] - u[2] * y[1]) / s;
            cy = (u[2] * y[0] - u[0] * y[2]) / s;
            cz = (u[0] * y[1] - u[1] * y[0]) / s;
            FZ_CHECK(sqrt(cx * cx + cy * cy + cz * cz) <= tol * (1 + d2 / (rho - d2)));
            FZ_CHECK(u[0] * y[0] + u[1] * y[1] + u[2] * y[2] > 0);
        }
    }
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(pt, 2));
        return;
    }
    FZ_CHECK(fz_finite(pt, 2));
    FZ_CHECK(pt[0] >= -(ade_real)FZ_PI && pt[0] <= (ade_real)FZ_PI);
#ifdef FUZZ_REFERENCE
    {
        const double rho = fz_hypot2((double)t[0], (double)t[1]);
        double td[3], ref[2];
        int i;
        fz_widen(t, td, 3);
        if (rho > fz_d2[arm][0] * 1.01 && fuzzref_point(FZ_ARM(arm), td, solution, ref) == ADE_OK) {
            for (i = 0; i < 2; ++i) { /* angles: compared on the circle */
                const double d = remainder((double)pt[i] - ref[i], 2 * FZ_PI);
                FZ_CHECK(fabs(d) <= 1e-5 * (1 + fz_d2[arm][0] / (rho - fz_d2[arm][0])));
            }
        }
    }
#endif
}

static int fz_in_limits(int arm, const ade_real q[4])
{
    int j;
    for (j = 0; j < 4; ++j) {
        if (!(q[j] >= fz_lo[arm][j] && q[j] <= fz_hi[arm][j])) {
            return 0;
        }
    }
    return 1;
}

/* IK. The mode byte: bits 0-1, the target: decoded (0), else (three inputs in four, the IK's real use)
 * the tool origin of a decoded q plus a decoded offset / 1024, mostly reachable; bit 2, q_out aliases
 * q_seed; bits 3-4, the clamped-seed check (below) when both are clear. Checks: ADE_OK or ADE_E_UNREACHABLE for any finite input, both outputs
 * written and finite; q_out within the limits (the model's and ade_check_limits'); on ADE_OK the
 * error within ADE_IK_TOL_M, and *pos_err_m the distance of ade_where(q_out) to the target (to
 * rounding); on ADE_E_UNREACHABLE that distance too (targets within 100 m) or at least |target| minus
 * the reach (farther); a seed outside the limits gives exactly the answer of the seed clamped into
 * them (the documented seed semantics; checked on a quarter of the inputs); q_out may alias q_seed. In float, the error of q_out measured
 * by the double build is within ADE_IK_TOL_M (the header's promise). */
static void fuzz_ik(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    const unsigned mode = fz_byte(in);
    ade_real *t = fz_reals(in, 3, "target");
    ade_real *seed = fz_reals(in, 4, "q_seed");
    const int alias = (mode & 4u) != 0u;
    ade_real *t0, *s0, *q, *err;
    ade_status pre, st;
    if ((mode & 3u) != 0u && fz_arm_ok(arm)) { /* target = p_T(q_gen) + the decoded target / 1024 */
        ade_real *qg = fz_reals(in, 4, "q_gen");
        ade_real *T = fz_alloc(16);
        int i;
        if (ade_where(FZ_ARM(arm), qg, T) == ADE_OK) {
            for (i = 0; i < 3; ++i) {
                t[i] = T[4 * i + 3] + t[i] / FZ_R(1024.0);
            }
            fz_note("-> target x %.17g (%a) ", (double)t[0]);
            fz_note("y %.17g (%a) ", (double)t[1]);
            fz_note("z %.17g (%a) ", (double)t[2]);
        }
    }
    t0 = fz_copy(t, 3);
    s0 = fz_copy(seed, 4);
    q = alias ? seed : fz_alloc(4);
    err = fz_alloc(1);
    pre = fz_expected(arm, nulls, 4, fz_finite(t, 3) && fz_finite(seed, 4));
    st = ade_ik(FZ_ARM(arm), FZ_NULL(nulls, 0, t), FZ_NULL(nulls, 1, seed), FZ_NULL(nulls, 2, q),
                FZ_NULL(nulls, 3, err));
    FZ_CHECK(pre == ADE_OK ? (st == ADE_OK || st == ADE_E_UNREACHABLE) : st == pre);
    FZ_CHECK(fz_same(t, t0, 3));
    if (st != ADE_OK && st != ADE_E_UNREACHABLE) {
        FZ_CHECK(fz_poisoned(q, 4) || (alias && fz_same(q, s0, 4)));
        FZ_CHECK(fz_poisoned(err, 1));
        return;
    }
    FZ_CHECK(alias || fz_same(seed, s0, 4));
    FZ_CHECK(fz_finite(q, 4) && isfinite(*err) && *err >= 0);
    FZ_CHECK(fz_in_limits(arm, q));
    FZ_CHECK(ade_check_limits(FZ_ARM(arm), q) == ADE_OK);
    if (st == ADE_OK) {
        FZ_CHECK(*err <= ADE_IK_TOL_M);
    }
    {
        ade_real *T = fz_alloc(16);
        const double far = fz_absmax(t, 3);
        double d;
        FZ_CHECK(ade_where(FZ_ARM(arm), q, T) == ADE_OK);
        if (far <= 100.0) {
            const double e[3] = {(double)t[0] - T[3], (double)t[1] - T[7], (double)t[2] - T[11]};
            d = fz_norm3(e);
            /* the IK's error and WHERE's: two kernels, each rounding about eps (|target| + reach) */
            FZ_CHECK(fabs(d - (double)*err) <= 64 * FZ_EPS * (far + fz_reach[arm][0]) + 1e-3 * d);
        } else {
            double e[3];
            int i;
            for (i = 0; i < 3; ++i) {
                e[i] = (double)t[i] / far - (double)T[4 * i + 3] / far;
            }
            d = far * fz_norm3(e); /* inf only beyond the double range: the error is capped at FZ_MAX */
            FZ_CHECK(st == ADE_E_UNREACHABLE);
            FZ_CHECK(!(d <= (double)FZ_MAX) || (double)*err >= d * (1 - 1e-3) - fz_reach[arm][0]);
        }
    }
#ifdef FUZZ_REFERENCE
    if (st == ADE_OK) { /* the float answer's error, measured by the double build (the header's promise) */
        double qd[4], ref[16];
        fz_widen(q, qd, 4);
        FZ_CHECK(fuzzref_where(FZ_ARM(arm), qd, ref) == ADE_OK);
        {
            const double e[3] = {(double)t[0] - ref[3], (double)t[1] - ref[7], (double)t[2] - ref[11]};
            FZ_CHECK(fz_norm3(e) <= (double)ADE_IK_TOL_M);
        }
    }
#endif
    /* the answer of the clamped seed, bit for bit: on a quarter of the inputs (mode bits 3-4), since it
     * costs a second search and almost every decoded seed is outside the limits */
    if ((mode & 24u) == 0u && !fz_in_limits(arm, s0)) {
        ade_real *c = fz_copy(s0, 4), *q2 = fz_alloc(4), *e2 = fz_alloc(1);
        int j;
        for (j = 0; j < 4; ++j) {
            c[j] = c[j] < fz_lo[arm][j] ? fz_lo[arm][j] : (c[j] > fz_hi[arm][j] ? fz_hi[arm][j] : c[j]);
        }
        FZ_CHECK(ade_ik(FZ_ARM(arm), t, c, q2, e2) == st);
        FZ_CHECK(fz_same(q, q2, 4) && fz_same(err, e2, 1));
    }
}

/* Limits: exactly "every joint within [q_min, q_max] of the model data, bounds included". */
static void fuzz_check_limits(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_real *q = fz_reals(in, 4, "q");
    ade_real *q0 = fz_copy(q, 4);
    const ade_status pre = fz_expected(arm, nulls, 1, fz_finite(q, 4));
    const ade_status st = ade_check_limits(FZ_ARM(arm), FZ_NULL(nulls, 0, q));
    FZ_CHECK(fz_same(q, q0, 4));
    FZ_CHECK(pre != ADE_OK ? st == pre : st == (fz_in_limits(arm, q) ? ADE_OK : ADE_E_LIMITS));
}

/* ---- sensor conversions ----
 * q = sign s + offset and tau = gain (raw - offset): affine maps of gain at most 1 / 0.000546 = 1831,
 * so a finite input below FZ_MAX / 1e4 cannot overflow. Checks: the slope of each axis is the
 * model's sign (position) or sign * N*m per unit (torque), to rounding; the inverse function returns
 * the input to within 8 eps (|input| + |output| / gain) (plus the subnormal spacing over the gain);
 * float against the double build. */

typedef ade_status (*fz_conv)(ade_arm, const ade_real *, ade_real *);

static void fuzz_conversion(fz_in *in, fz_conv f, fz_conv inverse, const double slope[2][4], int slope_inverted)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_real *x = fz_reals(in, 4, "in");
    ade_real *x0 = fz_copy(x, 4);
    ade_real *y = fz_alloc(4);
    const ade_status pre = fz_expected(arm, nulls, 2, fz_finite(x, 4));
    const ade_status st = f(FZ_ARM(arm), FZ_NULL(nulls, 0, x), FZ_NULL(nulls, 1, y));
    int i;
    FZ_CHECK(pre != ADE_OK ? st == pre : (st == ADE_OK || (st == ADE_E_NONFINITE && fz_absmax(x, 4) > FZ_MAX / 1e4)));
    FZ_CHECK(fz_same(x, x0, 4));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(y, 4));
        return;
    }
    FZ_CHECK(fz_finite(y, 4));
    for (i = 0; i < 4; ++i) { /* the slope: y(x + 1) - y(x) at a moderate x */
        const double k = slope_inverted ? 1.0 / slope[arm][i] : slope[arm][i];
        if (fabs((double)x[i]) < 1e3) {
            ade_real *x1 = fz_copy(x, 4), *y1 = fz_alloc(4);
            x1[i] += FZ_R(1.0);
            FZ_CHECK(f(FZ_ARM(arm), x1, y1) == ADE_OK);
            FZ_CHECK(fabs(((double)y1[i] - (double)y[i]) / ((double)x1[i] - (double)x[i]) - k) <=
                     1e-3 * fabs(k) + 64 * FZ_EPS * (fabs((double)y[i]) + fabs(k) * 1e3) / ((double)x1[i] - (double)x[i]));
        }
    }
    {
        ade_real *back = fz_alloc(4);
        const ade_status sb = inverse(FZ_ARM(arm), y, back);
        FZ_CHECK(sb == ADE_OK || (sb == ADE_E_NONFINITE && fz_absmax(y, 4) > FZ_MAX / 1e4));
        for (i = 0; i < 4 && sb == ADE_OK; ++i) {
            const double k = fabs(slope_inverted ? 1.0 / slope[arm][i] : slope[arm][i]);
            /* plus half the subnormal spacing of y, over the gain (gradual underflow) */
            FZ_CHECK(fabs((double)back[i] - (double)x[i]) <=
                     8 * FZ_EPS * (fabs((double)x[i]) + fabs((double)y[i]) / k) + (double)(FZ_MIN * (ade_real)FZ_EPS) / k);
        }
    }
}

#ifdef FUZZ_REFERENCE
typedef ade_status (*fz_ref_conv)(ade_arm, const double *, double *);
static void fz_conversion_ref(fz_ref_conv ref, int arm, const ade_real *x, const ade_real *y)
{
    double xd[4], r[4];
    int i;
    fz_widen(x, xd, 4);
    if (ref(FZ_ARM(arm), xd, r) == ADE_OK) {
        for (i = 0; i < 4; ++i) {
            FZ_CHECK(fabs((double)y[i] - r[i]) <= 2 * FZ_EPS * fabs(r[i]) + FZ_MIN);
        }
    }
}
#endif

/* the conversion harnesses record their last call for the reference check */
static void fuzz_sensor_conversion(fz_in *in, int which)
{
    static const fz_conv f[4] = {ade_sensor_to_q, ade_q_to_sensor, ade_sensor_to_torque, ade_torque_to_sensor};
    static const fz_conv inv[4] = {ade_q_to_sensor, ade_sensor_to_q, ade_torque_to_sensor, ade_sensor_to_torque};
    const uint8_t *start = in->p;
    const size_t n = in->n;
    fuzz_conversion(in, f[which], inv[which], which < 2 ? fz_position_sign : fz_torque_gain, which == 1 || which == 3);
#ifdef FUZZ_REFERENCE
    { /* decode the same arguments again and compare with the double build */
        static const fz_ref_conv ref[4] = {fuzzref_sensor_to_q, fuzzref_q_to_sensor, fuzzref_sensor_to_torque,
                                           fuzzref_torque_to_sensor};
        fz_in again = {start, n};
        const int arm = fz_arm_value(&again);
        const unsigned nulls = fz_nulls(&again);
        ade_real x[4], y[4];
        int i;
        for (i = 0; i < 4; ++i) {
            x[i] = fz_real(&again);
        }
        if (fz_arm_ok(arm) && nulls == 0u && f[which](FZ_ARM(arm), x, y) == ADE_OK) {
            fz_conversion_ref(ref[which], arm, x, y);
        }
    }
#else
    (void)start;
    (void)n;
#endif
}

static void fuzz_sensor_to_q(fz_in *in)
{
    fuzz_sensor_conversion(in, 0);
}

static void fuzz_q_to_sensor(fz_in *in)
{
    fuzz_sensor_conversion(in, 1);
}

static void fuzz_sensor_to_torque(fz_in *in)
{
    fuzz_sensor_conversion(in, 2);
}

static void fuzz_torque_to_sensor(fz_in *in)
{
    fuzz_sensor_conversion(in, 3);
}

/* ---- dynamics ----
 * A finite input can overflow only when |qd| exceeds sqrt(FZ_MAX) / 1e4 or |qdd| or |tau| exceeds
 * FZ_MAX / 1e8 (M is at most about 440 kg m^2 and M^-1 at most 180 / (kg m^2) up to the payload
 * bound, docs/dynamics.md): below, ADE_E_NONFINITE would be a wrong status. */
static int fz_dyn_may_overflow(const ade_real *qd, const ade_real *acc)
{
    return fz_absmax(qd, 4) > sqrt((double)FZ_MAX) / 1e4 || (acc != NULL && fz_absmax(acc, 4) > (double)FZ_MAX / 1e8);
}

/* N*m: the size of the torques at (qd, qdd) with payload m: mass times (g + |qdd| + |qd|^2) times the
 * reach (lever arm and radius of gyration); the Newton-Euler rounding is eps times this */
static double fz_dyn_scale(int arm, ade_real m, const ade_real *qd, const ade_real *qdd)
{
    const double v = fz_absmax(qd, 4), a = qdd != NULL ? fz_absmax(qdd, 4) : 0.0;
    return (fz_mass[arm][0] + (double)m) * (9.81 + a + v * v) * fz_reach[arm][0] * (1 + fz_reach[arm][0]);
}

/* Inverse dynamics: status; on ADE_OK with payload 0, tau = bias + M qdd (three functions, two
 * bodies: the recursion and the composed mass matrix) within 256 eps of the torque scale. */
static void fuzz_inverse_dynamics(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_real *q = fz_reals(in, 4, "q"), *qd = fz_reals(in, 4, "qd"), *qdd = fz_reals(in, 4, "qdd");
    ade_real *m = fz_reals(in, 1, "payload_kg");
    ade_real *tau = fz_alloc(4);
    ade_real *c0 = fz_copy(q, 4), *c1 = fz_copy(qd, 4), *c2 = fz_copy(qdd, 4);
    const int finite = fz_finite(q, 4) && fz_finite(qd, 4) && fz_finite(qdd, 4) && isfinite(*m);
    const ade_status pre = fz_expected(arm, nulls, 4, finite);
    const ade_status st = ade_inverse_dynamics(FZ_ARM(arm), FZ_NULL(nulls, 0, q), FZ_NULL(nulls, 1, qd),
                                               FZ_NULL(nulls, 2, qdd), *m, FZ_NULL(nulls, 3, tau));
    FZ_CHECK(fz_status_ok_with_option(st, pre, fz_payload_bad(*m)));
    FZ_CHECK(pre != ADE_OK || fz_payload_bad(*m) || st == ADE_OK || (st == ADE_E_NONFINITE && fz_dyn_may_overflow(qd, qdd)));
    FZ_CHECK(fz_same(q, c0, 4) && fz_same(qd, c1, 4) && fz_same(qdd, c2, 4));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(tau, 4));
        return;
    }
    FZ_CHECK(fz_finite(tau, 4));
    if (*m == 0 && !fz_dyn_may_overflow(qd, qdd)) {
        ade_real *h = fz_alloc(4), *M = fz_alloc(16);
        const double tol = 256 * FZ_EPS * fz_dyn_scale(arm, *m, qd, qdd);
        int i, j;
        FZ_CHECK(ade_bias(FZ_ARM(arm), q, qd, *m, h) == ADE_OK && ade_mass_matrix(FZ_ARM(arm), q, M) == ADE_OK);
        for (i = 0; i < 4; ++i) {
            double s = (double)h[i];
            for (j = 0; j < 4; ++j) {
                s += (double)M[4 * i + j] * (double)qdd[j];
            }
            FZ_CHECK(fabs(s - (double)tau[i]) <= tol);
        }
    }
#ifdef FUZZ_REFERENCE
    {
        const double tol = fz_trig_tol(fz_angle_scale(q));
        double qq[4], v[4], a[4], ref[4];
        fz_widen(q, qq, 4);
        fz_widen(qd, v, 4);
        fz_widen(qdd, a, 4);
        if (tol > 0 && fuzzref_inverse_dynamics(FZ_ARM(arm), qq, v, a, (double)*m, ref) == ADE_OK) {
            fz_check_near_ref(tau, ref, 4, 64 * tol, fz_dyn_scale(arm, *m, qd, qdd));
        }
    }
#endif
}

/* Mass matrix: ADE_OK for any finite q; exactly symmetric; positive definite (a Cholesky factorisation
 * in double, every pivot above 1e-3 kg m^2: the least eigenvalue is about 5e-3); its columns equal
 * ID(q, 0, 100 e_j) - ID(q, 0, 0) / 100 (the recursion's), within 64 eps of the gravity scale / 100. */
static void fuzz_mass_matrix(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_real *q = fz_reals(in, 4, "q");
    ade_real *q0 = fz_copy(q, 4);
    ade_real *M = fz_alloc(16);
    const ade_status want = fz_expected(arm, nulls, 2, fz_finite(q, 4));
    const ade_status st = ade_mass_matrix(FZ_ARM(arm), FZ_NULL(nulls, 0, q), FZ_NULL(nulls, 1, M));
    double L[16];
    int i, j, k;
    FZ_CHECK(st == want);
    FZ_CHECK(fz_same(q, q0, 4));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(M, 16));
        return;
    }
    FZ_CHECK(fz_finite(M, 16));
    for (i = 0; i < 4; ++i) {
        for (j = 0; j < 4; ++j) {
            FZ_CHECK(M[4 * i + j] == M[4 * j + i]);
        }
    }
    fz_widen(M, L, 16);
    for (j = 0; j < 4; ++j) {
        double d = L[4 * j + j];
        for (k = 0; k < j; ++k) {
            d -= L[4 * j + k] * L[4 * j + k];
        }
        FZ_CHECK(d > 1e-3 && isfinite(d)); /* the pivots are at least the least eigenvalue */
        L[4 * j + j] = sqrt(d);
        for (i = j + 1; i < 4; ++i) {
            double s = L[4 * i + j];
            for (k = 0; k < j; ++k) {
                s -= L[4 * i + k] * L[4 * j + k];
            }
            L[4 * i + j] = s / L[4 * j + j];
        }
    }
    {
        ade_real *zero = fz_alloc(4), *acc = fz_alloc(4), *g = fz_alloc(4), *col = fz_alloc(4);
        const double tol = 64 * FZ_EPS * (fz_gravity_scale(arm, 0) / 100.0 + 1.0);
        memset(zero, 0, 4 * sizeof *zero);
        FZ_CHECK(ade_inverse_dynamics(FZ_ARM(arm), q, zero, zero, 0, g) == ADE_OK);
        for (j = 0; j < 4; ++j) {
            memset(acc, 0, 4 * sizeof *acc);
            acc[j] = FZ_R(100.0);
            FZ_CHECK(ade_inverse_dynamics(FZ_ARM(arm), q, zero, acc, 0, col) == ADE_OK);
            for (i = 0; i < 4; ++i) {
                FZ_CHECK(fabs(((double)col[i] - (double)g[i]) / 100.0 - (double)M[4 * i + j]) <= tol);
            }
        }
    }
#ifdef FUZZ_REFERENCE
    {
        const double tol = fz_trig_tol(fz_angle_scale(q));
        double qq[4], ref[16];
        fz_widen(q, qq, 4);
        if (tol > 0) {
            FZ_CHECK(fuzzref_mass_matrix(FZ_ARM(arm), qq, ref) == ADE_OK);
            fz_check_near_ref(M, ref, 16, 4 * tol, 1.0);
        }
    }
#endif
}

/* Bias: status; the inverse dynamics at qdd = 0 exactly (one body serves both); at qd = 0,
 * ade_gravity's torque within 64 eps of the torque scale. */
static void fuzz_bias(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_real *q = fz_reals(in, 4, "q"), *qd = fz_reals(in, 4, "qd");
    ade_real *m = fz_reals(in, 1, "payload_kg");
    ade_real *h = fz_alloc(4);
    ade_real *c0 = fz_copy(q, 4), *c1 = fz_copy(qd, 4);
    const int finite = fz_finite(q, 4) && fz_finite(qd, 4) && isfinite(*m);
    const ade_status pre = fz_expected(arm, nulls, 3, finite);
    const ade_status st = ade_bias(FZ_ARM(arm), FZ_NULL(nulls, 0, q), FZ_NULL(nulls, 1, qd), *m, FZ_NULL(nulls, 2, h));
    FZ_CHECK(fz_status_ok_with_option(st, pre, fz_payload_bad(*m)));
    FZ_CHECK(pre != ADE_OK || fz_payload_bad(*m) || st == ADE_OK || (st == ADE_E_NONFINITE && fz_dyn_may_overflow(qd, NULL)));
    FZ_CHECK(fz_same(q, c0, 4) && fz_same(qd, c1, 4));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(h, 4));
        return;
    }
    FZ_CHECK(fz_finite(h, 4));
    {
        ade_real *zero = fz_alloc(4), *id = fz_alloc(4);
        memset(zero, 0, 4 * sizeof *zero);
        FZ_CHECK(ade_inverse_dynamics(FZ_ARM(arm), q, qd, zero, *m, id) == ADE_OK);
        int i;
        for (i = 0; i < 4; ++i) { /* equal values (a zero's sign may differ) */
            FZ_CHECK(h[i] == id[i]);
        }
        if (fz_absmax(qd, 4) == 0) {
            ade_real *g = fz_alloc(4);
            FZ_CHECK(ade_gravity(FZ_ARM(arm), q, *m, g) == ADE_OK);
            for (i = 0; i < 4; ++i) {
                FZ_CHECK(fabs((double)g[i] - (double)h[i]) <= 64 * FZ_EPS * fz_gravity_scale(arm, *m));
            }
        }
    }
}

/* Forward dynamics: status (ADE_OK up to the payload bound unless the input can overflow); the
 * inverse dynamics of the answer gives tau back: |ID(q, qd, FD(tau)) - tau| within 512 eps (the
 * Cholesky factorisation's backward error, a small multiple of eps |M| |qdd|, plus the Newton-Euler
 * rounding) of |tau| + |h| + |M| |qdd|. */
static void fuzz_forward_dynamics(fz_in *in)
{
    const int arm = fz_arm_value(in);
    const unsigned nulls = fz_nulls(in);
    ade_real *q = fz_reals(in, 4, "q"), *qd = fz_reals(in, 4, "qd"), *tau = fz_reals(in, 4, "tau");
    ade_real *m = fz_reals(in, 1, "payload_kg");
    ade_real *qdd = fz_alloc(4);
    ade_real *c0 = fz_copy(q, 4), *c1 = fz_copy(qd, 4), *c2 = fz_copy(tau, 4);
    const int finite = fz_finite(q, 4) && fz_finite(qd, 4) && fz_finite(tau, 4) && isfinite(*m);
    const ade_status pre = fz_expected(arm, nulls, 4, finite);
    const ade_status st = ade_forward_dynamics(FZ_ARM(arm), FZ_NULL(nulls, 0, q), FZ_NULL(nulls, 1, qd),
                                               FZ_NULL(nulls, 2, tau), *m, FZ_NULL(nulls, 3, qdd));
    FZ_CHECK(fz_status_ok_with_option(st, pre, fz_payload_bad(*m)));
    FZ_CHECK(pre != ADE_OK || fz_payload_bad(*m) || st == ADE_OK || (st == ADE_E_NONFINITE && fz_dyn_may_overflow(qd, tau)));
    FZ_CHECK(fz_same(q, c0, 4) && fz_same(qd, c1, 4) && fz_same(tau, c2, 4));
    if (st != ADE_OK) {
        FZ_CHECK(fz_poisoned(qdd, 4));
        return;
    }
    FZ_CHECK(fz_finite(qdd, 4));
    {
        ade_real *back = fz_alloc(4), *h = fz_alloc(4);
        const ade_status sb = ade_inverse_dynamics(FZ_ARM(arm), q, qd, qdd, *m, back);
        /* |M| |qdd| <= (0.72 + m |J|^2) |qdd|: the mass matrix's largest eigenvalue with the payload */
        const double mq = (0.72 + (double)*m * fz_reach[arm][0] * fz_reach[arm][0]) * fz_absmax(qdd, 4);
        int i;
        FZ_CHECK(ade_bias(FZ_ARM(arm), q, qd, *m, h) == ADE_OK);
        FZ_CHECK(sb == ADE_OK || (sb == ADE_E_NONFINITE && fz_dyn_may_overflow(qd, qdd)));
        for (i = 0; i < 4 && sb == ADE_OK; ++i) {
            const double scale = fz_absmax(tau, 4) + fz_absmax(h, 4) + mq + fz_dyn_scale(arm, *m, qd, NULL);
            FZ_CHECK(fabs((double)back[i] - (double)tau[i]) <= 512 * FZ_EPS * scale);
        }
    }
}

/* the trajectory and controller harnesses: their own files, sharing the helpers above */
#include "fuzz_traj.inc"
#include "fuzz_ctrl.inc"

/* ==== libFuzzer entry ==== */

typedef struct {
    const char *name;
    void (*run)(fz_in *in);
} fz_harness;

static const fz_harness fz_harnesses[] = {
    {"fk", fuzz_fk},
    {"where", fuzz_where},
    {"jacobian", fuzz_jacobian},
    {"jacobian_tool", fuzz_jacobian_tool},
    {"gravity", fuzz_gravity},
    {"point", fuzz_point},
    {"ik", fuzz_ik},
    {"check_limits", fuzz_check_limits},
    {"sensor_to_q", fuzz_sensor_to_q},
    {"q_to_sensor", fuzz_q_to_sensor},
    {"sensor_to_torque", fuzz_sensor_to_torque},
    {"torque_to_sensor", fuzz_torque_to_sensor},
    {"inverse_dynamics", fuzz_inverse_dynamics},
    {"mass_matrix", fuzz_mass_matrix},
    {"bias", fuzz_bias},
    {"forward_dynamics", fuzz_forward_dynamics},
    {"traj_limits_of", fuzz_traj_limits_of},
    {"traj_plan", fuzz_traj_plan},
    {"traj_sample", fuzz_traj_sample},
    {"ctrl_default_config", fuzz_ctrl_default_config},
    {"ctrl_check_config", fuzz_ctrl_check_config},
    {"ctrl_init", fuzz_ctrl_init},
    {"ctrl_step", fuzz_ctrl_step},
};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static void (*run)(fz_in *) = NULL; /* looked up on the first input */
    fz_in in;
    if (run == NULL) {
        size_t i;
        for (i = 0; i < sizeof fz_harnesses / sizeof fz_harnesses[0]; ++i) {
            run = strcmp(fz_harnesses[i].name, fuzz_function) == 0 ? fz_harnesses[i].run : run;
        }
        if (run == NULL) {
            fprintf(stderr, "fuzz_ade.c: no harness named %s\n", fuzz_function);
            abort();
        }
    }
    in.p = data;
    in.n = size;
    fz_log_len = 0;
    fz_log[0] = '\0';
    run(&in);
    fz_free_all();
    return 0;
}
