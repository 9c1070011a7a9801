"""Firmware in the loop (derive.sim.pil, `derive sim --pil`): the controller's firmware image on the emulated
Cortex-M4F (QEMU mps2-an386, -icount shift=5,sleep=off) in lockstep with MuJoCo over the board's Ethernet
controller (a packet per frame; its UART0 carries the same bytes, test_links_give_the_same_bytes).

The done-when figures, on shortened scenarios (CI cost; the full ones run in bench/bench_pil.py):
hold 300 cycles (0.3 s), line 600 (0.6 s, the fastest part of the move), payload-step 1400 (the step at
1.0 s and 0.4 s after it), both 300 per arm; at -Os, line 300 at -O2. Against the host builds of the
same controller (the compiled-in library, the C loop): M4F float vs host float <= 1e-5 rad, vs host
double <= 1e-4 rad; the scenario figures (hold <= 1 mrad, line <= 2 mm, recovery <= 0.5 s); the budgets
at -Os, instructions per cycle counted by the firmware (hold <= 5k, Cartesian <= 20k, maxima); three
runs give the same bytes; and every fault of docs/pil.md, injected, with the arm inside its joint limits.
"""

from __future__ import annotations

import os
import struct
import time

import numpy as np
import pytest

from tests.mujoco_support import mujoco  # noqa: F401  (skips without the sim extra; fails in CI)

from derive.native import ctrl as nctrl
from derive.sim import pil
from derive.sim import scenarios as sc
from derive.sim.plant import Plant
from derive.sim.run import Settings, _library, configure, simulate
from derive.symbolic.arms import load_model

SHORT = {"hold": 300, "line": 600, "payload-step": 1400, "both": 300}
ADE_OK, ADE_E_NONFINITE, ADE_E_LIMITS, ADE_E_UNREACHABLE = 0, 2, 3, 4
HOLDING, OPEN_LOOP = nctrl.FLAGS["holding"], nctrl.FLAGS["open_loop"]


def _require() -> None:
    """Skip (or, with CI=true, fail) without the cross toolchain and QEMU."""
    try:
        pil.require()
    except ValueError as exc:
        if os.environ.get("CI", "").strip().lower() == "true":
            pytest.fail(f"CI=true: {exc}", pytrace=False)
        pytest.skip(str(exc))


@pytest.fixture(scope="module")
def image() -> pil.Image:
    _require()
    return pil.build("-Os")


@pytest.fixture(scope="module")
def pil_runs(image):  # type: ignore[no-untyped-def]
    cache: dict = {}

    def get(scenario: str, opt: str = "-Os", n: int | None = None):  # type: ignore[no-untyped-def]
        n = n or SHORT[scenario]
        key = (scenario, opt, n)
        if key not in cache:
            cache[key] = (simulate(scenario, "left", Settings(precision="float", pil=opt, cycles=n)),
                          simulate(scenario, "left", Settings(precision="float", cycles=n)),
                          simulate(scenario, "left", Settings(precision="double", cycles=n)))
        return cache[key]

    return get


def test_crc_is_ccitt_false() -> None:
    """The host's CRC route against the catalogue's check value of CRC-16/CCITT-FALSE ("123456789")."""
    assert pil.crc16(b"123456789") == 0x29B1
    raw = pil.frame(b"S", bytes(range(256))[:61])
    assert pil.crc16(raw) == 0  # the CRC appended MSB first: the residue the firmware tests


@pytest.mark.parametrize("scenario", list(SHORT))
def test_sil_pil_agreement_and_figures(pil_runs, scenario: str) -> None:  # type: ignore[no-untyped-def]
    r, host_float, host_double = pil_runs(scenario)
    for a in r.arms:
        q = r.trace.arms[a].q
        assert np.abs(q - host_float.trace.arms[a].q).max() <= 1e-5, a
        assert np.abs(q - host_double.trace.arms[a].q).max() <= 1e-4, a
        f = r.figures[a]
        assert f["faults"] == 0 and f["limit_violations"] == 0, f
        assert r.pil.reports[a]["frames"]["ok"] == SHORT[scenario]
        assert sum(r.pil.reports[a]["frames"].values()) == SHORT[scenario]
        if scenario == "hold":
            assert f["steady_state_joint_error_rad"] <= 1e-3
        elif scenario in ("line", "both"):
            assert f["max_tool_error_m"] <= 2e-3
        else:
            assert f["recovery_s"] is not None and f["recovery_s"] <= 0.5, f
            assert f["saturated_cycles"] == 0


@pytest.mark.parametrize("scenario, kind, budget", [("hold", "joint", 5000), ("payload-step", "joint", 5000),
                                                     ("line", "Cartesian", 20000), ("both", "Cartesian", 20000)])
def test_instruction_budget_at_Os(pil_runs, scenario: str, kind: str, budget: int) -> None:  # type: ignore[no-untyped-def]
    """Instructions per control cycle (frame in to command ready), counted by the firmware through SysTick
    under -icount: deterministic, so the maximum is asserted. ade_ctrl_step's own count is part of it."""
    r = pil_runs(scenario)[0]
    for a in r.arms:
        cyc, step = r.pil.instructions(a), r.pil.instructions(a, "step")
        assert np.all(np.isfinite(cyc)) and len(cyc) == SHORT[scenario]
        assert np.all(step < cyc)
        assert cyc.max() <= budget, (kind, cyc.max())
        assert 0 < r.pil.reports[a]["stack_bytes"] <= 2048  # measured by painting (libm included)


def test_O2_image(pil_runs) -> None:  # type: ignore[no-untyped-def]
    r, host_float, host_double = pil_runs("line", "-O2", 300)
    q = r.trace.arms["left"].q
    assert np.abs(q - host_float.trace.arms["left"].q).max() <= 1e-5
    assert np.abs(q - host_double.trace.arms["left"].q).max() <= 1e-4
    os_run = pil_runs("line")[0]
    assert r.pil.image.opt == "-O2" and r.pil.image.text > os_run.pil.image.text  # -O2 trades size for speed
    assert r.pil.instructions("left").mean() < os_run.pil.instructions("left")[:300].mean()


def test_three_runs_same_bytes(image) -> None:  # type: ignore[no-untyped-def]
    """Lockstep under -icount sleep=off: the same scenario gives the same bytes on the link (commands,
    instruction counts included) and the same trajectory, three times (line, 100 cycles)."""
    runs = [simulate("line", "left", Settings(precision="float", pil="-Os", cycles=100)) for _ in range(3)]
    logs = [r.pil.logs["left"] for r in runs]
    assert len(logs[0]) > 100 * 60 and logs[0] == logs[1] == logs[2]
    assert all(np.array_equal(runs[0].trace.arms["left"].q, r.trace.arms["left"].q) for r in runs[1:])


def test_links_give_the_same_bytes(image) -> None:  # type: ignore[no-untyped-def]
    """The board's two devices carry the same stream: the run over UART0 (a byte at a time) gives the bytes
    of the run over the Ethernet controller (a packet per frame), and the same trajectory (line, 60 cycles)."""
    runs = {link: simulate("line", "left", Settings(precision="float", pil="-Os", cycles=60, pil_link=link))
            for link in pil.LINKS}
    assert runs["eth"].pil.logs["left"] == runs["uart"].pil.logs["left"]
    assert np.array_equal(runs["eth"].trace.arms["left"].q, runs["uart"].trace.arms["left"].q)


def test_foreign_packets_are_dropped(image) -> None:  # type: ignore[no-untyped-def]
    """A packet of another EtherType, or whose stream length runs past its end, carries nothing to the
    firmware (even a well-formed frame inside is not answered); the next packet of the link is answered."""
    lib = _library("float", None)
    with pil.Board(image) as board:
        assert board.configure("left", lib.default_config("left")) == 0
        frame = pil.slip(pil.frame(b"S", struct.pack("<IB8f", 0, 2, *[0.0] * 8) + bytes(16)))
        other = pil.ETH_BOARD + pil.ETH_HOST + struct.pack(">HH", 0x0800, len(frame)) + frame
        past = pil.ETH_BOARD + pil.ETH_HOST + struct.pack(">HH", pil.ETH_TYPE, len(frame) + 1) + frame
        board.sock.sendall(b"".join(struct.pack(">I", len(x)) + x for x in (other, past)))
        board.send_raw(pil.slip(pil.frame(b"S", struct.pack("<IB8f", 7, 2, *[0.0] * 8) + bytes(16))))
        c = board.command()
        assert c.seq == 7 and pil.LINK[c.link] == "ok"
        assert board.end()["frames"]["ok"] == 1 and sum(board.report["frames"].values()) == 1


def test_bad_link_names() -> None:
    with pytest.raises(ValueError, match="link must be one of eth, uart"):
        simulate("hold", "left", Settings(precision="float", pil="-Os", cycles=10, pil_link="can"))


# ---- faults ---------------------------------------------------------------------------------------

class Rig:
    """One arm on a board, stepped by hand: the hold scenario's pose and controller, the plant in MuJoCo."""

    def __init__(self, image: pil.Image, lockstep: bool = True, watchdog: bool = False, scenario: str = "hold") -> None:
        self.lib = _library("float", None)
        self.model = load_model("left")
        self.plan = sc.plan(scenario, 0.35 if scenario == "hold" else 0.0, 1e-3,
                            lambda q: self.lib.lib.where(np.atleast_2d(q), "left")[0][0, :3, 3])
        self.plant = Plant(("left",))
        self.plant.reset({"left": self.plan.q0})
        for k, kg in self.plan.plant_payload:
            self.plant.set_payload("left", kg)
        self.io = self.plant.io["left"]
        self.board = pil.Board(image, lockstep=lockstep)
        cfg = configure(self.lib, "left", Settings(precision="float"), self.plan)
        self.ctl = pil.FirmwareController(self.board, self.lib, "left", cfg)
        if watchdog:
            assert self.board.configure("left", cfg, watchdog=True) == 0
        refs = self.lib.references(self.plan.n)
        if self.plan.kind == "joint":
            nctrl.fill_joint(refs, self.plan.q, self.plan.qd, self.plan.qdd)
        else:
            nctrl.fill_cartesian(refs, self.plan.p, self.plan.pd)
        self.ctl.set_references(refs)
        self.q: list[np.ndarray] = []

    def apply(self, c: pil.Command) -> pil.Command:
        """A command from the board: applied over one period, the plant stepped."""
        self.io.ctrl[:] = self.ctl.apply(c)
        mujoco.mj_step(self.plant.m, self.plant.d)
        self.q.append(self.io.qpos.copy())
        return c

    def cycles(self, n: int) -> None:
        for _ in range(n):
            self.io.ctrl[:] = self.ctl.step(self.io.read_frame())
            mujoco.mj_step(self.plant.m, self.plant.d)
            self.q.append(self.io.qpos.copy())

    def inject(self, raw: bytes) -> pil.Command:
        """Send raw bytes (a faulty frame); the board's answer, applied."""
        self.board.send_raw(raw)
        return self.apply(self.board.command())

    def payload(self, seq: int | None = None, frame8: np.ndarray | None = None, ref=None) -> bytes:  # type: ignore[no-untyped-def]
        ref = self.ctl._refs[min(self.ctl.cycle, len(self.ctl._refs) - 1)] if ref is None else ref
        return pil.sensor_payload(self.ctl.seq if seq is None else seq,
                                  self.io.read_frame() if frame8 is None else frame8, ref)

    def in_limits(self) -> bool:
        q = np.array(self.q)
        return bool(np.all((q >= np.asarray(self.model.q_min)) & (q <= np.asarray(self.model.q_max))))

    def close(self) -> dict:
        r = self.ctl.finish()
        self.board.close()
        return r


@pytest.fixture
def rig(image):  # type: ignore[no-untyped-def]
    made: list[Rig] = []

    def make(**kw: object) -> Rig:
        made.append(Rig(image, **kw))  # type: ignore[arg-type]
        return made[-1]

    yield make
    for r in made:
        r.board.close()


def _rejected(r: Rig, c: pil.Command, code: str, tau_before: np.ndarray) -> None:
    assert pil.LINK[c.link] == code and c.status == pil.STATUS_NOT_RUN
    assert np.array_equal(c.tau, tau_before)  # the last command, held one cycle


def test_link_faults_rejected(rig) -> None:  # type: ignore[no-untyped-def]
    """Bad CRC, truncated frame, repeated and skipped sequence numbers: each frame rejected (one answer,
    the last command held, the controller untouched), the next good frame accepted, the arm held."""
    r = rig()
    r.cycles(50)
    raw = bytearray(pil.frame(b"S", r.payload()))
    raw[10] ^= 0x01  # one bit of a sensor value
    tau = r.ctl.tau.copy()
    _rejected(r, r.inject(pil.slip(bytes(raw))), "bad_crc", tau)
    r.cycles(20)
    good = pil.slip(pil.frame(b"S", r.payload()))
    tau = r.ctl.tau.copy()
    _rejected(r, r.inject(good[:30] + bytes([pil.SLIP_END])), "truncated", tau)
    r.cycles(20)
    tau = r.ctl.tau.copy()
    _rejected(r, r.inject(pil.slip(pil.frame(b"S", r.payload(seq=r.ctl.seq - 1)))), "seq_repeated", tau)
    r.cycles(20)
    tau = r.ctl.tau.copy()
    _rejected(r, r.inject(pil.slip(pil.frame(b"S", r.payload(seq=r.ctl.seq + 5)))), "seq_skipped", tau)
    r.ctl.seq += 6  # the board resynchronised on the skipped frame: the next in sequence is accepted
    r.cycles(50)
    assert r.ctl.cycles[-1].link == 0 and r.ctl.status == ADE_OK
    report = r.close()
    assert report["frames"] == {"ok": 160, "bad_crc": 1, "truncated": 1, "seq_repeated": 1, "seq_skipped": 1,
                                "bad_frame": 0, "link_lost": 0}
    assert r.in_limits()
    assert np.abs(np.array(r.q[-50:]) - r.plan.q0).max() <= 1e-3


@pytest.mark.parametrize("fault, status", [("nan", ADE_E_NONFINITE), ("out_of_range", ADE_E_LIMITS)])
def test_bad_sensor_value_holds(rig, fault: str, status: int) -> None:  # type: ignore[no-untyped-def]
    """A NaN or an out-of-range position reading: the controller's fault (latched), the documented hold
    (the last accepted reference, with feedback from the following valid frames): the arm stays put."""
    r = rig()
    r.cycles(50)
    frame8 = r.io.read_frame().copy()
    frame8[1] = np.nan if fault == "nan" else r.model.q_max[1] + 0.5  # beyond the limit and its 0.1 rad margin
    r.board.send(b"S", r.payload(frame8=frame8))
    r.ctl.seq += 1
    r.ctl.cycle += 1
    c = r.apply(r.board.command())
    assert c.status == status and c.flags & HOLDING
    r.cycles(300)
    assert r.ctl.status == status and r.ctl.cycles[-1].status == status and r.ctl.output_records[0]["flags"] & HOLDING
    assert r.in_limits()
    assert np.abs(np.array(r.q) - r.plan.q0).max() <= 1e-3
    r.close()


def test_reference_outside_workspace(rig) -> None:  # type: ignore[no-untyped-def]
    """A Cartesian reference out of reach (2 m away): ADE_E_UNREACHABLE, the hold at the last reachable
    reference: the arm stays where it was."""
    r = rig(scenario="line")
    r.cycles(100)
    q_at = r.io.qpos.copy()
    far = np.zeros(1, dtype=r.ctl._refs.dtype)[0]
    far["kind"], far["p"] = 1, (2.0, 2.0, 2.0)
    r.board.send(b"S", r.payload(ref=far))
    r.ctl.seq += 1
    c = r.apply(r.board.command())
    assert c.status == ADE_E_UNREACHABLE and c.flags & HOLDING
    r.cycles(300)
    assert r.ctl.status == ADE_E_UNREACHABLE
    assert r.in_limits()
    assert np.abs(np.array(r.q[100:]) - q_at).max() <= 1e-3
    r.close()


def test_host_stops_sending(rig) -> None:  # type: ignore[no-untyped-def]
    """The board free-running (-icount sleep=on: its clock follows real time while it waits) with the link
    watchdog on: no frame for LINK_TIMEOUT_MS (50 ms), then one LINK_LOST command per millisecond, the
    torque decaying linearly over LINK_DECAY_MS (100 ms) from the last command to the controller's
    open-loop hold (the feed-forward at the last valid pose, at rest, plus the integral term)."""
    r = rig(lockstep=False, watchdog=True)
    r.cycles(3)  # few: free-running, a host stall of 50 ms here would lose the link before the stop
    assert all(c.link == 0 for c in r.ctl.cycles)
    tau_last = r.ctl.tau.copy()
    t0 = time.perf_counter()
    lost = [r.apply(r.board.command()) for _ in range(pil.LINK_DECAY_MS + 50)]
    waited = time.perf_counter() - t0
    assert all(pil.LINK[c.link] == "link_lost" and c.seq == pil.SEQ_NONE for c in lost)
    assert waited >= 0.8 * (pil.LINK_TIMEOUT_MS + pil.LINK_DECAY_MS + 50) * 1e-3  # board time cannot run ahead
    assert all(c.status == ADE_E_NONFINITE and c.flags & OPEN_LOOP for c in lost)
    hold = lost[-1].tau
    assert all(np.array_equal(c.tau, hold) for c in lost[pil.LINK_DECAY_MS:])
    for k, c in enumerate(lost[:pil.LINK_DECAY_MS]):
        w = (pil.LINK_DECAY_MS - k) / pil.LINK_DECAY_MS
        np.testing.assert_allclose(c.tau, hold + w * (tau_last - hold), atol=1e-5)
    g, st = r.lib.lib.gravity(np.atleast_2d(r.plan.q0), "left", 0.35)  # no integral action in hold: I = 0
    assert np.all(st == 0)
    np.testing.assert_allclose(hold, np.ravel(g), atol=1e-3)  # the holding torque at (near) the hold pose
    assert r.in_limits()
    assert np.abs(np.array(r.q) - r.plan.q0).max() <= 5e-3
    r.close()


def test_board_refuses_bad_config(image) -> None:  # type: ignore[no-untyped-def]
    lib = _library("float", None)
    cfg = lib.default_config("left")
    cfg.kp = type(cfg.kp)(-1.0, 0.0, 0.0, 0.0)
    with pil.Board(image) as board:
        assert board.configure("left", cfg) != 0
        board.send(b"S", struct.pack("<IB8f", 0, 2, *[0.0] * 8) + bytes(16))
        c = board.command()
        assert pil.LINK[c.link] == "bad_frame" and c.status == pil.STATUS_NOT_RUN  # no controller yet


def test_missing_toolchain_exits_2(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Without the cross compiler and QEMU on PATH: status 2, one line naming the packages to install."""
    import subprocess
    import sys

    env = {**os.environ, "PATH": str(tmp_path)}
    p = subprocess.run([sys.executable, "-m", "derive.cli", "sim", "hold", "--pil"], capture_output=True, text=True,
                       env=env, timeout=120)
    assert p.returncode == 2 and p.stdout == ""
    lines = p.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("derive: error: --pil needs the ARM cross toolchain")
    assert pil.APT_PACKAGES in lines[0] and "qemu-system-arm" in lines[0]


def test_cli_pil_json(image) -> None:  # type: ignore[no-untyped-def]
    """`derive sim line --pil --cycles 50 --json --no-timing`: status 0, the image and counts in "pil"."""
    import json
    import subprocess
    import sys

    p = subprocess.run([sys.executable, "-m", "derive.cli", "sim", "line", "--pil", "--cycles", "50", "--json",
                        "--no-timing"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["controller"]["loop"] == "pil" and out["controller"]["precision"] == "float"
    left = out["pil"]["arms"]["left"]
    assert out["pil"]["opt"] == "-Os" and out["pil"]["link"] == "eth" and out["pil"]["image"]["text"] == image.text
    assert left["frames"]["ok"] == 50 and 0 < left["stack_bytes"] <= 4096
    assert left["instructions_ade_ctrl_step"]["max"] < left["instructions_per_cycle"]["max"] <= 20000
