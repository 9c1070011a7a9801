/* Test-vector table layout for the firmware harness (tests/firmware/main.c).
 *
 * The data (vectors_data.c) is generated on the host by tests/firmware/gen_vectors.py from the
 * NumPy/SymPy model (derive.fk/where/jacobian/gravity_torque/point); it is a build artifact, written
 * into the build directory, never committed. Expected values are stored as double whatever the
 * library precision. Every input (q, payload, target, seed) is exactly representable in float, so
 * the float and the double builds of the library see the same numbers and the expected values are
 * those of the exact input: the comparison measures the library's arithmetic, not input rounding.
 * Units: rad, m, kg, N*m. Layouts follow docs/c-library.md (T[4*row+col], J[4*row+col], 6x4).
 */
#ifndef ADE_FW_VECTORS_H
#define ADE_FW_VECTORS_H

typedef struct {
    int arm;            /* 0 left, 1 right */
    double q[4];        /* rad, document DH convention */
    double payload_kg;  /* point payload at the tool origin */
    double T04[16];     /* derive.fk */
    double T[16];       /* derive.where (station = base) */
    double J[24];       /* derive.jacobian(frame="base"), rows vx vy vz wx wy wz */
    double Jt[24];      /* derive.jacobian(frame="tool"), rows wx wy wz vx vy vz */
    double tau[4];      /* derive.gravity_torque (holding torque) */
} fw_q_vector;

typedef struct {
    int arm;
    double target[3];   /* base frame, m */
    int solution;       /* 1 or 2 */
    int status;         /* expected ade_status (ADE_OK when the host model has a solution) */
    double pan_tilt[2]; /* derive.point; compared modulo 2*pi */
} fw_point_vector;

typedef struct {
    int arm;
    double target[3];   /* tool origin in the base frame, m */
    double seed[4];     /* in-limit joint angles */
    int reachable;      /* 1: target = where(q_true), q_true in limits */
    double q_true[4];   /* the configuration the target was made from (not unique) */
} fw_ik_vector;

typedef struct {
    int arm;
    double q[4];
    int status;         /* expected ade_check_limits result: ADE_OK or ADE_E_LIMITS */
} fw_limits_vector;

typedef struct {
    int arm;
    double q[4];        /* far outside the limits (|q| of hundreds of rad): finite-output and stack probe */
} fw_probe_vector;

extern const fw_q_vector fw_q_vectors[];
extern const unsigned fw_q_count;
extern const fw_point_vector fw_point_vectors[];
extern const unsigned fw_point_count;
extern const fw_ik_vector fw_ik_vectors[];
extern const unsigned fw_ik_count;
extern const fw_limits_vector fw_limits_vectors[];
extern const unsigned fw_limits_count;
extern const fw_probe_vector fw_probe_vectors[];
extern const unsigned fw_probe_count;
/* Model limits (rad), for the harness's in-limit check of ade_ik outputs. */
extern const double fw_q_min[2][4];
extern const double fw_q_max[2][4];

#endif
