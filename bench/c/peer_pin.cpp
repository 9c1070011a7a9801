// Pinocchio peer for bench/c/bench_all.cpp (not a test): the same arm built programmatically from the
// model numbers (as bench_pin.cpp did): forwardKinematics + updateFramePlacement of the tool frame,
// computeFrameJacobian (LOCAL_WORLD_ALIGNED: base axes, at the tool origin) and
// computeGeneralizedGravity. The frame index is looked up once; no allocation per call.
#include "peers.h"

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <memory>
#include <string>

using namespace pinocchio;

namespace {

struct Pin {
    Model model;
    std::unique_ptr<Data> data;
    FrameIndex tool = 0;
    Eigen::VectorXd q = Eigen::VectorXd::Zero(4), v = Eigen::VectorXd::Zero(4), a = Eigen::VectorXd::Zero(4);
    Data::Matrix6x J = Data::Matrix6x::Zero(6, 4);
};

Pin *P = nullptr;

void load(const double q[4]) {
    for (int j = 0; j < 4; ++j) P->q(j) = q[j];
}

}  // namespace

extern "C" void pin_init(const double *place, const double *tool, const double *mass, const double *com,
                         const double *inertia, double g) {
    P = new Pin();
    Model &m = P->model;
    JointIndex parent = 0;
    for (int i = 0; i < 4; ++i) {
        Eigen::Matrix3d R, I;
        Eigen::Vector3d t, c;
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 3; ++k) {
                R(r, k) = place[16 * i + 4 * r + k];
                I(r, k) = inertia[9 * i + 3 * r + k];
            }
            t(r) = place[16 * i + 4 * r + 3];
            c(r) = com[3 * i + r];
        }
        parent = m.addJoint(parent, JointModelRZ(), SE3(R, t), "joint" + std::to_string(i + 1));
        m.appendBodyToJoint(parent, Inertia(mass[i], c, I), SE3::Identity());
    }
    Eigen::Matrix3d R;
    Eigen::Vector3d t;
    for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) R(r, k) = tool[4 * r + k];
        t(r) = tool[4 * r + 3];
    }
    P->tool = m.addFrame(Frame("tool", parent, 0, SE3(R, t), OP_FRAME));
    m.gravity.linear(Eigen::Vector3d(0, 0, -g));
    P->data.reset(new Data(m));
}

extern "C" void pin_where(const double q[4], double p[3]) {
    load(q);
    forwardKinematics(P->model, *P->data, P->q);
    updateFramePlacement(P->model, *P->data, P->tool);
    const Eigen::Vector3d &t = P->data->oMf[P->tool].translation();
    p[0] = t(0);
    p[1] = t(1);
    p[2] = t(2);
}

extern "C" void pin_jacobian(const double q[4], double J[24]) {
    load(q);
    P->J.setZero();
    computeFrameJacobian(P->model, *P->data, P->q, P->tool, LOCAL_WORLD_ALIGNED, P->J);
    for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 4; ++c) J[4 * r + c] = P->J(r, c);
}

// the URDF model of pin_rnea (built once; Eigen vectors preallocated: no allocation per call)
struct PinUrdf {
    Model model;
    std::unique_ptr<Data> data;
    Eigen::VectorXd q = Eigen::VectorXd::Zero(4), v = Eigen::VectorXd::Zero(4), a = Eigen::VectorXd::Zero(4);
};
PinUrdf *U = nullptr;

extern "C" void pin_init_urdf(const char *urdf_path, const char *finger_upper, const char *finger_lower, double g) {
    U = new PinUrdf();
    Model full;
    pinocchio::urdf::buildModel(urdf_path, full);
    std::vector<JointIndex> lock = {full.getJointId(finger_upper), full.getJointId(finger_lower)};
    U->model = buildReducedModel(full, lock, neutral(full));
    U->model.gravity.linear(Eigen::Vector3d(0, 0, -g));
    U->data.reset(new Data(U->model));
}

extern "C" void pin_rnea(const double q[4], const double qd[4], const double qdd[4], double tau[4]) {
    for (int j = 0; j < 4; ++j) {
        U->q(j) = q[j];
        U->v(j) = qd[j];
        U->a(j) = qdd[j];
    }
    const Eigen::VectorXd &t = rnea(U->model, *U->data, U->q, U->v, U->a);
    for (int j = 0; j < 4; ++j) tau[j] = t(j);
}

extern "C" void pin_gravity(const double q[4], double tau[4]) {
    load(q);
    const Eigen::VectorXd &g = computeGeneralizedGravity(P->model, *P->data, P->q);
    for (int j = 0; j < 4; ++j) tau[j] = g(j);
}
