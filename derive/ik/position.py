"""Optimization-based position inverse kinematics of the tool origin (CasADi + IPOPT).

All quantities are in the base frame (= station), metres and radians, document DH joint convention.
The model comes from the SymPy expressions through :mod:`derive.ik.casadi_model`. Craig's SOLVE (a whole
tool frame) is in :mod:`derive.ik.solve_pose`, tool pointing in :mod:`derive.ik.tool_pointing`; both reuse the
warm starts defined here (:data:`REST_POSTURE`, :func:`analytic_starts`).

Position IK (:func:`solve_ik`). The ADE arm has 4 joints for the 3 coordinates of the tool origin,
so the solutions of a reachable target form a one-parameter family (the "swivel" of the elbow
about the shoulder-tool line). The redundancy is resolved by a secondary objective:

    minimise 1/2 ||q - q_ref||^2   subject to   p_T(q) = p*,   q_min <= q <= q_max,

with q_ref = q0 when given, else the rest posture ``REST_POSTURE`` = (0, 0, 0, 0): the document's
zero position (arm hanging straight down along -z0), inside every joint limit. The position is an
equality constraint, which IPOPT meets to ~1e-15 m, and the solution is the member of the family
closest to q_ref (Euclidean norm of the joint angles in rad, unweighted). IPOPT is warm-started from
q0 (or the rest posture) and from both elbow branches of the document's simplified analytic IK
(derive.symbolic.pointing.simplified_ik, clipped to the limits); the best feasible result (smallest secondary
objective) wins. When no start meets the equality, a second problem minimises 1/2 ||p_T(q) - p*||^2
within the limits from every start: its result is the closest reachable configuration; if it
reaches the target after all, the equality-constrained problem is re-solved from it.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from typing import Any, Iterator

import casadi as ca
import numpy as np
import sympy as sp

from derive.model.parse import ArmModel
from derive.symbolic.arms import resolve
from derive.numeric import inputs
from derive.ik.ipopt import OPTIONS, check_q0, jsonable, limits, run
from derive.ik.casadi_model import matrix_function, where_function
from derive.numeric.api import as_joint_array, as_target_array
from derive.symbolic.pointing import TARGET, frame2_offset, pointing, simplified_ik

#: Rest posture used as q_ref when no q0 is given (rad): the document's zero position, arm hanging
#: straight down; inside the joint limits of both arms.
REST_POSTURE = (0.0, 0.0, 0.0, 0.0)
#: A result counts as reaching its target when the tool origin is within this distance (m).
POSITION_TOL = 1e-8
#: Accepted range of ``tol`` (m): below MIN_TOL round-off (~1e-15 m) could fail a reached target;
#: above MAX_TOL "reached" would mean nothing for an arm of 0.6 m reach.
MIN_TOL, MAX_TOL = 1e-12, 0.1


def check_tol(tol: object) -> float:
    """``tol`` (m) as a float in [MIN_TOL, MAX_TOL]; ValueError naming tol otherwise (also NaN, text)."""
    return inputs.real_scalar(tol, "tol", MIN_TOL, MAX_TOL)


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
        """JSON-ready dict (arrays as lists; units as in the fields: rad, m, s)."""
        return jsonable(asdict(self))


# ---------------------------------------------------------------------------------------------
# Problem construction (once per arm)


@dataclass(frozen=True)
class _Problems:
    """The IPOPT problems and position functions of one arm (base frame, m; q in rad)."""

    exact: ca.Function  # min 1/2|q - q_ref|^2  s.t. p(q) = p*
    closest: ca.Function  # min 1/2|p(q) - p*|^2
    position: ca.Function  # q -> p_T (3x1)
    position_jac: ca.Function  # q -> d p_T / dq (3x4)
    lb: np.ndarray
    ub: np.ndarray


@lru_cache(maxsize=None)
def _problems(arm: str) -> _Problems:
    """Build (once per arm) the equality problem min 1/2 |q - q_ref|^2 s.t. p_T(q) = p* (parameters
    p* (m, base frame) then q_ref (rad)), the closest-point problem min 1/2 |p_T(q) - p*|^2 (parameter
    p*), p_T(q) (3x1, m) and dp_T/dq (3x4, m/rad), with the joint limits (rad)."""
    arm = resolve(arm)
    q = ca.SX.sym("q", 4)
    target = ca.SX.sym("target", 3)
    q_ref = ca.SX.sym("q_ref", 4)
    pos = where_function(arm)(q)[:3, 3]
    params = ca.vertcat(target, q_ref)
    exact = ca.nlpsol(
        f"ik_exact_{arm.arm}", "ipopt", {"x": q, "p": params, "f": 0.5 * ca.sumsqr(q - q_ref), "g": pos - target}, OPTIONS
    )
    closest = ca.nlpsol(f"ik_closest_{arm.arm}", "ipopt", {"x": q, "p": target, "f": 0.5 * ca.sumsqr(pos - target)}, OPTIONS)
    lb, ub = limits(arm)
    return _Problems(
        exact,
        closest,
        ca.Function("p", [q], [pos]),
        ca.Function("dp", [q], [ca.jacobian(pos, q)]),
        lb,
        ub,
    )


def _other_shoulder(arm: str, expr: sp.Matrix) -> sp.Matrix:
    """``expr`` (symbolic, in TARGET = (x_a, y_a, z_a), base frame; built on pointing solution 1) rewritten
    on pointing solution 2: the two solutions differ only in the signs of acos(delta / rho) in the pan and of sqrt(rho^2 - delta^2) in the tilt."""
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
    """target (3,) (base frame, m) -> 4x4 (rad), row k-1 = start "analytic<k>": the document's simplified IK (elbow branch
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
    lb, ub = limits(arm)
    return np.random.default_rng(20120122).uniform(lb, ub, (n, 4))


def analytic_starts(target: np.ndarray, arm: str) -> list[tuple[str, np.ndarray]]:
    """Warm starts (name, q (4,) rad) from the document's simplified IK at ``target`` (3,) (base frame,
    m), clipped to the limits:
    "analytic1"/"analytic2" = its two elbow branches (on pointing solution 1, as the document does),
    "analytic3"/"analytic4" = the same branches on pointing solution 2 (the other shoulder
    configuration, which reaches targets above the shoulder with the pan inside its limits).
    Starts that are undefined (target on the pan axis) or duplicates are left out."""
    lb, ub = limits(arm)
    table = np.array(_analytic(arm)(target), dtype=float)
    out: list[tuple[str, np.ndarray]] = []
    for k, q in enumerate(table, start=1):
        if np.all(np.isfinite(q)):
            q = np.clip(q, lb, ub)
            if not any(np.allclose(q, o, atol=1e-9) for _, o in out):
                out.append((f"analytic{k}", q))
    return out


def _polish(pb: _Problems, q: np.ndarray, target: np.ndarray, steps: int = 5) -> np.ndarray:
    """A few minimum-norm Gauss-Newton steps on p_T(q) = p* (base frame, m; q in rad), kept only while
    they reduce the error and stay inside the limits (drives a converged solution to machine precision)."""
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
    """|p_T(q) - target| (m, base frame) for q in rad."""
    return float(np.linalg.norm(np.array(pb.position(q), dtype=float).ravel() - target))


# ---------------------------------------------------------------------------------------------
# Position IK


def solve_ik(
    target_xyz: object,
    arm: str | ArmModel = "left",
    q0: object = None,
    tol: float = POSITION_TOL,
    progress: bool = False,
) -> IKResult | list[IKResult]:
    """Joint angles (rad) placing the tool origin at ``target_xyz`` (base frame, m).

    target_xyz (3,) -> IKResult; (N, 3) -> list of IKResult (q0 then (4,) or (N, 4)).
    q0: preferred posture (rad), used as warm start and as q_ref of the secondary objective
    1/2 ||q - q_ref||^2; default q_ref = REST_POSTURE. tol: success threshold on the position
    error (m), within [MIN_TOL, MAX_TOL]: the solver meets the equality to ~1e-15 m, so a target
    that is reached is never reported as failed. Raises ValueError for a non-finite, non-real or
    wrongly shaped target or q0, a coordinate beyond inputs.MAX_TARGET_M (1 km, refused before
    IPOPT runs), a bad tol, or an unknown arm.
    """
    arm = resolve(arm)
    targets, single = as_target_array(target_xyz)
    tol = check_tol(tol)
    inputs.bounded_targets(targets, "target_xyz")
    if not single:
        return solve_ik_batch(targets, arm, q0=q0, tol=tol, progress=progress)
    return _solve_one(targets[0], arm, check_q0(q0), tol)


def solve_ik_batch(
    targets: object, arm: str | ArmModel = "left", q0: object = None, tol: float = POSITION_TOL, progress: bool = False
) -> list[IKResult]:
    """:func:`solve_ik` for each row of ``targets`` (N, 3), base frame, m; q0 (rad) None, (4,) or (N, 4);
    tol in m. progress=True shows a tqdm progress bar (on stderr). Raises ValueError for bad input."""
    results = iter_solve_ik(targets, arm, q0=q0, tol=tol)
    if progress:
        from tqdm import tqdm

        results = tqdm(results, total=len(as_target_array(targets, "targets")[0]), desc=f"ik {resolve(arm).arm}", unit="target")
    return list(results)


def iter_solve_ik(targets: object, arm: str | ArmModel = "left", q0: object = None, tol: float = POSITION_TOL) -> Iterator[IKResult]:
    """Like :func:`solve_ik_batch`, but yields each IKResult as soon as it is solved (for streaming
    output). Every input is validated before the first target is solved (ValueError)."""
    arm = resolve(arm)
    pts, _ = as_target_array(targets, "targets")
    inputs.bounded_targets(pts, "targets")
    tol = check_tol(tol)
    seeds: list[np.ndarray | None] = [None] * len(pts)
    if q0 is not None:
        a, one = as_joint_array(q0, "q0")
        if not one and len(a) != len(pts):
            raise ValueError(f"q0 must have shape (4,) or ({len(pts)}, 4), got {a.shape}")
        seeds = [a[0] if one else a[i] for i in range(len(pts))]
    return (_solve_one(pts[i], arm, seeds[i], tol) for i in range(len(pts)))


def _solve_one(target: np.ndarray, arm: str, q0: np.ndarray | None, tol: float) -> IKResult:
    """Position IK of one validated target (3,) (base frame, m), q0 (4,) rad or None, tol in m."""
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
        arm=resolve(arm).arm,
        objective=obj,
        q_ref=np.array(q_ref, dtype=float),
        starts_tried=n_starts,
        status=status,
        reached=np.array(pb.position(q), dtype=float).ravel(),
        total_iterations=total_iter,
    )


def _best_exact(pb: _Problems, starts: list, params: np.ndarray, target: np.ndarray, tol: float) -> tuple:  # type: ignore[type-arg]
    """Equality-constrained solve from each (name, q rad) start; the feasible result (error <= tol, m)
    nearest q_ref, as (q, error m, objective rad^2, iterations, start name, IPOPT status), or None; and the total iterations."""
    best, total = None, 0
    for name, x0 in starts:
        cand = _exact_from(pb, x0, params, target, name)
        total += cand[3]
        if cand[1] <= tol and (best is None or cand[2] < best[2] - 1e-12):  # ties: the earlier start
            best = cand
    return best, total


def _exact_from(pb: _Problems, x0: np.ndarray, params: np.ndarray, target: np.ndarray, name: str) -> tuple:  # type: ignore[type-arg]
    """Equality-constrained solve from x0 (rad), params = (p* m, q_ref rad), polished:
    (q, error m, objective rad^2, iterations, start name, IPOPT status)."""
    q, iters, status = run(pb.exact, x0, params, pb.lb, pb.ub, lbg=0.0, ubg=0.0)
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
    """Re-solve the equality from a closest-point result ``near`` within 0.1 mm (1e-4 m) of the target:
    (the result if it reaches within tol m, else None; its iterations)."""
    if near[1] >= 1e-4:
        return None, 0
    again = _exact_from(pb, near[0], params, target, near[4])
    return (again if again[1] <= tol else None), again[3]


def _closest(pb: _Problems, starts: list, params: np.ndarray, target: np.ndarray) -> tuple:  # type: ignore[type-arg]
    """min 1/2 |p_T(q) - p*|^2 (m^2, base frame) within the limits from each start: (the closest result
    (q, error m, objective rad^2, iterations, start name, IPOPT status), total iterations)."""
    best, total = None, 0
    for name, x0 in starts:
        q, iters, status = run(pb.closest, x0, target, pb.lb, pb.ub)
        total += iters
        err = _err(pb, q, target)
        if best is None or err < best[1]:
            best = (q, err, 0.5 * float(np.sum((q - params[3:]) ** 2)), iters, f"closest:{name}", status)
    return best, total
