/* C-linkage interface of the peer libraries for bench/c/bench_all.cpp (not a test). Each peer lives in
 * its own translation unit (peer_pin.cpp: Pinocchio with the pip wheel's Eigen; peer_kdl.cpp: Orocos KDL
 * with Debian's Eigen), so the two Eigen copies never meet in one TU. Arrays as in ade_arm.h: q (4) rad,
 * tool origin p (3) m, Jacobian 6x4 row-major (vx vy vz wx wy wz, base frame, at the tool origin),
 * holding torques tau (4) N*m. */
#ifndef BENCH_PEERS_H
#define BENCH_PEERS_H
#ifdef __cplusplus
extern "C" {
#endif

/* Pinocchio: the arm built programmatically from the model numbers (DH placements at q = 0, revolute z
 * joints, link inertias about the COM in the link frame, tool frame). place: 4 x 16 row-major
 * transforms, tool: 16, mass: 4, com: 4 x 3, inertia: 4 x 9, g: m/s^2 (gravity -g z in the base). */
void pin_init(const double *place, const double *tool, const double *mass, const double *com,
              const double *inertia, double g);
void pin_where(const double q[4], double p[3]);
void pin_jacobian(const double q[4], double J[24]);
void pin_gravity(const double q[4], double tau[4]);
/* Inverse dynamics (rnea) on the arm's URDF (the model the dynamics are checked against, as
 * bench/c/bench_dyn.cpp: finger joints locked out of the model; gravity -g z): pin_init_urdf once,
 * then tau (N*m) for q (rad), qd (rad/s), qdd (rad/s^2), no payload. */
void pin_init_urdf(const char *urdf_path, const char *finger_upper, const char *finger_lower, double g);
void pin_rnea(const double q[4], const double qd[4], const double qdd[4], double tau[4]);

/* Orocos KDL: the chain base -> tip from the URDF file (kdl_parser); lo/hi: joint limits (rad).
 * Returns 0 on success. */
int kdl_init(const char *urdf_path, const char *base, const char *tip, const double lo[4], const double hi[4], double g);
void kdl_where(const double q[4], double p[3]);
void kdl_jacobian(const double q[4], double J[24]);
void kdl_gravity(const double q[4], double tau[4]);
/* ChainIkSolverPos_LMA, position-only weights (1,1,1,0,0,0), from the seed then up to `restarts`
 * random in-limit starts (LCG state *rng) until |dp| <= tol_m and q in the limits (joints moved by
 * 2 pi into them where possible). Returns the number of starts used (> restarts + 1 means failure). */
int kdl_ik(const double target[3], const double seed[4], int restarts, double tol_m, unsigned *rng, double q[4]);

#ifdef __cplusplus
}
#endif
#endif
