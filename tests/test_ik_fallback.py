"""derive.solve_ik's fallback: when the seeded solve misses, the multistart runs and its result says so.

The seeded route (the compiled search's closed-form seed, then one SQP solve) succeeds on every target
the other tests draw, so they never reach the fallback. Here the seed is made to miss on purpose: the
compiled search returns a singular posture as if it were the answer (the stretched arm at q = 0, where
no Gauss-Newton step can shorten the reach) and the seeded solver does not move from it. The target is
reachable, so the multistart must reach it, and report which start won and how many it tried.
"""

from __future__ import annotations

import numpy as np
import pytest

import derive
from derive.ik import position

STRETCHED = np.zeros(4)  # theta4 = 0: the elbow straight, a singular posture of the position Jacobian


class _StuckSolver:
    """A stand-in for the seeded NLP solver that returns its start unchanged, as a solver that fails."""

    def __call__(self, x0, **_):
        return {"x": np.asarray(x0, dtype=float)}

    def stats(self):
        return {"iter_count": 3, "return_status": "Maximum_Iterations_Exceeded"}


def _target(arm: str) -> np.ndarray:
    """A reachable target well inside the reach shell: the tool origin of an elbow bent by 60 deg."""
    return derive.where(np.radians([20.0, 40.0, 10.0, 60.0]), arm)[:3, 3]


@pytest.fixture
def seed_misses(monkeypatch):
    """The compiled search returns the stretched posture with status ADE_OK; the seeded solve is stuck."""
    def wrong_seed(targets, arm, seeds):
        n = len(targets)
        return np.tile(STRETCHED, (n, 1)), np.zeros(n), np.zeros(n, dtype=int)

    monkeypatch.setattr(position, "closed_form", wrong_seed)
    monkeypatch.setattr(position, "_seeded_problem", lambda arm, solver: _StuckSolver())


def test_the_planted_seed_does_miss(arm, seed_misses):
    """The premise: from that seed the seeded route alone (solve + polish) does not reach the target."""
    pb = position._problems(arm)
    target = _target(arm)
    params = np.concatenate([target, position.REST_POSTURE])
    cand = position._exact_from(pb, STRETCHED, params, target, "closed-form", _StuckSolver())
    assert cand[1] > 1e-3  # millimetres to centimetres off: a miss, not round-off


def test_a_seeded_solve_that_misses_falls_back_to_the_multistart(arm, seed_misses):
    target = _target(arm)
    r = derive.solve_ik(target, arm)
    assert r.success and r.position_error_m <= position.POSITION_TOL
    assert np.linalg.norm(derive.where(r.q, arm)[:3, 3] - target) <= 1e-8  # judged by the NumPy model
    assert r.starts_tried > 1, "the multistart did not run"
    assert r.start != "closed-form" or r.starts_tried > 1
    assert r.start in {"rest", "closed-form", "analytic1", "analytic2", "analytic3", "analytic4"} \
        or r.start.startswith(("seed", "closest:")), r.start


def test_a_search_that_finds_nothing_falls_back_too(arm, monkeypatch):
    """The compiled search reports no in-limit solution (status ADE_E_UNREACHABLE) for a reachable target:
    no seeded solve, the multistart answers."""
    def nothing(targets, arm, seeds):
        n = len(targets)
        return np.tile(STRETCHED, (n, 1)), np.full(n, 0.2), np.full(n, 4, dtype=int)

    monkeypatch.setattr(position, "closed_form", nothing)
    r = derive.solve_ik(_target(arm), arm)
    assert r.success and r.starts_tried > 1 and r.start != "closed-form-only"


def test_the_seeded_route_is_taken_when_it_succeeds(arm):
    """Without the planted failure the same target is answered by the one seeded solve."""
    r = derive.solve_ik(_target(arm), arm)
    assert r.success and r.start == "closed-form" and r.starts_tried == 1


def test_total_iterations_is_the_sum_over_every_solver_run(arm, seed_misses, monkeypatch):
    """IKResult.total_iterations counts every IPOPT run of the multistart (the seeded attempt before it
    is not one of its starts), tallied here independently by wrapping the runner; the winning start's
    own count is one of those runs'."""
    runs = []
    real_run = position.run

    def counting_run(solver, *args, **kwargs):
        out = real_run(solver, *args, **kwargs)
        if not isinstance(solver, _StuckSolver):
            runs.append(out[1])
        return out

    monkeypatch.setattr(position, "run", counting_run)
    r = derive.solve_ik(_target(arm), arm)
    assert r.success and len(runs) >= 2
    assert r.total_iterations == sum(runs)
    assert r.iterations in runs
