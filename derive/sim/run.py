"""Run a scenario: the plant (MuJoCo, generated MJCF), one C controller per arm (derive.native.ctrl, the
compiled-in library), the loop (derive.sim.loop), then the figures (docs/sim.md)."""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from derive.native import ctrl as nctrl
from derive.sim import scenarios as sc
from derive.sim.loop import Event, Trace, run, run_native
from derive.sim.plant import Plant

GAINS = ("kp", "kd", "ki")


@lru_cache(maxsize=None)
def _library(precision: str, model_path: str | None) -> nctrl.CtrlLib:
    """The controller's library: the compiled-in module for the shipped model (a run-time build of the
    committed generated/c when the install is older than it), else generated and built now for the model
    file (C compiler needed)."""
    from derive.native import cbridge, compiled

    if model_path is None:
        return nctrl.CtrlLib(compiled.library(precision))
    from derive.emit.codegen import write_c

    out = Path(tempfile.mkdtemp(prefix="ade-sim-c-"))
    write_c(out, model_path)
    return nctrl.CtrlLib(cbridge.CLib(precision, source_dir=out / "c"))


@dataclass
class Settings:
    """What `derive sim` lets a user choose besides the scenario and the arms."""

    payload_kg: float | None = None  # None: the scenario's default
    mode: str = "computed-torque"
    gains: dict[str, Any] = field(default_factory=dict)  # kp / kd / ki: a number or 4
    feedforward: bool = True
    precision: str = "double"
    model_path: str | None = None
    loop: str = "c"  # "c": the cycle in MuJoCo's control callback (derive.sim.loop.run_native); "python": loop.run
    pil: str | None = None  # "-Os" / "-O2": the firmware image on the emulated M4F (derive.sim.pil), float
    cycles: int | None = None  # run this many cycles (the plan cut, or held at its last reference); None: the plan's
    pil_link: str = "eth"  # the board's device for the frames: "eth" (LAN9118, a packet per frame) or "uart" (UART0)


@dataclass
class Result:
    scenario: str
    arms: tuple[str, ...]
    settings: Settings
    payload_kg: float
    plans: dict[str, sc.Plan]
    configs: dict[str, Any]
    trace: Trace
    figures: dict[str, dict[str, Any]]
    tool_ref: dict[str, np.ndarray] = field(default_factory=dict)  # the tool origin's reference per cycle (m)
    extra: dict[str, Any] = field(default_factory=dict)
    without_feedforward: "Result | None" = None
    pil: Any = None  # derive.sim.pil.PilInfo of a --pil run


def arms_of(scenario: str, arm: str) -> tuple[str, ...]:
    if arm not in ("left", "right", "both"):
        raise ValueError(f"--arm must be left, right or both, got {arm!r}")
    return ("left", "right") if scenario == "both" or arm == "both" else (arm,)


def configure(lib: nctrl.CtrlLib, arm: str, settings: Settings, plan: sc.Plan):  # type: ignore[no-untyped-def]
    """The controller's configuration for ``arm``: the defaults of the mode, the scenario's integral
    choice, the user's gains and feed-forward, the payload the scenario tells it; checked by the C."""
    cfg = lib.default_config(arm, settings.mode)
    if not plan.integral:
        cfg.ki = type(cfg.ki)(0.0, 0.0, 0.0, 0.0)
    values = {k: v for k, v in settings.gains.items() if v is not None}
    nctrl.set_config(cfg, feedforward=settings.feedforward, payload_kg=plan.told_payload_kg, **values)
    status = lib.check_config(arm, cfg)
    if status != 0:
        raise ValueError(f"the controller refuses these settings ({nctrl.status_name(status)}): gains must be "
                         "finite and >= 0, the payload within the library's range")
    return cfg


def simulate(scenario: str, arm: str = "left", settings: Settings | None = None) -> Result:
    """Run ``scenario`` on ``arm`` (left, right or both) and compute its figures."""
    from derive.symbolic.arms import load_model

    settings = settings or Settings()
    if scenario not in sc.SCENARIOS:
        raise ValueError(f"unknown scenario {scenario!r}: choose one of {', '.join(sc.SCENARIOS)}")
    arms = arms_of(scenario, arm)
    payload = sc.DEFAULT_PAYLOAD_KG[scenario] if settings.payload_kg is None else float(settings.payload_kg)
    if not math.isfinite(payload) or payload < 0:
        raise ValueError(f"--payload must be a finite mass >= 0 kg, got {payload!r}")
    if settings.pil is not None:
        if settings.precision != "float":
            raise ValueError("--pil runs the float firmware: --precision double does not apply")
        if settings.model_path is not None:
            raise ValueError("--pil runs the firmware of the shipped model (generated/c): --model does not apply")
        from derive.sim import pil

        if settings.pil_link not in pil.LINKS:
            raise ValueError(f"the board's link must be one of {', '.join(pil.LINKS)}, got {settings.pil_link!r}")
        pil.require()
    lib = _library(settings.precision, settings.model_path)
    plant = Plant(arms, settings.model_path)
    models = {a: load_model(a, settings.model_path) for a in arms}
    left = sc.plan(scenario, payload, plant.dt, lambda q: _where(lib, "left", q))
    signs, pmap = sc.mirror(settings.model_path)
    if settings.cycles is not None:
        left = sc.resized(left, settings.cycles)
    plans = {a: left if a == "left" else sc.mirrored(left, signs, pmap) for a in arms}
    configs = {a: configure(lib, a, settings, plans[a]) for a in arms}
    if settings.loop not in ("c", "python"):
        raise ValueError(f"loop must be 'c' or 'python', got {settings.loop!r}")
    if settings.pil is not None:
        result, info = _run_pil(lib, plant, models, plans, configs, settings.pil, settings.pil_link)
    else:
        result, info = _run(lib, plant, models, plans, configs, run_native if settings.loop == "c" else run), None
    out = Result(scenario, arms, settings, payload, plans, configs, result[0], result[1], result[2], pil=info)
    if len(arms) == 2:
        q_l, q_r = out.trace.arms["left"].q, out.trace.arms["right"].q
        out.extra["mirror_error_rad"] = float(np.abs(q_r - signs * q_l).max())
    if scenario == "hold" and settings.feedforward:
        out.without_feedforward = simulate(scenario, arm, replace(settings, feedforward=False, payload_kg=payload))
    return out


def _where(lib: nctrl.CtrlLib, arm: str, q: np.ndarray) -> np.ndarray:
    """The tool origin (m) of joint rows q through the library's ade_where."""
    t, st = lib.lib.where(np.atleast_2d(q), arm)
    if np.any(st != 0):
        raise RuntimeError("ade_where failed on a reference")
    return t[:, :3, 3] if np.ndim(q) == 2 else t[0, :3, 3]


def _references(lib: nctrl.CtrlLib, pl: sc.Plan):  # type: ignore[no-untyped-def]
    """The plan's references as a ctypes array of ade_ctrl_ref, one per cycle."""
    refs = lib.references(pl.n)
    if pl.kind == "joint":
        nctrl.fill_joint(refs, pl.q, pl.qd, pl.qdd)
    else:
        nctrl.fill_cartesian(refs, pl.p, pl.pd)
    return refs


def _run_pil(lib: nctrl.CtrlLib, plant: Plant, models, plans, configs, opt: str,  # type: ignore[no-untyped-def]
             link: str = "eth"):
    """:func:`_run` with each arm's controller on its own emulated board (derive.sim.pil), the Python loop
    in lockstep, the frames over the board's ``link``; returns (the _run tuple, the PilInfo)."""
    from contextlib import ExitStack

    from derive.sim import pil

    image = pil.build(opt)
    info = pil.PilInfo(image, link)
    with ExitStack() as stack:
        boards = {a: stack.enter_context(pil.Board(image, link=link)) for a in plans}
        make = lambda a: pil.FirmwareController(boards[a], lib, a, configs[a])  # noqa: E731
        result = _run(lib, plant, models, plans, configs, run, make)
        for a, b in boards.items():
            c = result[3][a]
            info.reports[a] = c.finish()
            info.cycles[a] = c.cycles
            info.logs[a] = bytes(b.log)
    info.wall_s = result[0].wall_s
    return result[:3], info


def _run(lib: nctrl.CtrlLib, plant: Plant, models, plans, configs, loop, make=None):  # type: ignore[no-untyped-def]
    controllers, events = {}, []
    for a, pl in plans.items():
        c = nctrl.Controller(lib, a, configs[a]) if make is None else make(a)
        c.set_references(_references(lib, pl))
        controllers[a] = c
        events += [Event(k, a, kg) for k, kg in pl.plant_payload]
    plant.reset({a: pl.q0 for a, pl in plans.items()})
    n = next(iter(plans.values())).n
    trace = loop(plant, controllers, n, events)
    tool_ref = {a: pl.p if pl.kind == "cartesian" else _where(lib, a, pl.q) for a, pl in plans.items()}
    figs = {a: figures(trace, a, plans[a], tool_ref[a], models[a], configs[a], plant.dt) for a in plans}
    return (trace, figs, tool_ref) if make is None else (trace, figs, tool_ref, controllers)


def _fig(x: float) -> float:
    """A figure for the JSON: 6 significant digits (the run is deterministic; this keeps it readable)."""
    v = float(f"{float(x):.6g}")
    return 0.0 if v == 0 else v


def figures(trace: Trace, arm: str, pl: sc.Plan, p_ref: np.ndarray, model, cfg, dt: float) -> dict[str, Any]:  # type: ignore[no-untyped-def]
    """The scenario's figures for one arm (docs/sim.md)."""
    tr = trace.arms[arm]
    n = len(trace.t)
    q_ref = tr.out["q_ref"] if tr.out is not None else pl.q
    e_q = np.abs(q_ref - tr.q).max(axis=1)
    e_p = np.linalg.norm(tr.tool - p_ref, axis=1)
    tail = slice(n - int(round(sc.STEADY_WINDOW_S / dt)), n)
    lo, hi = np.asarray(model.q_min), np.asarray(model.q_max)
    outside = np.any((tr.q < lo) | (tr.q > hi), axis=1)
    bad = tr.status != 0
    f: dict[str, Any] = {
        "max_joint_error_rad": _fig(e_q.max()),
        "steady_state_joint_error_rad": _fig(e_q[tail].max()),
        "max_tool_error_m": _fig(e_p.max()),
        "steady_state_tool_error_m": _fig(e_p[tail].max()),
        "max_torque_nm": [_fig(v) for v in np.abs(tr.tau).max(axis=0)],
        "torque_limit_nm": [_fig(v) for v in cfg.tau_max],
        "saturated_cycles": int(np.count_nonzero(tr.out["flags"] & nctrl.FLAGS["saturated"])) if tr.out is not None
        else int(np.count_nonzero(np.any(np.abs(tr.tau) >= np.asarray(cfg.tau_max), axis=1))),
        "limit_violations": int(np.count_nonzero(outside)),
        "faults": int(np.count_nonzero(bad)),
        "first_fault": None if not bad.any() else nctrl.status_name(int(tr.status[np.argmax(bad)])),
    }
    if pl.step_k is not None:
        after = e_q[pl.step_k:]
        outside_band = np.nonzero(after > sc.RECOVERY_BAND_RAD)[0]
        last_out = outside_band[-1] + 1 if len(outside_band) else 0
        f["step_at_s"] = _fig(pl.step_k * dt)
        f["max_joint_error_after_step_rad"] = _fig(after.max())
        f["recovery_s"] = None if last_out >= len(after) else _fig(last_out * dt)
        if tr.out is not None:
            f["max_integral"] = [_fig(v) for v in np.abs(tr.out["integral"]).max(axis=0)]
            f["integral_bound"] = [_fig(v) for v in cfg.i_max]
    return f
