"""Joint-space moves: :func:`joint_move` and the :class:`Trajectory` every move returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from derive.model.parse import ArmModel
from derive.numeric.api import as_joint_array
from derive.numeric.dynamics import inverse_dynamics
from derive.symbolic.arms import resolve

#: rad, rad/s... the limit names of a Trajectory and of the model (ArmModel fields)
LIMIT_FIELDS = {"velocity": "velocity_max", "acceleration": "acceleration_max", "jerk": "jerk_max",
                "effort": "effort_max"}


def need(module: str) -> Any:
    """Import an engine of the ``traj`` extra, or say how to install it (NotImplementedError)."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise NotImplementedError(f"this needs the package {module!r}: pip install 'derive-ade[traj]'") from None


@dataclass(frozen=True)
class Trajectory:
    """A timed joint trajectory sampled every ``dt``: t (N,) s, q (N, 4) rad, qd rad/s, qdd rad/s^2,
    tau (N, 4) N*m = inverse_dynamics(q, qd, qdd) (the joint torques of the move, gravity included).
    ``limits``: the per-joint magnitudes it was planned within (velocity, acceleration, jerk, effort);
    ``engine``: which planner made it; ``kind``: "joint" or "line"; ``path``: for a line, the tool
    points (M, 3) the path was sampled at."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    limits: dict[str, np.ndarray]
    arm: str
    engine: str
    kind: str
    path: np.ndarray | None = field(default=None)

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @property
    def jerk(self) -> np.ndarray:
        """Finite-difference jerk (N, 4), rad/s^3 (from the sampled qdd)."""
        return np.gradient(self.qdd, self.t, axis=0) if len(self.t) > 1 else np.zeros_like(self.qdd)

    def peaks(self) -> dict[str, np.ndarray]:
        """Per joint, the largest |value| over the samples: velocity, acceleration, effort (tau)
        (and jerk for a joint move, whose jerk is bounded; a line's TOPP-RA parametrisation is not
        jerk-limited)."""
        out = {"velocity": np.abs(self.qd).max(axis=0), "acceleration": np.abs(self.qdd).max(axis=0),
               "effort": np.abs(self.tau).max(axis=0)}
        if self.kind == "joint":
            out["jerk"] = np.abs(self.jerk).max(axis=0)
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: duration, peaks and limits per joint, and the samples."""
        peaks = self.peaks()
        return {
            "arm": self.arm, "kind": self.kind, "engine": self.engine, "duration_s": self.duration,
            "samples": len(self.t),
            "peaks": {k: v.tolist() for k, v in peaks.items()},
            "limits": {k: self.limits[k].tolist() for k in peaks},
            "t": self.t.tolist(), "q": self.q.tolist(), "qd": self.qd.tolist(), "qdd": self.qdd.tolist(),
            "tau": self.tau.tolist(),
        }


def model_limits(model: ArmModel, velocity_scale: float = 1.0, acceleration_scale: float = 1.0,
                 jerk_scale: float = 1.0, effort_scale: float = 1.0) -> dict[str, np.ndarray]:
    """The model's per-joint limits (magnitudes), each scaled by a factor in (0, 1]."""
    scales = {"velocity": velocity_scale, "acceleration": acceleration_scale, "jerk": jerk_scale, "effort": effort_scale}
    out = {}
    for name, attr in LIMIT_FIELDS.items():
        s = float(scales[name])
        if not (np.isfinite(s) and 0.0 < s <= 1.0):
            raise ValueError(f"the {name} scale must be in (0, 1], got {scales[name]!r}")
        out[name] = s * np.asarray(getattr(model, attr), dtype=float)
    return out


def check_goal(q_goal: np.ndarray, model: ArmModel, what: str = "the goal") -> None:
    """ValueError naming the first joint of ``q_goal`` outside the joint limits."""
    for i in range(4):
        if not model.q_min[i] <= q_goal[i] <= model.q_max[i]:
            raise ValueError(f"{what}: joint {i + 1} = {q_goal[i]:.6g} rad is outside its limits "
                             f"[{model.q_min[i]:.6g}, {model.q_max[i]:.6g}] rad")


def _vector(x: object, name: str, default: float = 0.0) -> np.ndarray:
    if x is None:
        return np.full(4, default)
    a, single = as_joint_array(x, name)
    if not single:
        raise ValueError(f"{name} must have shape (4,), got {np.shape(x)}")
    return a[0]


def sample_times(duration: float, dt: float) -> np.ndarray:
    """0, dt, 2 dt, ... and the duration itself as the last sample."""
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a positive number of seconds, got {dt!r}")
    n = int(np.floor(duration / dt + 1e-9))
    t = np.arange(n + 1) * dt
    return t if t[-1] >= duration - 1e-12 else np.append(t, duration)


def joint_move(q_goal: object, q0: object, qd0: object = None, qdd0: object = None, qd_goal: object = None,
               qdd_goal: object = None, arm: str | ArmModel = "left", dt: float = 0.001,
               velocity_scale: float = 1.0, acceleration_scale: float = 1.0, jerk_scale: float = 1.0,
               payload_kg: float = 0.0, engine: str = "ruckig") -> Trajectory:
    """The time-optimal jerk-limited move from (q0, qd0, qdd0) to (q_goal, qd_goal, qdd_goal), all 4
    joints time-synchronised (they start and finish together), within the model's per-joint
    velocity/acceleration/jerk limits (times the scales, in (0, 1]). Sampled every ``dt`` seconds.

    ``engine``: "ruckig" (any target state) or "generated" (the compiled ade_traj C unit, the
    firmware's generator: the goal at rest only). ValueError: bad shapes or values, the goal outside
    the joint limits, a start state beyond the dynamic limits, a scale outside (0, 1]."""
    model = resolve(arm)
    goal, start = _vector(q_goal, "q_goal"), _vector(q0, "q0")
    v0, a0 = _vector(qd0, "qd0"), _vector(qdd0, "qdd0")
    vg, ag = _vector(qd_goal, "qd_goal"), _vector(qdd_goal, "qdd_goal")
    check_goal(goal, model)
    limits = model_limits(model, velocity_scale, acceleration_scale, jerk_scale)
    for name, x, lim in (("qd0", v0, "velocity"), ("qdd0", a0, "acceleration"), ("qd_goal", vg, "velocity"),
                         ("qdd_goal", ag, "acceleration")):
        over = np.nonzero(np.abs(x) > limits[lim])[0]
        if over.size:
            i = int(over[0])
            raise ValueError(f"{name}: joint {i + 1} = {x[i]:.6g} is beyond its {lim} limit {limits[lim][i]:.6g}")
    if engine == "ruckig":
        t, q, qd, qdd = _ruckig(start, v0, a0, goal, vg, ag, limits, dt)
    elif engine == "generated":
        if np.any(vg != 0) or np.any(ag != 0):
            raise ValueError("engine 'generated' plans to a goal at rest: qd_goal and qdd_goal must be 0")
        t, q, qd, qdd = _generated(start, v0, a0, goal, model, limits, dt)
    else:
        raise ValueError(f"engine must be 'ruckig' or 'generated', got {engine!r}")
    tau = inverse_dynamics(q, qd, qdd, model, payload_kg)
    return Trajectory(t, q, qd, qdd, tau, limits, model.arm, engine, "joint")


def _ruckig(q0, v0, a0, qg, vg, ag, limits, dt):  # type: ignore[no-untyped-def]
    ruckig = need("ruckig")
    otg, inp, traj = ruckig.Ruckig(4), ruckig.InputParameter(4), ruckig.Trajectory(4)
    inp.current_position, inp.current_velocity, inp.current_acceleration = q0, v0, a0
    inp.target_position, inp.target_velocity, inp.target_acceleration = qg, vg, ag
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = limits["velocity"], limits["acceleration"], limits["jerk"]
    result = otg.calculate(inp, traj)
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise ValueError(f"no trajectory within the limits from this state (Ruckig: {result.name})")
    t = sample_times(traj.duration, dt)
    states = np.array([traj.at_time(float(x)) for x in t])  # (N, 3, 4)
    return t, states[:, 0], states[:, 1], states[:, 2]


def _generated(q0, v0, a0, qg, model, limits, dt):  # type: ignore[no-untyped-def]
    from derive.native import compiled
    from derive.native.clib import STATUS, traj_fields

    lib = compiled.library("double")
    lim = np.stack([model.q_min, model.q_max, limits["velocity"], limits["acceleration"], limits["jerk"]])
    tr, st = lib.traj_plan(lim, q0, v0, a0, qg)
    if st[0] != 0:
        raise ValueError(f"ade_traj_plan: {STATUS[st[0]]} (a start state beyond the limits, or a move "
                         "that would leave the joint range)")
    t = sample_times(float(traj_fields(tr)["duration"][0]), dt)
    q, qd, qdd, _ = lib.traj_sample(tr, t[None, :])
    return t, q[0], qd[0], qdd[0]
