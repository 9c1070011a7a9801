"""Optimization-based inverse kinematics, Craig's SOLVE and tool pointing (CasADi + IPOPT).

All quantities are in the base frame (= station), metres and radians, document DH joint convention.
The model comes from the SymPy expressions through :mod:`derive.casadi_model`.

Position IK (:func:`solve_ik`). The ADE arm has 4 joints for the 3 coordinates of the tool origin,
so the solutions of a reachable target form a one-parameter family (the "swivel" of the elbow
about the shoulder-tool line). The redundancy is resolved by a secondary objective:

    minimise 1/2 ||q - q_ref||^2   subject to   p_T(q) = p*,   q_min <= q <= q_max,

with q_ref = q0 when given, else the rest posture ``REST_POSTURE`` = (0, 0, 0, 0): the document's
zero position (arm hanging straight down along -z0), inside every joint limit. The position is an
equality constraint, which IPOPT meets to ~1e-15 m, and the solution is the member of the family
closest to q_ref (Euclidean norm of the joint angles in rad, unweighted). IPOPT is warm-started from
q0 (or the rest posture) and from both elbow branches of the document's simplified analytic IK
(derive.pointing.simplified_ik, clipped to the limits); the best feasible result (smallest secondary
objective) wins. When no start meets the equality, a second problem minimises 1/2 ||p_T(q) - p*||^2
within the limits from every start: its result is the closest reachable configuration; if it
reaches the target after all, the equality-constrained problem is re-solved from it.

SOLVE (:func:`solve`): a desired tool frame T* = (R*, p*) generally has no exact solution with
4 joints. The metric minimised within the limits is

    cost(q) = w_p ||p_T(q) - p*||^2 + w_R (3 - trace(R*^T R(q)))
            = w_p ||dp||^2 + w_R 1/2 ||R - R*||_F^2 = w_p ||dp||^2 + 2 w_R (1 - cos phi),

phi = the angle of the rotation R*^T R. Defaults w_p = 1 m^-2, w_R = 0.01 (an orientation error
of 1 rad costs about as much as 0.1 m of position error). Both residuals (m, rad) are reported and
``attainable`` says whether both are below their tolerances.

Tool pointing (:func:`point_tool`): the tool's approach axis is x_T, which equals y_4: it runs along
the forearm toward the fingertips (the tool origin sits 0.269 m out along y_4), so it is the
direction in which the gripper points. With the arm straight (theta3 = theta4 = 0) x_T is parallel to
the document's pointing axis y_2, but displaced from it by a3, d4 and the tool offsets; the document's
pan/tilt therefore misses by those offsets. point_tool solves pan and tilt on the full model (roll
and elbow held at given values, default 0), with the document's solution as warm start, so that
the ray from the tool origin along +x_T passes through the target.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from typing import Any

import casadi as ca
import numpy as np
import sympy as sp

from derive.casadi_model import matrix_function, where_function
from derive.model import check_arm, load_model
from derive.numeric import as_joint_array, as_target_array, point
from derive.pointing import TARGET, frame2_offset, pointing, simplified_ik

#: Rest posture used as q_ref when no q0 is given (rad): the document's zero position, arm hanging
#: straight down; inside the joint limits of both arms.
REST_POSTURE = (0.0, 0.0, 0.0, 0.0)
#: A result counts as reaching its target when the tool origin is within this distance (m).
POSITION_TOL = 1e-8
#: Default SOLVE weights (w_p in m^-2, w_R dimensionless) and attainability tolerances (m, rad).
SOLVE_WEIGHTS = (1.0, 0.01)
SOLVE_TOL = (1e-8, 1e-8)
#: Tool pointing counts as achieved when the angle between x_T and the target ray is below this (rad).
POINTING_TOL = 1e-6

_IPOPT = {
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "print_time": False,
    "ipopt.tol": 1e-12,
    "ipopt.constr_viol_tol": 1e-12,
    "ipopt.acceptable_tol": 1e-9,
    "ipopt.max_iter": 100,
}


@dataclass
class IKResult:
    """Result of :func:`solve_ik`. q in rad (inside the limits), errors in m, time in s.

    success: the tool origin reaches the target within ``tol`` (m). For an unreachable target, q is
    the closest reachable configuration found and position_error_m its distance to the target.
    start: which warm start produced q ("q0", "rest", "analytic1".."analytic4", "seed<k>", or "closest:<start>"
    when the result came from the closest-point problem). objective: 1/2 ||q - q_ref||^2 (rad^2).
    iterations: IPOPT iterations of the winning start; total_iterations: over every start tried.
    status: IPOPT's return status for the winning start; reached: p_T(q) (m).
    """

    q: np.ndarray
    success: bool
    position_error_m: float
    iterations: int
    solve_time_s: float
    start: str
    target: np.ndarray
    arm: str
    objective: float
    q_ref: np.ndarray
    starts_tried: int
    status: str
    reached: np.ndarray = field(default_factory=lambda: np.zeros(3))
    total_iterations: int = 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (arrays as lists)."""
        return _jsonable(asdict(self))


@dataclass
class SolveResult:
    """Result of :func:`solve` (Craig's SOLVE). q in rad; residuals in m and rad (angle of R*^T R)."""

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
        return _jsonable(asdict(self))


@dataclass
class PointResult:
    """Result of :func:`point_tool`. q = (pan, tilt, roll, elbow) in rad; angles in rad.

    angular_error_rad: angle between x_T and the ray from the tool origin to the target.
    document_error_rad: the same angle for the document's pan/tilt (the warm start) on the full model
    (NaN when the document's pointing has no solution). start: "document1"/"document2" (warm start),
    "grid<k>", prefixed "closest:" when the exact pointing failed and the misalignment was minimised.
    """

    q: np.ndarray
    success: bool
    angular_error_rad: float
    document_error_rad: float
    iterations: int
    solve_time_s: float
    start: str
    arm: str
    target: np.ndarray

    def to_dict(self) -> dict[str, Any]:
        return _jsonable(asdict(self))


def _jsonable(d: dict[str, Any]) -> dict[str, Any]:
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


# ---------------------------------------------------------------------------------------------
# Problem construction (once per arm)


@dataclass(frozen=True)
class _Problems:
    exact: ca.Function  # min 1/2|q - q_ref|^2  s.t. p(q) = p*
    closest: ca.Function  # min 1/2|p(q) - p*|^2
    position: ca.Function  # q -> p_T (3x1)
    position_jac: ca.Function  # q -> d p_T / dq (3x4)
    lb: np.ndarray
    ub: np.ndarray


def _limits(arm: str) -> tuple[np.ndarray, np.ndarray]:
    m = load_model(arm)
    return np.array(m.q_min, dtype=float), np.array(m.q_max, dtype=float)


@lru_cache(maxsize=None)
def _problems(arm: str) -> _Problems:
    check_arm(arm)
    q = ca.SX.sym("q", 4)
    target = ca.SX.sym("target", 3)
    q_ref = ca.SX.sym("q_ref", 4)
    pos = where_function(arm)(q)[:3, 3]
    params = ca.vertcat(target, q_ref)
    exact = ca.nlpsol(
        f"ik_exact_{arm}", "ipopt", {"x": q, "p": params, "f": 0.5 * ca.sumsqr(q - q_ref), "g": pos - target}, _IPOPT
    )
    closest = ca.nlpsol(f"ik_closest_{arm}", "ipopt", {"x": q, "p": target, "f": 0.5 * ca.sumsqr(pos - target)}, _IPOPT)
    lb, ub = _limits(arm)
    return _Problems(
        exact,
        closest,
        ca.Function("p", [q], [pos]),
        ca.Function("dp", [q], [ca.jacobian(pos, q)]),
        lb,
        ub,
    )


def _other_shoulder(arm: str, expr: sp.Matrix) -> sp.Matrix:
    """``expr`` (built on pointing solution 1) rewritten on pointing solution 2: the two solutions
    differ only in the signs of acos(delta / rho) in the pan and of sqrt(rho^2 - delta^2) in the tilt."""
    xa, ya, za = TARGET
    delta = frame2_offset(arm)
    rho = sp.sqrt(xa**2 + ya**2)
    h = sp.sqrt(rho**2 - delta**2)
    swap = {sp.acos(delta / rho): -sp.acos(delta / rho), sp.atan2(-h, -za): sp.atan2(h, -za)}
    out = expr.xreplace(swap)
    pan2, tilt2 = pointing(arm)[2]
    if out[0] != pan2 or not out.has(tilt2) or out.has(sp.atan2(-h, -za)):
        raise ValueError("simplified IK: could not rewrite it on pointing solution 2")
    return out


_BRANCHES = ((1, 1), (1, 2), (2, 1), (2, 2))  # (pointing solution, elbow branch) of analytic1..4


@lru_cache(maxsize=None)
def _analytic(arm: str) -> ca.Function:
    """target (3,) -> 4x4, row k-1 = start "analytic<k>": the document's simplified IK (elbow branch
    1 or 2) on pointing solution 1 or 2 (_BRANCHES), every acos argument clamped to [-1, 1]: beyond
    the simplified model's reach it gives the stretched (or folded) arm aimed at the target, not NaN."""
    rows = []
    for shoulder, solution in _BRANCHES:
        expr = sp.Matrix(simplified_ik(arm)[solution])
        if shoulder == 2:
            expr = _other_shoulder(arm, expr)
        rows.append(expr.T)
    expr = sp.Matrix.vstack(*rows).replace(sp.acos, lambda a: sp.acos(sp.Max(-1, sp.Min(1, a))))
    return matrix_function("simplified_ik", expr, TARGET, arm)


@lru_cache(maxsize=None)
def spread_seeds(arm: str, n: int = 12) -> np.ndarray:
    """Fixed quasi-uniform in-limit joint vectors (n, 4), rad: fall-back starts (deterministic)."""
    lb, ub = _limits(arm)
    return np.random.default_rng(20120122).uniform(lb, ub, (n, 4))


def analytic_starts(target: np.ndarray, arm: str) -> list[tuple[str, np.ndarray]]:
    """Warm starts from the document's simplified IK at ``target`` (3,), clipped to the limits:
    "analytic1"/"analytic2" = its two elbow branches (on pointing solution 1, as the document does),
    "analytic3"/"analytic4" = the same branches on pointing solution 2 (the other shoulder
    configuration, which reaches targets above the shoulder with the pan inside its limits).
    Starts that are undefined (target on the pan axis) or duplicates are left out."""
    lb, ub = _limits(arm)
    table = np.array(_analytic(arm)(target), dtype=float)
    out: list[tuple[str, np.ndarray]] = []
    for k, q in enumerate(table, start=1):
        if np.all(np.isfinite(q)):
            q = np.clip(q, lb, ub)
            if not any(np.allclose(q, o, atol=1e-9) for _, o in out):
                out.append((f"analytic{k}", q))
    return out


def _run(solver: ca.Function, x0: np.ndarray, p: np.ndarray, lb: np.ndarray, ub: np.ndarray, **g) -> tuple[np.ndarray, int, str]:  # type: ignore[no-untyped-def]
    sol = solver(x0=x0, p=p, lbx=lb, ubx=ub, **g)
    stats = solver.stats()
    x = np.clip(np.array(sol["x"], dtype=float).ravel(), lb, ub)
    return x, int(stats.get("iter_count", 0)), str(stats.get("return_status", ""))


def _polish(pb: _Problems, q: np.ndarray, target: np.ndarray, steps: int = 5) -> np.ndarray:
    """A few minimum-norm Gauss-Newton steps on p(q) = p*, kept only while they reduce the error
    and stay inside the limits (drives a converged solution to machine precision)."""
    err = _err(pb, q, target)
    for _ in range(steps):
        if err < 1e-14:
            break
        r = np.array(pb.position(q), dtype=float).ravel() - target
        dq = np.linalg.lstsq(np.array(pb.position_jac(q), dtype=float), -r, rcond=None)[0]
        cand = np.clip(q + dq, pb.lb, pb.ub)
        e = _err(pb, cand, target)
        if e >= err:
            break
        q, err = cand, e
    return q


def _err(pb: _Problems, q: np.ndarray, target: np.ndarray) -> float:
    return float(np.linalg.norm(np.array(pb.position(q), dtype=float).ravel() - target))


# ---------------------------------------------------------------------------------------------
# Position IK


def _check_q0(q0: object, arm: str) -> np.ndarray | None:
    if q0 is None:
        return None
    a, single = as_joint_array(q0, "q0")
    if not single:
        raise ValueError(f"q0 must have shape (4,), got {np.shape(q0)}")
    return a[0]


def solve_ik(
    target_xyz: object,
    arm: str = "left",
    q0: object = None,
    tol: float = POSITION_TOL,
    progress: bool = False,
) -> IKResult | list[IKResult]:
    """Joint angles (rad) placing the tool origin at ``target_xyz`` (base frame, m).

    target_xyz (3,) -> IKResult; (N, 3) -> list of IKResult (q0 then (4,) or (N, 4)).
    q0: preferred posture (rad), used as warm start and as q_ref of the secondary objective
    1/2 ||q - q_ref||^2; default q_ref = REST_POSTURE. tol: success threshold on the position
    error (m). Raises ValueError for a non-finite or wrongly shaped target or q0, or an unknown arm.
    """
    check_arm(arm)
    targets, single = as_target_array(target_xyz)
    if not single:
        return solve_ik_batch(targets, arm, q0=q0, tol=tol, progress=progress)
    return _solve_one(targets[0], arm, _check_q0(q0, arm), tol)


def solve_ik_batch(
    targets: object, arm: str = "left", q0: object = None, tol: float = POSITION_TOL, progress: bool = False
) -> list[IKResult]:
    """:func:`solve_ik` for each row of ``targets`` (N, 3); q0 None, (4,) or (N, 4).
    progress=True shows a tqdm progress bar (on stderr)."""
    check_arm(arm)
    pts, _ = as_target_array(targets, "targets")
    seeds: list[np.ndarray | None] = [None] * len(pts)
    if q0 is not None:
        a, one = as_joint_array(q0, "q0")
        if not one and len(a) != len(pts):
            raise ValueError(f"q0 must have shape (4,) or ({len(pts)}, 4), got {a.shape}")
        seeds = [a[0] if one else a[i] for i in range(len(pts))]
    rows = range(len(pts))
    if progress:
        from tqdm import tqdm

        rows = tqdm(rows, desc=f"ik {arm}", unit="target")
    return [_solve_one(pts[i], arm, seeds[i], tol) for i in rows]


def _solve_one(target: np.ndarray, arm: str, q0: np.ndarray | None, tol: float) -> IKResult:
    pb = _problems(arm)  # built once per arm, outside the timing
    start_time = time.perf_counter()
    q_ref = np.array(REST_POSTURE) if q0 is None else q0
    starts = [("rest" if q0 is None else "q0", np.clip(q_ref, pb.lb, pb.ub))] + analytic_starts(target, arm)
    params = np.concatenate([target, q_ref])
    best, total_iter = _best_exact(pb, starts, params, target, tol)
    n_starts = len(starts)
    if best is None:
        best, extra, n_starts = _fallback(pb, arm, starts, params, target, tol)
        total_iter += extra
    q, err, obj, iters, name, status = best
    return IKResult(
        q=q,
        success=bool(err <= tol),
        position_error_m=err,
        iterations=iters,
        solve_time_s=time.perf_counter() - start_time,
        start=name,
        target=target.copy(),
        arm=arm,
        objective=obj,
        q_ref=np.array(q_ref, dtype=float),
        starts_tried=n_starts,
        status=status,
        reached=np.array(pb.position(q), dtype=float).ravel(),
        total_iterations=total_iter,
    )


def _best_exact(pb: _Problems, starts: list, params: np.ndarray, target: np.ndarray, tol: float) -> tuple:  # type: ignore[type-arg]
    """Equality-constrained solve from each start; the feasible result nearest q_ref (or None)."""
    best, total = None, 0
    for name, x0 in starts:
        cand = _exact_from(pb, x0, params, target, name)
        total += cand[3]
        if cand[1] <= tol and (best is None or cand[2] < best[2] - 1e-12):  # ties: the earlier start
            best = cand
    return best, total


def _exact_from(pb: _Problems, x0: np.ndarray, params: np.ndarray, target: np.ndarray, name: str) -> tuple:  # type: ignore[type-arg]
    q, iters, status = _run(pb.exact, x0, params, pb.lb, pb.ub, lbg=0.0, ubg=0.0)
    q = _polish(pb, q, target)
    return q, _err(pb, q, target), 0.5 * float(np.sum((q - params[3:]) ** 2)), iters, name, status


def _fallback(pb: _Problems, arm: str, starts: list, params: np.ndarray, target: np.ndarray, tol: float) -> tuple:  # type: ignore[type-arg]
    """No primary start met the equality. 1) closest point from the primary starts, re-solved exactly
    when it (nearly) reaches; 2) unless the target is clearly out of reach (> 1 cm), the equality from
    the spread seeds; 3) closest point from the seeds too, re-solved exactly if it reaches. Returns
    (result, iterations, starts tried); the result is the closest configuration if all fail."""
    seeds = [(f"seed{k}", s) for k, s in enumerate(spread_seeds(arm))]
    near, total = _closest(pb, starts, params, target)
    again, it = _exact_if_near(pb, near, params, target, tol)
    total += it
    if again is not None:
        return again, total, len(starts)
    if near[1] < 1e-2:
        best, it = _best_exact(pb, seeds, params, target, tol)
        total += it
        if best is not None:
            return best, total, len(starts) + len(seeds)
    far, it = _closest(pb, seeds, params, target)
    total += it
    near = far if far[1] < near[1] else near
    again, it = _exact_if_near(pb, near, params, target, tol)
    return (again if again is not None else near), total + it, len(starts) + len(seeds)


def _exact_if_near(pb: _Problems, near: tuple, params: np.ndarray, target: np.ndarray, tol: float) -> tuple:  # type: ignore[type-arg]
    if near[1] >= 1e-4:
        return None, 0
    again = _exact_from(pb, near[0], params, target, near[4])
    return (again if again[1] <= tol else None), again[3]


def _closest(pb: _Problems, starts: list, params: np.ndarray, target: np.ndarray) -> tuple:  # type: ignore[type-arg]
    """min 1/2 |p(q) - p*|^2 within the limits from each start: (the closest result, iterations)."""
    best, total = None, 0
    for name, x0 in starts:
        q, iters, status = _run(pb.closest, x0, target, pb.lb, pb.ub)
        total += iters
        err = _err(pb, q, target)
        if best is None or err < best[1]:
            best = (q, err, 0.5 * float(np.sum((q - params[3:]) ** 2)), iters, f"closest:{name}", status)
    return best, total


# ---------------------------------------------------------------------------------------------
# SOLVE


@lru_cache(maxsize=None)
def _solve_problem(arm: str) -> tuple[ca.Function, ca.Function]:
    q = ca.SX.sym("q", 4)
    goal = ca.SX.sym("goal", 12)  # R* row-major (9) then p* (3)
    w = ca.SX.sym("w", 2)
    t = where_function(arm)(q)
    r_star = ca.reshape(goal[:9], 3, 3).T
    dp = t[:3, 3] - goal[9:]
    dr = t[:3, :3] - r_star
    cost = w[0] * ca.sumsqr(dp) + w[1] * 0.5 * ca.sumsqr(dr)
    solver = ca.nlpsol(f"solve_{arm}", "ipopt", {"x": q, "p": ca.vertcat(goal, w), "f": cost}, _IPOPT)
    resid = ca.vertcat(ca.sqrt(w[0]) * dp, ca.sqrt(w[1] / 2) * ca.reshape(dr, 9, 1))
    gn = ca.Function(f"solve_resid_{arm}", [q, goal, w], [resid, ca.jacobian(resid, q)])
    return solver, gn


def _check_pose(t_goal: object) -> np.ndarray:
    t = np.asarray(t_goal, dtype=float)
    if t.shape == (16,):
        t = t.reshape(4, 4)
    if t.shape != (4, 4):
        raise ValueError(f"T_goal must be a (4, 4) homogeneous transform (or 16 numbers), got shape {t.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("T_goal contains non-finite values (NaN or inf)")
    r = t[:3, :3]
    if not np.allclose(r.T @ r, np.eye(3), atol=1e-6) or np.linalg.det(r) < 0:
        raise ValueError("T_goal rotation part is not a rotation matrix (R^T R != I or det(R) < 0)")
    if not np.allclose(t[3], [0, 0, 0, 1]):
        raise ValueError("T_goal last row must be (0, 0, 0, 1)")
    return t


def rotation_angle(r_a: np.ndarray, r_b: np.ndarray) -> float:
    """Angle (rad, in [0, pi]) of the rotation r_a^T r_b, accurate for small angles."""
    m = r_a.T @ r_b
    s = 0.5 * np.linalg.norm([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
    c = 0.5 * (np.trace(m) - 1.0)
    return float(np.arctan2(s, c))


def solve(
    T_goal: object,
    arm: str = "left",
    weights: tuple[float, float] = SOLVE_WEIGHTS,
    q0: object = None,
    tol: tuple[float, float] = SOLVE_TOL,
) -> SolveResult:
    """Craig's SOLVE: joint angles (rad) whose tool frame best matches ``T_goal`` (4x4, base frame, m).

    Minimises w_p ||p - p*||^2 + w_R (3 - trace(R*^T R)) within the joint limits (module docstring),
    each IPOPT result polished by Gauss-Newton. Starts, in order: q0 (if given), the rest posture, the
    simplified-IK branches for p*, six fixed spread seeds; the search stops at the first start that
    attains the pose, else the lowest cost wins. attainable: position residual <= tol[0] (m) and
    orientation residual (angle of R*^T R) <= tol[1] (rad). weights = (w_p in m^-2, w_R), both > 0.
    Raises ValueError for a non-finite or non-rigid T_goal (also accepted: 16 numbers, row-major).
    """
    check_arm(arm)
    _solve_problem(arm)  # built once per arm, outside the timing
    start_time = time.perf_counter()
    t = _check_pose(T_goal)
    w = (float(weights[0]), float(weights[1]))
    if not all(np.isfinite(w)) or w[0] <= 0 or w[1] <= 0:
        raise ValueError(f"weights must be two finite positive numbers (w_p, w_R), got {weights!r}")
    q_init = _check_q0(q0, arm)
    solver, gn = _solve_problem(arm)
    goal = np.concatenate([t[:3, :3].ravel(), t[:3, 3]])
    p = np.concatenate([goal, w])
    lb, ub = _limits(arm)
    best, total = None, 0
    for name, x0 in _solve_starts(t[:3, 3], arm, q_init):
        q, iters, _ = _run(solver, x0, p, lb, ub)
        q = _gauss_newton(gn, q, goal, np.array(w), lb, ub)
        total += iters
        cost = _cost(gn, q, goal, w)
        if best is None or cost < best[1]:
            best = (q, cost, name, *_residuals(q, t, arm))
        if best[3] <= tol[0] and best[4] <= tol[1]:
            break
    q, cost, name, pe, oe = best
    return SolveResult(q, bool(pe <= tol[0] and oe <= tol[1]), pe, oe, cost, w, total, time.perf_counter() - start_time, name, arm, t)


def _solve_starts(p_star: np.ndarray, arm: str, q0: np.ndarray | None) -> list[tuple[str, np.ndarray]]:
    lb, ub = _limits(arm)
    starts = [("q0", np.clip(q0, lb, ub))] if q0 is not None else []
    starts.append(("rest", np.array(REST_POSTURE)))
    for name, x0 in analytic_starts(p_star, arm):
        starts.append((name, x0))
    rng = np.random.default_rng(12345)  # fixed, so the result is deterministic
    for k in range(6):
        starts.append((f"seed{k}", rng.uniform(lb, ub)))
    return starts


def _cost(gn: ca.Function, q: np.ndarray, goal: np.ndarray, w: tuple[float, float]) -> float:
    r = np.array(gn(q, goal, w)[0], dtype=float).ravel()
    return float(r @ r)


def _gauss_newton(gn: ca.Function, q: np.ndarray, goal: np.ndarray, w: np.ndarray, lb: np.ndarray, ub: np.ndarray) -> np.ndarray:
    """Gauss-Newton polish of a SOLVE result (kept only while the cost decreases inside the limits):
    converges quadratically when the residual is zero, i.e. for an attainable pose."""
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
    tq = np.array(where_function(arm)(q), dtype=float)
    return float(np.linalg.norm(tq[:3, 3] - t[:3, 3])), rotation_angle(t[:3, :3], tq[:3, :3])


# ---------------------------------------------------------------------------------------------
# Tool pointing


@lru_cache(maxsize=None)
def _pointing_problems(arm: str) -> tuple[ca.Function, ca.Function, ca.Function]:
    x = ca.SX.sym("pan_tilt", 2)
    par = ca.SX.sym("par", 7)  # target (3), roll, elbow, warm pan, warm tilt
    t = where_function(arm)(ca.vertcat(x, par[3:5]))
    u = par[:3] - t[:3, 3]  # ray from the tool origin to the target
    axes = t[:3, :3]
    g = ca.vertcat(ca.dot(axes[:, 1], u), ca.dot(axes[:, 2], u), ca.dot(axes[:, 0], u))
    exact = ca.nlpsol(
        f"point_exact_{arm}", "ipopt", {"x": x, "p": par, "f": 0.5 * ca.sumsqr(x - par[5:7]), "g": g}, _IPOPT
    )
    misalign = 1.0 - ca.dot(axes[:, 0], u) / ca.norm_2(u)
    closest = ca.nlpsol(f"point_closest_{arm}", "ipopt", {"x": x, "p": par, "f": misalign}, _IPOPT)
    geom = ca.Function(f"point_geom_{arm}", [x, par], [axes[:, 0], u])
    return exact, closest, geom


def _pointing_warm_starts(target: np.ndarray, arm: str, solution: int | None) -> list[tuple[str, np.ndarray]]:
    """("document<s>", derive.point(target, arm, s)) for the requested solution(s); for a target within
    |d2| of the pan axis, where the document's pointing has no solution, a fixed 3x3 grid of pan/tilt
    ("grid<k>") instead."""
    try:
        return [(f"document{s}", point(target, arm, s)) for s in ((1, 2) if solution is None else (solution,))]
    except ValueError:
        lb, ub = _limits(arm)
        pans, tilts = np.linspace(lb[0], ub[0], 5)[1:4], np.linspace(lb[1], ub[1], 5)[1:4]
        return [(f"grid{k}", np.array([p, t])) for k, (p, t) in enumerate((p, t) for p in pans for t in tilts)]


def pointing_error(q: object, target_xyz: object, arm: str = "left") -> float:
    """Angle (rad) between the tool's x_T axis and the ray from the tool origin to the target (m)."""
    a, _ = as_joint_array(q)
    tgt, _ = as_target_array(target_xyz)
    t = np.array(where_function(arm)(a[0]), dtype=float)
    u = tgt[0] - t[:3, 3]
    x = t[:3, 0]
    return float(np.arctan2(np.linalg.norm(np.cross(x, u)), x @ u))


def point_tool(
    target_xyz: object, arm: str = "left", roll: float = 0.0, elbow: float = 0.0, solution: int | None = None
) -> PointResult:
    """Pan and tilt (rad) that point the tool's approach axis x_T (= y_4, along the forearm toward
    the fingertips) at ``target_xyz`` (base frame, m), roll = theta3 and elbow = theta4 held fixed
    (rad, default 0: the straight arm of the document's pointing).

    Warm starts: the document's pan/tilt derive.point(target, arm, s) (the y_2 pointing), clipped to
    the limits, for s = ``solution`` or, when None, both solutions (the best result wins). Constraints:
    the target lies on the +x_T ray from the tool origin (y_T.u = z_T.u = 0, x_T.u >= 0, u = target -
    tool origin), pan and tilt within their limits. If that fails, the misalignment 1 - x_T.u/|u| is
    minimised within the limits instead (closest pointing). success: angular error <= POINTING_TOL.
    A target within |d2| of the pan axis (no document solution) is started from a pan/tilt grid, and
    document_error_rad is then NaN. Raises ValueError for bad input."""
    check_arm(arm)
    _pointing_problems(arm)  # built once per arm, outside the timing
    start_time = time.perf_counter()
    tgt, single = as_target_array(target_xyz)
    if not single:
        raise ValueError(f"target_xyz must have shape (3,), got {np.shape(target_xyz)}")
    if solution not in (None, 1, 2):
        raise ValueError(f"solution must be None, 1 or 2, got {solution!r}")
    lb, ub = _limits(arm)
    for name, v, i in (("roll", roll, 2), ("elbow", elbow, 3)):
        if not np.isfinite(v) or not lb[i] <= v <= ub[i]:
            raise ValueError(f"{name} must be finite and within [{lb[i]}, {ub[i]}] rad, got {v!r}")
    fixed = np.array([roll, elbow], dtype=float)
    warms = _pointing_warm_starts(tgt[0], arm, solution)
    exact, closest, _ = _pointing_problems(arm)
    best, iters = None, 0
    for phase, solver, g in (("", exact, {"lbg": [0, 0, 0], "ubg": [0, 0, np.inf]}), ("closest:", closest, {})):
        for s, warm_raw in warms:
            warm = np.clip(warm_raw, lb[:2], ub[:2])
            x, it, _ = _run(solver, warm, np.concatenate([tgt[0], fixed, warm]), lb[:2], ub[:2], **g)
            iters += it
            q = np.concatenate([x, fixed])
            err = pointing_error(q, tgt[0], arm)
            doc_err = pointing_error(np.concatenate([warm_raw, fixed]), tgt[0], arm) if s.startswith("document") else np.nan
            if best is None or (err < best[1] and best[1] > POINTING_TOL):  # the first success is kept
                best = (q, err, doc_err, f"{phase}{s}")
        if best[1] <= POINTING_TOL:
            break
    q, err, doc_err, start = best
    return PointResult(q, bool(err <= POINTING_TOL), err, doc_err, iters, time.perf_counter() - start_time, start, arm, tgt[0].copy())
