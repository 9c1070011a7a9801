"""The scenarios of `derive sim`, their references and their figures (docs/sim.md).

Each scenario is stated for the left arm; the right arm runs its sagittal mirror image (joint angles
S q with S = the mirror's joint signs, points and velocities with the base y component negated), so that
``--arm right`` and ``--arm both`` need no second definition and ``both`` can compare the two arms.

* ``hold``: at rest at HOLD_Q with the payload (default 0.35 kg, known to the feed-forward), 2 s, the
  controller without integral action (ki = 0, unless given), so that the steady state shows what the
  feed-forward does; the same run with the feed-forward off is part of the result.
* ``line``: a straight tool-origin line of LINE_LENGTH_M from where(LINE_Q0) along LINE_DIRECTION in
  LINE_MOVE_S, minimum-jerk profile (position, velocity and acceleration continuous, zero at both ends),
  tracked through the Cartesian reference (ade_ik's tracking path), then LINE_SETTLE_S at the end point.
* ``payload-step``: at rest at HOLD_Q, the plant's payload goes from 0 to the payload (default 0.35 kg)
  at STEP_AT_S; the controller is not told (its payload stays 0): its integral action recovers.
* ``both``: ``line`` on both arms at once, the right arm on the mirrored line.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SCENARIOS = ("hold", "line", "payload-step", "both")
DEFAULT_PAYLOAD_KG = {"hold": 0.35, "line": 0.0, "payload-step": 0.35, "both": 0.0}
HOLD_Q = (0.2, 1.3, -0.3, 0.8)
HOLD_S = 2.0
LINE_Q0 = (0.3, 1.0, -0.4, 0.9)
LINE_DIRECTION = (0.0, 1.0, 1.0)  # normalised: outwards and up, in the left arm's base frame
LINE_LENGTH_M = 0.2
LINE_MOVE_S = 2.0
LINE_SETTLE_S = 0.5
STEP_AT_S = 1.0
STEP_S = 2.0
#: the figures' windows and thresholds
STEADY_WINDOW_S = 0.2
RECOVERY_BAND_RAD = 1e-3


def min_jerk(s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The minimum-jerk profile 10 s^3 - 15 s^4 + 6 s^5 on s in [0, 1] and its first two derivatives."""
    s = np.clip(s, 0.0, 1.0)
    return (s**3 * (10 - 15 * s + 6 * s**2), 30 * s**2 * (1 - s) ** 2, 60 * s * (1 - s) * (1 - 2 * s))


@dataclass
class Plan:
    """A scenario made concrete for the left arm: n cycles, the initial joint angles, the references
    (joint: q, qd, qdd rows; or Cartesian: p, pd rows), the plant's payload events (cycle, kg), the
    payload the controller is told, the integral action default."""

    name: str
    n: int
    q0: np.ndarray
    kind: str  # "joint" | "cartesian"
    q: np.ndarray | None = None
    qd: np.ndarray | None = None
    qdd: np.ndarray | None = None
    p: np.ndarray | None = None
    pd: np.ndarray | None = None
    plant_payload: tuple[tuple[int, float], ...] = ()
    told_payload_kg: float = 0.0
    integral: bool = True
    step_k: int | None = None


def plan(name: str, payload_kg: float, dt: float, where) -> Plan:  # type: ignore[no-untyped-def]
    """The left arm's plan of scenario ``name`` at period ``dt``; ``where(q)``: the tool origin (m)."""
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r}: choose one of {', '.join(SCENARIOS)}")
    if name in ("hold", "payload-step"):
        n = int(round((HOLD_S if name == "hold" else STEP_S) / dt))
        q = np.tile(np.array(HOLD_Q), (n, 1))
        if name == "hold":
            return Plan(name, n, q[0].copy(), "joint", q=q, plant_payload=((0, payload_kg),), told_payload_kg=payload_kg,
                        integral=False)
        k = int(round(STEP_AT_S / dt))
        return Plan(name, n, q[0].copy(), "joint", q=q, plant_payload=((0, 0.0), (k, payload_kg)), told_payload_kg=0.0,
                    step_k=k)
    n = int(round((LINE_MOVE_S + LINE_SETTLE_S) / dt))
    q0 = np.array(LINE_Q0)
    p0 = np.asarray(where(q0), dtype=float)
    u = np.array(LINE_DIRECTION) / np.linalg.norm(LINE_DIRECTION)
    s, sd, _ = min_jerk(np.arange(n) * dt / LINE_MOVE_S)
    p = p0 + LINE_LENGTH_M * s[:, None] * u
    pd = (LINE_LENGTH_M / LINE_MOVE_S) * sd[:, None] * u
    return Plan(name, n, q0, "cartesian", p=p, pd=pd, plant_payload=((0, payload_kg),), told_payload_kg=payload_kg)


def resized(pl: Plan, n: int) -> Plan:
    """The plan cut to its first ``n`` cycles, or extended by holding its last reference (a shortened or
    lengthened run of the same scenario: its events after cycle n are dropped)."""
    if n < 1:
        raise ValueError(f"a run needs at least one cycle, got {n}")
    f = lambda a: None if a is None else np.concatenate([a[:n], np.repeat(a[-1:], max(0, n - len(a)), axis=0)])  # noqa: E731
    qd = None if pl.qd is None else f(pl.qd)
    if qd is not None and n > pl.n:
        qd[pl.n:] = 0.0
    pd = None if pl.pd is None else f(pl.pd)
    if pd is not None and n > pl.n:
        pd[pl.n:] = 0.0
    qdd = None if pl.qdd is None else f(pl.qdd)
    if qdd is not None and n > pl.n:
        qdd[pl.n:] = 0.0
    step = pl.step_k if pl.step_k is not None and pl.step_k < n else None
    return Plan(pl.name, n, pl.q0, pl.kind, q=f(pl.q), qd=qd, qdd=qdd, p=f(pl.p), pd=pd,
                plant_payload=tuple(e for e in pl.plant_payload if e[0] < n), told_payload_kg=pl.told_payload_kg,
                integral=pl.integral, step_k=step)


def mirror(model_path: str | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(S, P): the joint signs (right q = S left q) and the base-frame point map (a diagonal of +-1) of the
    sagittal mirror of the model file's two DH tables (derive.symbolic.mirror, NumPy route)."""
    from derive.symbolic.arms import load_model
    from derive.symbolic.mirror import numeric_map

    mm = numeric_map(load_model("left", model_path), load_model("right", model_path))
    p = np.ones(3)
    p["xyz".index(mm.plane_normal)] = -1.0
    return np.array(mm.joint_signs, dtype=float), p


def mirrored(pl: Plan, signs: np.ndarray, pmap: np.ndarray) -> Plan:
    """The right arm's plan: the left plan through the sagittal mirror (``mirror()``)."""
    f = lambda a, s: None if a is None else a * s  # noqa: E731
    return Plan(pl.name, pl.n, pl.q0 * signs, pl.kind, q=f(pl.q, signs), qd=f(pl.qd, signs),
                qdd=f(pl.qdd, signs), p=f(pl.p, pmap), pd=f(pl.pd, pmap), plant_payload=pl.plant_payload,
                told_payload_kg=pl.told_payload_kg, integral=pl.integral, step_k=pl.step_k)
