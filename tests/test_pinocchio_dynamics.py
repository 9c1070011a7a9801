"""Rigid-body dynamics (SymPy RNEA, derive.numeric.dynamics) against Pinocchio's rnea/crba/aba on the
generated URDF, >= 1000 random in-limit states per arm (the right arm: its own mirrored model data in
both routes). Independent routes: the URDF carries COM inertias converted from the document's
frame-origin tensors; the SymPy route uses the frame-origin tensors directly."""

import numpy as np
import pytest

from derive.numeric import dynamics as nd
from tests.conftest import random_q
from tests.pinocchio_support import build, full_q

pin = pytest.importorskip("pinocchio", reason="pin (Pinocchio) is a test dependency: pip install -e '.[test]'")

N = 1000
PAYLOAD = 0.35


def _states(arm, seed):
    rng = np.random.default_rng(seed)
    return random_q(arm, N, seed), rng.uniform(-3, 3, (N, 4)), rng.uniform(-10, 10, (N, 4))


def test_rnea_crba_aba(arm, payload=PAYLOAD):
    """With a payload (tests/test_dynamics_c.py covers the C at payload 0 for M)."""
    model, data, idx = build(arm, payload)
    q, qd, qdd = _states(arm, 51)
    tau = nd.inverse_dynamics(q, qd, qdd, arm, payload)
    m = nd.mass_matrix(q, arm, payload)
    acc = nd.forward_dynamics(q, qd, tau, arm, payload)
    e_tau = e_m = e_acc = 0.0
    reduced = _reduced(model, full_q(model, idx, q[0]))
    for k in range(N):
        qq, v, a = full_q(model, idx, q[k]), np.zeros(model.nv), np.zeros(model.nv)
        v[idx[:4]], a[idx[:4]] = qd[k], qdd[k]
        e_tau = max(e_tau, np.abs(pin.rnea(model, data, qq, v, a)[idx[:4]] - tau[k]).max())
        mp = pin.crba(model, data, qq, pin.Convention.WORLD)
        mp = np.triu(mp) + np.triu(mp, 1).T
        e_m = max(e_m, np.abs(mp[np.ix_(idx[:4], idx[:4])] - m[k]).max())
        full_tau = np.zeros(model.nv)
        full_tau[idx[:4]] = tau[k]
        e_acc = max(e_acc, np.abs(_reduced_aba(reduced, idx, qq, v, full_tau) - qdd[k]).max())
        e_acc = max(e_acc, np.abs(acc[k] - qdd[k]).max())
    assert e_tau <= 1e-10, e_tau
    assert e_m <= 1e-10, e_m
    assert e_acc <= 1e-10, e_acc


def _reduced(model, qq):
    """The model with the (massless) finger joints locked, its data, and the arm joints' q indices."""
    lock = [model.getJointId(n) for n in model.names if "finger" in n]
    red = pin.buildReducedModel(model, lock, qq)
    names = [n for n in red.names if n.endswith(("_pan_joint", "_tilt_joint", "_roll_joint", "_elbow_joint"))]
    return red, red.createData(), [red.joints[red.getJointId(n)].idx_q for n in names]


def _reduced_aba(reduced, idx, qq, v, tau):
    """Pinocchio aba on the arm joints (fingers locked: aba needs every joint to carry inertia)."""
    red, data, ridx = reduced
    qr, vr, tr = np.zeros(red.nq), np.zeros(red.nv), np.zeros(red.nv)
    qr[ridx], vr[ridx], tr[ridx] = qq[idx[:4]], v[idx[:4]], tau[idx[:4]]
    return pin.aba(red, data, qr, vr, tr)[ridx]


def test_bias_is_rnea_at_zero_acceleration_and_gravity_at_rest(arm):
    import derive

    q, qd, _ = _states(arm, 52)
    np.testing.assert_allclose(nd.bias(q, 0 * qd, arm, PAYLOAD), derive.gravity_torque(q, arm, PAYLOAD), atol=1e-12)
    np.testing.assert_allclose(nd.bias(q, qd, arm), nd.inverse_dynamics(q, qd, 0 * qd, arm), atol=1e-12)
