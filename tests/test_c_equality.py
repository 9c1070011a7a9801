"""The generated C (via derive.native.cbridge) equals the NumPy/SymPy model at 10,000 random configurations
per function and arm: double to 1e-12 (m, rad, N*m to 1e-10), float within stated bounds.

Float bounds (single precision, unit roundoff u = 2^-24 = 6e-8): the inputs are rounded to float
first and the reference is evaluated in double on those rounded inputs, so only the C float
arithmetic is measured. FK/WHERE/Jacobian entries are sums of about 10 products of sines/cosines
(each with ~1 ulp error) and lengths <= 0.6 m: error <= ~20 u * 1 ~ 1e-6; bound 1e-5 (m or unitless).
Gravity: |tau| <= ~15 N*m built from ~25 terms of size <= 5 N*m: ~25 * 5 * 2u ~ 2e-5; bound 1e-4 N*m.
Pointing: angles from atan2/acos of O(1) arguments, acos ill-conditioned only near the pan axis
(targets are kept at rho >= 0.15 m): bound 1e-5 rad.
"""

from __future__ import annotations

import numpy as np
import pytest

import derive
from derive.native import cbridge

N = 10_000
FLOAT_BOUND = {"fk": 1e-5, "where": 1e-5, "jacobian": 1e-5, "jacobian_tool": 1e-5, "gravity": 1e-4, "point": 1e-5}


def wide_q(arm: str, n: int, seed: int) -> np.ndarray:
    """Joint vectors in the limits widened by 1 rad (the C computes for any finite q)."""
    m = derive.load_model(arm)
    return np.random.default_rng(seed).uniform(np.array(m.q_min) - 1.0, np.array(m.q_max) + 1.0, (n, 4))


def pointing_targets(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    rho = rng.uniform(0.15, 0.8, n)
    phi = rng.uniform(-np.pi, np.pi, n)
    return np.stack([rho * np.cos(phi), rho * np.sin(phi), rng.uniform(-0.8, 0.8, n)], axis=1)


def _reference(name: str, q: np.ndarray, arm: str, payload: np.ndarray | None = None) -> np.ndarray:
    if name == "fk":
        return derive.fk(q, arm)
    if name == "where":
        return derive.where(q, arm)
    if name == "jacobian":
        return derive.jacobian(q, arm, "base")
    if name == "jacobian_tool":
        return derive.jacobian(q, arm, "tool")
    raise KeyError(name)


def _c_matrix(lib: cbridge.CLib, name: str, q: np.ndarray, arm: str) -> tuple[np.ndarray, np.ndarray]:
    if name.startswith("jacobian"):
        return lib.jacobian(q, arm, "tool" if name == "jacobian_tool" else "base")
    return getattr(lib, name)(q, arm)


@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("name", ["fk", "where", "jacobian", "jacobian_tool"])
def test_kinematics_equal_model(arm: str, name: str, precision: str) -> None:
    lib = cbridge.load(precision)
    q = wide_q(arm, N, seed=11).astype(lib.dtype)
    out, status = _c_matrix(lib, name, q, arm)
    assert np.all(status == 0)
    assert np.all(np.isfinite(out))
    err = np.abs(out.astype(float) - _reference(name, q.astype(float), arm)).max()
    bound = 1e-12 if precision == "double" else FLOAT_BOUND[name]
    assert err <= bound, f"{name} {arm} {precision}: max error {err:.3g} > {bound}"


@pytest.mark.parametrize("precision", ["double", "float"])
def test_gravity_equals_model(arm: str, precision: str) -> None:
    lib = cbridge.load(precision)
    q = wide_q(arm, N, seed=12).astype(lib.dtype)
    payload = np.random.default_rng(3).uniform(0.0, 2.0, N).astype(lib.dtype)
    tau, status = lib.gravity(q, arm, payload)
    assert np.all(status == 0)
    qd, pd = q.astype(float), payload.astype(float)
    # derive.gravity_torque takes one payload per call: group rows by payload value (all distinct),
    # so compare against the linear decomposition tau(q, m) = tau(q, 0) + m * (tau(q, 1) - tau(q, 0)),
    # which holds exactly because the payload enters the potential linearly.
    t0 = derive.gravity_torque(qd, arm, 0.0)
    t1 = derive.gravity_torque(qd, arm, 1.0)
    ref = t0 + pd[:, None] * (t1 - t0)
    err = np.abs(tau.astype(float) - ref).max()
    bound = 1e-10 if precision == "double" else FLOAT_BOUND["gravity"]
    assert err <= bound, f"gravity {arm} {precision}: max error {err:.3g} N*m > {bound}"
    # spot check the linear decomposition itself against a direct call with that payload
    direct = derive.gravity_torque(qd[:50], arm, float(pd[0]))
    assert np.allclose(direct[0], ref[0], atol=1e-12)


@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("solution", [1, 2])
def test_point_equals_model(arm: str, solution: int, precision: str) -> None:
    lib = cbridge.load(precision)
    targets = pointing_targets(N, seed=13).astype(lib.dtype)
    out, status = lib.point(targets, arm, solution)
    assert np.all(status == 0)
    ref = derive.point(targets.astype(float), arm, solution)
    diff = np.angle(np.exp(1j * (out.astype(float) - ref)))  # pan is wrapped: compare modulo 2 pi
    err = np.abs(diff).max()
    bound = 1e-12 if precision == "double" else FLOAT_BOUND["point"]
    assert err <= bound, f"point {arm} sol {solution} {precision}: max error {err:.3g} rad > {bound}"


def test_point_aims_frame2_y_axis(arm: str) -> None:
    """Independent route: with (pan, tilt) from C, the y_2 axis of 0_2T (from the SymPy chain) passes
    through the target."""
    from derive.symbolic import kinematics as kin
    from derive.numeric.api import compile_matrix
    from derive.symbolic.symbols import Q

    t02 = compile_matrix(kin.base_transforms(arm)[1], tuple(Q), arm)
    targets = pointing_targets(500, seed=14)
    lib = cbridge.load("double")
    for solution in (1, 2):
        pt, status = lib.point(targets, arm, solution)
        assert np.all(status == 0)
        z = np.zeros(len(pt))
        t = t02(pt[:, 0], pt[:, 1], z, z)
        ray = targets - t[:, :3, 3]
        y2 = t[:, :3, 1]
        along = np.einsum("ij,ij->i", ray, y2)
        perp = np.linalg.norm(ray - along[:, None] * y2, axis=1)
        assert perp.max() < 1e-12 and np.all(along > 0)


def test_check_limits(arm: str) -> None:
    m = derive.load_model(arm)
    q = wide_q(arm, N, seed=15)
    inside = np.all((q >= np.array(m.q_min)) & (q <= np.array(m.q_max)), axis=1)
    status = cbridge.load("double").check_limits(q, arm)
    assert np.array_equal(status == 0, inside) and set(np.unique(status)) <= {0, 3}
    edges = np.array([m.q_min, m.q_max])
    assert np.all(cbridge.load("double").check_limits(edges, arm) == 0)


@pytest.mark.parametrize("precision", ["double", "float"])
def test_check_limits_one_ulp_out(arm: str, precision: str) -> None:
    """Each joint one ulp (of the precision) beyond either limit of the model is out, the limit itself
    in: ade_check_limits is "within [q_min, q_max], bounds included" with no tolerance."""
    m = derive.load_model(arm)
    dt = np.float64 if precision == "double" else np.float32
    lo, hi = np.array(m.q_min, dtype=dt), np.array(m.q_max, dtype=dt)
    mid = ((lo.astype(float) + hi.astype(float)) / 2).astype(dt)
    rows, want = [], []
    for j in range(4):
        for limit, outward in ((lo[j], dt(-np.inf)), (hi[j], dt(np.inf))):
            for value, ok in ((limit, True), (np.nextafter(limit, outward), False)):
                q = mid.copy()
                q[j] = value
                rows.append(q)
                want.append(0 if ok else 3)
    lib = cbridge.load(precision)
    # the float build's limits are the model's rounded to float: compare with those (the C constants' type)
    assert list(lib.check_limits(np.array(rows, dtype=float), arm)) == want
