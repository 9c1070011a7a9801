"""Firmware in the loop: the controller's firmware image (examples/firmware/pil, the generated C in float)
built for the Cortex-M4F and run under QEMU (mps2-an386), one frame each way per 1 ms cycle over the
board's Ethernet controller (a packet per frame) or its UART0 (the same bytes, five to ten times slower: QEMU
passes its main loop once per byte), in lockstep with the MuJoCo loop (derive.sim.loop.run): the simulation
steps only when the command of that cycle has arrived. docs/pil.md states the protocol, the timing and the
faults.

    image = build("-Os")                              # arm-none-eabi-gcc, cached per options and sources
    with Board(image, link="eth") as board:           # qemu-system-arm -icount shift=5,sleep=off
        ctl = FirmwareController(board, lib, "left", cfg)   # the loop's Controller: tau = ctl.step(frame)

The board's answers carry the instruction counts of each cycle (SysTick under -icount: ticks / 0.8
at shift 5), and every byte exchanged is kept (``Board.log``): the same run gives the same bytes.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import socket
import struct
import subprocess
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
FIRMWARE_DIR = ROOT / "examples" / "firmware" / "pil"
C_DIR = ROOT / "generated" / "c"
CC, SIZE, QEMU = "arm-none-eabi-gcc", "arm-none-eabi-size", "qemu-system-arm"
APT_PACKAGES = "gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm"
CPU = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"]
WARN = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wdouble-promotion", "-Wshadow", "-Werror"]
SOURCES = ("pil_fw.c",)
#: the startup code every firmware image of the project shares, here without stdio
STARTUP = ROOT / "tests" / "firmware" / "startup.c"
LIB_UNITS = ("ade_arm.c", "ade_sensors.c", "ade_dynamics.c", "ade_ctrl.c")
OPTS = ("-Os", "-O2")
ICOUNT_SHIFT = 5
#: SysTick ticks per instruction under -icount shift=5: 2^5 ns per instruction at the 25 MHz clock
TICKS_PER_INSTRUCTION = 2**ICOUNT_SHIFT * 25e6 * 1e-9
#: the firmware's link constants (pil_fw.c)
LINK = ("ok", "bad_crc", "truncated", "seq_repeated", "seq_skipped", "bad_frame", "link_lost")
LINK_TIMEOUT_MS, LINK_DECAY_MS = 50, 100
STATUS_NOT_RUN = 0xFF
SEQ_NONE = 0xFFFFFFFF
SLIP_END, SLIP_ESC, SLIP_ESC_END, SLIP_ESC_ESC = 0xC0, 0xDB, 0xDC, 0xDD
#: the links (pil_fw.c): the board's Ethernet controller (a packet per frame, the default) or its UART0
#: (a byte per pass of QEMU's main loop: 5x the wall time, docs/pil.md "Speed")
LINKS = ("eth", "uart")
ETH_TYPE = 0x88B5  # IEEE 802 local experimental EtherType 1
ETH_HOST, ETH_BOARD = bytes.fromhex("02ade0000001"), bytes.fromhex("02ade0000002")
#: stream bytes per packet the host sends at most (the board keeps packets of up to 512 bytes)
ETH_CHUNK = 256
#: wall-clock limit on one answer of the board (a stuck emulator is an error, never a hang)
ANSWER_TIMEOUT_S = 30.0
#: a free-running board sends a command per millisecond with the link lost: at most this many before 'R'
END_SKIP_MAX = 10_000


def missing_tools() -> list[str]:
    """The programs (or newlib) the firmware in the loop needs that are not installed."""
    missing = [t for t in (CC, SIZE, QEMU) if shutil.which(t) is None]
    if shutil.which(CC) is not None:
        spec = subprocess.run([CC, *CPU, "-print-file-name=nano.specs"], capture_output=True, text=True)
        if not Path(spec.stdout.strip()).is_file():
            missing.append("newlib (nano.specs)")
    return missing


def require() -> None:
    """ValueError naming what to install (or the checkout) when the firmware cannot be built and run."""
    if not (FIRMWARE_DIR / SOURCES[0]).is_file() or not STARTUP.is_file() or not (C_DIR / "ade_arm.h").is_file():
        raise ValueError(f"--pil builds the firmware from a checkout of the project ({FIRMWARE_DIR} and "
                         f"{C_DIR} not found)")
    missing = missing_tools()
    if missing:
        raise ValueError(f"--pil needs the ARM cross toolchain, newlib and QEMU (missing: {', '.join(missing)}): "
                         f"install them with apt-get install {APT_PACKAGES}")


@dataclass(frozen=True)
class Image:
    """A linked firmware image: its ELF and Berkeley sizes (bytes: .text = code + constants)."""

    elf: Path
    opt: str
    text: int
    data: int
    bss: int


def _digest(opt: str, c_dir: Path) -> str:
    h = hashlib.sha256(opt.encode())
    for p in [FIRMWARE_DIR / s for s in (*SOURCES, "mps2_an386.ld")] + [STARTUP] + [c_dir / s for s in (*LIB_UNITS, "ade_arm.h")]:
        h.update(p.name.encode() + p.read_bytes())
    return h.hexdigest()[:16]


_IMAGES: dict[tuple[str, str], Image] = {}


def build(opt: str = "-Os", out: Path | None = None, c_dir: Path = C_DIR) -> Image:
    """Compile and link the image at ``opt`` (-Os or -O2), float (-DADE_SINGLE_PRECISION); cached."""
    if opt not in OPTS:
        raise ValueError(f"firmware optimisation must be one of {', '.join(OPTS)}, got {opt!r}")
    require()
    key = (opt, _digest(opt, c_dir))
    if key in _IMAGES and _IMAGES[key].elf.is_file():
        return _IMAGES[key]
    # one image per (options, sources), shared by the processes of this user: built aside, then renamed
    d = Path(out) if out is not None else Path(tempfile.gettempdir()) / f"ade-pil-{os.getuid()}"
    d.mkdir(parents=True, exist_ok=True)
    elf = d / f"ade_pil{opt.replace('-', '_')}_{key[1]}.elf"
    if elf.is_file() and out is None:
        _IMAGES[key] = _sized(elf, opt)
        return _IMAGES[key]
    tmp = Path(tempfile.mkdtemp(prefix="ade-pil-build-", dir=d))
    part = tmp / elf.name
    cmd = [CC, *CPU, *WARN, "-DADE_SINGLE_PRECISION", opt, "-ffunction-sections", "-fdata-sections", "-I", str(c_dir),
           *[str(FIRMWARE_DIR / s) for s in SOURCES], "-DSTARTUP_NO_STDIO", str(STARTUP), *[str(c_dir / s) for s in LIB_UNITS],
           "-nostartfiles", "--specs=nano.specs", "--specs=nosys.specs", "-T", str(FIRMWARE_DIR / "mps2_an386.ld"),
           "-Wl,--gc-sections", "-lm", "-o", str(part)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"firmware build failed:\n{' '.join(cmd)}\n{p.stdout}{p.stderr}")
        os.replace(part, elf)  # atomic: a concurrent build of the same image writes the same bytes
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    _IMAGES[key] = _sized(elf, opt)
    return _IMAGES[key]


def _sized(elf: Path, opt: str) -> Image:
    """The Image of a linked ELF: Berkeley sizes from arm-none-eabi-size."""
    text, data, bss = (int(v) for v in subprocess.run([SIZE, "-B", str(elf)], capture_output=True, text=True,
                                                       check=True).stdout.splitlines()[1].split()[:3])
    return Image(elf, opt, text, data, bss)


# ---- framing ----------------------------------------------------------------------------------------

def crc16(data: bytes) -> int:
    """CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF), the firmware's; bitwise here (an independent route
    from its table)."""
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def frame(kind: bytes, payload: bytes) -> bytes:
    """An unescaped frame: type, length, payload (little-endian), CRC (most significant byte first)."""
    body = kind + bytes([len(payload)]) + payload
    return body + struct.pack(">H", crc16(body))


def slip(raw: bytes) -> bytes:
    """SLIP-delimited bytes of one frame: the escaped frame, END."""
    out = bytearray()
    for b in raw:
        if b == SLIP_END:
            out += bytes([SLIP_ESC, SLIP_ESC_END])
        elif b == SLIP_ESC:
            out += bytes([SLIP_ESC, SLIP_ESC_ESC])
        else:
            out.append(b)
    out.append(SLIP_END)
    return bytes(out)


def config_payload(arm: str, cfg: ctypes.Structure, watchdog: bool = False) -> bytes:
    """The 'K' frame's payload of an ade_ctrl_config (derive.native.ctrl's ctypes mirror); ``watchdog``:
    the link watchdog on (only meaningful on a free-running board, Board(lockstep=False))."""
    reals = [*cfg.kp, *cfg.kd, *cfg.ki, *cfg.i_max, *cfg.tau_max, cfg.payload_kg, cfg.period_s, cfg.qd_alpha,
             cfg.sensor_margin_rad]
    return struct.pack("<BBBB24f", {"left": 0, "right": 1}[arm], int(cfg.mode), int(cfg.feedforward), int(watchdog),
                       *reals)


REF_JOINT_AT_REST = 2  # the frame's reference kind for a joint reference with qd = qdd = 0 (q only)


def sensor_payload(seq: int, frame8: np.ndarray, ref: np.void) -> bytes:
    """The 'S' frame's payload: seq, the reference kind, the raw sensors (float32), the reference of the
    cycle (joint q, qd, qdd; joint at rest: q; Cartesian: p, pd)."""
    kind = int(ref["kind"])
    if kind == 0 and not (np.any(ref["qd"]) or np.any(ref["qdd"])):
        kind = REF_JOINT_AT_REST
    head = struct.pack("<IB8f", seq & 0xFFFFFFFF, kind, *np.asarray(frame8, dtype=np.float32).tolist())
    values = {0: ("q", "qd", "qdd"), 1: ("p", "pd"), REF_JOINT_AT_REST: ("q",)}[kind]
    return head + np.concatenate([ref[v] for v in values]).astype("<f4").tobytes()


@dataclass
class Command:
    """A 'C' answer: the seq it answers, the controller's status (255: not run), the link code, the
    ADE_CTRL_F_ flags, SysTick ticks: the previous cycle's processing (frame in to command ready), this
    cycle's ade_ctrl_step; tau, q_ref, integral."""

    seq: int
    status: int
    link: int
    flags: int
    prev_cycle_ticks: int
    step_ticks: int
    tau: np.ndarray
    q_ref: np.ndarray
    integral: np.ndarray


def parse(raw: bytes) -> tuple[bytes, bytes]:
    """(type, payload) of an unescaped frame from the board, its length and CRC checked."""
    if len(raw) < 4 or raw[1] + 4 != len(raw) or crc16(raw[:-2]) != struct.unpack(">H", raw[-2:])[0]:
        raise RuntimeError(f"a corrupt frame from the board: {raw.hex()}")
    return raw[:1], raw[2:-2]


def command_of(payload: bytes) -> Command:
    seq, status, link, flags, cyc, stp = struct.unpack_from("<IBBHII", payload)
    f = np.frombuffer(payload, dtype="<f4", count=12, offset=16).astype(np.float64)
    return Command(seq, status, link, flags, cyc, stp, f[:4], f[4:8], f[8:12])


# ---- the emulated board -----------------------------------------------------------------------------

class Board:
    """One QEMU mps2-an386 running ``image``, the link on a Unix socket this process listens on: ``link``
    'eth' (the board's LAN9118 on a QEMU stream netdev: packets, each a 4-byte big-endian length, then an
    Ethernet frame carrying a piece of the byte stream) or 'uart' (UART0 on a QEMU socket chardev: the bytes
    themselves). ``log`` keeps every byte of the stream sent and received, in order, each chunk tagged with
    its direction: the same bytes over either link."""

    def __init__(self, image: Image, shift: int = ICOUNT_SHIFT, lockstep: bool = True, link: str = "eth") -> None:
        if link not in LINKS:
            raise ValueError(f"the board's link must be one of {', '.join(LINKS)}, got {link!r}")
        self.image, self.shift, self.lockstep, self.link = image, shift, lockstep, link
        self._dir = tempfile.mkdtemp(prefix="ade-pil-link-")
        path = os.path.join(self._dir, link)
        self._srv = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self._srv.bind(path)
        self._srv.listen(1)
        self._srv.settimeout(ANSWER_TIMEOUT_S)
        if link == "eth":
            io = ["-serial", "null", "-netdev", f"stream,id=eth0,server=off,addr.type=unix,addr.path={path}",
                  "-net", "nic,model=lan9118,netdev=eth0"]
        else:
            io = ["-chardev", f"socket,id=uart0,path={path}", "-serial", "chardev:uart0", "-nic", "none"]
        cmd = [QEMU, "-M", "mps2-an386", "-display", "none", "-monitor", "none", "-semihosting",
               "-icount", f"shift={shift},sleep={'off' if lockstep else 'on'}", *io, "-kernel", str(image.elf)]
        self.proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                     preexec_fn=_die_with_parent)
        try:
            self.sock, _ = self._srv.accept()
        except OSError as exc:
            self.close()
            raise RuntimeError(f"QEMU did not connect its {'Ethernet' if link == 'eth' else 'UART'}: {exc}") from exc
        self._buf = bytearray()  # stream bytes received, not yet a frame
        self._packets = bytearray()  # Ethernet: what the socket gave, not yet a whole packet
        self.log = bytearray()
        self.report: dict | None = None
        try:
            self._handshake()
        except BaseException:
            self.close()
            raise
        self.sock.settimeout(ANSWER_TIMEOUT_S)
        self.log = bytearray()  # the session's bytes: from the configuration on

    def _handshake(self) -> None:
        """Probe ('P', an attempt number) until the board answers it ('H', the same number): a packet that
        reaches the Ethernet controller before the firmware has enabled its receiver is dropped. A late
        answer to an earlier attempt is skipped; once the current one is answered none can follow (the board
        answers in order). Not in ``log``: the number of attempts depends on the host's timing."""
        wait, t_end = 0.02, time.monotonic() + ANSWER_TIMEOUT_S
        for attempt in range(256):
            self.send(b"P", bytes([attempt]))
            deadline = min(time.monotonic() + wait, t_end)
            while (left := deadline - time.monotonic()) > 0:
                self.sock.settimeout(left)
                try:
                    kind, payload = self.receive()
                except RuntimeError:
                    if self.proc.poll() is not None:
                        raise
                    break
                if kind == b"H" and payload == bytes([attempt]):
                    return
            if time.monotonic() >= t_end:
                break
            wait = min(2 * wait, 1.0)
        raise RuntimeError(f"the board did not answer its probe (QEMU {self._status()})")

    def __enter__(self) -> "Board":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def send_raw(self, data: bytes) -> None:
        """Bytes as they are (fault injection may send anything)."""
        self.log += b">" + struct.pack("<H", len(data)) + data
        if self.link == "uart":
            self.sock.sendall(data)
            return
        out = bytearray()
        for k in range(0, max(len(data), 1), ETH_CHUNK):  # an empty send is an empty packet
            piece = data[k:k + ETH_CHUNK]
            packet = ETH_BOARD + ETH_HOST + struct.pack(">HH", ETH_TYPE, len(piece)) + piece
            out += struct.pack(">I", len(packet)) + packet
        self.sock.sendall(out)

    def send(self, kind: bytes, payload: bytes) -> None:
        self.send_raw(slip(frame(kind, payload)))

    def receive(self) -> tuple[bytes, bytes]:
        """The board's next frame (type, payload); RuntimeError if none comes within ANSWER_TIMEOUT_S."""
        while True:
            end = self._buf.find(SLIP_END)
            if end == 0:
                self._buf = self._buf[1:]  # an empty frame
                continue
            if end > 0:
                chunk, self._buf = bytes(self._buf[:end + 1]), self._buf[end + 1:]
                self.log += b"<" + struct.pack("<H", len(chunk)) + chunk
                return parse(_unslip(chunk[:-1]))
            try:
                data = self.sock.recv(65536)
            except socket.timeout:
                data = b""
            if not data:
                raise RuntimeError(f"the board did not answer (QEMU {self._status()})")
            if self.link == "uart":
                self._buf += data
            else:
                self._packets += data
                self._unpack()

    def _unpack(self) -> None:
        """The stream bytes of the whole packets received (the board's: its addresses and EtherType,
        a length within the packet; anything else is an error of the board)."""
        while len(self._packets) >= 4:
            n = struct.unpack_from(">I", self._packets)[0]
            if len(self._packets) < 4 + n:
                return
            packet, self._packets = bytes(self._packets[4:4 + n]), self._packets[4 + n:]
            head = ETH_HOST + ETH_BOARD + struct.pack(">H", ETH_TYPE)
            if n < 16 or packet[:14] != head or struct.unpack_from(">H", packet, 14)[0] > n - 16:
                raise RuntimeError(f"a packet from the board that is not the link's: {packet[:32].hex()}")
            self._buf += packet[16:16 + struct.unpack_from(">H", packet, 14)[0]]

    def command(self) -> Command:
        kind, payload = self.receive()
        if kind != b"C":
            raise RuntimeError(f"the board answered {kind!r} where a command was expected")
        return command_of(payload)

    def configure(self, arm: str, cfg: ctypes.Structure, watchdog: bool = False) -> int:
        """Send the configuration; the board's ade_ctrl_check_config status (0: accepted, controller reset)."""
        self.send(b"K", config_payload(arm, cfg, watchdog))
        kind, payload = self.receive()
        if kind != b"A":
            raise RuntimeError(f"the board answered {kind!r} to its configuration")
        return payload[0]

    def end(self) -> dict:
        """End the session: the board's report (stack bytes, frames per link code, last cycle's ticks)."""
        self.send(b"E", b"")
        kind, payload = self.receive()
        skipped = 0
        while kind == b"C" and not self.lockstep and skipped < END_SKIP_MAX:  # link-lost commands in flight
            kind, payload = self.receive()
            skipped += 1
        if kind != b"R":
            raise RuntimeError(f"the board answered {kind!r} to the end of the session")
        v = struct.unpack("<11I", payload)
        self.report = {"stack_bytes": v[0], "frames": dict(zip(LINK, v[1:8])), "last_cycle_ticks": v[8],
                       "max_cycle_ticks": v[9], "overhead_ticks": v[10]}
        try:
            self.proc.wait(timeout=ANSWER_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            pass
        return self.report

    def _status(self) -> str:
        code = self.proc.poll()
        return "running" if code is None else f"exited {code}: {self.proc.stderr.read().decode(errors='replace')[-400:]}"

    def close(self) -> None:
        for s in ("sock", "_srv"):
            if hasattr(self, s):
                getattr(self, s).close()
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        for stream in (self.proc.stdout, self.proc.stderr):
            if stream is not None:
                stream.close()
        shutil.rmtree(self._dir, ignore_errors=True)


def _die_with_parent() -> None:
    """In the QEMU child: SIGTERM when this process dies (Linux prctl PR_SET_PDEATHSIG), so that an
    interrupted run leaves no emulator behind."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, 15)
    except (OSError, AttributeError):
        pass


def _unslip(data: bytes) -> bytes:
    out, esc = bytearray(), False
    for b in data:
        if esc:
            out.append(SLIP_END if b == SLIP_ESC_END else SLIP_ESC if b == SLIP_ESC_ESC else b)
            esc = False
        elif b == SLIP_ESC:
            esc = True
        else:
            out.append(b)
    return bytes(out)


# ---- the loop's controller --------------------------------------------------------------------------

@dataclass
class Cycle:
    """What the host saw of one cycle: the link code, the status, the instructions of ade_ctrl_step and
    of the cycle's processing (filled one cycle later: the board reports it in its next answer)."""

    link: int
    status: int
    step_instructions: float
    instructions: float = float("nan")


class FirmwareController:
    """One arm's controller on the emulated board, with derive.native.ctrl.Controller's interface
    (``step``, ``status``, ``output_records``, ``set_references``): derive.sim.loop.run drives it.

    ``lib`` is the host library of the same precision (float), used for the struct layouts only; ``cfg``
    the configuration sent to the board. ``step(frame)`` sends the cycle's sensor frame and reference,
    waits for the command (lockstep) and returns its torques."""

    def __init__(self, board: Board, lib, arm: str, cfg: ctypes.Structure) -> None:  # type: ignore[no-untyped-def]
        from derive.native import ctrl as nctrl

        self.board, self.lib, self.arm, self.config = board, lib, arm, cfg
        status = board.configure(arm, cfg)
        if status != 0:
            raise ValueError(f"the board refuses the configuration ({nctrl.status_name(status)})")
        self.output_records = np.zeros(1, dtype=nctrl.numpy_dtype(lib.types["Output"]))
        self._refs = nctrl.as_records(lib.references(1))
        self.cycle, self.seq, self.status = 0, 0, 0
        self.cycles: list[Cycle] = []
        self.tau = np.zeros(4)

    def set_references(self, refs: ctypes.Array) -> None:
        from derive.native import ctrl as nctrl

        if len(refs) == 0:
            raise ValueError("no reference")
        self._refs = nctrl.as_records(refs)

    def reset(self) -> None:
        if self.board.configure(self.arm, self.config) != 0:
            raise RuntimeError("the board refused its configuration on reset")
        self.cycle = 0

    def step(self, frame8: np.ndarray) -> np.ndarray:
        """One lockstep cycle: the sensor frame out, the command in."""
        ref = self._refs[min(self.cycle, len(self._refs) - 1)]
        self.board.send(b"S", sensor_payload(self.seq, frame8, ref))
        self.seq += 1
        self.cycle += 1
        return self.apply(self.board.command())

    def apply(self, c: Command) -> np.ndarray:
        """Take a command from the board as this cycle's: torques, status, the output record."""
        if self.cycles:
            self.cycles[-1].instructions = c.prev_cycle_ticks / TICKS_PER_INSTRUCTION
        self.cycles.append(Cycle(c.link, c.status, c.step_ticks / TICKS_PER_INSTRUCTION))
        if c.status != STATUS_NOT_RUN:
            self.status = c.status
        rec = self.output_records[0]
        rec["tau"], rec["q_ref"], rec["integral"], rec["flags"] = c.tau, c.q_ref, c.integral, c.flags
        self.tau = c.tau
        return c.tau

    def finish(self) -> dict:
        """End the session; the last cycle's counts from the report; the report."""
        r = self.board.end()
        if self.cycles:
            self.cycles[-1].instructions = r["last_cycle_ticks"] / TICKS_PER_INSTRUCTION
        return r


@dataclass
class PilInfo:
    """What a PIL run adds to a simulation result, per arm: the image, the link, the board's report, the cycles."""

    image: Image
    link: str = "eth"
    reports: dict[str, dict] = field(default_factory=dict)
    cycles: dict[str, list[Cycle]] = field(default_factory=dict)
    logs: dict[str, bytes] = field(default_factory=dict)
    wall_s: float = 0.0

    def instructions(self, arm: str, kind: str = "cycle") -> np.ndarray:
        """Instructions per cycle of an accepted sensor frame: ``kind`` 'cycle' (frame in to command
        ready) or 'step' (ade_ctrl_step)."""
        return np.array([c.instructions if kind == "cycle" else c.step_instructions
                         for c in self.cycles[arm] if c.link == 0])

    def summary(self) -> dict:
        """JSON-ready: image sizes, stack, instructions per cycle (mean, max) and the link counters per arm."""
        out: dict = {"opt": self.image.opt, "link": self.link, "image": {"text": self.image.text, "data": self.image.data,
                                                      "bss": self.image.bss}, "arms": {}}
        for a, r in self.reports.items():
            out["arms"][a] = {"stack_bytes": r["stack_bytes"], "frames": r["frames"]}
            for kind, key in (("cycle", "instructions_per_cycle"), ("step", "instructions_ade_ctrl_step")):
                v = self.instructions(a, kind)
                out["arms"][a][key] = {"mean": round(float(v.mean())), "max": round(float(v.max()))}
        return out


def log_digest(info: PilInfo) -> str:
    """SHA-256 of every arm's byte log (the determinism check)."""
    h = hashlib.sha256()
    for a in sorted(info.logs):
        h.update(a.encode() + info.logs[a])
    return h.hexdigest()
