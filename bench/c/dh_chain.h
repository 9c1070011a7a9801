#ifndef DH_CHAIN_H
#define DH_CHAIN_H
typedef struct { double alpha, a, d, theta_offset; } dh_row;
void dh_chain_fk(const dh_row rows[4], const double q[4], double T[16]);
#endif
