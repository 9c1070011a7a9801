/* Timing driver for bench/bench_c.py (not a test). bench_data.h is written by bench_c.py from the
 * NumPy model: N in-limit joint vectors Q, the tool-origin targets TGT = WHERE(Q), seeds SEED, and the
 * arm's DH rows for the hand-written baseline.
 *   ./bench time            -> one line per function: name median_ns_per_call
 *   ./bench count NAME n    -> calls NAME n times (for callgrind instruction counts)
 *   ./bench ik_stats        -> IK success / iteration statistics */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ade_arm.h"
#ifndef ADE_SINGLE_PRECISION
#include "dh_chain.h"
#include "ik_dls.h"
#endif
#include "bench_data.h"

static volatile double sink;
static ade_real q_[BENCH_N][4], tgt_[BENCH_N][3], seed_[BENCH_N][4];

enum { F_FK, F_WHERE, F_JAC, F_JACT, F_GRAV, F_POINT, F_LIMITS, F_IK, F_DH, F_DLS1, F_DLS20, F_COUNT };
static const char *names[F_COUNT] = {"fk", "where", "jacobian", "jacobian_tool", "gravity", "point", "check_limits", "ik",
                                     "dh_chain_fk", "ik_dls_1start", "ik_dls_20restarts"};

static int fn_id(const char *name)
{
    int f;
    for (f = 0; f < F_COUNT; ++f) if (!strcmp(name, names[f])) return f;
    fprintf(stderr, "unknown function %s\n", name);
    exit(2);
}

static void call(int f, int i)
{
    ade_real out[24], e;
    int k = i % BENCH_N;
    switch (f) {
    case F_FK: ade_fk(BENCH_ARM, q_[k], out); break;
    case F_WHERE: ade_where(BENCH_ARM, q_[k], out); break;
    case F_JAC: ade_jacobian(BENCH_ARM, q_[k], out); break;
    case F_JACT: ade_jacobian_tool(BENCH_ARM, q_[k], out); break;
    case F_GRAV: ade_gravity(BENCH_ARM, q_[k], (ade_real)0.2, out); break;
    case F_POINT: ade_point(BENCH_ARM, tgt_[k], 1, out); break;
    case F_LIMITS: out[0] = (ade_real)ade_check_limits(BENCH_ARM, q_[k]); break;
    case F_IK: ade_ik(BENCH_ARM, tgt_[k], seed_[k], out, &e); break;
#ifndef ADE_SINGLE_PRECISION
    case F_DH: dh_chain_fk(BENCH_DH, q_[k], out); break;
    case F_DLS1:
    case F_DLS20: {
        unsigned rng = (unsigned)k * 2654435761u + 1u;
        int it;
        ik_dls(BENCH_ARM, tgt_[k], seed_[k], BENCH_LO, BENCH_HI, f == F_DLS1 ? 0 : 20, &rng, out, &e, &it);
        break;
    }
#endif
    default: out[0] = 0; break;
    }
    sink += (double)out[0];
}

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* median over 7 trials of the mean ns per call, calls per trial chosen to last ~20 ms */
static double time_fn(int f)
{
    double trials[7], t0;
    long n = 64, i;
    int t;
    for (;;) {
        t0 = now_ns();
        for (i = 0; i < n; ++i) call(f, (int)i);
        if (now_ns() - t0 > 2e7 || n > 100000000L) break;
        n *= 2;
    }
    for (t = 0; t < 7; ++t) {
        t0 = now_ns();
        for (i = 0; i < n; ++i) call(f, (int)i);
        trials[t] = (now_ns() - t0) / (double)n;
    }
    qsort(trials, 7, sizeof trials[0], cmp);
    return trials[3];
}

int main(int argc, char **argv)
{
#ifdef ADE_SINGLE_PRECISION
    const int n_fn = F_IK + 1;
#else
    const int n_fn = F_COUNT;
#endif
    int i, j;
    for (i = 0; i < BENCH_N; ++i) {
        for (j = 0; j < 4; ++j) { q_[i][j] = (ade_real)BENCH_Q[i][j]; seed_[i][j] = (ade_real)BENCH_SEED[i][j]; }
        for (j = 0; j < 3; ++j) tgt_[i][j] = (ade_real)BENCH_TGT[i][j];
    }
    if (argc >= 2 && !strcmp(argv[1], "time")) {
        for (i = 0; i < n_fn; ++i) printf("%s %.2f\n", names[i], time_fn(i));
        return 0;
    }
    if (argc >= 4 && !strcmp(argv[1], "count")) {
        long n = atol(argv[3]), k;
        int f = fn_id(argv[2]);
        for (k = 0; k < n; ++k) call(f, (int)k);
        return 0;
    }
    if (argc >= 2 && !strcmp(argv[1], "ik_stats")) {
        int ok = 0, ok_dls1 = 0, ok_dls20 = 0, it, it_sum1 = 0, it_sum20 = 0, worse = 0;
        for (i = 0; i < BENCH_N; ++i) {
            ade_real out[4], e;
            double c_ik = 0.0, c_true = 0.0;
            ok += ade_ik(BENCH_ARM, tgt_[i], seed_[i], out, &e) == ADE_OK;
            for (j = 0; j < 4; ++j) {
                c_ik += (double)((out[j] - seed_[i][j]) * (out[j] - seed_[i][j]));
                c_true += (double)((q_[i][j] - seed_[i][j]) * (q_[i][j] - seed_[i][j]));
            }
            worse += c_ik > c_true + 1e-6; /* farther from the seed than the generating configuration */
#ifndef ADE_SINGLE_PRECISION
            {
                unsigned rng = (unsigned)i * 2654435761u + 1u;
                ok_dls1 += ik_dls(BENCH_ARM, tgt_[i], seed_[i], BENCH_LO, BENCH_HI, 0, &rng, out, &e, &it);
                it_sum1 += it;
                rng = (unsigned)i * 2654435761u + 1u;
                ok_dls20 += ik_dls(BENCH_ARM, tgt_[i], seed_[i], BENCH_LO, BENCH_HI, 20, &rng, out, &e, &it);
                it_sum20 += it;
            }
#endif
        }
        printf("ik_worse %d\n", worse);
        printf("ik_ok %d\nik_dls_1start_ok %d\nik_dls_20restarts_ok %d\nik_dls_1start_iters %d\nik_dls_20restarts_iters %d\nn %d\n",
               ok, ok_dls1, ok_dls20, it_sum1, it_sum20, BENCH_N);
        return 0;
    }
    fprintf(stderr, "usage: bench time | count NAME n | ik_stats\n");
    return 2;
}
