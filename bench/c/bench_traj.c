/* Harness of bench/bench_traj.py (not a test): the generated trajectory unit ade_traj.c in double.
 *   bench_traj_plan / bench_traj_sample: n calls over the given inputs, ns per call (CLOCK_MONOTONIC);
 *   main(argv): for callgrind, reads n cases (limits, q0, qd0, qdd0, q_goal: 36 doubles each) from
 *   argv[1] and runs argv[2] = "plan" or "sample" k = argv[3] times (k = 0: the baseline run). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ade_arm.h"

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

double bench_traj_plan(long n, const ade_traj_limits *lim, const double *q0, const double *qd0, const double *qdd0,
                       const double *goal, ade_traj *out, int *fails);
double bench_traj_plan(long n, const ade_traj_limits *lim, const double *q0, const double *qd0, const double *qdd0,
                       const double *goal, ade_traj *out, int *fails)
{
    long i;
    const double t0 = now_ns();
    for (i = 0; i < n; ++i) {
        *fails += ade_traj_plan(lim + i, q0 + 4 * i, qd0 + 4 * i, qdd0 + 4 * i, goal + 4 * i, out + i) != ADE_OK;
    }
    return (now_ns() - t0) / (double)n;
}

double bench_traj_sample(long n, const ade_traj *traj, const double *t, double *q, int *fails);
double bench_traj_sample(long n, const ade_traj *traj, const double *t, double *q, int *fails)
{
    long i;
    double qd[4], qdd[4];
    const double t0 = now_ns();
    for (i = 0; i < n; ++i) {
        *fails += ade_traj_sample(traj + i, t[i], q + 4 * (i & 1023), qd, qdd) != ADE_OK;
    }
    return (now_ns() - t0) / (double)n;
}

int main(int argc, char **argv)
{
    FILE *f;
    long n, k, i;
    double *buf;
    ade_traj *traj;
    ade_traj_limits *lim;
    double q[4], qd[4], qdd[4];
    int fails = 0;
    if (argc != 4 || (f = fopen(argv[1], "rb")) == NULL) {
        return 2;
    }
    k = atol(argv[3]);
    fseek(f, 0, SEEK_END);
    n = ftell(f) / (long)(36 * sizeof(double));
    fseek(f, 0, SEEK_SET);
    buf = malloc((size_t)n * 36 * sizeof(double));
    traj = malloc((size_t)n * sizeof(ade_traj));
    lim = malloc((size_t)n * sizeof(ade_traj_limits));
    if (buf == NULL || traj == NULL || lim == NULL || fread(buf, sizeof(double), (size_t)n * 36, f) != (size_t)n * 36) {
        return 2;
    }
    fclose(f);
    for (i = 0; i < n; ++i) {
        memcpy(&lim[i], buf + 36 * i, sizeof(ade_traj_limits));
    }
    if (strcmp(argv[2], "sample") == 0) { /* plans first (counted in the baseline too), then k samples */
        for (i = 0; i < n; ++i) {
            const double *c = buf + 36 * i;
            fails += ade_traj_plan(&lim[i], c + 20, c + 24, c + 28, c + 32, &traj[i]) != ADE_OK;
        }
        for (i = 0; i < k; ++i) {
            const ade_traj *tr = &traj[i % n];
            fails += ade_traj_sample(tr, tr->duration * (double)(i % 97) / 96.0, q, qd, qdd) != ADE_OK;
        }
    } else {
        for (i = 0; i < k; ++i) {
            const double *c = buf + 36 * (i % n);
            fails += ade_traj_plan(&lim[i % n], c + 20, c + 24, c + 28, c + 32, &traj[i % n]) != ADE_OK;
        }
    }
    printf("%d\n", fails);
    free(buf);
    free(traj);
    free(lim);
    return fails != 0;
}
