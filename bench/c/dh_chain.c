/* Baseline for bench/bench_c.py: a straightforward hand-written forward kinematics, four 4x4
 * modified-DH link matrices multiplied in a loop (no CSE, no specialisation), double precision.
 * Row-major, T(i-1 -> i) = RotX(alpha) TransX(a) RotZ(theta) TransZ(d). */
#include "dh_chain.h"

#include <math.h>

static void link_matrix(const dh_row *r, double q, double M[16])
{
    const double ca = cos(r->alpha), sa = sin(r->alpha);
    const double ct = cos(r->theta_offset + q), st = sin(r->theta_offset + q);
    M[0] = ct;      M[1] = -st;     M[2] = 0.0;  M[3] = r->a;
    M[4] = st * ca; M[5] = ct * ca; M[6] = -sa;  M[7] = -sa * r->d;
    M[8] = st * sa; M[9] = ct * sa; M[10] = ca;  M[11] = ca * r->d;
    M[12] = 0.0;    M[13] = 0.0;    M[14] = 0.0; M[15] = 1.0;
}

static void matmul4(const double A[16], const double B[16], double C[16])
{
    int i, j, k;
    for (i = 0; i < 4; ++i) {
        for (j = 0; j < 4; ++j) {
            double s = 0.0;
            for (k = 0; k < 4; ++k) {
                s += A[4 * i + k] * B[4 * k + j];
            }
            C[4 * i + j] = s;
        }
    }
}

void dh_chain_fk(const dh_row rows[4], const double q[4], double T[16])
{
    double acc[16], M[16], tmp[16];
    int i, j;
    link_matrix(&rows[0], q[0], acc);
    for (i = 1; i < 4; ++i) {
        link_matrix(&rows[i], q[i], M);
        matmul4(acc, M, tmp);
        for (j = 0; j < 16; ++j) {
            acc[j] = tmp[j];
        }
    }
    for (j = 0; j < 16; ++j) {
        T[j] = acc[j];
    }
}
