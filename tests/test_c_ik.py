"""ade_ik (generated C, via derive.native.cbridge): success rate on reachable targets, limits, closeness to
the seed, unreachable and bad-input statuses with untouched outputs."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

import derive
from derive.native import cbridge

N = 10_000
OK, E_ARG, E_NONFINITE, E_UNREACHABLE = 0, 1, 2, 4
SENTINEL = 12345.0


def _problem(arm: str, n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q_true, target = tool origin of q_true by the NumPy model, random in-limit seed)."""
    m = derive.load_model(arm)
    rng = np.random.default_rng(seed)
    q_true = rng.uniform(m.q_min, m.q_max, (n, 4))
    seeds = rng.uniform(m.q_min, m.q_max, (n, 4))
    return q_true, derive.where(q_true, arm)[:, :3, 3], seeds


def _in_limits(arm: str, q: np.ndarray) -> np.ndarray:
    """Within the limits as the C sees them (limits rounded to q's precision)."""
    m = derive.load_model(arm)
    lo, hi = np.array(m.q_min, dtype=q.dtype), np.array(m.q_max, dtype=q.dtype)
    return np.all((q >= lo) & (q <= hi), axis=1)


def test_ik_reaches_reachable_targets(arm: str) -> None:
    q_true, targets, seeds = _problem(arm, N, seed=21)
    q, err, status = cbridge.load("double").ik(targets, seeds, arm)
    # independent check of the reported error with the NumPy model
    true_err = np.linalg.norm(derive.where(q, arm)[:, :3, 3] - targets, axis=1)
    ok = (status == OK) & (true_err <= 1e-9) & _in_limits(arm, q)
    assert ok.mean() >= 0.9999, f"{arm}: success {ok.mean():.5f}, failures at rows {np.where(~ok)[0][:10]}"
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(err))
    assert np.all(np.abs(err[status == OK] - true_err[status == OK]) < 1e-12)
    # closeness to the seed: never farther than the configuration that generated the target, apart
    # from rare cases where the bounded pan search misses a better branch segment
    cost = ((q - seeds) ** 2).sum(axis=1)
    cost_true = ((q_true - seeds) ** 2).sum(axis=1)
    worse = cost > cost_true + 1e-6
    assert worse.mean() < 0.02, f"{arm}: {worse.mean():.4f} of the solutions are farther from the seed than q_true"


def test_ik_seed_solution_is_kept(arm: str) -> None:
    """A seed that already solves the target is (nearly) returned unchanged."""
    q_true, targets, _ = _problem(arm, 500, seed=22)
    q, err, status = cbridge.load("double").ik(targets, q_true, arm)
    assert np.all(status == OK)
    assert np.abs(q - q_true).max() < 1e-4


def test_ik_float_build(arm: str) -> None:
    lib = cbridge.load("float")
    _, targets, seeds = _problem(arm, 2000, seed=23)
    t32, s32 = targets.astype(np.float32), seeds.astype(np.float32)
    q, err, status = lib.ik(t32, s32, arm)
    true_err = np.linalg.norm(derive.where(q.astype(float), arm)[:, :3, 3] - t32.astype(float), axis=1)
    ok = (status == OK) & (true_err <= 1e-5) & _in_limits(arm, q)
    assert ok.mean() >= 0.999


def test_ik_unreachable(arm: str) -> None:
    """Targets beyond reach: ADE_E_UNREACHABLE, q_out in limits, *pos_err_m its true distance, and
    no farther than the target's distance minus the maximum reach from the base (a lower bound)."""
    rng = np.random.default_rng(24)
    d = rng.normal(size=(200, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    targets = d * rng.uniform(1.0, 3.0, (200, 1))
    m = derive.load_model(arm)
    seeds = rng.uniform(m.q_min, m.q_max, (200, 4))
    q, err, status = cbridge.load("double").ik(targets, seeds, arm)
    assert np.all(status == E_UNREACHABLE)
    assert np.all(_in_limits(arm, q))
    true_err = np.linalg.norm(derive.where(q, arm)[:, :3, 3] - targets, axis=1)
    assert np.allclose(err, true_err, atol=1e-12)
    reach = np.linalg.norm(derive.where(np.random.default_rng(0).uniform(m.q_min, m.q_max, (20000, 4)), arm)[:, :3, 3], axis=1).max()
    assert np.all(err >= np.linalg.norm(targets, axis=1) - reach - 1e-3)
    # closest found: within a few mm of the sampled lower bound for targets straight out
    assert np.median(err - (np.linalg.norm(targets, axis=1) - reach)) < 0.2


@pytest.mark.parametrize("bad", ["target", "seed"])
def test_ik_nonfinite_untouched(arm: str, bad: str) -> None:
    lib = cbridge.CLib("double", fill=SENTINEL)
    _, targets, seeds = _problem(arm, 6, seed=25)
    values = [np.nan, np.inf, -np.inf]
    for i, v in enumerate(values):
        (targets if bad == "target" else seeds)[i, i % 3] = v
    q, err, status = lib.ik(targets, seeds, arm)
    assert np.all(status[:3] == E_NONFINITE) and np.all(status[3:] == OK)
    assert np.all(q[:3] == SENTINEL) and np.all(err[:3] == SENTINEL)


def test_ik_bad_arm_and_null(arm: str) -> None:
    lib = cbridge.CLib("double", fill=SENTINEL)
    _, targets, seeds = _problem(arm, 2, seed=26)
    q, err, status = lib.ik(targets, seeds, 7)
    assert np.all(status == E_ARG) and np.all(q == SENTINEL)
    f = lib._lib.ade_ik
    f.argtypes = [ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    t, s = np.ascontiguousarray(targets[0]), np.ascontiguousarray(seeds[0])
    out, e = np.full(4, SENTINEL), np.full(1, SENTINEL)
    args = [t.ctypes.data, s.ctypes.data, out.ctypes.data, e.ctypes.data]
    for k in range(4):
        call = list(args)
        call[k] = None
        assert f(cbridge.ARM_ID[arm], *call) == E_ARG
    assert np.all(out == SENTINEL) and e[0] == SENTINEL
    assert f(cbridge.ARM_ID[arm], *args) == OK


def test_ik_seed_outside_limits(arm: str) -> None:
    """The seed is only a preference: seeds outside the limits (by up to 2 rad) still give in-limit solutions."""
    _, targets, _ = _problem(arm, 1000, seed=27)
    m = derive.load_model(arm)
    seeds = np.random.default_rng(28).uniform(np.array(m.q_min) - 2.0, np.array(m.q_max) + 2.0, (1000, 4))
    q, err, status = cbridge.load("double").ik(targets, seeds, arm)
    ok = (status == OK) & (err <= 1e-9) & _in_limits(arm, q)
    assert ok.mean() >= 0.999


@pytest.mark.parametrize("precision", ["double", "float"])
def test_ik_absurd_targets_stay_finite(arm: str, precision: str) -> None:
    """Finite but absurd targets (up to the largest finite value): ADE_E_UNREACHABLE, finite in-limit
    q_out, and a distance that is finite and at least |target| - reach (capped at the largest finite value)."""
    lib = cbridge.load(precision)
    big = float(np.finfo(lib.dtype).max)
    targets = np.array([[1e5, 2e5, -3e5], [big / 2, 0, 0], [-big, big, big], [1e3, -1e3, 1e3]], dtype=lib.dtype)
    q, err, status = lib.ik(targets, np.zeros((4, 4)), arm)
    assert np.all(status == E_UNREACHABLE)
    assert np.all(np.isfinite(q)) and np.all(np.isfinite(err)) and np.all(_in_limits(arm, q))
    t = targets.astype(float)
    scale = np.abs(t).max(axis=1)
    with np.errstate(over="ignore"):
        norms = scale * np.linalg.norm(t / scale[:, None], axis=1)  # overflow-free, inf beyond the range
    finite = norms < big  # beyond, the distance is capped at the largest finite value
    assert np.all(err[finite] >= norms[finite] * (1 - 1e-6) - 0.7)
    assert np.all(err[~finite] == lib.dtype(big))
