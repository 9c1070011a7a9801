/* IK alternative for bench/bench_c.py: a general-purpose damped-least-squares (LM) position IK with
 * joint clamping and random restarts, built only on the public ade_where/ade_jacobian API. This is
 * what a generic solver does on this arm; the generated ade_ik exploits the arm's structure instead. */
#include "ik_dls.h"

#include <math.h>

static ade_real err3(ade_arm arm, const ade_real target[3], const ade_real q[4], ade_real e[3])
{
    ade_real T[16];
    (void)ade_where(arm, q, T);
    e[0] = target[0] - T[3];
    e[1] = target[1] - T[7];
    e[2] = target[2] - T[11];
    return (ade_real)sqrt((double)(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
}

static int lm_from(ade_arm arm, const ade_real target[3], const ade_real lo[4], const ade_real hi[4],
                   ade_real q[4], ade_real *err, int max_iter, int *iters)
{
    ade_real e[3], J[24], A[9], inv[9], y[3], dq[4], trial[4], et[3], lambda = (ade_real)1e-3, det, err_t;
    int it, i, r, j;
    *err = err3(arm, target, q, e);
    for (it = 0; it < max_iter && *err > (ade_real)1e-10; ++it) {
        (void)ade_jacobian(arm, q, J);
        for (i = 0; i < 3; ++i) {
            for (r = 0; r < 3; ++r) {
                ade_real s = (i == r) ? lambda : (ade_real)0;
                for (j = 0; j < 4; ++j) {
                    s += J[4 * i + j] * J[4 * r + j];
                }
                A[3 * i + r] = s;
            }
        }
        inv[0] = A[4] * A[8] - A[5] * A[7]; inv[1] = A[2] * A[7] - A[1] * A[8]; inv[2] = A[1] * A[5] - A[2] * A[4];
        inv[3] = A[5] * A[6] - A[3] * A[8]; inv[4] = A[0] * A[8] - A[2] * A[6]; inv[5] = A[2] * A[3] - A[0] * A[5];
        inv[6] = A[3] * A[7] - A[4] * A[6]; inv[7] = A[1] * A[6] - A[0] * A[7]; inv[8] = A[0] * A[4] - A[1] * A[3];
        det = A[0] * inv[0] + A[1] * inv[3] + A[2] * inv[6];
        for (i = 0; i < 3; ++i) {
            y[i] = (inv[3 * i] * e[0] + inv[3 * i + 1] * e[1] + inv[3 * i + 2] * e[2]) / det;
        }
        for (j = 0; j < 4; ++j) {
            dq[j] = J[j] * y[0] + J[4 + j] * y[1] + J[8 + j] * y[2];
            trial[j] = q[j] + dq[j];
            trial[j] = trial[j] < lo[j] ? lo[j] : (trial[j] > hi[j] ? hi[j] : trial[j]);
        }
        err_t = err3(arm, target, trial, et);
        if (err_t < *err) {
            for (j = 0; j < 4; ++j) q[j] = trial[j];
            for (j = 0; j < 3; ++j) e[j] = et[j];
            *err = err_t;
            lambda *= (ade_real)0.3;
        } else {
            lambda *= (ade_real)10;
            if (lambda > (ade_real)1e6) break;
        }
    }
    *iters += it;
    return *err <= (ade_real)ADE_IK_TOL_M;
}

int ik_dls(ade_arm arm, const ade_real target[3], const ade_real seed[4], const ade_real lo[4], const ade_real hi[4],
           int restarts, unsigned *rng, ade_real q[4], ade_real *err, int *iters)
{
    int k, j;
    *iters = 0;
    for (j = 0; j < 4; ++j) q[j] = seed[j];
    for (k = 0; k <= restarts; ++k) {
        if (k > 0) {
            for (j = 0; j < 4; ++j) {
                *rng = *rng * 1664525u + 1013904223u;
                q[j] = lo[j] + (hi[j] - lo[j]) * (ade_real)((double)(*rng >> 8) / 16777216.0);
            }
        }
        if (lm_from(arm, target, lo, hi, q, err, 100, iters)) return 1;
    }
    return 0;
}
