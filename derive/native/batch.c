/* Batch shim over the generated C library (generated/c): one call runs an ade_* function over the
 * N rows of C-contiguous arrays, so that one ctypes call from Python covers a whole NumPy batch.
 * Row i of each input/output starts at (row length) * i; st[i] receives the ade_status of row i.
 * Compiled with the library's units both by the run-time bridge (derive/native/cbridge.py) and by
 * the package build into the compiled-in modules (setup.py). */
#include "ade_arm.h"

#include <stddef.h>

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

/* The layout of the controller's structs (ade_arm.h, "Joint controller"): sizeof each, then the offset
 * of every field derive/native/ctrl.py mirrors with ctypes, in the order it lists them; returns the count. */
long ade_batch_ctrl_layout(long *out, long n);
long ade_batch_ctrl_layout(long *out, long n) {
    const long v[] = {
        (long)sizeof(ade_ctrl_sensors), (long)sizeof(ade_ctrl_ref), (long)sizeof(ade_ctrl_config),
        (long)sizeof(ade_ctrl_state), (long)sizeof(ade_ctrl_output),
        (long)offsetof(ade_ctrl_sensors, torque_raw),
        (long)offsetof(ade_ctrl_ref, q), (long)offsetof(ade_ctrl_ref, qd), (long)offsetof(ade_ctrl_ref, qdd),
        (long)offsetof(ade_ctrl_ref, p), (long)offsetof(ade_ctrl_ref, pd),
        (long)offsetof(ade_ctrl_config, kp), (long)offsetof(ade_ctrl_config, ki), (long)offsetof(ade_ctrl_config, tau_max),
        (long)offsetof(ade_ctrl_config, payload_kg), (long)offsetof(ade_ctrl_config, sensor_margin_rad),
        (long)offsetof(ade_ctrl_state, cycles), (long)offsetof(ade_ctrl_state, q), (long)offsetof(ade_ctrl_state, integ),
        (long)offsetof(ade_ctrl_output, tau_sensor), (long)offsetof(ade_ctrl_output, ik_err_m),
        (long)offsetof(ade_ctrl_output, flags)};
    long i, count = (long)(sizeof v / sizeof v[0]);
    for (i = 0; i < count && i < n; ++i) { out[i] = v[i]; }
    return count;
}

/* ---- The closed loop of derive.sim in C: ade_sim_control is installed as MuJoCo's mjcb_control ----
 * MuJoCo calls it once per mj_step (Euler and implicit integrators), after the position and velocity
 * stages and before the actuation, so that each step is one control cycle without Python in it. It does
 * what derive/sim/loop.py's Python loop does, in the same order and arithmetic: each arm's raw sensor
 * frame from MuJoCo's qpos and actuator_force (the plant's sensor model: gains and offsets from the model
 * data, given by derive.sim), one ade_ctrl_step, the torques into ctrl, the cycle recorded. The context
 * is bound by ade_sim_bind (one loop at a time per process: mjcb_control itself is global). MuJoCo's
 * arrays are double (mjtNum). The callback ignores its arguments. */
typedef struct {
    double *qpos, *force, *ctrl;  /* 4 entries each, in MuJoCo's arrays */
    double pos_gain[4], pos_bias[4], tor_gain[4], tor_bias[4];
    int offsets;                  /* add the biases (as the Python loop does only when one is non-zero) */
    ade_ctrl_state *st;
    const ade_ctrl_config *cfg;
    const ade_ctrl_ref *refs;
    long nrefs;
    ade_ctrl_sensors in;
    ade_ctrl_output out;
    ade_ctrl_output *out_rec;     /* n rows, or NULL */
    double *tau_rec;              /* n x 4 */
    int *status_rec;              /* n */
} ade_sim_arm;

typedef struct {
    long n, k;                    /* rows of the records; the next cycle's index */
    long stop;                    /* run cycles while k < stop */
    int narms;
    ade_sim_arm arm[2];
    const double *sensordata;
    long nsensor;
    double *sens_rec;             /* n x nsensor */
} ade_sim_ctx;

static ade_sim_ctx *sim_ctx;

void ade_sim_bind(ade_sim_ctx *ctx);
void ade_sim_bind(ade_sim_ctx *ctx) { sim_ctx = ctx; }
long ade_sim_sizes(long *out, long n);
long ade_sim_sizes(long *out, long n) {
    const long v[] = {(long)sizeof(ade_sim_arm), (long)sizeof(ade_sim_ctx), (long)offsetof(ade_sim_arm, st),
                      (long)offsetof(ade_sim_arm, in), (long)offsetof(ade_sim_arm, out_rec), (long)offsetof(ade_sim_ctx, arm),
                      (long)offsetof(ade_sim_ctx, sensordata)};
    long i, count = (long)(sizeof v / sizeof v[0]);
    for (i = 0; i < count && i < n; ++i) { out[i] = v[i]; }
    return count;
}

void ade_sim_control(const void *m, void *d);
void ade_sim_control(const void *m, void *d) {
    ade_sim_ctx *c = sim_ctx;
    long k, r, i;
    int a;
    (void)m; (void)d;
    if (c == NULL || c->k >= c->stop || c->k >= c->n) {
        return;
    }
    k = c->k;
    for (a = 0; a < c->narms; ++a) {
        ade_sim_arm *s = &c->arm[a];
        int status;
        for (i = 0; i < 4; ++i) {
            double p = s->qpos[i] * s->pos_gain[i], t = s->force[i] * s->tor_gain[i];
            if (s->offsets) { p += s->pos_bias[i]; t += s->tor_bias[i]; }
            s->in.position_rad[i] = (ade_real)p;
            s->in.torque_raw[i] = (ade_real)t;
        }
        r = k < s->nrefs ? k : s->nrefs - 1;
        status = (int)ade_ctrl_step(s->st, s->cfg, &s->in, s->refs + r, &s->out);
        for (i = 0; i < 4; ++i) {
            s->ctrl[i] = (double)s->out.tau[i];
            s->tau_rec[4 * k + i] = (double)s->out.tau[i];
        }
        s->status_rec[k] = status;
        if (s->out_rec != NULL) { s->out_rec[k] = s->out; }
    }
    for (i = 0; i < c->nsensor; ++i) { c->sens_rec[c->nsensor * k + i] = c->sensordata[i]; }
    c->k = k + 1;
}
