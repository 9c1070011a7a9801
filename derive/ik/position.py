"""Optimization-based position inverse kinematics of the tool origin: the compiled closed-form search
seeds one CasADi NLP solve (sqpmethod or IPOPT); an IPOPT multistart is the fallback.

All quantities are in the base frame (= station), metres and radians, document DH joint convention.
The model comes from the generated code for the shipped model, else from the SymPy expressions, through
:mod:`derive.ik.casadi_model`. Craig's SOLVE (a whole tool frame) is in :mod:`derive.ik.solve_pose`,
tool pointing in :mod:`derive.ik.tool_pointing`; both reuse the warm starts defined here
(:data:`REST_POSTURE`, :func:`analytic_starts`).

Position IK (:func:`solve_ik`). The ADE arm has 4 joints for the 3 coordinates of the tool origin,
so the solutions of a reachable target form a one-parameter family (the "swivel" of the elbow
about the shoulder-tool line). The redundancy is resolved by a secondary objective:

    minimise 1/2 ||q - q_ref||^2   subject to   p_T(q) = p*,   q_min <= q <= q_max,

with q_ref = q0 clamped to the joint limits when given, else the rest posture ``REST_POSTURE`` =
(0, 0, 0, 0): the document's zero position (arm hanging straight down along -z0), inside every joint
limit. The clamp is the seed semantics of the C library's ade_ik (a joint cannot be beyond its stops:
a q0 angle beyond a limit means the joint at that limit; no reduction modulo 2 pi), so both routes
answer the same question and the objective stays finite for any finite q0. The position is an
equality constraint, which IPOPT meets to ~1e-15 m, and the solution is the member of the family
closest to q_ref (Euclidean norm of the joint angles in rad, unweighted).

Seeded route (the shipped model): the compiled closed-form search of the C library (ade_ik, one batch
call for all targets, derive.native.compiled) returns the in-limit solution closest to q_ref; ONE
NLP solve (``solver="ipopt"`` or ``"sqpmethod"``, CasADi's SQP with the qrqp QP solver) refines it to
the local optimum, then a Gauss-Newton polish. When that solve does not reach the target (or the C
search reports no in-limit solution), the multistart below runs as the fallback.

Multistart (the fallback, and the route for a model other than the shipped one, which the compiled C
does not know): IPOPT is warm-started from q0 (or the rest posture), from the closed-form seed when
there is one, and from both elbow branches of the document's simplified analytic IK
(derive.symbolic.pointing.simplified_ik, clipped to the limits); the best feasible result (smallest
secondary objective) wins. When no start meets the equality, a second problem minimises
1/2 ||p_T(q) - p*||^2 within the limits from every start: its result is the closest reachable
configuration; if it reaches the target after all, the equality-constrained problem is re-solved from it.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field
from functools import cached_property, lru_cache
from typing import Any, Iterator

from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from derive.model.parse import ArmModel
from derive.symbolic.arms import resolve
from derive.numeric import generated, inputs
from derive.ik.ipopt import OPTIONS, check_q0, check_solver, jsonable, limits, nlp_options, run
from derive.ik.casadi_model import matrix_function, where_function
from derive.numeric.api import as_joint_array, as_target_array

if TYPE_CHECKING:
    import sympy as sp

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
    start: which warm start produced q ("closed-form" for the seeded route's one solve, else the
    multistart's "q0", "rest", "closed-form", "analytic1".."analytic4", "seed<k>", or "closest:<start>"
    when the result came from the closest-point problem; "closed-form-only" when no NLP ran). objective: 1/2 ||q - q_ref||^2 (rad^2),
    q_ref: q0 clamped to the joint limits (rad), or the rest posture.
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


class _Problems:
    """The IPOPT problems and position functions of one arm (base frame, m; q in rad). The IPOPT
    problems are built on first use: the seeded route needs only the position functions."""

    def __init__(self, arm: ArmModel) -> None:
        self.arm = arm
        self.q = ca.SX.sym("q", 4)
        self.target = ca.SX.sym("target", 3)
        self.q_ref = ca.SX.sym("q_ref", 4)
        self.pos = where_function(arm)(self.q)[:3, 3]
        self.position = ca.Function("p", [self.q], [self.pos])  # q -> p_T (3x1)
        self.position_jac = ca.Function("dp", [self.q], [ca.jacobian(self.pos, self.q)])  # q -> d p_T / dq (3x4)
        self.lb, self.ub = limits(arm)

    def exact_nlp(self, solver: str) -> ca.Function:
        """min 1/2|q - q_ref|^2  s.t. p(q) = p*, parameters (p* m, q_ref rad), by ``solver``."""
        nlp = {"x": self.q, "p": ca.vertcat(self.target, self.q_ref), "f": 0.5 * ca.sumsqr(self.q - self.q_ref),
               "g": self.pos - self.target}
        return ca.nlpsol(f"ik_exact_{self.arm.arm}_{solver}", solver, nlp, nlp_options(solver))

    @cached_property
    def exact(self) -> ca.Function:
        """The equality problem by IPOPT (the multistart's)."""
        return self.exact_nlp("ipopt")

    @cached_property
    def closest(self) -> ca.Function:
        """min 1/2|p(q) - p*|^2 by IPOPT, parameter p* (m)."""
        return ca.nlpsol(f"ik_closest_{self.arm.arm}", "ipopt",
                         {"x": self.q, "p": self.target, "f": 0.5 * ca.sumsqr(self.pos - self.target)}, OPTIONS)


@lru_cache(maxsize=None)
def _seeded_problem(arm: ArmModel, solver: str) -> ca.Function:
    """The equality problem with the NLP solver ``solver`` (built once per arm and solver): the one
    solve of the seeded route."""
    pb = _problems(arm)
    return pb.exact if solver == "ipopt" else pb.exact_nlp(solver)


@lru_cache(maxsize=None)
def _problems(arm: str | ArmModel) -> _Problems:
    """Build (once per arm) the equality problem min 1/2 |q - q_ref|^2 s.t. p_T(q) = p* (parameters
    p* (m, base frame) then q_ref (rad)), the closest-point problem min 1/2 |p_T(q) - p*|^2 (parameter
    p*), p_T(q) (3x1, m) and dp_T/dq (3x4, m/rad), with the joint limits (rad)."""
    return _Problems(resolve(arm))


def _other_shoulder(arm: str, expr: sp.Matrix) -> sp.Matrix:
    """``expr`` (symbolic, in TARGET = (x_a, y_a, z_a), base frame; built on pointing solution 1) rewritten
    on pointing solution 2: the two solutions differ only in the signs of acos(delta / rho) in the pan and of sqrt(rho^2 - delta^2) in the tilt."""
    import sympy as sp

    from derive.symbolic.pointing import TARGET, frame2_offset, pointing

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


def analytic_expr(arm: ArmModel) -> sp.Matrix:
    """4x4 SymPy matrix in TARGET (base frame, m -> rad), row k-1 = start "analytic<k>": the document's
    simplified IK (elbow branch 1 or 2) on pointing solution 1 or 2 (_BRANCHES), every acos argument
    clamped to [-1, 1]: beyond the simplified model's reach it gives the stretched (or folded) arm aimed
    at the target, not NaN. (Emitted into the generated code, derive.emit.numpy_code.)"""
    import sympy as sp

    from derive.symbolic.pointing import simplified_ik

    rows = []
    for shoulder, solution in _BRANCHES:
        expr = sp.Matrix(simplified_ik(arm)[solution])
        if shoulder == 2:
            expr = _other_shoulder(arm, expr)
        rows.append(expr.T)
    return sp.Matrix.vstack(*rows).replace(sp.acos, lambda a: sp.acos(sp.Max(-1, sp.Min(1, a))))


@lru_cache(maxsize=None)
def _analytic(arm: str | ArmModel) -> ca.Function:
    """target (3,) (base frame, m) -> 4x4 (rad): :func:`analytic_expr`, from the generated code for the
    shipped model, else converted from SymPy."""
    arm = resolve(arm)
    fn = generated.function(arm, "simplified_ik")
    if fn is not None:
        x = ca.SX.sym("x", 3)
        out = ca.reshape(ca.vertcat(*[ca.SX(e) for e in fn(x, ca)]), 4, 4).T  # row-major entries
        return ca.Function(f"simplified_ik_{arm.arm}", [x], [out])
    from derive.symbolic.pointing import TARGET

    return matrix_function("simplified_ik", analytic_expr(arm), TARGET, arm)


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


def _polish(pb: _Problems, q: np.ndarray, target: np.ndarray, steps: int = 5) -> tuple[np.ndarray, float]:
    """A few minimum-norm Gauss-Newton steps on p_T(q) = p* (base frame, m; q in rad), kept only while
    they reduce the error and stay inside the limits (drives a converged solution to machine precision).
    Returns (q, its position error in m)."""
    r = np.array(pb.position(q), dtype=float).ravel() - target
    err = float(np.linalg.norm(r))
    for _ in range(steps):
        if err < 1e-14:
            break
        dq = np.linalg.lstsq(np.array(pb.position_jac(q), dtype=float), -r, rcond=None)[0]
        cand = np.clip(q + dq, pb.lb, pb.ub)
        rc = np.array(pb.position(cand), dtype=float).ravel() - target
        e = float(np.linalg.norm(rc))
        if e >= err:
            break
        q, err, r = cand, e, rc
    return q, err


def _err(pb: _Problems, q: np.ndarray, target: np.ndarray) -> float:
    """|p_T(q) - target| (m, base frame) for q in rad."""
    return float(np.linalg.norm(np.array(pb.position(q), dtype=float).ravel() - target))


# ---------------------------------------------------------------------------------------------
# Closed-form seeds (the compiled C search)


def closed_form(targets: np.ndarray, arm: ArmModel, seeds: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """The compiled C search ade_ik over a batch: targets (N, 3) m (base frame), seeds (N, 4) rad ->
    (q (N, 4) rad, position error (N,) m, status (N,) ade_status codes: 0 = ADE_OK, an in-limit solution
    within ADE_IK_TOL_M), in one call. None when ``arm`` is not the shipped model (the C knows only the model
    it was generated from, which is the model of the committed generated code; derive.numeric.generated)."""
    arm = resolve(arm)
    if generated.function(arm, "where") is None:
        return None
    return _clib().ik(targets, seeds, arm.arm)


@lru_cache(maxsize=None)
def _clib():  # type: ignore[no-untyped-def]
    """The compiled C library in double (the installed module, else a run-time build; checked once)."""
    from derive.native import compiled

    return compiled.library("double")


def _result(best: tuple, target: np.ndarray, arm: ArmModel, q_ref: np.ndarray, n_starts: int, total: int,  # type: ignore[type-arg]
            tol: float, elapsed: float, reached: np.ndarray) -> IKResult:
    q, err, obj, iters, name, status = best
    return IKResult(q=q, success=bool(err <= tol), position_error_m=err, iterations=iters, solve_time_s=elapsed,
                    start=name, target=target.copy(), arm=arm.arm, objective=obj, q_ref=np.array(q_ref, dtype=float),
                    starts_tried=n_starts, status=status, reached=reached, total_iterations=total)


def closed_form_ik(targets: object, arm: str | ArmModel = "left", q0: object = None,
                   tol: float = POSITION_TOL) -> list[IKResult] | None:
    """The compiled closed-form search alone, no NLP (the fast batch route of ``derive ik --file``):
    one IKResult per row of ``targets`` (N, 3), base frame, m, q closest to q0 (rad; None, (4,) or
    (N, 4); default the rest posture) among the in-limit solutions, start "closed-form-only", status
    "ADE_OK" or the C status name. None when ``arm`` is not the shipped model. ValueError for bad input."""
    from derive.native.clib import STATUS

    model = resolve(arm)
    pts, refs, tol = _batch_inputs(targets, q0, tol, model)
    t0 = time.perf_counter()
    found = closed_form(pts, model, refs)
    if found is None:
        return None
    q, _, status = found
    each = (time.perf_counter() - t0) / max(len(pts), 1)
    reached = np.asarray(generated.evaluate(generated.function(model, "where"), "where", q.T))[:, :3, 3]
    out = []
    for i in range(len(pts)):
        e = float(np.linalg.norm(reached[i] - pts[i]))
        best = (q[i], e, 0.5 * float(np.sum((q[i] - refs[i]) ** 2)), 0, "closed-form-only", STATUS[int(status[i])])
        out.append(_result(best, pts[i], model, refs[i], 1, 0, tol, each, reached[i]))
    return out


# ---------------------------------------------------------------------------------------------
# Position IK


def solve_ik(
    target_xyz: object,
    arm: str | ArmModel = "left",
    q0: object = None,
    tol: float = POSITION_TOL,
    progress: bool = False,
    solver: str = "sqpmethod",
) -> IKResult | list[IKResult]:
    """Joint angles (rad) placing the tool origin at ``target_xyz`` (base frame, m).

    target_xyz (3,) -> IKResult; (N, 3) -> list of IKResult (q0 then (4,) or (N, 4)).
    q0: preferred posture (rad, any finite values), clamped to the joint limits: q_ref of the secondary
    objective 1/2 ||q - q_ref||^2 and warm start; default q_ref = REST_POSTURE. tol: success threshold on the position
    error (m), within [MIN_TOL, MAX_TOL]: the solver meets the equality to ~1e-15 m, so a target
    that is reached is never reported as failed. solver: the NLP solver of the one seeded solve,
    "sqpmethod" (default: same results as IPOPT from the closed-form seed, several times faster;
    bench/bench_ik.py, docs/ik.md) or "ipopt"; the fallback multistart always uses IPOPT.
    Raises ValueError for a non-finite, non-real or wrongly shaped target or q0, a coordinate beyond
    inputs.MAX_TARGET_M (1 km, refused before IPOPT runs), a bad tol or solver, or an unknown arm.
    """
    arm = resolve(arm)
    targets, single = as_target_array(target_xyz)
    tol = check_tol(tol)
    solver = check_solver(solver)
    inputs.bounded_targets(targets, "target_xyz")
    if not single:
        return solve_ik_batch(targets, arm, q0=q0, tol=tol, progress=progress, solver=solver)
    q_ref = check_q0(q0)
    refs = None if q_ref is None else clamped_q0(q_ref[None, :], arm)
    return next(_solve_all(targets, arm, refs, q_ref is None, tol, solver))


def solve_ik_batch(
    targets: object, arm: str | ArmModel = "left", q0: object = None, tol: float = POSITION_TOL, progress: bool = False,
    solver: str = "sqpmethod",
) -> list[IKResult]:
    """:func:`solve_ik` for each row of ``targets`` (N, 3), base frame, m; q0 (rad) None, (4,) or (N, 4);
    tol in m. progress=True shows a tqdm progress bar (on stderr). Raises ValueError for bad input."""
    results = iter_solve_ik(targets, arm, q0=q0, tol=tol, solver=solver)
    if progress:
        from tqdm import tqdm

        results = tqdm(results, total=len(as_target_array(targets, "targets")[0]), desc=f"ik {resolve(arm).arm}", unit="target")
    return list(results)


def clamped_q0(q0: np.ndarray, arm: str | ArmModel) -> np.ndarray:
    """Validated q0 (N, 4) rad clamped to the joint limits of ``arm``: the reference posture q_ref of
    every IK route (the seed semantics of ade_ik; module docstring)."""
    lb, ub = limits(arm)
    return np.clip(q0, lb, ub)


def _batch_inputs(targets: object, q0: object, tol: object, arm: str | ArmModel) -> tuple[np.ndarray, np.ndarray, float]:
    """Validated (targets (N, 3) m, q_ref (N, 4) rad: q0 broadcast and clamped to the joint limits of
    ``arm``, or the rest posture, tol m)."""
    pts, _ = as_target_array(targets, "targets")
    inputs.bounded_targets(pts, "targets")
    tol = check_tol(tol)
    if q0 is None:
        return pts, np.tile(REST_POSTURE, (len(pts), 1)), tol
    a, one = as_joint_array(q0, "q0")
    if not one and len(a) != len(pts):
        raise ValueError(f"q0 must have shape (4,) or ({len(pts)}, 4), got {a.shape}")
    return pts, clamped_q0(np.tile(a[0], (len(pts), 1)) if one else a, arm), tol


def iter_solve_ik(targets: object, arm: str | ArmModel = "left", q0: object = None, tol: float = POSITION_TOL,
                  solver: str = "sqpmethod") -> Iterator[IKResult]:
    """Like :func:`solve_ik_batch`, but yields each IKResult as soon as it is solved (for streaming
    output). Every input is validated before the first target is solved (ValueError); the closed-form
    seeds of all targets come from one batch call of the compiled search."""
    arm = resolve(arm)
    solver = check_solver(solver)
    pts, refs, tol = _batch_inputs(targets, q0, tol, arm)
    return _solve_all(pts, arm, refs, q0 is None, tol, solver)


def _solve_all(pts: np.ndarray, arm: ArmModel, refs: np.ndarray | None, rest: bool, tol: float,
               solver: str) -> Iterator[IKResult]:
    """Validated targets (N, 3) m and q_ref (N, 4) rad (None: the rest posture): seeds in one batch, then
    one target at a time."""
    if refs is None:
        refs = np.tile(REST_POSTURE, (len(pts), 1))
    t0 = time.perf_counter()
    seeds = closed_form(pts, arm, refs)
    seed_time = (time.perf_counter() - t0) / max(len(pts), 1)
    for i in range(len(pts)):
        seed = None if seeds is None else (seeds[0][i], bool(seeds[2][i] == 0))
        yield _solve_one(pts[i], arm, None if rest else refs[i], tol, solver, seed, seed_time)


def _solve_one(target: np.ndarray, arm: ArmModel, q0: np.ndarray | None, tol: float, solver: str = "sqpmethod",
               seed: tuple[np.ndarray, bool] | None = None, seed_time: float = 0.0) -> IKResult:
    """Position IK of one validated target (3,) (base frame, m), q0 (4,) rad or None, tol in m; ``seed``:
    the closed-form (q rad, found) of the compiled search, None for a model it does not know."""
    pb = _problems(arm)  # built once per arm, outside the timing
    if seed is not None and seed[1]:
        _seeded_problem(arm, solver)
    start_time = time.perf_counter() - seed_time
    q_ref = np.array(REST_POSTURE) if q0 is None else q0
    params = np.concatenate([target, q_ref])
    if seed is not None and seed[1]:
        cand = _exact_from(pb, seed[0], params, target, "closed-form", _seeded_problem(arm, solver))
        if cand[1] <= tol:
            return _result(cand, target, arm, q_ref, 1, cand[3], tol, time.perf_counter() - start_time,
                           np.array(pb.position(cand[0]), dtype=float).ravel())
    starts = [("rest" if q0 is None else "q0", np.clip(q_ref, pb.lb, pb.ub))]
    if seed is not None:
        starts.append(("closed-form", np.clip(seed[0], pb.lb, pb.ub)))
    starts += analytic_starts(target, arm)
    best, total_iter = _best_exact(pb, starts, params, target, tol)
    n_starts = len(starts)
    if best is None:
        best, extra, n_starts = _fallback(pb, arm, starts, params, target, tol)
        total_iter += extra
    return _result(best, target, arm, q_ref, n_starts, total_iter, tol, time.perf_counter() - start_time,
                   np.array(pb.position(best[0]), dtype=float).ravel())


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


def _exact_from(pb: _Problems, x0: np.ndarray, params: np.ndarray, target: np.ndarray, name: str,
                nlp: ca.Function | None = None) -> tuple:  # type: ignore[type-arg]
    """Equality-constrained solve from x0 (rad), params = (p* m, q_ref rad), polished, by ``nlp``
    (default: the IPOPT problem): (q, error m, objective rad^2, iterations, start name, solver status)."""
    q, iters, status = run(pb.exact if nlp is None else nlp, x0, params, pb.lb, pb.ub, lbg=0.0, ubg=0.0)
    q, err = _polish(pb, q, target)
    return q, err, 0.5 * float(np.sum((q - params[3:]) ** 2)), iters, name, status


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
