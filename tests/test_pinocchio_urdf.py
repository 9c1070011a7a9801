"""Pinocchio on the generated URDFs against derive (independent routes: Pinocchio's own parser and
spatial algebra vs the SymPy derivation): tool placement, frame Jacobian, gravity, >= 1000 random
in-limit configurations per arm."""

import numpy as np
import pytest

import derive
from tests.conftest import random_q
from tests.pinocchio_support import build, full_q

pin = pytest.importorskip("pinocchio", reason="pin (Pinocchio) is a test dependency: pip install -e '.[test]'")

N = 1000


def _finger_angles(model_arm, n, seed):
    m = derive.load_model(model_arm)
    rng = np.random.default_rng(seed)
    return rng.uniform(m.gripper_min, m.gripper_max, (n, 2))


def test_tool_placement_and_jacobian(arm):
    model, data, idx = build(arm)
    tool = model.getFrameId(f"{arm}_tool")
    qs = random_q(arm, N, seed=41)
    fingers = _finger_angles(arm, N, 42)
    where, jac = derive.where(qs, arm), derive.jacobian(qs, arm)
    pos_err = jac_err = 0.0
    for k in range(N):
        q = full_q(model, idx, qs[k], fingers[k])
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        pos_err = max(pos_err, np.abs(data.oMf[tool].homogeneous - where[k]).max())
        pin.computeJointJacobians(model, data, q)
        j = pin.getFrameJacobian(model, data, tool, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:, idx[:4]]
        jac_err = max(jac_err, np.abs(j - jac[k]).max())
    assert pos_err <= 1e-12, pos_err
    assert jac_err <= 1e-10, jac_err


@pytest.mark.parametrize("moving_fingers", [False, True])
def test_gravity(arm, moving_fingers):
    model, data, idx = build(arm)
    qs = random_q(arm, N, seed=43)
    fingers = _finger_angles(arm, N, 44) if moving_fingers else np.zeros((N, 2))
    tau = derive.gravity_torque(qs, arm)
    err = 0.0
    for k in range(N):
        g = pin.computeGeneralizedGravity(model, data, full_q(model, idx, qs[k], fingers[k]))
        err = max(err, np.abs(g[idx[:4]] - tau[k]).max())
        assert np.abs(g[idx[4:]]).max() <= 1e-12  # massless finger links: no load on the finger joints
    assert err <= 1e-10, err


def test_gravity_with_payload(arm):
    model, data, idx = build(arm, payload_kg=0.7)
    qs = random_q(arm, 200, seed=45)
    tau = derive.gravity_torque(qs, arm, payload_kg=0.7)
    err = max(np.abs(pin.computeGeneralizedGravity(model, data, full_q(model, idx, q))[idx[:4]] - t).max() for q, t in zip(qs, tau))
    assert err <= 1e-10, err


def test_two_arm_description_places_each_arm_on_its_mount():
    from derive.emit.urdf import MOUNT_Y_M, render_both

    model = pin.buildModelFromXML(render_both())
    data = model.createData()
    qs = {a: random_q(a, 50, seed=46 + i) for i, a in enumerate(("left", "right"))}
    for k in range(50):
        q = np.zeros(model.nq)
        for a in ("left", "right"):
            for i, n in enumerate(("pan", "tilt", "roll", "elbow")):
                q[model.joints[model.getJointId(f"{a}_{n}_joint")].idx_q] = qs[a][k, i]
        pin.framesForwardKinematics(model, data, q)
        for a, sign in (("left", 1.0), ("right", -1.0)):
            mount = np.eye(4)
            mount[1, 3] = sign * MOUNT_Y_M
            got = data.oMf[model.getFrameId(f"{a}_tool")].homogeneous
            np.testing.assert_allclose(got, mount @ derive.where(qs[a][k], a), atol=1e-12)
