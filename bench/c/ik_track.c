/* ade_ik driver for bench/bench_ik_boundary.py: random in-limit seeds (mode 0) or tracking seeds
 * (mode 1: q_true + uniform noise of standard deviation 0.01 rad), on the left arm.
 *   ik_track MODE N          -> "ok <n_ok> <n>" (for callgrind: instructions per call = Ir / N)
 *   ik_track MODE N ROUNDS   -> per round "round <ns per call>" (times whole rounds, same inputs) */
#define _POSIX_C_SOURCE 199309L /* clock_gettime */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "ade_arm.h"

#define MAXN 4096

static double urand(unsigned *s)
{
    *s = *s * 1103515245u + 12345u;
    return (double)((*s >> 8) & 0xFFFFFFu) / 16777216.0;
}

static ade_real targets[MAXN][3], seeds[MAXN][4];

int main(int argc, char **argv)
{
    static const double lo[4] = {-1.5707963267948966, -1.5707963267948966, -1.5707963267948966, -0.7504915783575616};
    static const double hi[4] = {1.5707963267948966, 3.141592653589793, 1.5707963267948966, 1.3962634015954636};
    const int mode = argc > 1 ? atoi(argv[1]) : 0;
    int n = argc > 2 ? atoi(argv[2]) : 1000, rounds = argc > 3 ? atoi(argv[3]) : 0, i, j, r, ok = 0;
    unsigned s = 7;
    volatile double sink = 0.0;
    n = n > MAXN ? MAXN : n;
    for (i = 0; i < n; ++i) {
        ade_real q[4], T[16];
        for (j = 0; j < 4; ++j) {
            q[j] = (ade_real)(lo[j] + (hi[j] - lo[j]) * urand(&s));
        }
        for (j = 0; j < 4; ++j) {
            double x = mode ? (double)q[j] + 0.01 * 3.4641016151377544 * (urand(&s) - 0.5) : lo[j] + (hi[j] - lo[j]) * urand(&s);
            seeds[i][j] = (ade_real)(x < lo[j] ? lo[j] : (x > hi[j] ? hi[j] : x));
        }
        (void)ade_where(ADE_LEFT, q, T);
        targets[i][0] = T[3];
        targets[i][1] = T[7];
        targets[i][2] = T[11];
    }
    for (r = 0; r < (rounds ? rounds : 1); ++r) {
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        for (i = 0; i < n; ++i) {
            ade_real out[4], e;
            ok += ade_ik(ADE_LEFT, targets[i], seeds[i], out, &e) == ADE_OK;
            sink += (double)out[0];
        }
        clock_gettime(CLOCK_MONOTONIC, &t1);
        if (rounds) {
            printf("round %.1f\n", ((double)(t1.tv_sec - t0.tv_sec) * 1e9 + (double)(t1.tv_nsec - t0.tv_nsec)) / n);
        }
    }
    if (!rounds) {
        printf("ok %d %d\n", ok, n);
    }
    return 0;
}
