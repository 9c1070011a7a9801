"""Craig's SOLVE: the joint angles whose tool frame best matches a desired one (CasADi + IPOPT).

All quantities are in the base frame (= station), metres and radians, document DH joint convention;
the tool frame is 0_TT = WHERE(q) (derive.where), its model from :mod:`derive.ik.casadi_model`.

A desired tool frame T* = (R*, p*) generally has no exact solution with 4 joints. The metric
minimised within the joint limits is

    cost(q) = w_p ||p_T(q) - p*||^2 + w_R (3 - trace(R*^T R(q)))
            = w_p ||dp||^2 + w_R 1/2 ||R - R*||_F^2 = w_p ||dp||^2 + 2 w_R (1 - cos phi),

phi = the angle of the rotation R*^T R. Defaults w_p = 1 m^-2, w_R = 0.01 (an orientation error
of 1 rad costs about as much as 0.1 m of position error). Both residuals (m, rad) are reported and
``attainable`` says whether both are below their tolerances. Warm starts reuse the position IK's
(derive.ik.position): first the closed-form C search for p* (closest to q0, else to the rest posture;
shipped model only), so that an attainable pose is usually one IPOPT solve; then, only when that does
not attain the pose, q0, the rest posture, the simplified-IK branches and fixed spread seeds.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from functools import lru_cache
from typing import Any, Iterator

import casadi as ca
import numpy as np

from derive.model.parse import ArmModel
from derive.symbolic.arms import resolve
from derive.numeric import inputs
from derive.ik.ipopt import OPTIONS, check_q0, jsonable, limits, run
from derive.ik.casadi_model import where_function
from derive.ik.position import REST_POSTURE, analytic_starts, closed_form

#: Default SOLVE weights (w_p in m^-2, w_R dimensionless) and attainability tolerances (m, rad).
SOLVE_WEIGHTS = (1.0, 0.01)
#: Largest weight accepted: beyond it the cost of a target far out of reach overflows the double range.
MAX_WEIGHT = 1e6
SOLVE_TOL = (1e-8, 1e-8)


@dataclass
class SolveResult:
    """Result of :func:`solve` (Craig's SOLVE). q in rad (inside the limits); residuals in m (|p_T - p*|,
    base frame) and rad (angle of R*^T R, in [0, pi]); cost as in the module docstring (dimensionless
    with w_p in m^-2); weights = (w_p, w_R); time in s; pose = T_goal (4x4, base frame, m);
    start: the warm start that won ("q0", "rest", "analytic<k>", "seed<k>")."""

    q: np.ndarray
    attainable: bool
    position_error_m: float
    orientation_error_rad: float
    cost: float
    weights: tuple[float, float]
    iterations: int
    solve_time_s: float
    start: str
    arm: str
    pose: np.ndarray

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (arrays and tuples as lists; units as in the fields: rad, m, s)."""
        return jsonable(asdict(self))


@lru_cache(maxsize=None)
def _solve_problem(arm: str) -> tuple[ca.Function, ca.Function]:
    """Build (once per arm) the IPOPT problem min cost(q) with parameters (goal, w), goal = R* row-major
    (9) then p* (3, m, base frame), w = (w_p m^-2, w_R), and the residual function (q, goal, w) ->
    (r, dr/dq) with |r|^2 = cost, used by the Gauss-Newton polish. q in rad."""
    q = ca.SX.sym("q", 4)
    goal = ca.SX.sym("goal", 12)  # R* row-major (9) then p* (3)
    w = ca.SX.sym("w", 2)
    t = where_function(arm)(q)
    r_star = ca.reshape(goal[:9], 3, 3).T
    dp = t[:3, 3] - goal[9:]
    dr = t[:3, :3] - r_star
    cost = w[0] * ca.sumsqr(dp) + w[1] * 0.5 * ca.sumsqr(dr)
    solver = ca.nlpsol(f"solve_{resolve(arm).arm}", "ipopt", {"x": q, "p": ca.vertcat(goal, w), "f": cost}, OPTIONS)
    resid = ca.vertcat(ca.sqrt(w[0]) * dp, ca.sqrt(w[1] / 2) * ca.reshape(dr, 9, 1))
    gn = ca.Function(f"solve_resid_{resolve(arm).arm}", [q, goal, w], [resid, ca.jacobian(resid, q)])
    return solver, gn


def _check_pose(t_goal: object) -> np.ndarray:
    """``t_goal`` as a float (4, 4) rigid transform (base frame, m; 16 numbers are read row-major) whose
    translation is within MAX_TARGET_M. Raises ValueError (naming T_goal) otherwise."""
    t = inputs.rigid_transform(t_goal, "T_goal")
    inputs.bounded_targets(t[None, :3, 3], "T_goal translation")
    return t


def rotation_angle(r_a: np.ndarray, r_b: np.ndarray) -> float:
    """Angle (rad, in [0, pi], unsigned) of the rotation r_a^T r_b between two 3x3 rotation matrices
    expressed in the same frame; atan2 of the sine and cosine parts, so accurate for small angles."""
    m = r_a.T @ r_b
    s = 0.5 * np.linalg.norm([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    c = 0.5 * (np.trace(m) - 1.0)
    return float(np.arctan2(s, c))


def solve(
    T_goal: object,
    arm: str | ArmModel = "left",
    weights: tuple[float, float] = SOLVE_WEIGHTS,
    q0: object = None,
    tol: tuple[float, float] = SOLVE_TOL,
) -> SolveResult:
    """Craig's SOLVE: joint angles (rad) whose tool frame best matches ``T_goal`` (4x4, base frame, m).

    Minimises w_p ||p - p*||^2 + w_R (3 - trace(R*^T R)) within the joint limits (module docstring),
    each IPOPT result polished by Gauss-Newton. Starts, in order: the closed-form C search for p*
    (shipped model), q0 (if given), the rest posture, the simplified-IK branches for p*, six fixed
    spread seeds; the search stops at the first start that
    attains the pose, else the lowest cost wins. attainable: position residual <= tol[0] (m) and
    orientation residual (angle of R*^T R) <= tol[1] (rad). weights = (w_p in m^-2, w_R), both in (0, MAX_WEIGHT].
    Raises ValueError for a non-finite or non-rigid T_goal (also accepted: 16 numbers, row-major).
    """
    arm = resolve(arm)
    t = _check_pose(T_goal)  # every input is checked before the problem is built
    w = _pair(weights, "weights", lambda x, name: inputs.positive_scalar(x, name, MAX_WEIGHT))
    tol = _pair(tol, "tol", inputs.positive_scalar)
    q_init = check_q0(q0)
    _solve_problem(arm)  # built once per arm, outside the timing
    start_time = time.perf_counter()
    solver, gn = _solve_problem(arm)
    goal = np.concatenate([t[:3, :3].ravel(), t[:3, 3]])
    p = np.concatenate([goal, w])
    lb, ub = limits(arm)
    best, total = None, 0
    for name, x0 in _solve_starts(t[:3, 3], arm, q_init):
        q, iters, _ = run(solver, x0, p, lb, ub)
        q = _gauss_newton(gn, q, goal, np.array(w), lb, ub)
        total += iters
        cost = _cost(gn, q, goal, w)
        if best is None or cost < best[1]:
            best = (q, cost, name, *_residuals(q, t, arm))
        if best[3] <= tol[0] and best[4] <= tol[1]:
            break
    q, cost, name, pe, oe = best
    return SolveResult(q, bool(pe <= tol[0] and oe <= tol[1]), pe, oe, cost, w, total, time.perf_counter() - start_time, name, arm.arm, t)


def _pair(v: object, name: str, check) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """Two numbers (a tuple or list), each checked by ``check(x, name)``; ValueError naming ``name``."""
    if isinstance(v, (str, bytes)) or not hasattr(v, "__len__") or len(v) != 2:  # type: ignore[arg-type]
        raise ValueError(f"{name} must be two numbers, got {v!r}")
    return check(v[0], f"{name}[0]"), check(v[1], f"{name}[1]")  # type: ignore[index]


def _solve_starts(p_star: np.ndarray, arm: ArmModel, q0: np.ndarray | None) -> Iterator[tuple[str, np.ndarray]]:
    """SOLVE's warm starts (name, q (4,) rad), in order, each computed only when the previous ones did
    not attain the pose: the closed-form C search for p_star (3,) (base frame, m) closest to q0 or the
    rest posture (shipped model, when it finds an in-limit solution), q0 clipped to the limits (if
    given), the rest posture, the simplified-IK branches for p_star, six fixed in-limit seeds."""
    lb, ub = limits(arm)
    ref = np.array(REST_POSTURE) if q0 is None else q0
    seed = closed_form(p_star[None, :], arm, ref[None, :])
    if seed is not None and seed[2][0] == 0:
        yield "closed-form", seed[0][0]
    if q0 is not None:
        yield "q0", np.clip(q0, lb, ub)
    yield "rest", np.array(REST_POSTURE)
    yield from analytic_starts(p_star, arm)
    rng = np.random.default_rng(12345)  # fixed, so the result is deterministic
    for k in range(6):
        yield f"seed{k}", rng.uniform(lb, ub)


def _cost(gn: ca.Function, q: np.ndarray, goal: np.ndarray, w: tuple[float, float]) -> float:
    """SOLVE cost w_p |dp|^2 + w_R 1/2 |R - R*|_F^2 at q (rad), goal and w as in :func:`_solve_problem`."""
    r = np.array(gn(q, goal, w)[0], dtype=float).ravel()
    return float(r @ r)


def _gauss_newton(gn: ca.Function, q: np.ndarray, goal: np.ndarray, w: np.ndarray, lb: np.ndarray, ub: np.ndarray) -> np.ndarray:
    """Gauss-Newton polish of a SOLVE result q (rad; steps kept only while the cost decreases, clipped to
    the limits lb, ub in rad): converges quadratically when the residual is zero, i.e. for an
    attainable pose."""
    cost = _cost(gn, q, goal, w)
    for _ in range(8):
        r, j = (np.array(v, dtype=float) for v in gn(q, goal, w))
        cand = np.clip(q + np.linalg.lstsq(j, -r.ravel(), rcond=None)[0], lb, ub)
        c = _cost(gn, cand, goal, w)
        if c >= cost:
            break
        q, cost = cand, c
    return q


def _residuals(q: np.ndarray, t: np.ndarray, arm: str) -> tuple[float, float]:
    """(|p_T(q) - p*| in m, angle of R*^T R(q) in rad) for q (rad) against the goal t (4x4, base frame)."""
    tq = np.array(where_function(arm)(q), dtype=float)
    return float(np.linalg.norm(tq[:3, 3] - t[:3, 3])), rotation_angle(t[:3, :3], tq[:3, :3])
