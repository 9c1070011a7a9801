// Pinocchio timing for bench/bench_c.py (not a test): the same arm built programmatically from the
// model numbers (pin_model.h, written by bench_c.py: DH placements at q = 0, revolute z joints, link
// inertias, tool frame), timing forwardKinematics + updateFramePlacement, computeFrameJacobian and
// computeGeneralizedGravity. `./bench_pin time` | `./bench_pin count NAME n` | `./bench_pin check`.
#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "pin_model.h"

using namespace pinocchio;

static volatile double sink;

static Model build(FrameIndex &tool)
{
    Model m;
    JointIndex parent = 0;
    for (int i = 0; i < 4; ++i) {
        Eigen::Matrix3d R;
        Eigen::Vector3d t, com;
        Eigen::Matrix3d I;
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
                R(r, c) = PIN_PLACEMENT[i][4 * r + c];
                I(r, c) = PIN_INERTIA[i][3 * r + c];
            }
            t(r) = PIN_PLACEMENT[i][4 * r + 3];
            com(r) = PIN_COM[i][r];
        }
        parent = m.addJoint(parent, JointModelRZ(), SE3(R, t), "joint" + std::to_string(i + 1));
        m.appendBodyToJoint(parent, Inertia(PIN_MASS[i], com, I), SE3::Identity());
    }
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) R(r, c) = PIN_TOOL[4 * r + c];
        t(r) = PIN_TOOL[4 * r + 3];
    }
    tool = m.addFrame(Frame("tool", parent, 0, SE3(R, t), OP_FRAME));
    m.gravity.linear(Eigen::Vector3d(0, 0, -PIN_G));
    return m;
}

int main(int argc, char **argv)
{
    FrameIndex tool;
    Model model = build(tool);
    Data data(model);
    std::vector<Eigen::VectorXd> qs(PIN_N, Eigen::VectorXd(4));
    for (int i = 0; i < PIN_N; ++i)
        for (int j = 0; j < 4; ++j) qs[i](j) = PIN_Q[i][j];
    Data::Matrix6x J(6, 4);
    const char *names[] = {"pin_fk_frame", "pin_frame_jacobian", "pin_gravity"};
    // the function by index, resolved once per timing loop: no per-call string (malloc/free) in the loop
    auto kind_of = [&](const char *name) {
        for (int i = 0; i < 3; ++i)
            if (!std::strcmp(name, names[i])) return i;
        return -1;
    };
    auto run = [&](int kind, int k) {
        const Eigen::VectorXd &q = qs[k % PIN_N];
        if (kind == 0) {
            forwardKinematics(model, data, q);
            updateFramePlacement(model, data, tool);
            sink += data.oMf[tool].translation()(0);
        } else if (kind == 1) {
            J.setZero();
            computeFrameJacobian(model, data, q, tool, LOCAL_WORLD_ALIGNED, J);
            sink += J(0, 0);
        } else if (kind == 2) {
            sink += computeGeneralizedGravity(model, data, q)(1);
        }
    };
    if (argc >= 2 && !std::strcmp(argv[1], "check")) {
        // tool position, base Jacobian and holding torque at the first configuration, for bench_c.py
        run(0, 0);
        const Eigen::Vector3d p = data.oMf[tool].translation();
        std::printf("p %.17g %.17g %.17g\n", p(0), p(1), p(2));
        run(1, 0);
        std::printf("J");
        for (int r = 0; r < 6; ++r)
            for (int c = 0; c < 4; ++c) std::printf(" %.17g", J(r, c));
        std::printf("\n");
        const Eigen::VectorXd g = computeGeneralizedGravity(model, data, qs[0]);
        std::printf("g %.17g %.17g %.17g %.17g\n", g(0), g(1), g(2), g(3));
        return 0;
    }
    if (argc >= 4 && !std::strcmp(argv[1], "count")) {
        long n = std::atol(argv[3]);
        const int kind = kind_of(argv[2]);
        for (long k = 0; k < n; ++k) run(kind, (int)k);
        return 0;
    }
    for (const char *name : names) {
        const int kind = kind_of(name);
        long n = 64;
        using clk = std::chrono::steady_clock;
        for (;;) {
            auto t0 = clk::now();
            for (long i = 0; i < n; ++i) run(kind, (int)i);
            if (std::chrono::duration<double>(clk::now() - t0).count() > 0.02 || n > 100000000L) break;
            n *= 2;
        }
        std::vector<double> trials;
        for (int t = 0; t < 7; ++t) {
            auto t0 = clk::now();
            for (long i = 0; i < n; ++i) run(kind, (int)i);
            trials.push_back(std::chrono::duration<double, std::nano>(clk::now() - t0).count() / (double)n);
        }
        std::sort(trials.begin(), trials.end());
        std::printf("%s %.2f\n", name, trials[3]);
    }
    return 0;
}
