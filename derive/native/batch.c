/* Batch shim over the generated C library (generated/c): one call runs an ade_* function over the
 * N rows of C-contiguous arrays, so that one ctypes call from Python covers a whole NumPy batch.
 * Row i of each input/output starts at (row length) * i; st[i] receives the ade_status of row i.
 * Compiled with the library's units both by the run-time bridge (derive/native/cbridge.py) and by
 * the package build into the compiled-in modules (setup.py). */
#include "ade_arm.h"

#define ADE_BATCH(name, call) \
    void ade_batch_##name(int arm, long n, const ade_real *in, ade_real *out, int *st); \
    void ade_batch_##name(int arm, long n, const ade_real *in, ade_real *out, int *st) { \
        long i; (void)out; for (i = 0; i < n; ++i) { st[i] = (int)(call); } }
ADE_BATCH(fk, ade_fk((ade_arm)arm, in + 4 * i, out + 16 * i))
ADE_BATCH(where, ade_where((ade_arm)arm, in + 4 * i, out + 16 * i))
ADE_BATCH(jacobian, ade_jacobian((ade_arm)arm, in + 4 * i, out + 24 * i))
ADE_BATCH(jacobian_tool, ade_jacobian_tool((ade_arm)arm, in + 4 * i, out + 24 * i))
ADE_BATCH(check_limits, ade_check_limits((ade_arm)arm, in + 4 * i))

/* sizeof(ade_real): lets the Python side check that a library is of the precision it expects. */
int ade_batch_real_size(void);
int ade_batch_real_size(void) { return (int)sizeof(ade_real); }

void ade_batch_gravity(int arm, long n, const ade_real *q, const ade_real *payload, ade_real *tau, int *st);
void ade_batch_gravity(int arm, long n, const ade_real *q, const ade_real *payload, ade_real *tau, int *st) {
    long i; for (i = 0; i < n; ++i) { st[i] = (int)ade_gravity((ade_arm)arm, q + 4 * i, payload[i], tau + 4 * i); } }

void ade_batch_point(int arm, long n, const ade_real *target, int solution, ade_real *out, int *st);
void ade_batch_point(int arm, long n, const ade_real *target, int solution, ade_real *out, int *st) {
    long i; for (i = 0; i < n; ++i) { st[i] = (int)ade_point((ade_arm)arm, target + 3 * i, solution, out + 2 * i); } }

void ade_batch_ik(int arm, long n, const ade_real *target, const ade_real *seed, ade_real *q, ade_real *err, int *st);
void ade_batch_ik(int arm, long n, const ade_real *target, const ade_real *seed, ade_real *q, ade_real *err, int *st) {
    long i; for (i = 0; i < n; ++i) {
        st[i] = (int)ade_ik((ade_arm)arm, target + 3 * i, seed + 4 * i, q + 4 * i, err + i); } }

/* Trajectories (ade_traj.c): row i plans lim[i] (an ade_traj_limits: 20 reals) from q0/qd0/qdd0[i] to
 * q_goal[i] into traj[i]; sampling evaluates traj[i] at the m times t[i*m .. i*m+m-1], outputs 4 per time. */
void ade_batch_traj_plan(long n, const ade_traj_limits *lim, const ade_real *q0, const ade_real *qd0,
                         const ade_real *qdd0, const ade_real *q_goal, ade_traj *traj, int *st);
void ade_batch_traj_plan(long n, const ade_traj_limits *lim, const ade_real *q0, const ade_real *qd0,
                         const ade_real *qdd0, const ade_real *q_goal, ade_traj *traj, int *st) {
    long i; for (i = 0; i < n; ++i) {
        st[i] = (int)ade_traj_plan(lim + i, q0 + 4 * i, qd0 + 4 * i, qdd0 + 4 * i, q_goal + 4 * i, traj + i); } }

void ade_batch_traj_sample(long n, long m, const ade_traj *traj, const ade_real *t, ade_real *q, ade_real *qd,
                           ade_real *qdd, int *st);
void ade_batch_traj_sample(long n, long m, const ade_traj *traj, const ade_real *t, ade_real *q, ade_real *qd,
                           ade_real *qdd, int *st) {
    long i, k; for (i = 0; i < n; ++i) { for (k = 0; k < m; ++k) { const long r = i * m + k;
        st[r] = (int)ade_traj_sample(traj + i, t[r], q + 4 * r, qd + 4 * r, qdd + 4 * r); } } }

void ade_batch_traj_limits_of(int arm, ade_traj_limits *lim, int *st);
void ade_batch_traj_limits_of(int arm, ade_traj_limits *lim, int *st) { st[0] = (int)ade_traj_limits_of((ade_arm)arm, lim); }

/* sizeof(ade_traj) / sizeof(ade_real): the Python side checks the struct layout it assumes. */
int ade_batch_traj_reals(void);
int ade_batch_traj_reals(void) { return (int)(sizeof(ade_traj) / sizeof(ade_real)); }
