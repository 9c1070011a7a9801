"""The closed loop: at every period, each arm's raw sensor frame goes to its controller, the torques it
returns go to the simulated motors, and MuJoCo advances one step.

The controller is anything with ``step(frame) -> torques`` (and ``status``, ``output``): the C
controller through derive.native.ctrl.Controller here; an emulated firmware exchanging frames over a
UART can stand in its place, the loop waiting for each cycle's command (lockstep). Cycle k reads the
sensors at t_k = k * period, the command it returns is applied over [t_k, t_k+1).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from derive.sim.plant import Plant, mujoco


class Controller(Protocol):
    """What the loop needs of a controller (derive.native.ctrl.Controller is one)."""

    status: int

    def step(self, frame: np.ndarray) -> np.ndarray: ...

    def reset(self) -> None: ...


@dataclass(frozen=True)
class Event:
    """At cycle ``k``, the plant's payload on ``arm`` becomes ``payload_kg`` (the controller is not told)."""

    k: int
    arm: str
    payload_kg: float


@dataclass
class ArmTrace:
    """One arm's record, one row per cycle k (time t_k): q, qd (rad, rad/s, the plant), tool (m, the
    tool site in the arm's base frame), tau (N*m, applied over [t_k, t_k+1)), status (ade_status code)
    and out (the controller's ade_ctrl_output of that cycle, when it has one)."""

    q: np.ndarray
    qd: np.ndarray
    tool: np.ndarray
    tau: np.ndarray
    status: np.ndarray
    out: np.ndarray | None


@dataclass
class Trace:
    """One run: times t_k (s), per-arm records, the loop's wall-clock and CPU seconds (this process), events."""

    t: np.ndarray
    arms: dict[str, ArmTrace]
    wall_s: float
    events: list[Event] = field(default_factory=list)
    cpu_s: float = float("nan")


def run(plant: Plant, controllers: dict[str, Controller], n: int, events: list[Event] = ()) -> Trace:  # type: ignore[assignment]
    """``n`` cycles of the loop from the plant's current state. Events apply before their cycle's read."""
    m, d = plant.m, plant.d
    arms = list(controllers)
    io = [plant.io[a] for a in arms]
    ctl = [controllers[a] for a in arms]
    at = {}
    for e in events:
        at.setdefault(e.k, []).append(e)
    sens = np.zeros((n, m.nsensordata))
    taus = np.zeros((len(arms), n, 4))
    status = np.zeros((len(arms), n), dtype=np.int32)
    outs = [np.zeros(n, dtype=c.output_records.dtype) if hasattr(c, "output_records") else None for c in ctl]
    sensordata = d.sensordata
    step = mujoco.mj_step
    pairs = list(enumerate(zip(io, ctl)))
    c0, t0 = time.process_time(), time.perf_counter()
    for k in range(n):
        if k in at:
            for e in at[k]:
                plant.set_payload(e.arm, e.payload_kg)
        for i, (a_io, c) in pairs:
            tau = c.step(a_io.read_frame())
            a_io.ctrl[:] = tau
            taus[i, k] = tau
            status[i, k] = c.status
            if outs[i] is not None:
                outs[i][k] = c.output_records[0]
        step(m, d)
        sens[k] = sensordata  # computed by this step's forward pass: the state at t_k
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return _trace(plant, arms, sens, taus, status, outs, events, wall, cpu)


def _trace(plant: Plant, arms: list[str], sens: np.ndarray, taus, status, outs, events, wall: float, cpu: float) -> Trace:  # type: ignore[no-untyped-def]
    """The run's Trace from the per-cycle sensor record (joint position, velocity, tool site per arm, in the
    MJCF's sensor order; the tool relative to the arm's base), torques, statuses and controller outputs:
    one construction for both loops, whose traces tests/test_sim.py compares bit for bit."""
    m = plant.m
    traces = {}
    for i, a in enumerate(arms):
        base = _sensor_base(m, a)
        traces[a] = ArmTrace(q=sens[:, base:base + 4].copy(), qd=sens[:, base + 4:base + 8].copy(),
                             tool=sens[:, base + 8:base + 11] - plant.io[a].base, tau=taus[i], status=status[i],
                             out=outs[i])
    return Trace(t=np.arange(len(sens)) * plant.dt, arms=traces, wall_s=wall, events=list(events), cpu_s=cpu)


def _sensor_base(m, arm: str) -> int:  # type: ignore[no-untyped-def]
    """Where the arm's sensors start in sensordata: its 4 jointpos, then 4 jointvel, then the tool framepos
    (the order of the MJCF's <sensor> block, checked)."""
    adr = int(m.sensor(f"{arm}_pan_pos").adr[0])
    names = [f"{arm}_{j}_pos" for j in ("pan", "tilt", "roll", "elbow")] + \
            [f"{arm}_{j}_vel" for j in ("pan", "tilt", "roll", "elbow")] + [f"{arm}_tool_pos"]
    for off, name in enumerate(names):
        if int(m.sensor(name).adr[0]) != adr + (off if off < 8 else 8):
            raise RuntimeError(f"sensor {name} is not where the loop expects it")
    return adr


def _native_types(lib):  # type: ignore[no-untyped-def]
    """The ctypes mirror of batch.c's ade_sim_arm / ade_sim_ctx for this library (layout checked)."""
    import ctypes

    t = lib.types
    d4 = ctypes.c_double * 4
    p = ctypes.c_void_p

    class SimArm(ctypes.Structure):
        _fields_ = [("qpos", p), ("force", p), ("ctrl", p), ("pos_gain", d4), ("pos_bias", d4), ("tor_gain", d4),
                    ("tor_bias", d4), ("offsets", ctypes.c_int), ("st", p), ("cfg", p), ("refs", p), ("nrefs", ctypes.c_long),
                    ("in_", t["Sensors"]), ("out", t["Output"]), ("out_rec", p), ("tau_rec", p), ("status_rec", p)]

    class SimCtx(ctypes.Structure):
        _fields_ = [("n", ctypes.c_long), ("k", ctypes.c_long), ("stop", ctypes.c_long), ("narms", ctypes.c_int),
                    ("arm", SimArm * 2), ("sensordata", p), ("nsensor", ctypes.c_long), ("sens_rec", p)]

    so = lib.lib._lib
    so.ade_sim_sizes.argtypes, so.ade_sim_sizes.restype = [p, ctypes.c_long], ctypes.c_long
    so.ade_sim_bind.argtypes, so.ade_sim_bind.restype = [p], None
    got = (ctypes.c_long * 16)()
    n = so.ade_sim_sizes(got, 16)
    want = [ctypes.sizeof(SimArm), ctypes.sizeof(SimCtx), SimArm.st.offset, SimArm.in_.offset, SimArm.out_rec.offset,
            SimCtx.arm.offset, SimCtx.sensordata.offset]
    if list(got[:n]) != want:
        raise RuntimeError(f"the ctypes mirror of ade_sim_ctx does not match batch.c ({list(got[:n])} vs {want})")
    return SimArm, SimCtx, so


def run_native(plant: Plant, controllers: dict, n: int, events: list[Event] = ()) -> Trace:  # type: ignore[assignment]
    """:func:`run` with the cycle in C: MuJoCo's control callback (batch.c's ade_sim_control) reads the frames,
    calls ade_ctrl_step and records, so that no Python runs per step. The same arithmetic in the same order
    as :func:`run` (tests/test_sim.py checks that both give identical traces). For the library's own
    controllers (derive.native.ctrl.Controller) only; the Python loop serves any other."""
    import ctypes

    if plant.m.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
        raise ValueError("the C loop needs one control call per step: not the RK4 integrator")
    arms = list(controllers)
    lib = controllers[arms[0]].lib
    SimArm, SimCtx, so = _native_types(lib)
    m, d = plant.m, plant.d
    ctx = SimCtx(n=n, k=0, stop=0, narms=len(arms), sensordata=d.sensordata.ctypes.data, nsensor=m.nsensordata)
    sens = np.zeros((n, m.nsensordata))
    ctx.sens_rec = sens.ctypes.data
    keep = [sens]
    outs, taus, status = [], [], []
    for i, a in enumerate(arms):
        c, io = controllers[a], plant.io[a]
        s = ctx.arm[i]
        s.qpos, s.force, s.ctrl = io.qpos.ctypes.data, io.force.ctypes.data, io.ctrl.ctypes.data
        s.pos_gain[:], s.pos_bias[:] = io._pos_gain.tolist(), io._pos_bias.tolist()
        s.tor_gain[:], s.tor_bias[:] = io._tor_gain.tolist(), io._tor_bias.tolist()
        s.offsets = int(io._offsets)
        s.st, s.cfg = ctypes.addressof(c.state), ctypes.addressof(c.config)
        off = min(c.cycle, len(c._refs) - 1)  # the reference of cycle k is row min(cycle + k, last)
        s.refs, s.nrefs = ctypes.addressof(c._refs) + off * c._ref_size, len(c._refs) - off
        rec = np.zeros(n, dtype=c.output_records.dtype)
        tau, st = np.zeros((n, 4)), np.zeros(n, dtype=np.int32)
        s.out_rec, s.tau_rec, s.status_rec = rec.ctypes.data, tau.ctypes.data, st.ctypes.data
        outs.append(rec), taus.append(tau), status.append(st)
        keep += [rec, tau, st]
    at = sorted({e.k for e in events if 0 < e.k < n})
    for e in events:
        if e.k == 0:
            plant.set_payload(e.arm, e.payload_kg)
    so.ade_sim_bind(ctypes.addressof(ctx))
    mujoco.set_mjcb_control(so.ade_sim_control)
    c0, t0 = time.process_time(), time.perf_counter()
    try:
        start = 0
        for stop in [*at, n]:
            for e in events:
                if e.k == start and start > 0:  # before cycle e.k reads its frame, as in run()
                    plant.set_payload(e.arm, e.payload_kg)
            ctx.stop = stop
            mujoco.mj_step(m, d, stop - start)
            start = stop
    finally:
        mujoco.set_mjcb_control(None)
        so.ade_sim_bind(None)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    if ctx.k != n:
        raise RuntimeError(f"the control callback ran {ctx.k} cycles of {n}")
    for i, a in enumerate(arms):
        c = controllers[a]
        c.cycle += n
        c.status = int(status[i][-1])
        ctypes.memmove(ctypes.addressof(c.output), ctypes.addressof(ctx.arm[i].out), ctypes.sizeof(c.output))
    trace = _trace(plant, arms, sens, taus, status, outs, events, wall, cpu)
    del keep
    return trace
