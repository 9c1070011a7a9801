"""Helpers shared by the solver tests (test_ik.py, test_solve.py, test_tool_pointing.py). Every check
goes through the NumPy model (derive.where): a route independent of the CasADi functions the solvers use."""

import numpy as np

import derive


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
