"""Helpers shared by the solver tests (test_ik.py, test_solve.py, test_tool_pointing.py, test_c_ik_boundary.py)
and the IK benchmarks (bench/bench_ik_boundary.py, bench/bench_c.py: no pytest import here). Every check
goes through the NumPy model (derive.where): a route independent of the CasADi functions the solvers use."""

import numpy as np

import derive


OK = 0
N_SET = 1500  # per arm and set here; bench/bench_ik_boundary.py runs >= 20k
TOL = {"double": 1e-9, "float": 1e-5}
#: rad: a solution counts as farther from the seed than q_true only beyond this joint-distance margin.
#: float: 1e-4 rad moves the tool by ~30 um, the scale of the float tolerance (1e-5 m) over the arm's
#: lever arms (0.3 m): below it, "closer" is within the float solution's own freedom.
CLOSE_EPS = {"double": 1e-6, "float": 1e-4}


def limits(arm: str) -> tuple[np.ndarray, np.ndarray]:
    """(q_min, q_max) of ``arm``, rad."""
    m = derive.load_model(arm)
    return np.array(m.q_min), np.array(m.q_max)


def position(q: np.ndarray, arm: str) -> np.ndarray:
    """Tool origin p_T(q) (..., 3), base frame, m, for q (..., 4) in rad."""
    return derive.where(q, arm)[..., :3, 3]


def pointable_targets(arm: str, n: int, seed: int) -> np.ndarray:
    """Targets (n, 3) (base frame, m) on the +x_T ray of random straight-arm postures, 0.3 to 1.5 m
    from the tool origin."""
    rng = np.random.default_rng(seed)
    lb, ub = limits(arm)
    pan_tilt = rng.uniform(lb[:2] + 0.05, ub[:2] - 0.05, (n, 2))
    t = derive.where(np.c_[pan_tilt, np.zeros((n, 2))], arm)
    return t[:, :3, 3] + rng.uniform(0.3, 1.5, (n, 1)) * t[:, :3, 0]


def run_cli(argv: list[str], capsys) -> tuple[int, object]:  # type: ignore[no-untyped-def]
    """derive.cli.main(argv): (exit code, captured stdout/stderr)."""
    from derive.cli import main

    rc = main(argv)
    return rc, capsys.readouterr()


def boundary_sets(arm: str, n: int, seed: int) -> dict[str, np.ndarray]:
    """q_true (n, 4) per set: 'at1'..'at3' (k random joints exactly at a random limit), 'near' (one
    joint within 1e-6 rad inside a limit), 'elbow' (theta4 exactly at either limit)."""
    lo, hi = limits(arm)
    rng = np.random.default_rng(seed)
    out = {}
    for k in (1, 2, 3):
        q = rng.uniform(lo, hi, (n, 4))
        for row in q:
            for j in rng.choice(4, k, replace=False):
                row[j] = lo[j] if rng.random() < 0.5 else hi[j]
        out[f"at{k}"] = q
    q = rng.uniform(lo, hi, (n, 4))
    j = rng.integers(0, 4, n)
    inside = rng.uniform(0.0, 1e-6, n)
    low = rng.random(n) < 0.5
    q[np.arange(n), j] = np.where(low, lo[j] + inside, hi[j] - inside)
    out["near"] = q
    q = rng.uniform(lo, hi, (n, 4))
    q[:, 3] = np.where(rng.random(n) < 0.5, lo[3], hi[3])
    out["elbow"] = q
    return out
