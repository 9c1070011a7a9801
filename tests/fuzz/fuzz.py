#!/usr/bin/env python3
"""Build and run the libFuzzer harnesses of the generated C library (tests/fuzz/fuzz_ade.c): one binary
per public function and build variant, with AddressSanitizer and UndefinedBehaviorSanitizer (every
finding aborts). docs/testing.md describes what each harness checks.

    python tests/fuzz/fuzz.py build                       # every harness, every variant -> build/fuzz
    python tests/fuzz/fuzz.py run --seconds 600           # each harness for 10 min (--jobs in parallel)
    python tests/fuzz/fuzz.py run --runs 200000 ik fk     # a bounded number of executions (what CI runs)
    python tests/fuzz/fuzz.py merge                       # minimise the grown corpus into tests/fuzz/corpus
    python tests/fuzz/fuzz.py list                        # the harness names

`make fuzz` runs `run` with FUZZ_SECONDS or FUZZ_RUNS. Inputs that grow coverage go to
build/fuzz/work/<function>_<variant>/; a crash is written to build/fuzz/crashes/ and reproduced by passing the file
to the binary it names (build/fuzz/bin/<variant>/fuzz_<function> <file>).

Needs clang with libFuzzer (Debian: clang and libclang-rt-<version>-dev) and the package (the harness
header with the model's limits and frames comes from the model data, `derive.load_model`).
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import contextlib
import fcntl
import hashlib
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
LIB_DIR = REPO / "generated" / "c"
HARNESS = HERE / "fuzz_ade.c"
#: the harness's included parts (ade_traj, ade_ctrl)
HARNESS_PARTS = (HERE / "fuzz_traj.inc", HERE / "fuzz_ctrl.inc")
ENTRY = HERE / "entry.c"
CORPUS = HERE / "corpus"
BUILD = REPO / "build" / "fuzz"

#: the public functions of generated/c/ade_arm.h, one harness each (the names after ade_): ade_arm.c,
#: ade_sensors.c, ade_dynamics.c, ade_traj.c, ade_ctrl.c
FUNCTIONS = ("fk", "where", "jacobian", "jacobian_tool", "gravity", "point", "ik", "check_limits",
             "sensor_to_q", "q_to_sensor", "sensor_to_torque", "torque_to_sensor",
             "inverse_dynamics", "mass_matrix", "bias", "forward_dynamics",
             "traj_limits_of", "traj_plan", "traj_sample",
             "ctrl_default_config", "ctrl_check_config", "ctrl_init", "ctrl_step")
#: build variants: name -> the library's and the harness's flags (after CFLAGS: -Os replaces -O2). The
#: float variants also link a double build of the library under other names (fuzzref_*) as their
#: reference. float-Os is the firmware's configuration: size-optimised builds take other code paths
#: (libm sin/cos and atan2, no branch skipping in the IK search: __OPTIMIZE_SIZE__).
VARIANTS = {"double": [], "float": ["-DADE_SINGLE_PRECISION"], "float-Os": ["-DADE_SINGLE_PRECISION", "-Os"]}
SANITIZE = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all"]
CFLAGS = ["-std=c99", "-g", "-O2", "-fno-omit-frame-pointer", "-Wall", "-Wextra", "-Wpedantic", "-Wshadow",
          "-Werror"]
#: libFuzzer options of every run: inputs decode to at most ~150 bytes; a call that takes 10 s is a hang
RUN_FLAGS = ["-max_len=256", "-timeout=10", "-rss_limit_mb=2048", "-print_final_stats=1"]


def harnesses(variants: tuple[str, ...] | list[str] = tuple(VARIANTS)) -> list[str]:
    """Every harness of ``variants`` (default all) as '<function>/<variant>'."""
    unknown = set(variants) - set(VARIANTS)
    if unknown:
        raise ValueError(f"unknown fuzz variant(s) {sorted(unknown)}; known: {list(VARIANTS)}")
    return [f"{f}/{v}" for v in VARIANTS if v in variants for f in FUNCTIONS]


def find_clang() -> str | None:
    """clang from $FUZZ_CC, else clang on PATH, if it can link a libFuzzer binary; else None."""
    cc = os.environ.get("FUZZ_CC") or shutil.which("clang")
    if not cc:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "t.c"
        src.write_text("#include <stdint.h>\n#include <stddef.h>\n"
                       "int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n")
        ok = subprocess.run([cc, "-fsanitize=fuzzer,address,undefined", str(src), "-o", str(Path(tmp) / "t")],
                            capture_output=True).returncode == 0
    return cc if ok else None


# ---- the model header (limits, frames and sensor constants from the model data) ----

def _c_real(v: float) -> str:
    """A real literal of the harness: FZ_R(repr), the same decimal text the generator writes."""
    return f"FZ_R({float(v)!r})"


def model_header() -> str:
    """fuzz_model.h: what the harnesses check the library against, computed from the model data by
    the NumPy/SymPy routes (never read from the generated C)."""
    import numpy as np

    import derive
    from derive.numeric.api import compile_matrix
    from derive.symbolic.kinematics import base_transforms, link_transforms
    from derive.symbolic.pointing import frame2_offset
    from derive.symbolic.symbols import Q, parameter_values

    lines = ["/* fuzz_model.h -- written by tests/fuzz/fuzz.py from the model data; do not edit. */",
             "#ifndef FUZZ_MODEL_H", "#define FUZZ_MODEL_H", ""]

    def table(name: str, rows: list[list[float]], real: bool = True) -> None:
        cols = len(rows[0])
        fmt = _c_real if real else (lambda v: f"{float(v)!r}")
        body = ",\n".join("    {" + ", ".join(fmt(v) for v in r) + "}" for r in rows)
        lines.append(f"static const {'ade_real' if real else 'double'} {name}[2][{cols}] = {{\n{body}\n}};")

    lo, hi, d2, t4t, t24, sign, gain, reach, mass = [], [], [], [], [], [], [], [], []
    for arm in ("left", "right"):
        m = derive.load_model(arm)
        lo.append(list(m.q_min))
        hi.append(list(m.q_max))
        d2.append([abs(float(frame2_offset(arm).subs(parameter_values(m))))])
        zero = np.zeros(4)
        t4t.append(list((np.linalg.inv(derive.fk(zero, arm)) @ derive.where(zero, arm)).ravel()))
        t02 = np.asarray(compile_matrix(base_transforms(arm)[1], tuple(Q), arm)(0, 0, 0, 0), dtype=float).reshape(4, 4)
        t24.append(list((np.linalg.inv(t02) @ derive.fk(zero, arm)).ravel()))
        sign.append(list(m.position_sign))
        gain.append(list(np.array(m.torque_sign) * np.array(m.torque_nm_per_unit)))
        links = [np.asarray(compile_matrix(t, tuple(Q), arm)(0, 0, 0, 0), dtype=float).reshape(4, 4) for t in link_transforms(arm)]
        reach.append([sum(float(np.linalg.norm(t[:3, 3])) for t in links) + float(np.linalg.norm(np.array(t4t[-1]).reshape(4, 4)[:3, 3]))])
        mass.append([sum(m.bodies[b].mass for b in m.gravity_links)])
    lines.append("/* joint limits (rad), the model's q_min / q_max: the same decimal text as the generated C */")
    table("fz_lo", lo)
    table("fz_hi", hi)
    lines.append("/* |d2| (m): the frame-2 origin's distance from the pan axis (ade_point's reach) */")
    table("fz_d2", d2, real=False)
    lines.append("/* 4_TT: the tool frame in frame 4, row-major (derive.fk(0)^-1 derive.where(0)) */")
    table("fz_t4t", t4t, real=False)
    lines.append("/* 2_4T at theta3 = theta4 = 0 (a constant): frame 2 is 0_4T(pan, tilt, 0, 0) 2_4T^-1 */")
    table("fz_t24", t24, real=False)
    lines.append("/* position_sign (q = sign * sensor + offset) and torque_sign * torque_nm_per_unit (N*m/unit) */")
    table("fz_position_sign", sign, real=False)
    lines.append("static const double fz_torque_gain[2][4] = {\n" + ",\n".join(
        "    {" + ", ".join(repr(float(v)) for v in r) + "}" for r in gain) + "\n};")
    lines.append("/* actuator limits of the model file's [actuators]: rad/s, rad/s^2, rad/s^3, N*m */")
    for name, attr in (("fz_vel", "velocity_max"), ("fz_acc", "acceleration_max"), ("fz_jerk", "jerk_max"),
                       ("fz_effort", "effort_max")):
        table(name, [list(getattr(derive.load_model(a), attr)) for a in ("left", "right")])
    lines.append("/* m: a bound on |p_T| (the link translations' and the tool offset's norms added) */")
    table("fz_reach", reach, real=False)
    lines.append("/* kg: the links' mass (gravity.links) */")
    table("fz_mass", mass, real=False)
    lines += ["", "#endif /* FUZZ_MODEL_H */", ""]
    return "\n".join(lines)


#: the reference library of the float variant: the double build, its public names prefixed
REF_NAMES = "".join(f"#define ade_{f} fuzzref_{f}\n" for f in FUNCTIONS)


# ---- build ----

def _sources_key(cc: str) -> str:
    h = hashlib.sha256()
    for p in [*sorted(LIB_DIR.glob("ade_*")), HARNESS, *HARNESS_PARTS, ENTRY, Path(__file__)]:
        h.update(p.name.encode() + p.read_bytes())
    h.update(" ".join([cc, *CFLAGS, *SANITIZE]).encode())
    return h.hexdigest()[:16]


def _run(cmd: list[str]) -> None:
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"build failed: {' '.join(cmd)}\n{proc.stderr}")


def cache_dir(cc: str) -> Path:
    """A build directory outside the checkout for these sources and flags (the test suite's: checkouts
    and pytest-xdist workers of the same sources share one build, other sources get their own)."""
    return Path(tempfile.gettempdir()) / f"ade_fuzz_{os.getuid()}" / _sources_key(cc)


def build(out: Path = BUILD, cc: str | None = None, jobs: int | None = None, only: list[str] | None = None) -> Path:
    """Compile the harnesses ('<function>/<variant>', default all) into out/bin/<variant>/fuzz_<function>;
    skipped when out holds a build of the same sources and flags. Returns out/bin."""
    cc = cc or find_clang()
    if cc is None:
        raise RuntimeError("clang with libFuzzer not found (set FUZZ_CC; Debian: clang libclang-rt-14-dev)")
    out.mkdir(parents=True, exist_ok=True)
    wanted = only or harnesses()
    with open(out / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # concurrent builders (pytest-xdist workers) wait for the first
        stamp = out / "stamp"
        key = _sources_key(cc)
        bins = out / "bin"
        if stamp.exists() and stamp.read_text().split()[0] == key and all(
                (bins / h.split("/")[1] / f"fuzz_{h.split('/')[0]}").exists() for h in wanted):
            return bins
        obj = out / "obj"
        obj.mkdir(exist_ok=True)
        (obj / "fuzz_model.h").write_text(model_header())
        (obj / "ref_names.h").write_text(REF_NAMES)
        units = sorted(LIB_DIR.glob("ade_*.c"))
        inc = ["-I", str(LIB_DIR), "-I", str(obj)]
        cov = "-fsanitize=fuzzer-no-link"
        jobs_list: list[list[str]] = []
        variants = sorted({h.split("/")[1] for h in wanted})
        for v in variants:
            (obj / v).mkdir(exist_ok=True)
            for u in units:
                jobs_list.append([cc, *CFLAGS, *SANITIZE, cov, *VARIANTS[v], *inc, "-c", str(u), "-o", str(obj / v / f"{u.stem}.o")])
                if v != "double":  # the double reference: no coverage, no sanitizer (the double variant has them)
                    jobs_list.append([cc, *CFLAGS, "-include", str(obj / "ref_names.h"), *inc, "-c", str(u),
                                      "-o", str(obj / v / f"ref_{u.stem}.o")])
            # every harness in one object per variant; a one-line entry object names the function
            jobs_list.append([cc, *CFLAGS, *SANITIZE, cov, *VARIANTS[v], *inc, f'-DFUZZ_VARIANT="{v}"',
                              *([] if v == "double" else ["-DFUZZ_REFERENCE"]), "-c", str(HARNESS),
                              "-o", str(obj / v / "fuzz_ade.o")])
        for f in sorted({h.split("/")[0] for h in wanted}):
            jobs_list.append([cc, *CFLAGS, f"-DFUZZ_FUNCTION={f}", "-c", str(ENTRY), "-o", str(obj / f"entry_{f}.o")])
        with cf.ThreadPoolExecutor(jobs or os.cpu_count() or 2) as pool:
            list(pool.map(_run, jobs_list))
            links = []
            for h in wanted:
                f, v = h.split("/")
                (bins / v).mkdir(parents=True, exist_ok=True)
                objs = [str(obj / v / f"{u.stem}.o") for u in units]
                if v != "double":
                    objs += [str(obj / v / f"ref_{u.stem}.o") for u in units]
                links.append([cc, "-fsanitize=fuzzer,address,undefined", str(obj / f"entry_{f}.o"),
                              str(obj / v / "fuzz_ade.o"), *objs, "-lm", "-o", str(bins / v / f"fuzz_{f}")])
            list(pool.map(_run, links))
        stamp.write_text(key + "\n")
        return bins


# ---- regression inputs: the findings, encoded for the harnesses ----

#: largest finite value per variant
BIG = {"double": 1.7976931348623157e308, "float": 3.4028234663852886e38}


def _real(x: float, variant: str) -> bytes:
    """One real in the harness encoding: tag 0 (raw bits) then the value's bytes, little-endian."""
    return b"\x00" + struct.pack("<d" if variant == "double" else "<f", x)


def _args(variant: str, arm: int, *values: float, head: bytes = b"") -> bytes:
    """arm byte, NULL byte (no NULL), the harness's extra bytes ``head``, then the reals."""
    return bytes([arm, 0]) + head + b"".join(_real(v, variant) for v in values)


def regression_inputs(variant: str) -> dict[str, dict[str, bytes]]:
    """{function: {name: input}} reproducing each defect the fuzzing found (docs/testing.md), so that
    every run executes them first, whatever the corpus holds."""
    big = BIG["double" if variant == "double" else "float"]
    out: dict[str, dict[str, bytes]] = {f: {} for f in FUNCTIONS}
    # ade_ik with a huge seed pan: the pan window was empty and a float -> int conversion overflowed
    for arm, y in ((0, -0.5127), (1, 0.5127)):
        for k, pan in enumerate((5e9, -5e9, 3e9, big, -big)):
            out["ik"][f"huge_seed_{arm}_{k}"] = _args(variant, arm, -0.0758, y, -0.0231, pan, 0, 0, 0, head=b"\x00")
        out["ik"][f"huge_seed_all_{arm}"] = _args(variant, arm, -0.0758, y, -0.0231, big, -big, big, -big, head=b"\x00")
    # the forward dynamics at huge payloads: ADE_E_NONFINITE for a finite answer (Cholesky breakdown)
    for k, m in enumerate((1e7, 1e6, 1e5, 1000.0, 1e17, big)):
        out["forward_dynamics"][f"payload_{k}"] = _args(variant, 0, 0.3, 0.4, 0.5, 0.6, 0, 0, 0, 0, 0, 0, 0, 0, m)
    for f, n in (("gravity", 4), ("bias", 8), ("inverse_dynamics", 12)):
        out[f]["payload_huge"] = _args(variant, 0, *([0.3] * 4), *([0.0] * (n - 4)), big)
    # ade_point at targets whose squares overflow: a wrong tilt (float) or ADE_E_UNREACHABLE
    for k, t in enumerate(((1e20, 0, 1e20), (1e30, 1e30, 1e30), (big, big, big), (1.0, 0.0, 1e35))):
        out["point"][f"far_{k}"] = _args(variant, 0, *t, head=b"\x00")  # solution byte 0: solution 1
    out.update(_traj_ctrl_regressions(variant, big))
    return {f: d for f, d in out.items() if d}


def _traj_ctrl_regressions(variant: str, big: float) -> dict[str, dict[str, bytes]]:
    """The findings in ade_traj and ade_ctrl (docs/testing.md), in the harnesses' encodings
    (tests/fuzz/fuzz_traj.inc, fuzz_ctrl.inc)."""
    r = lambda *v: b"".join(_real(x, variant) for x in v)  # noqa: E731
    out: dict[str, dict[str, bytes]] = {"traj_plan": {}, "traj_sample": {}, "ctrl_step": {}}
    # ade_traj_plan from a moving start, slow joints (long cruises): the rounding of the acceleration at the
    # end of a ramp, one ulp, was held through the cruise (float: 0.14 rad off the goal, not at rest).
    # Mode 0x3b: every limit decoded, q0 and q_goal raw, qd0 and qdd0 decoded.
    lim = ([-1.5707963267948966] * 4, [1.5707963267948966] * 4, [2.0 ** -10, 2.0 ** -11, 2.0 ** -10, 2.0 ** -11],
           [40.0, 80.0, 20.0, 160.0], [1600.0, 12.5, 800.0, 3200.0])
    q0 = [-0.22241449356079102, -1.5707963705062866, -1.5707963705062866, -0.75049155950546265]
    qd0 = [1.0842021724855044e-19, 5.4210108624275222e-20, 1.0842021724855044e-19, 5.4210108624275222e-20]
    qdd0 = [-1.7668828964233398, -0.11043018102645874, -1.2493748664855957, -1.7668828964233398]
    for k, goal in enumerate(([0.0] * 4, [1.0, 0.5, -0.5, 0.2])):
        case = bytes([0, 0x3B]) + r(*[x for row in lim for x in row], *q0, *goal, *qd0, *qdd0)
        out["traj_plan"][f"cruise_drift_{k}"] = b"\x00" + case  # nulls byte first
        out["traj_sample"][f"cruise_drift_{k}"] = b"\x00" + bytes([0x34]) + case + r(0.999)  # t = 1.1 duration
    # ade_traj_plan at rest but for a subnormal acceleration (49 x the smallest subnormal) on a slow jerk: the
    # stop's ramp is 125 subnormal time units long; its acceleration one ulp before its end samples as one
    # subnormal, at its end 0, past the harness's continuity bound (relative only; the planner's profile is
    # the exact one, correctly rounded). The fuzzer's case (float -Os, 194k runs), in the encoding of mode
    # 0x3b; the same subnormal count in double.
    a_sub = 49 * (2.0 ** -149 if variant != "double" else 2.0 ** -1074)
    lim = ([-1.5707963267948966] * 4, [1.5707963267948966] * 4, [2.0 ** -10, 2.0 ** -11, 2.0 ** -11, 2.0 ** -11],
           [2.0 ** -10 * 5, 2.0 ** -11 * 5, 2.0 ** -11 * 5, 2.0 ** -11 * 5], [12800.0, 0.390625, 800.0, 0.0244140625])
    q0 = [-1.5707963267948966] * 3 + [-0.75049155950546265]
    for k, qdd0 in enumerate(([0.0, a_sub, 0.0, 0.0], [a_sub, -a_sub, a_sub, -a_sub])):
        case = bytes([0, 0x3B]) + r(*[x for row in lim for x in row], *q0, *q0, *[0.0] * 4, *qdd0)
        out["traj_plan"][f"subnormal_ramp_{k}"] = b"\x00" + case
    # ade_traj_sample of a plan from q0 at the largest finite value: the sum of the 12 magnitudes, the
    # finiteness test, overflowed (ADE_E_NONFINITE for a finite state). Mode 0x1c: model limits, q0 raw,
    # on the velocity limit.
    for k, t in enumerate((0.0, 1e-3, 0.5)):
        case = bytes([0, 0x1C]) + r(63456.0, big, 0.0, -big / 2, 0.3, 0.4, 0.5, 0.6) + bytes([0x0E])
        out["traj_sample"][f"huge_q0_{k}"] = b"\x00" + bytes([0x00]) + case + r(t)
    # ade_ctrl_step with the smallest positive period_s (check_config accepts it): the velocity estimate
    # overflowed to Inf, was stored in the state, and the next cycle refused that state (ADE_E_ARG instead
    # of the latched fault). Mode 0x18: payload, period, qd_alpha and margin decoded in their ranges;
    # 1 + 1 cycles, each a consistent frame and a joint reference.
    tiny = -1e-300 if variant == "double" else -1e-30  # its fractional part rounds to 1: period = 1 ulp of 0
    cycle = lambda q: bytes([0]) + r(q, 0.5, 0.5, 0.5) + r(*[0.5] * 4, *[0.0] * 8)  # noqa: E731
    for k, (alpha, steps) in enumerate(((0.0, 1), (tiny, 1), (0.0, 3))):
        out["ctrl_step"][f"tiny_period_{k}"] = (bytes([0, 0, 0x18 + k % 2, steps]) + r(0.0, tiny, alpha, 0.1)
                                                + b"".join(cycle(0.25 + 0.1 * i) for i in range(steps + 1)))
    # ade_ctrl_step on a state whose invalid-frame count is beyond its saturation (0xFFFF; 0xFFFFFFFF
    # wraps the velocity estimate's period to 0): accepted, not refused. Mode 0x60: corrupt the state
    # before the last of 2 cycles, field 6 (the count).
    for k, b in enumerate((6, 6 + 9 * 16, 6 + 9 * 27)):
        out["ctrl_step"][f"stale_{k}"] = bytes([0, 0, 0x60, 1]) + cycle(0.3) + cycle(0.3) + bytes([b % 256]) + r(0.0)
    # ade_ctrl_step where the law overflows on a valid frame (a huge measured pose inside a huge margin, then
    # a jump): that cycle reported its rejected reference as q_ref, the later cycles the hold pose. The
    # fuzzer's own inputs (build/fuzz/crashes), one per precision.
    found = {"double": "c0a9fafa19196d6d6d6d6d6d6d6d6d6d6d6d6d6d6d6d6d6d0a",
             "float": "04aa9ab903fd9aaaaa9ac0b9ba3e659aba19b9b919c419f79a"}
    out["ctrl_step"]["law_overflow_hold"] = bytes.fromhex(found["double" if variant == "double" else "float"])
    return out


def _write_regressions(variant: str, function: str, root: Path) -> Path | None:
    inputs = regression_inputs(variant).get(function)
    if not inputs:
        return None
    d = root / f"regressions_{function}_{variant}"
    d.mkdir(parents=True, exist_ok=True)
    for name, data in inputs.items():
        (d / name).write_bytes(data)
    return d


# ---- run ----

EXECUTED = re.compile(r"stat::number_of_executed_units:\s*(\d+)")


def run_one(bins: Path, harness: str, runs: int | None = None, seconds: int | None = None, work: Path | None = None,
            crashes: Path | None = None, seed: int = 1, extra: tuple[str, ...] = ()) -> tuple[int, int, str]:
    """Run one harness from its committed corpus (read only: new inputs go to ``work``).
    Returns (exit code, executions, output)."""
    f, v = harness.split("/")
    work = Path(work or tempfile.mkdtemp(prefix=f"fuzz_{f}_{v}_"))
    work.mkdir(parents=True, exist_ok=True)
    limit = [f"-runs={runs}"] if runs is not None else [f"-max_total_time={seconds}"] if seconds else []
    crash = [f"-artifact_prefix={crashes}/{f}_{v}-"] if crashes else []
    if crashes:
        Path(crashes).mkdir(parents=True, exist_ok=True)
    regressions = _write_regressions(v, f, work.parent)
    corpus = [str(d) for d in (CORPUS / f, regressions) if d is not None and d.is_dir()]
    cmd = [str(bins / v / f"fuzz_{f}"), *RUN_FLAGS, f"-seed={seed}", *limit, *crash, *extra, str(work), *corpus]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    out = proc.stdout + proc.stderr
    found = EXECUTED.findall(out)
    return proc.returncode, int(found[-1]) if found else 0, out


def _cmd_run(args: argparse.Namespace) -> int:
    names = _select(args.harness)
    bins = build(Path(args.out), jobs=args.jobs, only=names)
    if args.runs is None and args.seconds is None:
        args.seconds = 60
    failed = []

    def one(h: str) -> tuple[str, int, int, str]:
        f, v = h.split("/")
        rc, n, out = run_one(bins, h, args.runs, args.seconds, Path(args.out) / "work" / f"{f}_{v}",
                             Path(args.out) / "crashes", seed=args.seed)
        return h, rc, n, out

    with cf.ThreadPoolExecutor(args.jobs or os.cpu_count() or 2) as pool:
        for h, rc, n, out in pool.map(one, names):
            print(f"{h:<28} {'ok  ' if rc == 0 else 'FAIL'} {n:>10} executions", flush=True)
            if rc != 0:
                failed.append(h)
                print(_finding(out), flush=True)
    return 1 if failed else 0


def _finding(out: str) -> str:
    """The lines of a libFuzzer log that say what broke."""
    keep = [ln for ln in out.splitlines() if any(k in ln for k in ("FUZZ CONTRACT", "runtime error", "ERROR:", "SUMMARY",
                                                                     "Test unit written", "args:"))]
    return "\n".join(keep[-12:]) or out[-2000:]


def _cmd_merge(args: argparse.Namespace) -> int:
    """Minimise committed corpus + grown work corpora into tests/fuzz/corpus/<function>/, keeping every
    input that adds coverage in either variant."""
    bins = build(Path(args.out), jobs=args.jobs)
    for f in (args.harness or FUNCTIONS):
        sources = [CORPUS / f] + [Path(args.out) / "work" / f"{f}_{v}" for v in VARIANTS]
        sources = [str(s) for s in sources if s.is_dir() and any(s.iterdir())]
        with tempfile.TemporaryDirectory() as tmp:
            for v in VARIANTS:
                subprocess.run([str(bins / v / f"fuzz_{f}"), "-merge=1", *RUN_FLAGS[:1], tmp, *sources],
                               capture_output=True, check=True)
            dest = CORPUS / f
            if dest.exists():
                shutil.rmtree(dest)
            shutil.copytree(tmp, dest)
        size = sum(p.stat().st_size for p in (CORPUS / f).iterdir())
        print(f"{f:<18} {len(list((CORPUS / f).iterdir())):>4} inputs, {size:>6} bytes")
    return 0


def _select(names: list[str]) -> list[str]:
    """'ik' -> both variants of ik; 'ik/float' -> that one; nothing -> every harness."""
    if not names:
        return harnesses()
    out = []
    for n in names:
        f, _, v = n.partition("/")
        if f not in FUNCTIONS or (v and v not in VARIANTS):
            raise SystemExit(f"fuzz.py: unknown harness {n!r} (fuzz.py list)")
        out += [f"{f}/{x}" for x in VARIANTS if not v or x == v]
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="fuzz.py", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default=str(BUILD), help="build and work directory (default build/fuzz)")
    p.add_argument("--jobs", type=int, default=None, help="parallel builds / runs (default: CPU count)")
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("build").add_argument("harness", nargs="*")
    r = sub.add_parser("run")
    r.add_argument("harness", nargs="*", help="function or function/variant (default: all)")
    r.add_argument("--runs", type=int, help="executions per harness")
    r.add_argument("--seconds", type=int, help="seconds per harness (default 60 without --runs)")
    r.add_argument("--seed", type=int, default=1, help="libFuzzer's random seed")
    sub.add_parser("merge").add_argument("harness", nargs="*")
    sub.add_parser("list")
    args = p.parse_args(argv)
    if args.command == "list":
        print("\n".join(harnesses()))
        return 0
    if args.command == "build":
        print(build(Path(args.out), jobs=args.jobs, only=_select(args.harness)))
        return 0
    with contextlib.suppress(KeyboardInterrupt):
        return _cmd_run(args) if args.command == "run" else _cmd_merge(args)
    return 130


if __name__ == "__main__":
    sys.exit(main())
