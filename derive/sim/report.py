"""What `derive sim` writes: the JSON summary, the record of a run (a joint trajectory a viewer can play
back) and the plot (docs/sim.md states the formats)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from derive.emit.urdf import JOINTS
from derive.native import ctrl as nctrl
from derive.sim.run import Result, _fig

RECORD_FORMAT = "ade-sim-record/1"
#: decimals kept in a record: 1e-9 rad, m, N*m (far below what a viewer shows; keeps files small)
RECORD_DECIMALS = 9


def _controller(result: Result) -> dict[str, Any]:
    cfg = result.configs[result.arms[0]]
    return {"mode": result.settings.mode, "precision": result.settings.precision, "loop": "pil" if result.settings.pil else result.settings.loop,
            "feedforward": bool(cfg.feedforward), "payload_kg": _fig(cfg.payload_kg), "period_s": _fig(cfg.period_s),
            **{k: [_fig(v) for v in getattr(cfg, k)] for k in ("kp", "kd", "ki", "i_max", "tau_max")}}


def summary(result: Result, timing: bool = True) -> dict[str, Any]:
    """The JSON of a run. Deterministic (two runs give the same) except the "timing" object (wall clock),
    left out with ``timing=False``."""
    n = len(result.trace.t)
    dt = float(result.trace.t[1] - result.trace.t[0]) if n > 1 else 0.0
    out: dict[str, Any] = {"scenario": result.scenario, "arms": list(result.arms), "duration_s": _fig(n * dt),
                           "payload_kg": _fig(result.payload_kg), "controller": _controller(result),
                           "figures": result.figures}
    if "mirror_error_rad" in result.extra:
        out["mirror_error_rad"] = _fig(result.extra["mirror_error_rad"])
    if result.without_feedforward is not None:
        out["without_feedforward"] = {"figures": result.without_feedforward.figures}
    if result.pil is not None:
        out["pil"] = result.pil.summary()  # instruction counts: deterministic under -icount
    if timing:
        wall = result.trace.wall_s + (result.without_feedforward.trace.wall_s if result.without_feedforward else 0.0)
        sim = n * dt * (2 if result.without_feedforward else 1)
        out["timing"] = {"wall_s": round(wall, 4), "real_time_factor": round(sim / wall, 1) if wall > 0 else None}
    return out


def to_json(result: Result, timing: bool = True) -> str:
    return json.dumps(summary(result, timing), indent=2, allow_nan=False) + "\n"


def record(result: Result) -> dict[str, Any]:
    """The run as a joint trajectory (docs/sim.md, "Record format")."""
    from derive.sim.plant import MJCF

    tr = result.trace
    r = lambda a: np.round(np.asarray(a, dtype=float), RECORD_DECIMALS).tolist()  # noqa: E731
    arms = {}
    for a in result.arms:
        t, pl = tr.arms[a], result.plans[a]
        arms[a] = {"base_m": r(result_base(result, a)), "joints": list(JOINTS), "reference": pl.kind,
                   "q_rad": r(t.q), "q_ref_rad": r(t.out["q_ref"] if t.out is not None else pl.q),
                   "tool_m": r(t.tool), "tool_ref_m": r(result.tool_ref[a]), "tau_nm": r(t.tau), "status": t.status.tolist()}
    key = result.arms[0] if len(result.arms) == 1 else "both"
    return {"format": RECORD_FORMAT, "scenario": result.scenario, "mjcf": MJCF[key],
            "period_s": _fig(tr.t[1] - tr.t[0]), "samples": len(tr.t), "t_s": r(tr.t),
            "events": [{"t_s": _fig(e.k * (tr.t[1] - tr.t[0])), "arm": e.arm, "payload_kg": _fig(e.payload_kg)}
                       for e in tr.events],
            "status_names": list(nctrl.STATUS), "arms": arms}


def result_base(result: Result, arm: str) -> np.ndarray:
    """The arm's base origin in MuJoCo's world (m): 0, or the mounting offset with both arms."""
    from derive.emit.urdf import MOUNT_Y_M

    if len(result.arms) == 1:
        return np.zeros(3)
    return np.array([0.0, MOUNT_Y_M if arm == "left" else -MOUNT_Y_M, 0.0])


def write_record(result: Result, path: Path) -> None:
    Path(path).write_text(json.dumps(record(result), allow_nan=False, separators=(",", ":")) + "\n", encoding="utf-8")


def plot(result: Result, path: Path) -> None:
    """Joint errors, torques and the tool path against its reference, one column per arm (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    arms = result.arms
    fig, axes = plt.subplots(3, len(arms), figsize=(6.5 * len(arms), 9), squeeze=False)
    tr = result.trace
    for j, a in enumerate(arms):
        t, pl = tr.arms[a], result.plans[a]
        q_ref = t.out["q_ref"] if t.out is not None else pl.q
        ax = axes[0, j]
        for i, name in enumerate(JOINTS):
            ax.plot(tr.t, 1e3 * (q_ref[:, i] - t.q[:, i]), label=name)
        if result.without_feedforward is not None:
            off = result.without_feedforward.trace.arms[a]
            ax.plot(tr.t, 1e3 * np.abs(off.out["q_ref"] - off.q).max(axis=1), "k:", label="max |e|, feed-forward off")
        ax.set_title(f"{result.scenario}, {a} arm: joint error q_ref - q")
        ax.set_ylabel("mrad")
        ax.legend(fontsize=8)
        ax = axes[1, j]
        for i, name in enumerate(JOINTS):
            ax.plot(tr.t, t.tau[:, i], label=name)
        ax.set_ylabel("torque (N*m)")
        ax.set_xlabel("t (s)")
        ax.legend(fontsize=8)
        ax = axes[2, j]
        ref = result.tool_ref[a]
        span = np.ptp(ref, axis=0) + np.ptp(t.tool, axis=0)
        u, v = sorted(np.argsort(span)[-2:])
        ax.plot(1e3 * ref[:, u], 1e3 * ref[:, v], "k--", label="reference")
        ax.plot(1e3 * t.tool[:, u], 1e3 * t.tool[:, v], label="tool (MuJoCo site)")
        ax.set_xlabel(f"{'xyz'[u]} (mm, base frame)")
        ax.set_ylabel(f"{'xyz'[v]} (mm)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=80, metadata={"Software": None})
    plt.close(fig)

