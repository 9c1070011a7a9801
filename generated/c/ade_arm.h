/*
 * ade_arm.h -- kinematics, gravity, pointing and IK of the two 4-DOF ADE arms (IntRoLab Johnny-0).
 *
 * GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/ade_arm.h.j2).
 * Generator: derive 0.1.0 / codegen c-4
 * Model data (derive/model/data/model.toml) sha256: 61b2821a3999e6abcb9506d4d99c3c561fe2b8553d27afa49975aa5cd472b551
 *
 * C99; needs only <math.h> (libm). No heap, no I/O, no global mutable state, re-entrant,
 * bounded loops, no recursion.
 *
 * Conventions (docs/conventions.md):
 *   - SI units: metres, radians, kilograms, newton-metres.
 *   - q = (theta1 pan, theta2 tilt, theta3 roll, theta4 elbow) in the document's modified (Craig) DH
 *     convention; the 180 deg offsets of joints 3 and 4 are part of the model, not of q.
 *   - Frames: 0 = base (= station), 1..4 = DH frames, T = tool frame ("Placement du repere outil").
 *   - Homogeneous transforms are 4x4 row-major: T[4*row + col].
 *   - Jacobians are 6x4 row-major: J[4*row + col] (row = velocity component, col = joint).
 *   - Precision: ade_real is double, or float when ADE_SINGLE_PRECISION is defined (the library
 *     and every caller must agree on it).
 *
 * Status codes (every function): ADE_E_ARG for a NULL pointer, an unknown arm or an invalid
 * option; ADE_E_NONFINITE for any NaN/Inf input. On any error the output buffers are left
 * untouched. A successful call never writes NaN or Inf.
 */
#ifndef ADE_ARM_H
#define ADE_ARM_H

#ifdef __cplusplus
extern "C" {
#endif

#ifdef ADE_SINGLE_PRECISION
typedef float ade_real;
#else
typedef double ade_real;
#endif

typedef enum { ADE_LEFT = 0, ADE_RIGHT = 1 } ade_arm;

/* ---- Model numbers a caller needs (from the model file; docs/model-file.md) ----
 * ADE_REAL(x): the literal x in the library's precision (x##f when ADE_SINGLE_PRECISION is defined). */
#ifdef ADE_SINGLE_PRECISION
#define ADE_REAL(x) x##f
#else
#define ADE_REAL(x) x
#endif

/* sha256 of the model file this library was generated from, so a firmware can report which model it
 * carries (the same digest as the header comment above and `derive.load_model(...).data_hash`). */
#define ADE_MODEL_SHA256 "61b2821a3999e6abcb9506d4d99c3c561fe2b8553d27afa49975aa5cd472b551"

/* 1: the actuator limits below are the model file's PLACEHOLDERS (the document gives no motor data:
 * they are not motor ratings); 0: the model file gives the motors' values. */
#define ADE_ACTUATOR_LIMITS_PLACEHOLDER 1

/* left arm, per joint i = 1..4 (pan, tilt, roll, elbow): joint limits ADE_LEFT_Qi_MIN/_MAX (rad,
 * bounds included by ade_check_limits) and actuator limits (magnitudes, both directions): effort
 * _EFFORT_MAX (N*m), velocity _VELOCITY_MAX (rad/s), acceleration _ACCEL_MAX (rad/s^2), jerk _JERK_MAX (rad/s^3). */
#define ADE_LEFT_Q1_MIN (ADE_REAL(-1.5707963267948966)) /* rad, joint 1 min limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q1_MAX (ADE_REAL(1.5707963267948966)) /* rad, joint 1 max limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q1_EFFORT_MAX (ADE_REAL(30.0)) /* N*m, joint 1, placeholder of the model file */
#define ADE_LEFT_Q1_VELOCITY_MAX (ADE_REAL(2.0)) /* rad/s, joint 1, placeholder of the model file */
#define ADE_LEFT_Q1_ACCEL_MAX (ADE_REAL(10.0)) /* rad/s^2, joint 1, placeholder of the model file */
#define ADE_LEFT_Q1_JERK_MAX (ADE_REAL(100.0)) /* rad/s^3, joint 1, placeholder of the model file */
#define ADE_LEFT_Q2_MIN (ADE_REAL(-1.5707963267948966)) /* rad, joint 2 min limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q2_MAX (ADE_REAL(3.141592653589793)) /* rad, joint 2 max limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q2_EFFORT_MAX (ADE_REAL(30.0)) /* N*m, joint 2, placeholder of the model file */
#define ADE_LEFT_Q2_VELOCITY_MAX (ADE_REAL(2.0)) /* rad/s, joint 2, placeholder of the model file */
#define ADE_LEFT_Q2_ACCEL_MAX (ADE_REAL(10.0)) /* rad/s^2, joint 2, placeholder of the model file */
#define ADE_LEFT_Q2_JERK_MAX (ADE_REAL(100.0)) /* rad/s^3, joint 2, placeholder of the model file */
#define ADE_LEFT_Q3_MIN (ADE_REAL(-1.5707963267948966)) /* rad, joint 3 min limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q3_MAX (ADE_REAL(1.5707963267948966)) /* rad, joint 3 max limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q3_EFFORT_MAX (ADE_REAL(30.0)) /* N*m, joint 3, placeholder of the model file */
#define ADE_LEFT_Q3_VELOCITY_MAX (ADE_REAL(2.0)) /* rad/s, joint 3, placeholder of the model file */
#define ADE_LEFT_Q3_ACCEL_MAX (ADE_REAL(10.0)) /* rad/s^2, joint 3, placeholder of the model file */
#define ADE_LEFT_Q3_JERK_MAX (ADE_REAL(100.0)) /* rad/s^3, joint 3, placeholder of the model file */
#define ADE_LEFT_Q4_MIN (ADE_REAL(-0.7504915783575616)) /* rad, joint 4 min limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q4_MAX (ADE_REAL(1.3962634015954636)) /* rad, joint 4 max limit, 'Limitations des axes' (p. 5) */
#define ADE_LEFT_Q4_EFFORT_MAX (ADE_REAL(30.0)) /* N*m, joint 4, placeholder of the model file */
#define ADE_LEFT_Q4_VELOCITY_MAX (ADE_REAL(2.0)) /* rad/s, joint 4, placeholder of the model file */
#define ADE_LEFT_Q4_ACCEL_MAX (ADE_REAL(10.0)) /* rad/s^2, joint 4, placeholder of the model file */
#define ADE_LEFT_Q4_JERK_MAX (ADE_REAL(100.0)) /* rad/s^3, joint 4, placeholder of the model file */

/* right arm, per joint i = 1..4 (pan, tilt, roll, elbow): joint limits ADE_RIGHT_Qi_MIN/_MAX (rad,
 * bounds included by ade_check_limits) and actuator limits (magnitudes, both directions): effort
 * _EFFORT_MAX (N*m), velocity _VELOCITY_MAX (rad/s), acceleration _ACCEL_MAX (rad/s^2), jerk _JERK_MAX (rad/s^3). */
#define ADE_RIGHT_Q1_MIN (ADE_REAL(-1.5707963267948966)) /* rad, joint 1 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q1_MAX (ADE_REAL(1.5707963267948966)) /* rad, joint 1 max limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q1_EFFORT_MAX (ADE_REAL(30.0)) /* N*m, joint 1, placeholder of the model file */
#define ADE_RIGHT_Q1_VELOCITY_MAX (ADE_REAL(2.0)) /* rad/s, joint 1, placeholder of the model file */
#define ADE_RIGHT_Q1_ACCEL_MAX (ADE_REAL(10.0)) /* rad/s^2, joint 1, placeholder of the model file */
#define ADE_RIGHT_Q1_JERK_MAX (ADE_REAL(100.0)) /* rad/s^3, joint 1, placeholder of the model file */
#define ADE_RIGHT_Q2_MIN (ADE_REAL(-1.5707963267948966)) /* rad, joint 2 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q2_MAX (ADE_REAL(3.141592653589793)) /* rad, joint 2 max limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q2_EFFORT_MAX (ADE_REAL(30.0)) /* N*m, joint 2, placeholder of the model file */
#define ADE_RIGHT_Q2_VELOCITY_MAX (ADE_REAL(2.0)) /* rad/s, joint 2, placeholder of the model file */
#define ADE_RIGHT_Q2_ACCEL_MAX (ADE_REAL(10.0)) /* rad/s^2, joint 2, placeholder of the model file */
#define ADE_RIGHT_Q2_JERK_MAX (ADE_REAL(100.0)) /* rad/s^3, joint 2, placeholder of the model file */
#define ADE_RIGHT_Q3_MIN (ADE_REAL(-1.5707963267948966)) /* rad, joint 3 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q3_MAX (ADE_REAL(1.5707963267948966)) /* rad, joint 3 max limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q3_EFFORT_MAX (ADE_REAL(30.0)) /* N*m, joint 3, placeholder of the model file */
#define ADE_RIGHT_Q3_VELOCITY_MAX (ADE_REAL(2.0)) /* rad/s, joint 3, placeholder of the model file */
#define ADE_RIGHT_Q3_ACCEL_MAX (ADE_REAL(10.0)) /* rad/s^2, joint 3, placeholder of the model file */
#define ADE_RIGHT_Q3_JERK_MAX (ADE_REAL(100.0)) /* rad/s^3, joint 3, placeholder of the model file */
#define ADE_RIGHT_Q4_MIN (ADE_REAL(-0.7504915783575616)) /* rad, joint 4 min limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q4_MAX (ADE_REAL(1.3962634015954636)) /* rad, joint 4 max limit, 'Limitations des axes' (p. 5) */
#define ADE_RIGHT_Q4_EFFORT_MAX (ADE_REAL(30.0)) /* N*m, joint 4, placeholder of the model file */
#define ADE_RIGHT_Q4_VELOCITY_MAX (ADE_REAL(2.0)) /* rad/s, joint 4, placeholder of the model file */
#define ADE_RIGHT_Q4_ACCEL_MAX (ADE_REAL(10.0)) /* rad/s^2, joint 4, placeholder of the model file */
#define ADE_RIGHT_Q4_JERK_MAX (ADE_REAL(100.0)) /* rad/s^3, joint 4, placeholder of the model file */

typedef enum {
    ADE_OK = 0,        /* success */
    ADE_E_ARG,         /* NULL pointer, unknown arm, invalid option (solution, payload_kg range) */
    ADE_E_NONFINITE,   /* NaN or Inf input (or a result that would overflow) */
    ADE_E_LIMITS,      /* ade_check_limits: a joint is outside its limits */
    ADE_E_UNREACHABLE, /* ade_point / ade_ik: no solution for this target */
    ADE_E_SINGULAR,    /* reserved (not returned by this version) */
    ADE_E_NOCONVERGE   /* reserved (not returned by this version) */
} ade_status;

/* Forward kinematics 0_4T(q): frame 4 in the base frame, T04[4*row + col], translation in m.
 * Any finite q (limits are the caller's policy). Returns ADE_OK, ADE_E_ARG, ADE_E_NONFINITE. */
ade_status ade_fk(ade_arm arm, const ade_real q[4], ade_real T04[16]);

/* Craig's WHERE with the station at the base: 0_TT(q) = 0_4T(q) 4_TT, the tool frame in the base
 * frame, T[4*row + col], translation (tool origin) in m. Any finite q.
 * Returns ADE_OK, ADE_E_ARG, ADE_E_NONFINITE. */
ade_status ade_where(ade_arm arm, const ade_real q[4], ade_real T[16]);

/* Geometric Jacobian, base form: J[4*row + col], 6 rows (vx, vy, vz, wx, wy, wz) x 4 joints:
 * linear velocity of the tool origin (m/s per rad/s) and angular velocity of the tool (rad/s per
 * rad/s), both expressed in the base frame: column i = [z_i x (p_T - o_i); z_i].
 * Returns ADE_OK, ADE_E_ARG, ADE_E_NONFINITE. */
ade_status ade_jacobian(ade_arm arm, const ade_real q[4], ade_real J[24]);

/* The document's Jacobian (tool form): J[4*row + col], rows (wx, wy, wz, vx, vy, vz): angular
 * velocity and linear velocity of the tool origin, both expressed in the tool frame T;
 * column i = [T_z_i ; S(T_p_i) T_z_i]. Returns ADE_OK, ADE_E_ARG, ADE_E_NONFINITE. */
ade_status ade_jacobian_tool(ade_arm arm, const ade_real q[4], ade_real J[24]);

/* Largest payload_kg (kg) that ade_gravity and the dynamics functions accept: beyond it, as below 0,
 * they return ADE_E_ARG. It is far above what the arm can lift, and the bound of the Python API. It
 * also keeps the forward dynamics well posed in float: a point payload m at the tool gives
 * M(q) = M_arm(q) + m Jp^T Jp, whose condition number grows in proportion to m (up to about 7e4 at
 * this bound), so float keeps qdd to about 1e-3 relative there; the Cholesky factorisation breaks
 * down only from about 5e5 kg in float and 6e14 kg in double (docs/dynamics.md). */
#ifdef ADE_SINGLE_PRECISION
#define ADE_PAYLOAD_MAX_KG 1000.0f
#else
#define ADE_PAYLOAD_MAX_KG 1000.0
#endif

/* Static gravity: HOLDING torque tau = dV/dq (N*m) that the motors must apply to hold the arm
 * still (the document's M_i = sum r x m g is -tau), g = 9.81 m/s^2 along -z0, links pan, tilt, roll
 * and forearm with gripper, plus a point payload payload_kg (kg, 0 <= payload_kg <= ADE_PAYLOAD_MAX_KG)
 * at the tool origin. Returns ADE_OK, ADE_E_ARG (also payload_kg out of that range), ADE_E_NONFINITE. */
ade_status ade_gravity(ade_arm arm, const ade_real q[4], ade_real payload_kg, ade_real tau[4]);

/* The document's pointing: pan_tilt = (theta1, theta2) in rad such that the y axis of frame 2 (a ray
 * from the frame-2 origin) passes through target (x, y, z in the base frame, m). solution 1 or 2 (the
 * two pan/tilt pairs); pan is wrapped to (-pi, pi]. The joint limits are not applied. Any finite
 * target: one whose |x| or |y| exceeds 1e15 m (float: 1e8 m) is pointed at through its direction,
 * the same angles to rounding (d2 / distance is below their resolution there).
 * Returns ADE_OK, ADE_E_ARG (also solution not 1 or 2), ADE_E_NONFINITE, ADE_E_UNREACHABLE when the
 * target is within |d2| of the pan axis (x^2 + y^2 <= d2^2: no pointing solution). */
ade_status ade_point(ade_arm arm, const ade_real target[3], int solution, ade_real pan_tilt[2]);

/* Position inverse kinematics of the tool origin. target: tool-origin position in the base frame (m);
 * q_seed: the current (or preferred) joint angles, rad, any finite values. Each seed angle is first
 * clamped to its joint's limits [q_min, q_max] (no reduction modulo 2 pi: as for ade_check_limits, a
 * joint coordinate is not an angle modulo 2 pi; a joint cannot pass its stops, so a reading beyond a
 * limit is taken as the joint at that limit, on that side); a seed within the limits is used as given.
 * Among the solutions within the joint limits (4 joints, 3 equations: a one-parameter family,
 * parametrised by the pan angle, with 4 closed-form branches per pan angle) returns the one closest to
 * the clamped seed (sum of squared joint differences): Newton steps from the seed onto the solution
 * curve and along it give a local answer; its cost bounds the pan window that can hold a closer
 * solution (|pan - seed pan| < sqrt(cost): narrow when tracking), which is searched, including the
 * pans where a joint sits exactly at a limit; the best candidates are moved along the solution curve
 * towards the seed (a local minimum of that distance; docs/c-ik.md).
 *   ADE_OK: q_out within the limits, *pos_err_m = |p_T(q_out) - target| <= ADE_IK_TOL_M less the
 *     rounding bound of that error (so in float, the error measured in double is within ADE_IK_TOL_M too).
 *   ADE_E_UNREACHABLE: no in-limit solution was found; q_out = the closest in-limit configuration
 *     found (a local minimum of the distance, from the best closed-form branch) and *pos_err_m = its
 *     distance to the target (m). Both outputs are written in this case. A target farther than
 *     100 m is solved for its direction at 100 m; its distance is capped at the largest finite value.
 *   ADE_E_ARG, ADE_E_NONFINITE: outputs untouched.
 * Work is bounded (fixed sample counts and iteration caps); q_out and *pos_err_m are always finite.
 * q_out may be the same array as q_seed. Stack: the deepest call of the library; measured 512 B (-Os) /
 * 488 B (-O2) on a Cortex-M4F in float, libm included (gcc 12; docs/firmware.md). Cost on that MCU,
 * float: about 7-11k instructions per call when tracking (seed within 0.01 rad), 41-80k from a random
 * seed (-O2 / -Os; docs/c-ik.md). */
ade_status ade_ik(ade_arm arm, const ade_real target[3], const ade_real q_seed[4],
                  ade_real q_out[4], ade_real *pos_err_m);

/* Position tolerance of ade_ik (m): 1e-9 in double, 1e-5 in float (observed float errors are below 2e-7 m;
 * a float ADE_OK needs a computed error <= 1e-5 - 1.5e-6 m, the rounding bound of the error itself). */
#ifdef ADE_SINGLE_PRECISION
#define ADE_IK_TOL_M 1e-5f
#else
#define ADE_IK_TOL_M 1e-9
#endif

/* ADE_OK if every joint is within [q_min, q_max] ('Limitations des axes', p. 5; bounds included),
 * ADE_E_LIMITS otherwise; ADE_E_ARG, ADE_E_NONFINITE. */
ade_status ade_check_limits(ade_arm arm, const ade_real q[4]);

/* ---- Sensor conventions (ade_sensors.c; docs/identify.md) ----
 * Position: q = position_sign * sensor + position_offset (rad, per joint). The document (p. 5): the
 * tilt joint turns opposite to its position sensor on both arms, the roll joint on the right arm.
 * Torque: tau = torque_sign * torque_nm_per_unit * (raw - torque_offset), where tau is the HOLDING
 * torque (N*m, the sign of ade_gravity: what the motors apply to hold the arm) and raw the reading in
 * sensor units (0.00086029 N*m/unit axes 1-2, 0.000546185 axes 3-4, p. 21). The torque signs and the
 * offsets come from the model data (derive identify calibrates the torque offsets; generated/verification.md says
 * which signs the document's data decide and which are hypotheses).
 * Each pair is an exact inverse up to rounding. Returns ADE_OK, ADE_E_ARG (NULL pointer, unknown
 * arm), ADE_E_NONFINITE (NaN/Inf input, or a result that would overflow); outputs untouched on error. */
ade_status ade_sensor_to_q(ade_arm arm, const ade_real sensor_rad[4], ade_real q[4]);
ade_status ade_q_to_sensor(ade_arm arm, const ade_real q[4], ade_real sensor_rad[4]);
ade_status ade_sensor_to_torque(ade_arm arm, const ade_real raw[4], ade_real tau[4]);
ade_status ade_torque_to_sensor(ade_arm arm, const ade_real tau[4], ade_real raw[4]);

/* ---- Rigid-body dynamics (ade_dynamics.c) ----
 * tau = M(q) qdd + C(q, qd) qd + g(q): recursive Newton-Euler generated from SymPy
 * (derive/symbolic/dynamics.py; docs/dynamics.md). Links pan, tilt, roll and forearm with gripper
 * (the same mass model as ade_gravity), inertias about the frame origins as the document prints
 * them (products read as +integral(xy dm)); payload_kg (kg, 0 <= payload_kg <= ADE_PAYLOAD_MAX_KG): a
 * point mass at the tool origin.
 * q rad, qd rad/s, qdd rad/s^2, tau/h N*m, M kg*m^2 row-major M[4*row + col]. At qd = qdd = 0,
 * tau is ade_gravity's holding torque. Any finite input (limits are the caller's policy).
 * Returns ADE_OK, ADE_E_ARG (NULL, unknown arm, payload_kg out of range), ADE_E_NONFINITE (a NaN/Inf input,
 * or a result that would overflow); on error the outputs are untouched. No heap; each call's stack
 * is measured by tests/test_dynamics_c.py (<= 512 B on a Cortex-M4F in float). */

/* Inverse dynamics: the joint torques tau (N*m) that produce qdd at (q, qd). */
ade_status ade_inverse_dynamics(ade_arm arm, const ade_real q[4], const ade_real qd[4], const ade_real qdd[4],
                                ade_real payload_kg, ade_real tau[4]);

/* Joint-space mass matrix M(q) (kg*m^2, symmetric positive definite), without payload. */
ade_status ade_mass_matrix(ade_arm arm, const ade_real q[4], ade_real M[16]);

/* Bias h = C(q, qd) qd + g(q) (N*m): the torque at qdd = 0. */
ade_status ade_bias(ade_arm arm, const ade_real q[4], const ade_real qd[4], ade_real payload_kg, ade_real h[4]);

/* Forward dynamics: qdd = M^-1 (tau - h) (rad/s^2), M with the payload, by Cholesky (no heap). */
ade_status ade_forward_dynamics(ade_arm arm, const ade_real q[4], const ade_real qd[4], const ade_real tau[4],
                                ade_real payload_kg, ade_real qdd[4]);
/* ---- Jerk-limited joint trajectories (ade_traj.c; docs/trajectories.md) ----
 * Plan once into a caller-owned ade_traj, then sample q, qd, qdd at any t (e.g. once per control cycle).
 * Each joint follows at most ADE_TRAJ_SEGMENTS pieces of constant jerk (a 7-segment profile: jerk
 * +-jerk[i] or 0, acceleration within +-acc[i], velocity within +-vel[i]) from its state (q0, qd0, qdd0)
 * to q_goal at rest (zero velocity and acceleration). The duration is the smallest time in which
 * every joint can finish (the slowest joint's time-optimal profile); the other joints are
 * re-planned to finish at that same time (time-synchronised). */
#define ADE_TRAJ_SEGMENTS 7

/* The limits a plan respects: joint range (rad) and magnitudes of velocity (rad/s), acceleration
 * (rad/s^2) and jerk (rad/s^3), per joint. ade_traj_limits_of fills them from the model file. */
typedef struct {
    ade_real q_min[4];
    ade_real q_max[4];
    ade_real vel[4];
    ade_real acc[4];
    ade_real jerk[4];
} ade_traj_limits;

/* One joint's profile: segment k runs from t[k] to t[k + 1] (s, from the start of the trajectory)
 * with jerk j[k], starting from position p[k], velocity v[k], acceleration a[k]. After t[7] the
 * joint rests at its goal. */
typedef struct {
    ade_real t[ADE_TRAJ_SEGMENTS + 1];
    ade_real j[ADE_TRAJ_SEGMENTS];
    ade_real p[ADE_TRAJ_SEGMENTS];
    ade_real v[ADE_TRAJ_SEGMENTS];
    ade_real a[ADE_TRAJ_SEGMENTS];
} ade_traj_joint;

/* A planned trajectory (caller-owned; written by ade_traj_plan, read by ade_traj_sample). */
typedef struct {
    ade_real duration;              /* s: every joint is at its goal, at rest, from then on */
    ade_traj_joint joint[4];
} ade_traj;

/* The model's limits for arm: the joint limits ('Limitations des axes', p. 5) and the actuator
 * limits of the model file's [actuators] (ADE_<ARM>_Qi_VELOCITY_MAX, _ACCEL_MAX, _JERK_MAX; see
 * ADE_ACTUATOR_LIMITS_PLACEHOLDER). Returns ADE_OK, ADE_E_ARG (NULL, unknown arm). */
ade_status ade_traj_limits_of(ade_arm arm, ade_traj_limits *lim);

/* Plans the move from (q0, qd0, qdd0) (rad, rad/s, rad/s^2) to q_goal at rest, within lim.
 * q0 may lie outside the joint range (the move must not go farther out); q_goal must lie inside it.
 *   ADE_OK: *traj written; every joint's profile ends at q_goal by traj->duration.
 *   ADE_E_ARG: NULL pointer, a limit <= 0 (vel, acc, jerk) or q_min > q_max.
 *   ADE_E_NONFINITE: a NaN/Inf input or limit.
 *   ADE_E_LIMITS: q_goal outside [q_min, q_max]; |qd0| > vel or |qdd0| > acc; a state whose
 *     velocity passes the velocity limit whatever the jerk (|qd0 + qdd0 |qdd0| / (2 jerk)| > vel);
 *     or a move that would leave the joint range (an overshoot from a moving start).
 * On error *traj is untouched. Work is bounded (fixed iteration caps), no heap, no recursion. */
ade_status ade_traj_plan(const ade_traj_limits *lim, const ade_real q0[4], const ade_real qd0[4],
                         const ade_real qdd0[4], const ade_real q_goal[4], ade_traj *traj);

/* The planned state at time t (s from the start): q (rad), qd (rad/s), qdd (rad/s^2). t <= 0 gives
 * the start state, t >= traj->duration the goal at rest. Returns ADE_OK, ADE_E_ARG (NULL pointer,
 * traj->duration negative), ADE_E_NONFINITE (t or traj->duration NaN/Inf, or a trajectory struct
 * that was not written by ade_traj_plan and gives a non-finite state); outputs untouched on error. */
ade_status ade_traj_sample(const ade_traj *traj, ade_real t, ade_real q[4], ade_real qd[4], ade_real qdd[4]);

/* ---- Joint controller, one call per control cycle (ade_ctrl.c; docs/sim.md) ----
 *
 * Each cycle the firmware calls ade_ctrl_step once, with the raw sensor frame it has just read, the
 * reference of this cycle (from any trajectory generator: a joint state, or a tool-origin point), the
 * configuration (gains, limits, period) and the controller's state, which the caller owns and which
 * ade_ctrl_init sets up. It returns the joint torque commands (N*m, the library's holding-torque sign:
 * what each motor applies about its joint axis) and a status. No heap, no global state: one state per
 * arm, any number of arms.
 *
 *     ade_ctrl_config cfg;  ade_ctrl_state st;  ade_ctrl_sensors in;  ade_ctrl_ref ref;  ade_ctrl_output out;
 *     ade_ctrl_default_config(ADE_LEFT, ADE_CTRL_COMPUTED_TORQUE, &cfg);   (then adjust gains, payload)
 *     ade_ctrl_init(ADE_LEFT, &st);
 *     every period:  read in;  set ref;  s = ade_ctrl_step(&st, &cfg, &in, &ref, &out);
 *                    s == ADE_E_ARG ? apply your safe state (nothing was computed) : apply out.tau
 *
 * Control law, per joint, e = q_ref - q, ed = qd_ref - qd (q from the position sensors, qd estimated):
 *   ADE_CTRL_COMPUTED_TORQUE: v = qdd_ref + kp e + kd ed + I,  tau = ade_inverse_dynamics(q, qd, v, payload)
 *     = M(q) v + C(q, qd) qd + g(q) (the payload included); kp 1/s^2, kd 1/s, ki 1/s^3, I rad/s^2.
 *     Feed-forward off: tau = ade_mass_matrix(q) v (no gravity, Coriolis or payload).
 *   ADE_CTRL_PD: tau = ade_inverse_dynamics(q, qd_ref, qdd_ref, payload) + kp e + kd ed + I (at rest: the
 *     gravity and payload holding torque); kp N*m/rad, kd N*m*s/rad, ki N*m/(rad*s), I N*m.
 *     Feed-forward off: tau = kp e + kd ed + I.
 *   I: integral action, I += ki e period after each cycle, |I| <= i_max; not integrated on a cycle where a
 *     torque saturates (no windup past the torque limits: the joints are coupled through M, so every joint's
 *     term holds), nor while a fault holds. It removes a constant unmodelled load (an unannounced payload)
 *     in the steady state.
 *   Torque saturation: |tau_i| <= tau_max_i <= the named effort limit ADE_<ARM>_Qi_EFFORT_MAX.
 *   qd: the backward difference of q over the period, low-pass filtered by qd_alpha (1: no filter).
 *
 * References (ade_ctrl_ref.kind):
 *   ADE_CTRL_REF_JOINT: q (rad), qd (rad/s), qdd (rad/s^2) given by the caller.
 *   ADE_CTRL_REF_CARTESIAN: p, the tool origin (m, base frame), and pd its velocity (m/s; 0 for a set
 *     point). q_ref = ade_ik(p) seeded with the previous cycle's q_ref (its tracking path: the in-limit
 *     solution closest to the seed); qd_ref = Jv^T (Jv Jv^T + ADE_CTRL_DAMPING_M2 I)^-1 pd, the
 *     minimum-norm joint velocity that the tracking path follows (Jv: ade_jacobian's linear rows);
 *     qdd_ref = the backward difference of qd_ref (0 on the first Cartesian cycle).
 *   Joint limits: q_ref is clamped into [ADE_<ARM>_Qi_MIN, _MAX] (ADE_CTRL_F_REF_CLAMPED), and at a limit
 *   qd_ref and qdd_ref are zeroed where they point outwards: the controller never commands motion past a
 *   joint limit (ade_ik's solutions are within the limits by contract).
 *
 * Status of ade_ctrl_step:
 *   ADE_E_ARG: a NULL pointer, a state ade_ctrl_init did not set up (or corrupted since), a configuration that
 *     ade_ctrl_check_config refuses (any reason, a non-finite number included) or an unknown
 *     reference kind. NOTHING is written, neither out nor the state: the caller applies its own safe
 *     state (nothing was computed).
 *   Every other status writes out with a finite, saturated command and advances the state:
 *   ADE_OK: tracking.
 *   ADE_E_NONFINITE: a NaN/Inf sensor value or reference (or a command that would overflow; or a velocity
 *     estimate that would: a reading that jumps farther than the type's range within the period, which
 *     counts as an invalid frame);
 *   ADE_E_LIMITS: a position sensor reads beyond a joint limit by more than sensor_margin_rad;
 *   ADE_E_UNREACHABLE: ade_ik finds no in-limit solution for the Cartesian reference.
 *   These faults LATCH: every later cycle returns the first fault's status and commands the hold,
 *   until ade_ctrl_init (re-initialise to resume from the current pose).
 * Hold (ADE_CTRL_F_HOLDING): the reference becomes the hold pose, with zero velocity and acceleration:
 *   the last reference accepted before the fault (so the arm stays where the last reachable reference
 *   put it), or, when there was none, the first valid measured pose. With a valid sensor frame the law
 *   above holds that pose (feedback, damping, the feed-forward as configured); the integral term keeps
 *   its value and stops integrating. On a cycle whose sensor frame is invalid (ADE_CTRL_F_OPEN_LOOP) no
 *   feedback is possible: tau = the feed-forward at the last valid measured pose, at rest, plus the
 *   integral term (COMPUTED_TORQUE: ade_inverse_dynamics(q_last, 0, I, payload); PD:
 *   ade_inverse_dynamics(q_last, 0, 0, payload) + I; feed-forward off: the integral term alone),
 *   saturated; zero torque if no valid frame was ever read. A fault never makes the command non-finite.
 *
 * Cost: a joint-reference cycle is one ade_inverse_dynamics plus the sensor conversions; a Cartesian cycle
 * adds one tracking ade_ik and one ade_jacobian. On a Cortex-M4F in float (QEMU, tests/firmware/ctrl_fw.py;
 * docs/sim.md): about 3.0k / 13k instructions per joint / Cartesian cycle at -Os (2.7k / 8.9k at -O2); stack
 * of ade_ctrl_step, ade_ik included, measured 736 B (-Os and -O2) with libm. */

/* ade_ctrl_config.mode */
#define ADE_CTRL_COMPUTED_TORQUE 0
#define ADE_CTRL_PD 1
/* ade_ctrl_ref.kind */
#define ADE_CTRL_REF_JOINT 0
#define ADE_CTRL_REF_CARTESIAN 1
/* ade_ctrl_output.flags */
#define ADE_CTRL_F_SATURATED 0x01u       /* a torque was clipped at tau_max this cycle */
#define ADE_CTRL_F_REF_CLAMPED 0x02u     /* the joint reference was clamped into the joint limits */
#define ADE_CTRL_F_HOLDING 0x04u         /* a fault is latched: the hold command */
#define ADE_CTRL_F_OPEN_LOOP 0x08u       /* this cycle's sensor frame was invalid: open-loop hold */
#define ADE_CTRL_F_INTEGRATOR_HELD 0x10u /* the integral terms were not integrated (saturation, hold) */
/* Natural frequency of the default gains (rad/s): the error's three poles at -ADE_CTRL_OMEGA. */
#define ADE_CTRL_OMEGA ADE_REAL(20.0)
/* Damping of the Cartesian reference's velocity map (m^2): Jv Jv^T + ADE_CTRL_DAMPING_M2 I stays
 * invertible at a singularity (and its Cholesky pivots are kept >= it); away from one it changes qd_ref by
 * a relative ADE_CTRL_DAMPING_M2 / sigma_min(Jv)^2. Float: above the rounding of Jv Jv^T's entries. */
#ifdef ADE_SINGLE_PRECISION
#define ADE_CTRL_DAMPING_M2 1e-6f
#else
#define ADE_CTRL_DAMPING_M2 1e-9
#endif

/* One frame of the arm's sensors, raw: position sensors in rad in the sensor's own sign (converted by
 * ade_sensor_to_q) and torque sensors in their units (ade_sensor_to_torque). */
typedef struct {
    ade_real position_rad[4];
    ade_real torque_raw[4];
} ade_ctrl_sensors;

/* The reference of one cycle (see "References" above); the fields of the other kind are ignored. */
typedef struct {
    int kind;          /* ADE_CTRL_REF_JOINT or ADE_CTRL_REF_CARTESIAN */
    ade_real q[4];     /* JOINT: rad */
    ade_real qd[4];    /* JOINT: rad/s */
    ade_real qdd[4];   /* JOINT: rad/s^2 */
    ade_real p[3];     /* CARTESIAN: tool origin, m, base frame */
    ade_real pd[3];    /* CARTESIAN: its velocity, m/s */
} ade_ctrl_ref;

/* Gains and limits; ade_ctrl_default_config fills it, the caller may change it between cycles. */
typedef struct {
    int mode;                    /* ADE_CTRL_COMPUTED_TORQUE or ADE_CTRL_PD */
    int feedforward;             /* 1: the model terms of the law; 0: off (for comparison) */
    ade_real kp[4], kd[4], ki[4]; /* >= 0, in the mode's units (see the law) */
    ade_real i_max[4];           /* >= 0: bound of the integral term, the mode's units (rad/s^2 or N*m) */
    ade_real tau_max[4];         /* N*m, 0 < tau_max_i <= ADE_<ARM>_Qi_EFFORT_MAX */
    ade_real payload_kg;         /* the payload the feed-forward assumes (kg, the dynamics' range) */
    ade_real period_s;           /* control period, 0 < period_s <= 1 (default 1e-3) */
    ade_real qd_alpha;           /* velocity filter weight, 0 < qd_alpha <= 1 (1: plain difference) */
    ade_real sensor_margin_rad;  /* >= 0: how far beyond a joint limit a position reading may be */
} ade_ctrl_config;

/* The controller's state, owned by the caller, set up by ade_ctrl_init; do not change its fields. */
typedef struct {
    unsigned magic;      /* set by ade_ctrl_init */
    int arm;
    int fault;           /* the latched ade_status, ADE_OK when none */
    int primed;          /* a valid sensor frame was read */
    int have_ref;        /* q_ref holds an accepted reference (or the hold pose) */
    int cart_prev;       /* the previous cycle's reference was Cartesian (qd_ref valid for qdd_ref) */
    unsigned stale;      /* invalid frames since the last valid one */
    unsigned long cycles;
    ade_real q[4];       /* last valid measured q (rad) */
    ade_real qd[4];      /* velocity estimate (rad/s) */
    ade_real q_ref[4];   /* last accepted reference: the next ade_ik seed, the hold pose on a fault */
    ade_real qd_ref[4];  /* last qd_ref */
    ade_real integ[4];   /* integral term I */
} ade_ctrl_state;

/* What one cycle computed. */
typedef struct {
    ade_real tau[4];        /* joint torque commands, N*m, |tau_i| <= tau_max_i: apply these */
    ade_real q[4];          /* measured q (rad; the last valid one on an invalid frame) */
    ade_real qd[4];         /* estimated qd (rad/s) */
    ade_real q_ref[4];      /* the joint reference used (rad): clamped, ade_ik's solution, or the hold pose */
    ade_real qd_ref[4];     /* rad/s */
    ade_real tau_sensor[4]; /* the torque sensors as holding torque (N*m; 0 on an invalid frame) */
    ade_real integral[4];   /* the integral term I after this cycle (the mode's units) */
    ade_real ik_err_m;      /* Cartesian reference: ade_ik's position error (m); 0 otherwise */
    unsigned flags;         /* ADE_CTRL_F_* */
} ade_ctrl_output;

/* cfg = the defaults for arm and mode (ADE_CTRL_COMPUTED_TORQUE or ADE_CTRL_PD): feed-forward on,
 * period 1 ms, tau_max = the named effort limits, payload 0, no velocity filter, sensor margin 0.1 rad,
 * and gains placing the error's poles at -ADE_CTRL_OMEGA (triple: kp = 3 w^2, kd = 3 w, ki = w^3 in
 * computed torque; PD: the same times a nominal inertia per joint, docs/sim.md).
 * Returns ADE_OK, ADE_E_ARG (NULL, unknown arm or mode; cfg untouched). */
ade_status ade_ctrl_default_config(ade_arm arm, int mode, ade_ctrl_config *cfg);

/* ADE_OK if cfg is valid for arm (the ranges in ade_ctrl_config); ADE_E_NONFINITE for a NaN/Inf
 * number; ADE_E_ARG for anything else (NULL, unknown arm, mode or feedforward, a number out of range). */
ade_status ade_ctrl_check_config(ade_arm arm, const ade_ctrl_config *cfg);

/* Sets up st for arm: no fault, no sample yet, integral 0; the first valid frame seeds the velocity
 * estimate (0) and the first Cartesian reference's ade_ik (the measured pose). Also clears a latched
 * fault. Returns ADE_OK, ADE_E_ARG (NULL, unknown arm; st untouched). */
ade_status ade_ctrl_init(ade_arm arm, ade_ctrl_state *st);

/* One control cycle (see above). Returns the status; out and st written unless ADE_E_ARG. */
ade_status ade_ctrl_step(ade_ctrl_state *st, const ade_ctrl_config *cfg, const ade_ctrl_sensors *in,
                         const ade_ctrl_ref *ref, ade_ctrl_output *out);
#ifdef __cplusplus
}
#endif

#endif /* ADE_ARM_H */
