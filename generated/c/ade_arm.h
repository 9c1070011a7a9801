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

#ifdef __cplusplus
}
#endif

#endif /* ADE_ARM_H */
