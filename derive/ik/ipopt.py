"""Shared plumbing of the IPOPT-based solvers (derive.ik.position, derive.ik.solve_pose, derive.ik.tool_pointing).

Solver options, one bounded IPOPT run, the joint-limit arrays, q0 validation and the JSON
conversion of result dataclasses. Angles in rad (document DH joint convention), lengths in m.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from derive.model.parse import ArmModel
from derive.symbolic.arms import resolve
from derive.numeric.api import as_joint_array

#: IPOPT options shared by every problem: silent, tight tolerances (the problems are small and smooth).
OPTIONS = {
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "print_time": False,
    "ipopt.tol": 1e-12,
    "ipopt.constr_viol_tol": 1e-12,
    "ipopt.acceptable_tol": 1e-9,
    "ipopt.max_iter": 100,
}
#: The NLP solvers of the seeded one-solve route (derive.ik.position): IPOPT, or CasADi's SQP method
#: with its dense active-set QP solver qrqp (no interior-point overhead: the problems have 4 variables).
SOLVERS = ("ipopt", "sqpmethod")
#: sqpmethod options: silent, exact Hessian, tolerances as tight as IPOPT's above.
SQP_OPTIONS = {
    "qpsol": "qrqp",
    "qpsol_options": {"print_iter": False, "print_header": False, "print_info": False, "error_on_fail": False},
    "print_header": False,
    "print_iteration": False,
    "print_status": False,
    "print_time": False,
    "tol_pr": 1e-12,
    "tol_du": 1e-12,
    "max_iter": 50,
    "error_on_fail": False,
}


def check_solver(solver: object) -> str:
    """``solver`` if it is one of SOLVERS; ValueError naming solver otherwise."""
    if not isinstance(solver, str) or solver not in SOLVERS:
        raise ValueError(f"solver must be one of {SOLVERS}, got {solver!r}")
    return solver


def nlp_options(solver: str) -> dict[str, Any]:
    """CasADi nlpsol options of ``solver`` (one of SOLVERS)."""
    return dict(OPTIONS) if check_solver(solver) == "ipopt" else dict(SQP_OPTIONS)


def limits(arm: str | ArmModel) -> tuple[np.ndarray, np.ndarray]:
    """(q_min, q_max) of ``arm`` as float arrays (4,), rad, document DH joint convention."""
    m = resolve(arm)
    return np.array(m.q_min, dtype=float), np.array(m.q_max, dtype=float)


def run(solver: ca.Function, x0: np.ndarray, p: np.ndarray, lb: np.ndarray, ub: np.ndarray, **g) -> tuple[np.ndarray, int, str]:  # type: ignore[no-untyped-def]
    """One IPOPT solve from ``x0`` with parameters ``p`` and bounds lb <= x <= ub (same units as x,
    here rad); ``g`` passes lbg/ubg. Returns (x clipped to the bounds, iterations, return status)."""
    sol = solver(x0=x0, p=p, lbx=lb, ubx=ub, **g)
    stats = solver.stats()
    x = np.clip(np.array(sol["x"], dtype=float).ravel(), lb, ub)
    return x, int(stats.get("iter_count", 0)), str(stats.get("return_status", ""))


def check_q0(q0: object) -> np.ndarray | None:
    """``q0`` (4,) joint angles in rad as a float array, or None when q0 is None.
    Raises ValueError (naming q0) for a non-finite value or a shape other than (4,)."""
    if q0 is None:
        return None
    a, single = as_joint_array(q0, "q0")
    if not single:
        raise ValueError(f"q0 must have shape (4,), got {np.shape(q0)}")
    return a[0]


def jsonable(d: dict[str, Any]) -> dict[str, Any]:
    """``d`` (from dataclasses.asdict) with NumPy arrays as lists, NumPy scalars as Python scalars and
    tuples as lists; values keep their units (rad, m, s)."""
    out: dict[str, Any] = {}
    for k, v in d.items():
        if isinstance(v, np.ndarray):
            out[k] = v.tolist()
        elif isinstance(v, (np.floating, np.integer, np.bool_)):
            out[k] = v.item()
        elif isinstance(v, tuple):
            out[k] = list(v)
        else:
            out[k] = v
    return out
