#ifndef IK_DLS_H
#define IK_DLS_H
#include "ade_arm.h"
int ik_dls(ade_arm arm, const ade_real target[3], const ade_real seed[4], const ade_real lo[4], const ade_real hi[4],
           int restarts, unsigned *rng, ade_real q[4], ade_real *err, int *iters);
#endif
