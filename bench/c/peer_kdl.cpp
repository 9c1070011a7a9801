// Orocos KDL peer for bench/c/bench_all.cpp (not a test): the chain from the URDF through kdl_parser,
// ChainFkSolverPos_recursive, ChainJntToJacSolver, ChainDynParam (gravity) and ChainIkSolverPos_LMA
// (the solver behind MoveIt's default KDL kinematics plugin) with position-only weights and random
// in-limit restarts. Solver objects and joint arrays are allocated once in kdl_init.
#include "peers.h"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

namespace {

struct Kdl {
    KDL::Chain chain;
    std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
    std::unique_ptr<KDL::ChainJntToJacSolver> jac;
    std::unique_ptr<KDL::ChainDynParam> dyn;
    std::unique_ptr<KDL::ChainIkSolverPos_LMA> ik;
    KDL::JntArray q{4}, q_out{4}, out{4};
    KDL::Jacobian J{4};
    KDL::Frame f;
    double lo[4], hi[4];
};

Kdl *K = nullptr;

void load(const double q[4]) {
    for (int j = 0; j < 4; ++j) K->q(j) = q[j];
}

// the in-limit representative of each joint angle (modulo 2 pi), if there is one
bool into_limits(KDL::JntArray &q) {
    const double two_pi = 6.283185307179586;
    for (int j = 0; j < 4; ++j) {
        double x = std::remainder(q(j), two_pi);
        if (x < K->lo[j]) x += two_pi;
        if (x > K->hi[j]) x -= two_pi;
        if (x < K->lo[j] || x > K->hi[j]) return false;
        q(j) = x;
    }
    return true;
}

}  // namespace

extern "C" int kdl_init(const char *urdf_path, const char *base, const char *tip, const double lo[4], const double hi[4], double g) {
    KDL::Tree tree;
    K = new Kdl();
    if (!kdl_parser::treeFromFile(urdf_path, tree) || !tree.getChain(base, tip, K->chain) || K->chain.getNrOfJoints() != 4) {
        std::fprintf(stderr, "kdl_init: no 4-joint chain %s -> %s in %s\n", base, tip, urdf_path);
        return 1;
    }
    for (int j = 0; j < 4; ++j) {
        K->lo[j] = lo[j];
        K->hi[j] = hi[j];
    }
    Eigen::Matrix<double, 6, 1> L;
    L << 1, 1, 1, 0, 0, 0;
    K->fk.reset(new KDL::ChainFkSolverPos_recursive(K->chain));
    K->jac.reset(new KDL::ChainJntToJacSolver(K->chain));
    K->dyn.reset(new KDL::ChainDynParam(K->chain, KDL::Vector(0, 0, -g)));
    // eps 1e-10 m on the weighted position error, 100 iterations per start
    K->ik.reset(new KDL::ChainIkSolverPos_LMA(K->chain, L, 1e-10, 100));
    return 0;
}

extern "C" void kdl_where(const double q[4], double p[3]) {
    load(q);
    K->fk->JntToCart(K->q, K->f);
    for (int r = 0; r < 3; ++r) p[r] = K->f.p(r);
}

extern "C" void kdl_jacobian(const double q[4], double J[24]) {
    load(q);
    K->jac->JntToJac(K->q, K->J);
    for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 4; ++c) J[4 * r + c] = K->J(r, c);
}

extern "C" void kdl_gravity(const double q[4], double tau[4]) {
    load(q);
    K->dyn->JntToGravity(K->q, K->out);
    for (int j = 0; j < 4; ++j) tau[j] = K->out(j);
}

extern "C" int kdl_ik(const double target[3], const double seed[4], int restarts, double tol_m, unsigned *rng, double q[4]) {
    const KDL::Frame goal(KDL::Vector(target[0], target[1], target[2]));
    load(seed);
    int start = 0;
    for (; start <= restarts; ++start) {
        if (start > 0) {
            for (int j = 0; j < 4; ++j) {
                *rng = *rng * 1664525u + 1013904223u;
                K->q(j) = K->lo[j] + (K->hi[j] - K->lo[j]) * ((double)(*rng >> 8) / 16777216.0);
            }
        }
        K->ik->CartToJnt(K->q, goal, K->q_out);
        if (!into_limits(K->q_out)) continue;
        K->fk->JntToCart(K->q_out, K->f);
        if ((K->f.p - goal.p).Norm() <= tol_m) break;
    }
    for (int j = 0; j < 4; ++j) q[j] = K->q_out(j);
    return start + 1;
}
