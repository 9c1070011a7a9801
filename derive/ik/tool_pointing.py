"""Tool pointing: pan and tilt that aim the tool's approach axis at a target (CasADi + IPOPT).

All quantities are in the base frame (= station), metres and radians, document DH joint convention;
the tool frame is 0_TT = WHERE(q) (derive.where), its model from :mod:`derive.ik.casadi_model`.

The tool's approach axis is x_T, which equals y_4: it runs along the forearm toward the fingertips
(the tool origin sits 0.269 m out along y_4), so it is the direction in which the gripper points.
With the arm straight (theta3 = theta4 = 0) x_T is parallel to the document's pointing axis y_2,
but displaced from it by a3, d4 and the tool offsets; the document's pan/tilt (derive.point)
therefore misses by those offsets. :func:`point_tool` solves pan and tilt on the full model (roll
and elbow held at given values, default 0), with the document's solution as warm start, so that
the ray from the tool origin along +x_T passes through the target.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from functools import lru_cache
from typing import Any

import casadi as ca
import numpy as np

from derive.model.parse import ArmModel
from derive.symbolic.arms import resolve
from derive.numeric import inputs
from derive.ik.ipopt import OPTIONS, jsonable, limits, run
from derive.ik.casadi_model import where_function
from derive.numeric.api import as_joint_array, as_target_array, point

#: Tool pointing counts as achieved when the angle between x_T and the target ray is below this (rad).
POINTING_TOL = 1e-6


@dataclass
class PointResult:
    """Result of :func:`point_tool`. q = (pan, tilt, roll, elbow) in rad; angles in rad, unsigned, in
    [0, pi]; target (3,) in m, base frame; time in s; iterations: IPOPT iterations over all starts.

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
        """JSON-ready dict (arrays as lists; units as in the fields: rad, m, s)."""
        return jsonable(asdict(self))


@lru_cache(maxsize=None)
def _pointing_problems(arm: str) -> tuple[ca.Function, ca.Function, ca.Function]:
    """Build (once per arm), over x = (pan, tilt) rad with parameters (target m base frame, roll, elbow,
    warm pan, warm tilt rad): the exact problem min 1/2 |x - warm|^2 s.t. y_T.u = z_T.u = 0, x_T.u >= 0
    (u = target - tool origin, m), the closest problem min 1 - x_T.u/|u| (dimensionless), and
    (x, par) -> (x_T, u)."""
    x = ca.SX.sym("pan_tilt", 2)
    par = ca.SX.sym("par", 7)  # target (3), roll, elbow, warm pan, warm tilt
    t = where_function(arm)(ca.vertcat(x, par[3:5]))
    u = par[:3] - t[:3, 3]  # ray from the tool origin to the target
    axes = t[:3, :3]
    g = ca.vertcat(ca.dot(axes[:, 1], u), ca.dot(axes[:, 2], u), ca.dot(axes[:, 0], u))
    exact = ca.nlpsol(
        f"point_exact_{resolve(arm).arm}", "ipopt", {"x": x, "p": par, "f": 0.5 * ca.sumsqr(x - par[5:7]), "g": g}, OPTIONS
    )
    misalign = 1.0 - ca.dot(axes[:, 0], u) / ca.norm_2(u)
    closest = ca.nlpsol(f"point_closest_{resolve(arm).arm}", "ipopt", {"x": x, "p": par, "f": misalign}, OPTIONS)
    geom = ca.Function(f"point_geom_{resolve(arm).arm}", [x, par], [axes[:, 0], u])
    return exact, closest, geom


def _pointing_warm_starts(target: np.ndarray, arm: str, solution: int | None) -> list[tuple[str, np.ndarray]]:
    """Pan/tilt warm starts (rad): ("document<s>", derive.point(target, arm, s)) for the requested
    solution(s), target (3,) in m, base frame; for a target within
    |d2| of the pan axis, where the document's pointing has no solution, a fixed 3x3 grid of pan/tilt
    ("grid<k>") instead."""
    try:
        return [(f"document{s}", point(target, arm, s)) for s in ((1, 2) if solution is None else (solution,))]
    except ValueError:
        lb, ub = limits(arm)
        pans, tilts = np.linspace(lb[0], ub[0], 5)[1:4], np.linspace(lb[1], ub[1], 5)[1:4]
        return [(f"grid{k}", np.array([p, t])) for k, (p, t) in enumerate((p, t) for p in pans for t in tilts)]


def pointing_error(q: object, target_xyz: object, arm: str | ArmModel = "left") -> float:
    """Angle (rad, unsigned, in [0, pi]) between the tool's x_T axis and the ray from the tool origin to
    ``target_xyz`` (3,) (base frame, m) at joint angles ``q`` (4,) (rad): 0 when x_T points at it."""
    a, _ = as_joint_array(q)
    tgt, _ = as_target_array(target_xyz)
    t = np.array(where_function(arm)(a[0]), dtype=float)
    u = tgt[0] - t[:3, 3]
    x = t[:3, 0]
    return float(np.arctan2(np.linalg.norm(np.cross(x, u)), x @ u))


def _check_inputs(target_xyz: object, arm: object, roll: object, elbow: object, solution: object) -> tuple:  # type: ignore[type-arg]
    """Validated (target (1, 3) m, (roll, elbow) rad within their limits, solution None/1/2) of
    :func:`point_tool`; ValueError naming the argument otherwise."""
    tgt, single = as_target_array(target_xyz)
    if not single:
        raise ValueError(f"target_xyz must have shape (3,), got {np.shape(target_xyz)}")
    inputs.bounded_targets(tgt, "target_xyz")
    if solution is not None:
        solution = inputs.choice(solution, "solution", (1, 2))
    lb, ub = limits(arm)
    fixed = np.array([inputs.real_scalar(v, name, lb[i], ub[i]) for name, v, i in (("roll", roll, 2), ("elbow", elbow, 3))])
    return tgt, fixed, solution


def point_tool(
    target_xyz: object, arm: str | ArmModel = "left", roll: float = 0.0, elbow: float = 0.0, solution: int | None = None
) -> PointResult:
    """Pan and tilt (rad) that point the tool's approach axis x_T (= y_4, along the forearm toward
    the fingertips) at ``target_xyz`` (base frame, m), roll = theta3 and elbow = theta4 held fixed
    (rad, default 0: the straight arm of the document's pointing).

    Warm starts: the document's pan/tilt derive.point(target, arm, s) (the y_2 pointing, closed form),
    clipped to the limits, for s = ``solution`` or, when None, both solutions in turn: the first that
    points wins, so a pointable target usually costs one solve. Constraints:
    the target lies on the +x_T ray from the tool origin (y_T.u = z_T.u = 0, x_T.u >= 0, u = target -
    tool origin), pan and tilt within their limits. If that fails, the misalignment 1 - x_T.u/|u| is
    minimised within the limits instead (closest pointing). success: angular error <= POINTING_TOL.
    A target within |d2| of the pan axis (no document solution) is started from a pan/tilt grid, and
    document_error_rad is then NaN. Raises ValueError for bad input."""
    arm = resolve(arm)
    tgt, fixed, solution = _check_inputs(target_xyz, arm, roll, elbow, solution)
    _pointing_problems(arm)  # built once per arm, outside the timing
    start_time = time.perf_counter()
    lb, ub = limits(arm)
    warms = _pointing_warm_starts(tgt[0], arm, solution)
    exact, closest, _ = _pointing_problems(arm)
    best, iters = None, 0
    for phase, solver, g in (("", exact, {"lbg": [0, 0, 0], "ubg": [0, 0, np.inf]}), ("closest:", closest, {})):
        for s, warm_raw in warms:
            warm = np.clip(warm_raw, lb[:2], ub[:2])
            x, it, _ = run(solver, warm, np.concatenate([tgt[0], fixed, warm]), lb[:2], ub[:2], **g)
            iters += it
            q = np.concatenate([x, fixed])
            err = pointing_error(q, tgt[0], arm)
            doc_err = pointing_error(np.concatenate([warm_raw, fixed]), tgt[0], arm) if s.startswith("document") else np.nan
            if best is None or (err < best[1] and best[1] > POINTING_TOL):  # the first success is kept
                best = (q, err, doc_err, f"{phase}{s}")
            if best[1] <= POINTING_TOL:
                break  # the first success is kept anyway: the other warm starts cannot change the result
        if best[1] <= POINTING_TOL:
            break
    q, err, doc_err, start = best
    return PointResult(q, bool(err <= POINTING_TOL), err, doc_err, iters, time.perf_counter() - start_time, start, arm.arm, tgt[0].copy())
