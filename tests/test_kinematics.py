"""Kinematics: independent routes agree (plain DH products, finite differences, symbolic identities)."""

import numpy as np
import pytest
import sympy as sp

import derive
from derive.symbolic import algebra
from derive.symbolic import kinematics
from derive.symbolic.arms import load_model
from tests.conftest import random_q


def dh_numpy(alpha, a, theta, d):
    """Craig's modified DH, written independently of derive.symbolic.kinematics."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])


def fk_plain(q, arm):
    m = load_model(arm)
    t = np.eye(4)
    for row, qi in zip(m.dh, q):
        a, d = row.a.evaluate(m.distances), row.d.evaluate(m.distances)
        t = t @ dh_numpy(row.alpha, a, row.theta_offset + qi, d)
    return t


def tool_numpy(arm):
    f = load_model(arm).frames["tool"]
    t = np.eye(4)
    t[:3, :3] = f.rotation
    t[:3, 3] = f.origin
    return t


def test_fk_matches_plain_dh_product(arm):
    q = random_q(arm, 200, seed=1)
    ours = derive.fk(q, arm)
    for qi, t in zip(q, ours):
        np.testing.assert_allclose(t, fk_plain(qi, arm), atol=1e-13)


def test_where_is_fk_times_tool(arm):
    q = random_q(arm, 50, seed=2)
    np.testing.assert_allclose(derive.where(q, arm), derive.fk(q, arm) @ tool_numpy(arm), atol=1e-13)


def test_where_station(arm):
    q = random_q(arm, 5, seed=3)
    station = fk_plain(np.array([0.3, 0.1, -0.2, 0.4]), arm)
    expect = np.linalg.inv(station) @ derive.where(q, arm)
    np.testing.assert_allclose(derive.where(q, arm, station=station), expect, atol=1e-12)


def _fd_jacobian_base(q, arm, h=1e-6):
    """Central differences of WHERE: v = dp/dq; w from skew(dR/dq R^T)."""
    cols = []
    for i in range(4):
        dq = np.zeros(4)
        dq[i] = h
        tp, tm = derive.where(q + dq, arm), derive.where(q - dq, arm)
        t0 = derive.where(q, arm)
        v = (tp[:3, 3] - tm[:3, 3]) / (2 * h)
        w = ((tp[:3, :3] - tm[:3, :3]) / (2 * h)) @ t0[:3, :3].T
        cols.append(np.concatenate([v, [w[2, 1], w[0, 2], w[1, 0]]]))
    return np.array(cols).T


def test_jacobian_base_vs_finite_differences(arm):
    for q in random_q(arm, 100, seed=4):
        np.testing.assert_allclose(derive.jacobian(q, arm), _fd_jacobian_base(q, arm), atol=1e-7)


def test_jacobian_tool_vs_finite_differences(arm):
    for q in random_q(arm, 100, seed=5):
        fd = _fd_jacobian_base(q, arm)
        r = derive.where(q, arm)[:3, :3]
        expect = np.vstack([r.T @ fd[3:], r.T @ fd[:3]])  # document rows: (w; v) in the tool frame
        np.testing.assert_allclose(derive.jacobian(q, arm, frame="tool"), expect, atol=1e-7)


def test_symbolic_jacobian_equals_derivative_of_where(arm):
    diff = kinematics.jacobian_base(arm) - kinematics.jacobian_from_where(arm)
    assert all(algebra.is_zero(e) for e in diff)


def test_canonical_form_detects_differences():
    t1, t2 = sp.symbols("theta1 theta2", real=True)
    assert algebra.is_zero(sp.sin(t1) ** 2 + sp.cos(t1) ** 2 - 1)
    assert algebra.is_zero(sp.sin(t1 + t2) - sp.sin(t1) * sp.cos(t2) - sp.cos(t1) * sp.sin(t2))
    assert not algebra.is_zero(sp.sin(t1) ** 2 - sp.cos(t1) ** 2)


def test_roll_axis_passes_through_frame2_origin(arm):
    """Structure used by the IK: distance frame-2 origin -> tool depends on theta4 only."""
    t02 = kinematics.base_transforms(arm)[1]
    p = kinematics.where(arm)[:3, 3] - t02[:3, 3]
    dist2 = algebra.to_trig(algebra.canonical(p.dot(p)))
    q = sp.symbols("theta1:5", real=True)
    assert not dist2.has(q[0]) and not dist2.has(q[1]) and not dist2.has(q[2])
    assert dist2.has(q[3])


@pytest.mark.parametrize("fn", [derive.fk, derive.where, derive.jacobian, derive.gravity_torque])
def test_batch_equals_single(fn, arm):
    q = random_q(arm, 20, seed=6)
    batch = fn(q, arm)
    for qi, b in zip(q, batch):
        np.testing.assert_array_equal(fn(qi, arm), b)


@pytest.mark.parametrize("fn", [derive.fk, derive.where, derive.jacobian, derive.gravity_torque])
@pytest.mark.parametrize(
    "bad, message",
    [
        (np.zeros(3), "shape"),
        (np.zeros((2, 5)), "shape"),
        (np.zeros((2, 2, 4)), "shape"),
        (np.array([0.0, np.nan, 0.0, 0.0]), "non-finite"),
        (np.array([[0.0, 0.0, np.inf, 0.0]]), "non-finite"),
    ],
)
def test_bad_input_raises(fn, bad, message):
    with pytest.raises(ValueError, match=message):
        fn(bad)


def test_bad_options_raise():
    with pytest.raises(ValueError, match="frame"):
        derive.jacobian(np.zeros(4), frame="world")
    with pytest.raises(ValueError, match="arm"):
        derive.fk(np.zeros(4), arm="centre")
    with pytest.raises(ValueError, match="payload"):
        derive.gravity_torque(np.zeros(4), payload_kg=float("nan"))
    with pytest.raises(ValueError, match="station"):
        derive.where(np.zeros(4), station=np.eye(3))


def test_symbolic_where_in_station_is_the_inverse_station_times_where(arm):
    """derive.symbolic.kinematics.where_in_station (Craig's S_TT = (B_ST)^-1 0_TT) evaluated at the model's
    numbers and a few q equals NumPy's inverse of the station times the plain DH product and tool frame."""
    from derive.symbolic.symbols import Q, parameter_values

    station = fk_plain(np.array([0.3, 0.1, -0.2, 0.4]), arm)  # a rotation and a translation, both generic
    expr = kinematics.where_in_station(arm, sp.Matrix(station)).subs(parameter_values(load_model(arm)))
    f = sp.lambdify(Q, expr, "numpy")
    for q in random_q(arm, 3, seed=7):
        expect = np.linalg.inv(station) @ fk_plain(q, arm) @ tool_numpy(arm)
        np.testing.assert_allclose(np.array(f(*q), dtype=float), expect, atol=1e-12)
