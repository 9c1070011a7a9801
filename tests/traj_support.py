"""Random state-to-state cases for the generated trajectory unit (ade_traj.c), Ruckig's answer for
them, and the checks of a plan against its limits. Shared by tests/test_traj_c.py and the
trajectories notebook; no pytest here.

A case: per joint limits (vel, acc, jerk), a start state (q0, qd0, qdd0) from which the limits can be
kept (|qd0| <= vel, |qdd0| <= acc and the velocity where the acceleration can first be brought to
zero, qd0 + qdd0 |qdd0| / (2 jerk), within +-vel: Ruckig brakes from any other state, beyond its
limits) and a goal at rest. Classes: "rest" (qd0 = qdd0 = 0), "general" (any such state).
"""

from __future__ import annotations

import numpy as np

#: joint range of the random cases: wide enough that no overshoot reaches it (the plan's range check
#: is tested on its own)
WIDE = 1e6


def random_cases(n: int, kind: str, seed: int, limits: str = "random") -> dict[str, np.ndarray]:
    """``n`` cases of class ``kind`` ("rest" or "general"): arrays q0, qd0, qdd0, q_goal (n, 4) and
    vel, acc, jerk (n, 4). ``limits``: "random" (each joint's limits drawn over a decade or more
    around the model's placeholders) or "model" (2 rad/s, 10 rad/s^2, 100 rad/s^3)."""
    rng = np.random.default_rng(seed)
    shape = (n, 4)
    if limits == "model":
        vel, acc, jerk = np.full(shape, 2.0), np.full(shape, 10.0), np.full(shape, 100.0)
    else:
        vel = 10 ** rng.uniform(-0.7, 0.7, shape) * 2.0
        acc = 10 ** rng.uniform(-1.0, 1.0, shape) * 10.0
        jerk = 10 ** rng.uniform(-1.0, 1.5, shape) * 100.0
    q0 = rng.uniform(-1.6, 1.6, shape)
    # distances from tiny to a few rad
    q_goal = q0 + rng.choice([-1.0, 1.0], shape) * 10 ** rng.uniform(-4, 0.6, shape)
    if kind == "rest":
        qd0 = np.zeros(shape)
        qdd0 = np.zeros(shape)
    else:
        # |qdd0| <= sqrt(4 jerk vel): else no velocity in [-vel, vel] keeps the natural velocity within it
        qdd0 = rng.uniform(-1.0, 1.0, shape) * np.minimum(acc, np.sqrt(4 * jerk * vel))
        lo = np.maximum(-vel, np.where(qdd0 < 0, -vel + qdd0 ** 2 / (2 * jerk), -vel))
        hi = np.minimum(vel, np.where(qdd0 > 0, vel - qdd0 ** 2 / (2 * jerk), vel))
        qd0 = rng.uniform(lo, hi)
        # a share of states within 1e-6 of the edge of the feasible set (on it, Ruckig's own rounding
        # may take the state for one beyond its limits, and brake)
        edge = rng.random(shape) < 0.05
        qd0 = np.where(edge, np.where(rng.random(shape) < 0.5, lo + 1e-6 * (hi - lo), hi - 1e-6 * (hi - lo)), qd0)
    return {"q0": q0, "qd0": qd0, "qdd0": qdd0, "q_goal": q_goal, "vel": vel, "acc": acc, "jerk": jerk}


def limits_array(case: dict[str, np.ndarray]) -> np.ndarray:
    """The cases' ade_traj_limits (n, 5, 4): q_min, q_max (a wide range), vel, acc, jerk."""
    n = len(case["q0"])
    return np.stack([np.full((n, 4), -WIDE), np.full((n, 4), WIDE), case["vel"], case["acc"], case["jerk"]], axis=1)


def ruckig_durations(case: dict[str, np.ndarray], independent: bool = False) -> np.ndarray:
    """Ruckig's time-synchronised duration of each case (n,) (or, with ``independent``, each joint's
    own minimal duration (n, 4)); NaN where Ruckig reports an error."""
    from ruckig import InputParameter, Result, Ruckig, Trajectory

    otg, inp, traj = Ruckig(4), InputParameter(4), Trajectory(4)
    n = len(case["q0"])
    out = np.full((n, 4) if independent else n, np.nan)
    for i in range(n):
        inp.current_position = case["q0"][i]
        inp.current_velocity = case["qd0"][i]
        inp.current_acceleration = case["qdd0"][i]
        inp.target_position = case["q_goal"][i]
        inp.target_velocity = [0.0] * 4
        inp.target_acceleration = [0.0] * 4
        inp.max_velocity = case["vel"][i]
        inp.max_acceleration = case["acc"][i]
        inp.max_jerk = case["jerk"][i]
        if otg.calculate(inp, traj) in (Result.Working, Result.Finished):
            out[i] = traj.independent_min_durations if independent else traj.duration
    return out


def plan_checks(fields: dict[str, np.ndarray], case: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Per case, from the planned segments (derive.native.clib.traj_fields), computed in double:
    "vel", "acc", "jerk": the largest |value| / limit over every joint and time (the velocity's
    extremes inside a segment included); "end": the largest |q - q_goal| at each joint's end (rad);
    "end_v", "end_a": the largest |qd|, |qdd| there; "jump": the largest mismatch between one
    segment's end state and the next one's start (continuity); "finish": the largest time between
    a joint's end and the trajectory's duration... (s, >= 0: every joint ends by the duration)."""
    t, j = fields["t"].astype(float), fields["j"].astype(float)
    p, v, a = fields["p"].astype(float), fields["v"].astype(float), fields["a"].astype(float)
    dt = np.diff(t, axis=-1)
    # state at each segment's end
    pe = p + dt * (v + dt * (a / 2 + dt * j / 6))
    ve = v + dt * (a + dt * j / 2)
    ae = a + dt * j
    # velocity extreme inside a segment: where a + j s = 0
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(j != 0, -a / j, -1.0)
    inside = (s > 0) & (s < dt)
    vin = np.where(inside, v + s * (a + s * j / 2), 0.0)
    vmax = np.maximum(np.maximum(np.abs(v), np.abs(ve)), np.abs(vin)).max(axis=-1)
    amax = np.maximum(np.abs(a), np.abs(ae)).max(axis=-1)
    jmax = np.where(dt > 0, np.abs(j), 0.0).max(axis=-1)
    jump = np.maximum.reduce([np.abs(pe[..., :-1] - p[..., 1:]), np.abs(ve[..., :-1] - v[..., 1:]),
                              np.abs(ae[..., :-1] - a[..., 1:])]).max(axis=(-1, -2))
    return {
        "vel": (vmax / case["vel"]).max(axis=-1),
        "acc": (amax / case["acc"]).max(axis=-1),
        "jerk": (jmax / case["jerk"]).max(axis=-1),
        "end": np.abs(pe[..., -1] - case["q_goal"]).max(axis=-1),
        "end_v": np.abs(ve[..., -1]).max(axis=-1),
        "end_a": np.abs(ae[..., -1]).max(axis=-1),
        "jump": jump,
        "finish": (fields["duration"].astype(float)[:, None] - t[..., -1]).min(axis=-1),
    }
