// Same-process benchmark: generated C dynamics (ade_inverse_dynamics, ade_mass_matrix) against
// Pinocchio C++ rnea / crba on the generated URDF (left arm, finger joints locked out of the model).
// Usage: bench_dyn URDF STATES_FILE ROUNDS [ONLY]   (STATES_FILE: N lines of q qd qdd, 12 numbers;
// ONLY: run just that loop in the rounds, for callgrind instruction counts)
// Output: one line per (function, round): "name round ns_per_call", rounds interleaved, then a
// check line with the largest |C - Pinocchio| over the states.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>

extern "C" {
#include "ade_arm.h"
}

namespace pin = pinocchio;
using Clock = std::chrono::steady_clock;

static volatile double sink;

int main(int argc, char **argv) {
    if (argc != 4 && argc != 5) { std::fprintf(stderr, "usage: bench_dyn URDF STATES ROUNDS [ONLY]\n"); return 2; }
    const std::string only = argc == 5 ? argv[4] : "";
    auto run = [&only](const char *name) { return only.empty() || only == name; };
    pin::Model full;
    pin::urdf::buildModel(argv[1], full);
    std::vector<pin::JointIndex> lock = {full.getJointId("left_finger_upper_joint"), full.getJointId("left_finger_lower_joint")};
    pin::Model model = pin::buildReducedModel(full, lock, pin::neutral(full));
    model.gravity.linear(Eigen::Vector3d(0, 0, -9.81));
    pin::Data data(model);
    std::ifstream in(argv[2]);
    std::vector<double> s;
    for (double v; in >> v;) s.push_back(v);
    const size_t n = s.size() / 12;
    const int rounds = std::atoi(argv[3]);
    std::vector<Eigen::VectorXd> q(n), v(n), a(n);
    for (size_t i = 0; i < n; ++i) {
        q[i] = Eigen::Map<Eigen::VectorXd>(&s[12 * i], 4);
        v[i] = Eigen::Map<Eigen::VectorXd>(&s[12 * i + 4], 4);
        a[i] = Eigen::Map<Eigen::VectorXd>(&s[12 * i + 8], 4);
    }
    double err = 0.0;
    for (size_t i = 0; i < n; ++i) {
        double tau[4], M[16];
        ade_inverse_dynamics(ADE_LEFT, &s[12 * i], &s[12 * i + 4], &s[12 * i + 8], 0.0, tau);
        ade_mass_matrix(ADE_LEFT, &s[12 * i], M);
        const Eigen::VectorXd &t = pin::rnea(model, data, q[i], v[i], a[i]);
        for (int k = 0; k < 4; ++k) err = std::fmax(err, std::fabs(t[k] - tau[k]));
        pin::crba(model, data, q[i], pin::Convention::WORLD);
        for (int r = 0; r < 4; ++r)
            for (int c = r; c < 4; ++c) err = std::fmax(err, std::fabs(data.M(r, c) - M[4 * r + c]));
    }
    for (int r = 0; r < rounds; ++r) {
        auto t0 = Clock::now();
        for (size_t i = 0; i < n && run("ade_inverse_dynamics"); ++i) {
            double tau[4];
            ade_inverse_dynamics(ADE_LEFT, &s[12 * i], &s[12 * i + 4], &s[12 * i + 8], 0.0, tau);
            sink = tau[0];
        }
        auto t1 = Clock::now();
        for (size_t i = 0; i < n && run("pin_rnea"); ++i) sink = pin::rnea(model, data, q[i], v[i], a[i])[0];
        auto t2 = Clock::now();
        for (size_t i = 0; i < n && run("ade_mass_matrix"); ++i) {
            double M[16];
            ade_mass_matrix(ADE_LEFT, &s[12 * i], M);
            sink = M[0];
        }
        auto t3 = Clock::now();
        for (size_t i = 0; i < n && run("pin_crba"); ++i) sink = pin::crba(model, data, q[i], pin::Convention::WORLD)(0, 0);
        auto t4 = Clock::now();
        auto ns = [n](Clock::time_point x, Clock::time_point y) {
            return std::chrono::duration<double, std::nano>(y - x).count() / double(n);
        };
        std::printf("ade_inverse_dynamics %d %.2f\npin_rnea %d %.2f\nade_mass_matrix %d %.2f\npin_crba %d %.2f\n",
                    r, ns(t0, t1), r, ns(t1, t2), r, ns(t2, t3), r, ns(t3, t4));
    }
    std::printf("check %d %.3g\n", 0, err);
    return 0;
}
