"""ade_ik at the joint limits (generated C via derive.native.cbridge), judged by the NumPy model
(derive.where), independently of the solver's own flag: boundary target sets (1-3 joints exactly at
a limit, within 1e-6 rad of one, the elbow at either extreme), the issue's repro, float honesty
(ADE_OK means a true error <= ADE_IK_TOL_M measured in double) and closeness to the seed."""

from __future__ import annotations

import numpy as np
import pytest

import derive
from derive.native import cbridge

from tests.ik_support import CLOSE_EPS, N_SET, OK, TOL, boundary_sets
from tests.ik_support import limits as _limits


def _solve(arm: str, precision: str, targets: np.ndarray, seeds: np.ndarray):
    lib = cbridge.load(precision)
    t, s = targets.astype(lib.dtype), seeds.astype(lib.dtype)
    q, err, status = lib.ik(t, s, arm)
    q64 = q.astype(float)
    true_err = np.linalg.norm(derive.where(q64, arm)[:, :3, 3] - t.astype(float), axis=1)
    lo, hi = _limits(arm)
    in_lim = np.all((q >= lo.astype(lib.dtype)) & (q <= hi.astype(lib.dtype)), axis=1)
    return q64, s.astype(float), status, true_err, in_lim


def _farther(q: np.ndarray, q_true: np.ndarray, seeds: np.ndarray, precision: str) -> np.ndarray:
    d = np.linalg.norm(q - seeds, axis=1)
    d_true = np.linalg.norm(q_true - seeds, axis=1)
    return d > d_true + CLOSE_EPS[precision]


@pytest.mark.parametrize("precision", ["double", "float"])
def test_boundary_sets_all_reached(arm: str, precision: str) -> None:
    """Every boundary target is reachable (its q_true is in limits): every call returns ADE_OK with a
    true error within the tolerance and q_out within the limits."""
    lo, hi = _limits(arm)
    far = []
    for i, (name, q_true) in enumerate(boundary_sets(arm, N_SET, seed=31).items()):
        targets = derive.where(q_true, arm)[:, :3, 3]
        seeds = np.random.default_rng(40 + i).uniform(lo, hi, q_true.shape)
        q, s, status, true_err, in_lim = _solve(arm, precision, targets, seeds)
        ok = (status == OK) & (true_err <= TOL[precision]) & in_lim
        assert ok.all(), f"{arm} {precision} {name}: {np.sum(~ok)} misses, rows {np.where(~ok)[0][:8]}, errors {true_err[~ok][:4]}"
        far.append(_farther(q, q_true, s, precision))
    if precision == "double":  # float closeness at the limits: see test_closeness_random_and_tracking
        share = np.concatenate(far).mean()
        assert share <= 0.005, f"{arm}: {share:.4f} of the boundary solutions are farther from the seed than q_true"


def test_issue_repro_isolated_point() -> None:
    """Left arm, three joints at limits: the solution set is an isolated point (seed 0)."""
    q_true = np.array([-0.5804552976252461, -np.pi / 2, np.pi / 2, 1.3962634015954636])
    target = derive.where(q_true, "left")[:3, 3]
    for precision in ("double", "float"):
        q, _, status, true_err, in_lim = _solve("left", precision, target[None], np.zeros((1, 4)))
        assert status[0] == OK and true_err[0] <= TOL[precision] and in_lim[0], (precision, q, true_err)


def _o2(arm: str, t1: np.ndarray) -> np.ndarray:
    """Frame-2 origin in the base frame (on the pan axis' offset circle): the tool point's distance
    to it depends on theta4 only. Found from the model: the point of frame 4's chain whose distance to
    the tool does not change with theta2 and theta3 (checked below)."""
    from derive.emit.codegen import ik_structure
    from derive.symbolic.symbols import parameter_values

    delta = float(ik_structure(arm)["delta"].subs(parameter_values(derive.load_model(arm))))
    return np.stack([-np.sin(t1) * delta, np.cos(t1) * delta, np.zeros_like(t1)], axis=1)


def test_float_ok_is_honest_beyond_max_reach() -> None:
    """Targets 0.99e-5 .. 1.01e-5 m beyond the arm's maximum reach (left arm): a float ADE_OK must
    mean a true (double) error <= 1e-5 m. The reach from O_2 (frame 2's origin, on a circle of radius
    delta about the pan axis) is R = max |p_2| over theta4; a target at frame-1 coordinates
    u = (0, delta + r cos phi, r sin phi) has its nearest O_2 at exactly that pan (u_x = 0), so with
    r = R + e it is at least e beyond reach (the theta2/theta3 limits only take more away)."""
    arm = "left"
    lo, hi = _limits(arm)
    rng = np.random.default_rng(33)
    n = 4000
    th4 = np.linspace(lo[3], hi[3], 200001)
    q = np.zeros((th4.size, 4))
    q[:, 3] = th4
    reach = np.linalg.norm(derive.where(q, arm)[:, :3, 3] - _o2(arm, q[:, 0]), axis=1).max()
    # the reach from O_2 is independent of theta2/theta3 (the structure the construction relies on)
    qr = rng.uniform(lo, hi, (50, 4))
    qr[:, 3] = th4[np.argmax(np.linalg.norm(derive.where(q, arm)[:, :3, 3] - _o2(arm, q[:, 0]), axis=1))]
    assert np.allclose(np.linalg.norm(derive.where(qr, arm)[:, :3, 3] - _o2(arm, qr[:, 0]), axis=1), reach, atol=1e-12)
    delta = _o2(arm, np.zeros(1))[0, 1]
    t1 = rng.uniform(lo[0], hi[0], n)
    phi = rng.uniform(-np.pi, np.pi, n)
    r = reach + rng.uniform(0.99e-5, 1.01e-5, n)
    u = np.stack([np.zeros(n), delta + r * np.cos(phi), r * np.sin(phi)], axis=1)
    c, s = np.cos(t1), np.sin(t1)
    targets = np.stack([c * u[:, 0] - s * u[:, 1], s * u[:, 0] + c * u[:, 1], u[:, 2]], axis=1)
    seeds = rng.uniform(lo, hi, (n, 4))
    _, _, status, true_err, _ = _solve(arm, "float", targets, seeds)
    bad = (status == OK) & (true_err > TOL["float"])
    assert not bad.any(), f"{bad.sum()} float ADE_OK with true errors up to {true_err[bad].max():.4g} m"


@pytest.mark.parametrize("precision", ["double", "float"])
def test_closeness_random_and_tracking(arm: str, precision: str) -> None:
    """Share of solutions farther from the seed than the q_true that generated the target <= 0.5 %,
    for random in-limit seeds and for tracking seeds (q_true + N(0, 0.01 rad), clipped to the limits)."""
    lo, hi = _limits(arm)
    rng = np.random.default_rng(34)
    n = 4000
    q_true = rng.uniform(lo, hi, (n, 4))
    targets = derive.where(q_true, arm)[:, :3, 3]
    for name, seeds in (("random", rng.uniform(lo, hi, (n, 4))),
                        ("tracking", np.clip(q_true + rng.normal(0.0, 0.01, (n, 4)), lo, hi))):
        q, s, status, true_err, in_lim = _solve(arm, precision, targets, seeds)
        ok = (status == OK) & (true_err <= TOL[precision]) & in_lim
        assert ok.all(), f"{name}: {np.sum(~ok)} misses"
        share = _farther(q, q_true, s, precision).mean()
        assert share <= 0.005, f"{arm} {precision} {name}: {share:.4f} farther from the seed than q_true"


@pytest.mark.parametrize("precision", ["double", "float"])
def test_closeness_from_seeds_a_step_away(arm: str, precision: str) -> None:
    """Seeds a control step or a short jump away (q_true + N(0, 0.05 rad), clipped): every call is a
    success and at most 0.5 % of the answers are farther from the seed than q_true. (The former
    start from the seed, damped least squares then curve steps, gave 1.1-1.2 % in double on this
    draw; the Gauss-Newton projection of the seed lands on the closest solution far more often.)"""
    lo, hi = _limits(arm)
    rng = np.random.default_rng(35)
    n = 4000
    q_true = rng.uniform(lo, hi, (n, 4))
    seeds = np.clip(q_true + rng.normal(0.0, 0.05, (n, 4)), lo, hi)
    q, s, status, true_err, in_lim = _solve(arm, precision, derive.where(q_true, arm)[:, :3, 3], seeds)
    ok = (status == OK) & (true_err <= TOL[precision]) & in_lim
    assert ok.all(), f"{np.sum(~ok)} misses"
    share = _farther(q, q_true, s, precision).mean()
    assert share <= 0.005, f"{arm} {precision}: {share:.4f} farther from the seed than q_true"


@pytest.mark.parametrize("precision", ["double", "float"])
def test_small_search_builds_and_solves(precision: str) -> None:
    """The search's one compile-time choice, ADE_IK_SMALL=1 (the size-optimised variant: libm atan2, no
    branch skipping, no secant curvature, no certified tracking start), built at -O2 with the
    library's warnings as errors, still reaches every boundary target of a small set."""
    extra = ("-DADE_IK_SMALL=1",)
    lib = cbridge.CLib(precision, extra=extra)
    arm = "left"
    lo, hi = _limits(arm)
    q_true = np.vstack(list(boundary_sets(arm, 60, seed=77).values()))
    targets = derive.where(q_true, arm)[:, :3, 3].astype(lib.dtype)
    seeds = np.random.default_rng(78).uniform(lo, hi, q_true.shape).astype(lib.dtype)
    q, _, status = lib.ik(targets, seeds, arm)
    true_err = np.linalg.norm(derive.where(q.astype(float), arm)[:, :3, 3] - targets.astype(float), axis=1)
    ok = (status == OK) & (true_err <= TOL[precision])
    assert ok.all(), f"{precision}: {np.sum(~ok)} of {len(ok)} missed with {extra}"
