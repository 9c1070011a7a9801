/* ade_ik driver for bench/bench_ik_cost.py: reads n, then n records of (target x, y, z, seed q1..q4) as
 * little-endian doubles from FILE, and calls ade_ik on the left arm for the first K of them.
 *   ik_drive FILE K   -> "ok <n_ok>" (for callgrind: the difference of K and 0 calls is K calls) */
#include <stdio.h>
#include <stdlib.h>

#include "ade_arm.h"

int main(int argc, char **argv)
{
    FILE *f = argc > 2 ? fopen(argv[1], "rb") : NULL;
    int n = 0, k = argc > 2 ? atoi(argv[2]) : 0, i, j, ok = 0;
    double *d;
    if (f == NULL || fread(&n, sizeof n, 1, f) != 1 || n <= 0) {
        fprintf(stderr, "usage: ik_drive FILE K\n");
        return 2;
    }
    d = malloc(sizeof(double) * 7u * (size_t)n);
    if (d == NULL || fread(d, sizeof(double), 7u * (size_t)n, f) != 7u * (size_t)n) {
        fprintf(stderr, "ik_drive: short file\n");
        return 2;
    }
    fclose(f);
    for (i = 0; i < k && i < n; ++i) {
        ade_real t[3], s[4], q[4], e;
        for (j = 0; j < 3; ++j) {
            t[j] = (ade_real)d[7 * i + j];
        }
        for (j = 0; j < 4; ++j) {
            s[j] = (ade_real)d[7 * i + 3 + j];
        }
        ok += ade_ik(ADE_LEFT, t, s, q, &e) == ADE_OK;
    }
    printf("ok %d\n", ok);
    free(d);
    return 0;
}
