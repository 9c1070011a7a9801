"""A straight tool path, time-parameterised: :func:`line_move`."""

from __future__ import annotations

import logging

import numpy as np

from derive.model.parse import ArmModel
from derive.numeric.api import where
from derive.numeric.dynamics import inverse_dynamics
from derive.numeric.api import gravity_torque
from derive.symbolic.arms import load_model, resolve
from derive.trajectory.joint import Trajectory, _vector, check_goal, model_limits, need, sample_times

#: Path sampling: one IK point per PATH_STEP_M of tool travel (at least PATH_MIN_POINTS points).
PATH_STEP_M = 0.002
PATH_MIN_POINTS = 51
#: Largest joint change between two path points (rad) taken as the same IK branch; more is a jump
#: (a change of branch, or a singularity on the way).
MAX_JOINT_STEP = 0.25


class PathError(ValueError):
    """The line cannot be followed: it leaves the workspace or the joint range, the IK jumps, or no
    timing keeps the limits. ``s`` is the path fraction (0 start, 1 target) where it fails, ``point``
    the tool point there (m)."""

    def __init__(self, message: str, s: float, point: np.ndarray) -> None:
        super().__init__(message)
        self.s = float(s)
        self.point = np.asarray(point, dtype=float)


def _ik_tracking(points: np.ndarray, q0: np.ndarray, model: ArmModel) -> tuple[np.ndarray, np.ndarray]:
    """Joint angles along ``points`` (M, 3), each solved from the previous one (the tracking path of
    ade_ik): (q (M, 4), status (M,), 0 = reached). The shipped model runs the compiled ade_ik; another
    model file its own IK (derive.solve_ik, the previous point as the warm start)."""
    qs = np.empty((len(points), 4))
    st = np.zeros(len(points), dtype=int)
    qs[0] = q0
    if model == load_model(model.arm):
        from derive.native import compiled

        lib = compiled.library("double")
        for k in range(1, len(points)):
            q, _, s = lib.ik(points[k], qs[k - 1], model.arm)
            qs[k], st[k] = q[0], s[0]
            if s[0] != 0:
                break
        return qs, st
    from derive.ik.position import solve_ik

    for k in range(1, len(points)):
        r = solve_ik(points[k], model, q0=qs[k - 1])
        qs[k], st[k] = r.q, 0 if r.success else 4
        if not r.success:
            break
    return qs, st


def _path(target: object, q0: np.ndarray, model: ArmModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The line from the tool origin at q0 to ``target``: (s (M,), points (M, 3), q (M, 4)), or PathError."""
    p1 = np.asarray(target, dtype=float).reshape(-1)
    if p1.shape != (3,) or not np.all(np.isfinite(p1)):
        raise ValueError(f"the target must be 3 finite numbers (m), got {target!r}")
    p0 = where(q0, model)[:3, 3]
    length = float(np.linalg.norm(p1 - p0))
    m = max(PATH_MIN_POINTS, int(np.ceil(length / PATH_STEP_M)) + 1)
    s = np.linspace(0.0, 1.0, m)
    points = p0 + s[:, None] * (p1 - p0)
    qs, st = _ik_tracking(points, q0, model)
    bad = np.nonzero(st)[0]
    if bad.size:
        k = int(bad[0])
        raise PathError(f"the line leaves the workspace within the joint limits at s = {s[k]:.3f} "
                        f"({s[k] * length * 1e3:.0f} mm of {length * 1e3:.0f} mm), tool point "
                        f"[{points[k][0]:.4f}, {points[k][1]:.4f}, {points[k][2]:.4f}] m", s[k], points[k])
    step = np.abs(np.diff(qs, axis=0)).max(axis=1)
    jumps = np.nonzero(step > MAX_JOINT_STEP)[0]
    if jumps.size:
        k = int(jumps[0]) + 1
        raise PathError(f"the joint solution jumps by {step[k - 1]:.2f} rad at s = {s[k]:.3f} (a change of IK "
                        "branch or a singularity on the line)", s[k], points[k])
    return s, points, qs


def _static_check(s: np.ndarray, points: np.ndarray, qs: np.ndarray, model: ArmModel, effort: np.ndarray,
                  payload_kg: float) -> None:
    """PathError where holding the arm still on the path already needs more than the torque limit."""
    g = np.abs(gravity_torque(qs, model, payload_kg))
    over = np.argwhere(g > effort)
    if over.size:
        k, i = (int(x) for x in over[0])
        raise PathError(f"holding the arm at s = {s[k]:.3f} needs {g[k, i]:.2f} N*m at joint {i + 1}, beyond its "
                        f"torque limit {effort[i]:.2f} N*m", s[k], points[k])


def line_move(target: object, q0: object, arm: str | ArmModel = "left", dt: float = 0.001,
              velocity_scale: float = 1.0, acceleration_scale: float = 1.0, effort_scale: float = 1.0,
              payload_kg: float = 0.0, gridpoints: int = 201) -> Trajectory:
    """The tool origin along the straight line from its position at q0 (at rest) to ``target``
    (base frame, m), to rest there: the path sampled through the IK's tracking path, then
    time-optimal under the joint velocity and acceleration limits (times the scales) and the joint
    torque limits (effort, times its scale), torques from derive.inverse_dynamics, by TOPP-RA on ``gridpoints``
    stages. PathError (a ValueError) says where the line leaves the workspace, the joint range or
    the torque limits; the joint values of the line's points stay within the joint limits (the IK's
    answers are)."""
    toppra = need("toppra")
    model = resolve(arm)
    start = _vector(q0, "q0")
    check_goal(start, model, "the start q0")
    limits = model_limits(model, velocity_scale, acceleration_scale, effort_scale=effort_scale)
    s, points, qs = _path(target, start, model)
    _static_check(s, points, qs, model, limits["effort"], payload_kg)
    logging.getLogger("toppra").setLevel(logging.WARNING)
    path = toppra.SplineInterpolator(s, qs)
    vlim = np.stack([-limits["velocity"], limits["velocity"]], axis=1)
    alim = np.stack([-limits["acceleration"], limits["acceleration"]], axis=1)
    tlim = np.stack([-limits["effort"], limits["effort"]], axis=1)

    def inv_dyn(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        return inverse_dynamics(q, qd, qdd, model, payload_kg)

    constraints = [toppra.constraint.JointVelocityConstraint(vlim),
                   toppra.constraint.JointAccelerationConstraint(alim),
                   toppra.constraint.JointTorqueConstraint(inv_dyn, tlim, np.zeros(4))]
    algo = toppra.algorithm.TOPPRA(constraints, path, gridpoints=np.linspace(0.0, 1.0, gridpoints),
                                   parametrizer="ParametrizeConstAccel")
    timed = algo.compute_trajectory(0.0, 0.0)
    if timed is None:
        raise PathError("no timing of the line keeps the velocity, acceleration and torque limits", 0.0, points[0])
    t = sample_times(float(timed.duration), dt)
    q, qd, qdd = timed(t), timed(t, 1), timed(t, 2)
    tau = inverse_dynamics(q, qd, qdd, model, payload_kg)
    return Trajectory(t, q, qd, qdd, tau, limits, model.arm, "toppra", "line", points)


def naive_line_duration(traj: Trajectory, payload_kg: float = 0.0) -> float:
    """The duration of the same line with a naive timing: a trapezoidal path speed (constant path
    acceleration over the first and last quarter of the time, constant speed between), the
    shortest such timing that keeps the joint velocity, acceleration and torque limits at every
    path point: the baseline a time-optimal parametrisation is measured against."""
    pts = traj.path
    if pts is None:
        raise ValueError("naive_line_duration needs a line trajectory (line_move)")
    model = load_model(traj.arm)
    qs, _ = _ik_tracking(pts, traj.q[0], model)
    s = np.linspace(0.0, 1.0, len(pts))
    d1 = np.gradient(qs, s, axis=0)
    d2 = np.gradient(d1, s, axis=0)
    # normalised trapezoid s(u), u = t / T in [0, 1]: accelerate over u < 1/4, cruise, decelerate
    u = np.interp(s, np.array([0.0, 1 / 12, 11 / 12, 1.0]), np.array([0.0, 0.25, 0.75, 1.0]))  # rough inverse
    for _ in range(30):  # solve s(u) = s for u by Newton on the exact trapezoid
        su = np.where(u < 0.25, 8 / 3 * u ** 2, np.where(u > 0.75, 1 - 8 / 3 * (1 - u) ** 2, (4 * u - 0.5) / 3))
        dsu = np.where(u < 0.25, 16 / 3 * u, np.where(u > 0.75, 16 / 3 * (1 - u), 4 / 3))
        u = np.clip(u - (su - s) / np.maximum(dsu, 1e-9), 0.0, 1.0)
    ds = np.where(u < 0.25, 16 / 3 * u, np.where(u > 0.75, 16 / 3 * (1 - u), 4 / 3))
    dds = np.where(u < 0.25, 16 / 3, np.where(u > 0.75, -16 / 3, 0.0))

    def ok(T: float) -> bool:
        qd = d1 * (ds / T)[:, None]
        qdd = d1 * (dds / T ** 2)[:, None] + d2 * ((ds / T) ** 2)[:, None]
        tau = inverse_dynamics(qs, qd, qdd, model, payload_kg)
        return bool(np.all(np.abs(qd) <= traj.limits["velocity"]) and np.all(np.abs(qdd) <= traj.limits["acceleration"])
                    and np.all(np.abs(tau) <= traj.limits["effort"]))

    lo, hi = 0.0, max(traj.duration, 1e-3)
    while not ok(hi):
        lo, hi = hi, 2 * hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi
