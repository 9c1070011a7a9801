"""Benchmark of the generated C library (not a test), in ONE process with interleaved rounds.

bench/c/bench_all.cpp holds three builds of ade_arm.c side by side (every public symbol renamed by -D
macros): "before", the library before the certified tracking start (commit a60ee95, double; the column is left out, with a note,
when git history is unavailable), this checkout in double and in float;
for the kernel rows (ade_where, ade_jacobian, ade_gravity, ade_inverse_dynamics) also "old", generated/c at
a60ee95 (objects with every symbol prefixed old_ by objcopy; skipped with a note without git history),
this checkout's ade_dynamics.c in both precisions, Pinocchio's rnea on the arm's URDF, and each kernel's
floating-point operations counted on its emitted expressions (derive.emit.codegen.kernel_ops);
and the peers: Pinocchio C++ (the arm built from the model numbers), Orocos KDL (chain from the URDF by
kdl_parser: FK, Jacobian, gravity, ChainIkSolverPos_LMA with position-only weights and random in-limit
restarts), the hand-written 4x4 DH chain and the damped-least-squares IK with restarts (bench/c). In
each of R rounds every case runs over the same inputs, in an order rotated each round; the report gives
the minimum and the median of the rounds' ns per call, and callgrind instructions per call (one
callgrind run of the same executable: per case, counters zeroed, k calls, dumped; minus the dump of 0
calls). IK cases: random in-limit seeds, tracking seeds (q_true + N(0, 0.01 rad), clipped to the
limits) and the boundary sets of tests/test_c_ik_boundary.py; success is judged here by the model
(derive.where) and the limits, not by the solvers' flags. Robotics Toolbox's C++ ik_LM can only be
called from Python: it runs in this process, interleaved per round with ade_ik through ctypes on the
same targets, each with its call overhead measured and subtracted. Progress goes to stderr.

    .venv/bin/python bench/bench_c.py [--quick] [--rounds 15] [--n 1000] [--n-ik 1000] [--n-rtb 300]
                                      [--no-callgrind] [--no-rtb] [--no-m4f] [--out FILE.md]

Needs g++, the Pinocchio wheel (`pin`, with cmeel-eigen and cmeel-urdfdom-headers: the `bench` extra),
Debian's liborocos-kdl-dev and libkdl-parser-dev, git (for the baseline's sources), valgrind for the
instruction counts and roboticstoolbox-python for ik_LM.
"""

from __future__ import annotations

import argparse
import ctypes
import hashlib
import os
import re
import shutil
import struct
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

import derive  # noqa: E402
from derive.emit.urdf import render_urdf  # noqa: E402
from derive.symbolic import kinematics as kin  # noqa: E402
from derive.symbolic.symbols import Q, parameter_values  # noqa: E402
from ik_support import CLOSE_EPS, TOL, boundary_sets  # noqa: E402

GEN = ROOT / "generated" / "c"
BENCH_C = ROOT / "bench" / "c"
ARM = "left"
BASELINE = "a60ee95"  # "before": the library before the certified tracking start and the options removed
#: "old": the kernels before the 2026-12-20 kernel work (ade_where, ade_jacobian, ade_gravity, ade_inverse_dynamics), linked
#: as one more peer: its objects' symbols prefixed with old_ by objcopy
KERNEL_BASELINE = "a60ee95"
#: the kernel rows: case group -> (public function, goal in instructions, goal against Pinocchio's Ir)
KERNELS = {"where": ("ade_where", 450, None), "jacobian": ("ade_jacobian", 600, None), "gravity": ("ade_gravity", 450, None),
           "inverse_dynamics": ("ade_inverse_dynamics", None, 4.0)}
IK_SETS = ["random", "tracking", "at1", "at2", "at3", "near", "elbow"]  # order = bench_all.cpp's SET_NAMES
#: variant tag -> (label, precision); the tags prefix the renamed symbols (td_ade_ik, ...)
#: (the case names keep "today" for the baseline; the report calls it "before (BASELINE)")
VARIANTS = {"td": ("today", "double"), "nd": ("new_double", "double"), "nf": ("new_float", "float")}
PIN_DEFS = ["-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30", "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
            "-DBOOST_FUSION_INVOKE_MAX_ARITY=12", "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "-DNDEBUG"]
OPT = "-O2"  # every side: our library, the peers' translation units, the harness
#: the goals set for the redesign (docs/c-ik.md), by headline row
GOALS = {"ik_random": "<= 15k instr, median <= 2 us, >= 10x RTB C++",
         "ik_tracking": "<= 4k instr, median <= 0.5 us, >= 10x RTB C++",
         "where": "<= 450 instr, >= 4x Pinocchio", "jacobian": "<= 600 instr, >= 4x Pinocchio",
         "gravity": "<= 450 instr, >= 8x Pinocchio"}


def log(msg: str) -> None:
    print(f"[bench_c] {msg}", file=sys.stderr, flush=True)


def _run(cmd: list[str], cwd: Path | None = None, env: dict | None = None, beat: str | None = None) -> str:
    """Run `cmd`, return its stdout; with `beat`, log a line every 15 s while it runs."""
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=cwd, env=env) as proc:
        t0 = time.perf_counter()
        while True:
            try:
                out, err = proc.communicate(timeout=15)
                break
            except subprocess.TimeoutExpired:
                if beat:
                    log(f"... {beat}: {time.perf_counter() - t0:.0f} s")
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))}\n{out}\n{err}")
    return out


# ---------------------------------------------------------------- build

def pin_prefix() -> Path:
    p = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
    if not (p / "include" / "pinocchio").is_dir():
        raise SystemExit("bench_c: Pinocchio not installed (pip install -e '.[bench]')")
    return p


def baseline_sources(build: Path) -> Path:
    """generated/c/ade_arm.{c,h} at the baseline commit, into build/today/ (without git history: the
    checkout's own sources stand in, and the report leaves the column out, see HAVE_BASELINE)."""
    out = build / "today"
    out.mkdir(exist_ok=True)
    for name in ("ade_arm.c", "ade_arm.h"):
        (out / name).write_text(_baseline_text(name))
    return out


def _baseline_text(name: str) -> str:
    """generated/c/NAME at BASELINE, or the checkout's copy when git or the commit is unavailable."""
    global HAVE_BASELINE
    try:
        return _run(["git", "-C", str(ROOT), "show", f"{BASELINE}:generated/c/{name}"])
    except (OSError, subprocess.CalledProcessError, RuntimeError):
        HAVE_BASELINE = False
        return (GEN / name).read_text()


HAVE_BASELINE = True  # False when git history is unavailable: the "before" column is not reported


def _globals(obj: Path) -> list[str]:
    """Names of the symbols an object file defines globally."""
    out = _run(["nm", "-g", "--defined-only", str(obj)])
    return sorted({ln.split()[-1] for ln in out.splitlines() if ln.strip()})


def compile_variant(cc: str, tag: str, src: Path, precision: str, build: Path, pic: bool = False) -> tuple[Path, list[str]]:
    """ade_arm.c of `src` compiled with every global symbol renamed to tag_NAME (-D macros, found from a
    first plain compile); returns the object and the original names."""
    defs = ["-DADE_SINGLE_PRECISION"] if precision == "float" else []
    plain = build / f"{tag}_plain.o"
    _run([cc, OPT, "-std=c99", *defs, "-I", str(src), "-c", str(src / "ade_arm.c"), "-o", str(plain)])
    # and every function the header declares (it also declares the other units' functions)
    declared = re.findall(r"^\s*ade_status\s+(ade_\w+)\s*\(", (src / "ade_arm.h").read_text(), re.M)
    names = sorted(set(_globals(plain)) | set(declared))
    renames = [f"-D{s}={tag}_{s}" for s in names]
    obj = build / (f"{tag}_ade_arm" + (".so" if pic else ".o"))
    extra = ["-fPIC", "-shared"] if pic else ["-c"]
    _run([cc, OPT, "-std=c99", *defs, *renames, "-I", str(src), *extra, str(src / "ade_arm.c"), "-o", str(obj),
          *(["-lm"] if pic else [])])
    if not pic:
        left = [s for s in _globals(obj) if not s.startswith(f"{tag}_")]
        assert not left, f"{tag}: symbols not renamed: {left}"
    return obj, names


def variants_header(build: Path, variants: dict[str, tuple[Path, str, list[str]]]) -> None:
    """ade_variants.h: each build's ade_arm.h inside its own namespace (td, nd, nf), its function names
    mapped to the renamed symbols, its macros undefined afterwards so the next header starts clean."""
    text = ["// written by bench/bench_c.py: the three builds of ade_arm.h, one namespace each",
            "#include <stddef.h>", "#include <stdint.h>"]
    for tag, (src, precision, names) in variants.items():
        header = (src / "ade_arm.h").read_text()
        macros = sorted(set(re.findall(r"^\s*#\s*define\s+(\w+)", header, re.M)))
        text.append(f"// ---- {tag}: {src / 'ade_arm.h'} ({precision})")
        if precision == "float":
            text.append("#define ADE_SINGLE_PRECISION")
        text += [f"#define {s} {tag}_{s}" for s in names]
        text += [f"namespace {tag} {{", f'#include "{src / "ade_arm.h"}"', "}"]
        text += [f"#undef {s}" for s in names + macros]
        if precision == "float":
            text.append("#undef ADE_SINGLE_PRECISION")
    (build / "ade_variants.h").write_text("\n".join(text) + "\n")


def build_old(cc: str, build: Path) -> tuple[list[Path], tuple[Path, str, list[str]]] | None:
    """generated/c/ade_arm.c and ade_dynamics.c at KERNEL_BASELINE compiled to objects whose every symbol
    is prefixed with old_ (objcopy; the libm calls they make keep their names), and the variants_header
    entry of their header. None, with a note, when the checkout has no such commit (no git history)."""
    out = build / "old"
    out.mkdir(exist_ok=True)
    try:
        for name in ("ade_arm.c", "ade_arm.h", "ade_dynamics.c"):
            (out / name).write_text(_run(["git", "-C", str(ROOT), "show", f"{KERNEL_BASELINE}:generated/c/{name}"]))
    except (RuntimeError, OSError) as e:
        log(f"no git history of {KERNEL_BASELINE} ({str(e).splitlines()[0]}): the kernels' old column is skipped")
        return None
    objs = []
    for name in ("ade_arm.c", "ade_dynamics.c"):
        plain = out / name.replace(".c", ".o")
        _run([cc, OPT, "-std=c99", "-I", str(out), "-c", str(out / name), "-o", str(plain)])
        undefined = [ln.split()[-1] for ln in _run(["nm", "-u", str(plain)]).splitlines() if ln.strip()]
        obj = out / ("old_" + plain.name)
        _run(["objcopy", "--prefix-symbols=old_", str(plain), str(obj)])
        if undefined:  # libm's names back (objcopy prefixes the undefined symbols too)
            _run(["objcopy", *[f"--redefine-sym=old_{u}={u}" for u in undefined], str(obj)])
        objs.append(obj)
    declared = re.findall(r"^\s*ade_status\s+(ade_\w+)\s*\(", (out / "ade_arm.h").read_text(), re.M)
    return objs, (out, "double", sorted(set(declared)))


def compile_dynamics(cc: str, tag: str, precision: str, names: list[str], build: Path) -> Path:
    """This checkout's ade_dynamics.c with the public names renamed to tag_NAME, as compile_variant."""
    defs = ["-DADE_SINGLE_PRECISION"] if precision == "float" else []
    obj = build / f"{tag}_ade_dynamics.o"
    _run([cc, OPT, "-std=c99", *defs, *[f"-D{s}={tag}_{s}" for s in names], "-I", str(GEN), "-c",
          str(GEN / "ade_dynamics.c"), "-o", str(obj)])
    return obj


def _cache_dir(cc: str, today: str) -> Path:
    """Builds are cached by the hash of every source and the compilers' versions."""
    h = hashlib.sha256(today.encode())
    for f in sorted(BENCH_C.glob("*")) + [GEN / "ade_arm.c", GEN / "ade_arm.h", GEN / "ade_dynamics.c", Path(__file__)]:
        h.update(f.name.encode() + f.read_bytes())
    h.update(_run([cc, "--version"]).encode() + _run(["g++", "--version"]).encode())
    return Path(tempfile.gettempdir()) / f"ade_bench_c_{os.getuid()}" / h.hexdigest()[:16]


def build_all(cc: str) -> tuple[Path, dict[str, Path]]:
    """The one-process harness and a ctypes library per variant (for the RTB comparison)."""
    today = _baseline_text("ade_arm.c")
    build = _cache_dir(cc, today)
    exe = build / "bench_all"
    sos = {tag: build / f"{tag}_ade_arm.so" for tag in VARIANTS}
    if exe.exists() and all(p.exists() for p in sos.values()):
        log(f"building... cached in {build}")
        return exe, sos
    for old in build.parent.glob("*"):  # earlier builds of other sources (the Pinocchio objects stay)
        if old.is_dir() and old != build:
            shutil.rmtree(old, ignore_errors=True)
    build.mkdir(parents=True, exist_ok=True)
    srcs = {"td": baseline_sources(build), "nd": GEN, "nf": GEN}
    variants, objs = {}, []
    for tag, (label, precision) in VARIANTS.items():
        log(f"building... ade_arm.c {label} ({precision})")
        obj, names = compile_variant(cc, tag, srcs[tag], precision, build)
        compile_variant(cc, tag, srcs[tag], precision, build, pic=True)
        variants[tag] = (srcs[tag], precision, names)
        objs.append(obj)
    for tag in ("nd", "nf"):  # the kernel rows' inverse dynamics
        objs.append(compile_dynamics(cc, tag, VARIANTS[tag][1], variants[tag][2], build))
    old = build_old(cc, build)
    if old:
        objs += old[0]
        variants["old"] = old[1]
    variants_header(build, variants)
    nd_renames = [f"-D{s}=nd_{s}" for s in variants["nd"][2]]
    for name in ("ik_dls.c", "dh_chain.c"):  # the DLS baseline calls the new double build
        obj = build / name.replace(".c", ".o")
        _run([cc, OPT, "-std=c99", *nd_renames, "-I", str(GEN), "-I", str(BENCH_C), "-c", str(BENCH_C / name), "-o", str(obj)])
        objs.append(obj)
    prefix = pin_prefix()
    cxx = ["g++", OPT, "-std=c++17", "-I", str(BENCH_C), "-I", str(build)]
    log("building... peer_kdl.cpp (Orocos KDL, Debian's Eigen)")
    _run([*cxx, "-I/usr/include/eigen3", "-c", str(BENCH_C / "peer_kdl.cpp"), "-o", str(build / "peer_kdl.o")])
    # Pinocchio's TU takes about a minute: cached on its own sources, beside the other builds
    pin_obj = build.parent / ("peer_pin_" + hashlib.sha256(b"".join(
        (BENCH_C / f).read_bytes() for f in ("peer_pin.cpp", "peers.h")) + str(prefix).encode() + " ".join(PIN_DEFS).encode()
        + _run(["g++", "--version"]).encode()).hexdigest()[:16] + ".o")
    if not pin_obj.exists():
        log("building... peer_pin.cpp (Pinocchio, the wheel's Eigen; about a minute)")
        _run([*cxx, *PIN_DEFS, f"-I{prefix / 'include'}", f"-I{prefix / 'include' / 'eigen3'}",
              "-c", str(BENCH_C / "peer_pin.cpp"), "-o", str(pin_obj)], beat="compiling peer_pin.cpp")
    shutil.copy(pin_obj, build / "peer_pin.o")
    log("building... bench_all.cpp")
    _run([*cxx, *(["-DBENCH_HAVE_OLD"] if old else []), "-c", str(BENCH_C / "bench_all.cpp"), "-o", str(build / "bench_all.o")])
    _run(["g++", OPT, *map(str, [build / "bench_all.o", build / "peer_pin.o", build / "peer_kdl.o", *objs]), "-o", str(exe),
          f"-L{prefix / 'lib'}", f"-Wl,-rpath,{prefix / 'lib'}", "-lpinocchio_default", "-lpinocchio_parsers", "-lkdl_parser", "-lorocos-kdl", "-lm"])
    return exe, sos


# ---------------------------------------------------------------- inputs

def ik_sets(n_ik: int) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(q_true, seeds) per IK set, left arm: uniform q_true with random in-limit seeds, with tracking
    seeds (q_true + N(0, 0.01 rad), clipped to the limits), and the boundary sets with random seeds."""
    m = derive.load_model(ARM)
    lo, hi = np.array(m.q_min), np.array(m.q_max)
    rng = np.random.default_rng(52)
    q_u = rng.uniform(lo, hi, (n_ik, 4))
    sets = {"random": (q_u, rng.uniform(lo, hi, (n_ik, 4))),
            "tracking": (q_u, np.clip(q_u + rng.normal(0.0, 0.01, (n_ik, 4)), lo, hi))}
    for name, q in boundary_sets(ARM, n_ik, seed=51).items():
        sets[name] = (q, rng.uniform(lo, hi, (n_ik, 4)))
    assert list(sets) == IK_SETS
    return sets


def kdl_urdf() -> str:
    """The arm's URDF with a massless root link above the base: KDL cannot give a root link an inertia
    (kdl_parser warns and drops it); the chain used starts at the base either way."""
    text = render_urdf(ARM)
    root = (f'<link name="bench_root"/><joint name="bench_root_joint" type="fixed"><parent link="bench_root"/>'
            f'<child link="{ARM}_base"/></joint>')
    at = text.index("<link ")
    return text[:at] + root + "\n  " + text[at:]


def _record(name: str, a: np.ndarray) -> bytes:
    a = np.atleast_2d(np.asarray(a, dtype=float))
    return struct.pack("48s2i", name.encode(), *a.shape) + a.astype("<f8").tobytes()


def write_data(path: Path, n: int, sets: dict[str, tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """The harness's inputs (left arm): kernel configurations, IK targets/seeds, limits, DH rows,
    Pinocchio's model (joint placements = link transforms at q = 0, link inertias about the COM in the
    link frame, tool frame). Returns the kernel configurations."""
    m = derive.load_model(ARM)
    q = np.random.default_rng(7).uniform(m.q_min, m.q_max, (n, 4))
    rates = np.random.default_rng(8)  # the inverse dynamics' rates, within the actuator limits
    qd = rates.uniform(-1.0, 1.0, (n, 4)) * np.array(m.velocity_max)
    qdd = rates.uniform(-1.0, 1.0, (n, 4)) * np.array(m.acceleration_max)
    values = parameter_values(m)
    zero = {s: 0 for s in Q}
    place = [np.array(t.xreplace(zero).xreplace(values), dtype=float).reshape(16) for t in kin.link_transforms(ARM)]
    tool = np.array(kin.fixed_frame(ARM, "tool").xreplace(values), dtype=float).reshape(16)
    bodies = [m.bodies[b] for b in m.gravity_links]
    assert [b.frame for b in bodies] == ["1", "2", "3", "4"]
    dh = [[r.alpha, r.a.evaluate(m.distances), r.d.evaluate(m.distances), r.theta_offset] for r in m.dh]
    rec = [_record("kernel/q", q), _record("kernel/qd", qd), _record("kernel/qdd", qdd), _record("lo", m.q_min), _record("hi", m.q_max), _record("dh", dh),
           _record("g", [m.gravity_g]), _record("pin/place", place), _record("pin/tool", tool),
           _record("pin/mass", [b.mass for b in bodies]), _record("pin/com", [b.com for b in bodies]),
           _record("pin/inertia", [np.array(b.inertia).reshape(9) for b in bodies]),
           _record("ik/sets", np.arange(len(sets))[:, None])]
    for name, (q_true, seeds) in sets.items():
        rec += [_record(f"ik/{name}/target", derive.where(q_true, ARM)[:, :3, 3]), _record(f"ik/{name}/seed", seeds)]
    path.write_bytes(b"".join(rec))
    return q


def read_records(path: Path) -> dict[str, np.ndarray]:
    raw, out, at = path.read_bytes(), {}, 0
    while at < len(raw):
        name, r, c = struct.unpack_from("48s2i", raw, at)
        at += struct.calcsize("48s2i")
        out[name.rstrip(b"\0").decode()] = np.frombuffer(raw, "<f8", r * c, at).reshape(r, c)
        at += 8 * r * c
    return out


# ---------------------------------------------------------------- measurements

def judge(sol: dict[str, np.ndarray], sets: dict[str, tuple[np.ndarray, np.ndarray]]) -> dict[str, dict[str, float]]:
    """Per IK case: success by the model (|where(q) - target| <= tolerance, q in the limits), the share
    of successes farther from the seed than q_true, OK flags with a larger true error, mean aux
    (KDL: starts used)."""
    m = derive.load_model(ARM)
    lo, hi = np.array(m.q_min), np.array(m.q_max)
    out = {}
    for case, a in sol.items():
        group, who = case.split("/")
        q_true, seeds = sets[group[3:]]
        precision = "float" if who == "new_float" else "double"
        dt = np.float32 if precision == "float" else np.float64
        target = derive.where(q_true, ARM)[:, :3, 3].astype(dt).astype(float)
        seeds = seeds.astype(dt).astype(float)
        q, flag = a[:, :4], a[:, 4]
        finite = np.all(np.isfinite(q), axis=1)
        qq = np.where(finite[:, None], q, 0.0)
        err = np.where(finite, np.linalg.norm(derive.where(qq, ARM)[:, :3, 3] - target, axis=1), np.inf)
        in_lim = np.all((q >= lo.astype(dt)) & (q <= hi.astype(dt)), axis=1)
        ok = (err <= TOL[precision]) & in_lim
        far = np.linalg.norm(q - seeds, axis=1) > np.linalg.norm(q_true - seeds, axis=1) + CLOSE_EPS[precision]
        res = {"n": len(q), "ok": ok.mean(), "far": far[ok].mean() if ok.any() else float("nan")}
        if who in ("today", "new_double", "new_float"):
            res["dishonest"] = int(((flag == 0) & (err > TOL[precision])).sum())
            res["unreachable"] = int((flag == 4).sum())
        if who == "kdl_lma":
            res["starts"] = float(flag.mean())
        out[case] = res
    return out


def time_rounds(exe: Path, data: Path, urdf: Path, rounds: int) -> dict[str, list[float]]:
    """ns per call per round, by case (the harness prints progress on stderr)."""
    proc = subprocess.run([str(exe), str(data), str(urdf), "time", str(rounds)], stdout=subprocess.PIPE, text=True, check=True)
    out: dict[str, list[float]] = {}
    for ln in proc.stdout.splitlines():
        _, case, _, ns = ln.split()
        out.setdefault(case, []).append(float(ns))
    return out


def callgrind(exe: Path, data: Path, urdf: Path, build: Path, k_kernel: int, k_ik: int) -> dict[str, float]:
    """Instructions per call by case: (Ir of k calls - Ir of 0 calls) / k, both measured in one
    callgrind run of the harness (counters zeroed and dumped around each loop by client requests)."""
    cg = build / "cg"
    shutil.rmtree(cg, ignore_errors=True)
    cg.mkdir()
    env = dict(os.environ, LD_BIND_NOW="1")
    subprocess.run(["valgrind", "-q", "--tool=callgrind", f"--callgrind-out-file={cg / 'out'}", str(exe), str(data),
                    str(urdf), "count", str(k_kernel), str(k_ik)], check=True, env=env, stdout=subprocess.DEVNULL)
    ir: dict[str, dict[int, int]] = {}
    for f in cg.iterdir():
        text = f.read_text(errors="replace")
        m = re.search(r"^desc: Trigger: Client Request: (\S+) (\d+)$", text, re.M)
        if not m:
            continue
        total = re.search(r"^(?:summary|totals):\s+(\d+)", text, re.M)
        ir.setdefault(m.group(1), {})[int(m.group(2))] = int(total.group(1))
    return {case: (v[k] - v[0]) / k for case, v in ir.items() for k in v if k != 0}


def _rtb_robot():
    """The arm as a Robotics Toolbox ETS from the same DH rows and tool frame, with the joint limits."""
    import roboticstoolbox as rtb
    from spatialmath import SE3
    m = derive.load_model(ARM)
    ets = None
    for j, r in enumerate(m.dh):
        e = rtb.ET.Rx(r.alpha) * rtb.ET.tx(r.a.evaluate(m.distances)) * rtb.ET.Rz(r.theta_offset) * rtb.ET.Rz(jindex=j) * rtb.ET.tz(r.d.evaluate(m.distances))
        ets = e if ets is None else ets * e
    tool = np.eye(4)
    tool[:3, :3], tool[:3, 3] = np.array(m.frames["tool"].rotation), m.frames["tool"].origin
    robot = rtb.Robot(ets * rtb.ET.SE3(SE3(tool, check=False)))
    robot.qlim = np.array([m.q_min, m.q_max])
    return robot.ets()  # ETS.ik_LM: the same C++ solver as Robot.ik_LM with fewer Python layers per call


def rtb_compare(sets: dict[str, tuple[np.ndarray, np.ndarray]], sos: dict[str, Path], n: int, rounds: int) -> dict | None:
    """Robotics Toolbox's C++ ik_LM (from Python: up to 100 searches of 30 iterations, position-only
    mask, joint limits on, tol 1e-20) interleaved per round with ade_ik through ctypes (today and new
    double) on the same targets (the first n of the random and tracking sets). Call overheads,
    subtracted: ik_LM on a target its seed already solves (slimit 1), ade_ik with an invalid arm (its
    argument check returns at once, same five ctypes arguments)."""
    try:
        ets = _rtb_robot()
    except ImportError:
        log("roboticstoolbox not installed: no RTB comparison")
        return None
    m = derive.load_model(ARM)
    lo, hi = np.array(m.q_min), np.array(m.q_max)
    assert np.abs(ets.fkine(sets["random"][0][0]).A - derive.where(sets["random"][0][0], ARM)).max() < 1e-12
    mask = np.array([1.0, 1, 1, 0, 0, 0])
    dv4, dv3 = ctypes.c_double * 4, ctypes.c_double * 3
    libs = {}
    for tag in ("td", "nd"):
        lib = ctypes.CDLL(str(sos[tag]))
        fn = getattr(lib, f"{tag}_ade_ik")
        fn.argtypes = [ctypes.c_int, ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_double),
                       ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_double)]
        fn.restype = ctypes.c_int
        libs[tag] = fn
    cases = {}
    for name in ("random", "tracking"):
        q_true, seeds = sets[name][0][:n], sets[name][1][:n]
        tgt = derive.where(q_true, ARM)[:, :3, 3]
        teps = []
        for p in tgt:
            t = np.eye(4)
            t[:3, 3] = p
            teps.append(t)
        cases[name] = (q_true, seeds, tgt, teps, [dv3(*p) for p in tgt], [dv4(*s) for s in seeds])
    out_q, err = dv4(), ctypes.c_double()
    times: dict[str, list[float]] = {}
    sols: dict[str, list[np.ndarray]] = {}

    def run(kind: str, name: str) -> float:
        q_true, seeds, tgt, teps, ct, cs = cases[name]
        t0 = time.perf_counter()
        if kind == "rtb":
            got = [ets.ik_LM(teps[i], q0=seeds[i], ilimit=30, slimit=100, tol=1e-20, mask=mask, joint_limits=True)
                   for i in range(len(teps))]
        elif kind == "rtb_overhead":
            got = [ets.ik_LM(teps[i], q0=q_true[i], ilimit=30, slimit=1, tol=1e-20, mask=mask, joint_limits=True)
                   for i in range(len(teps))]
        else:
            tag, arm = kind.split("_")[0], (7 if kind.endswith("null") else 0)
            fn = libs[tag]
            for i in range(len(ct)):
                fn(arm, ct[i], cs[i], out_q, ctypes.byref(err))
            got = None
        dt = (time.perf_counter() - t0) / len(teps) * 1e9
        if kind == "rtb" and name not in sols:
            sols[name] = [s.q for s in got]
        return dt

    kinds = ["rtb", "rtb_overhead", "nd_ik", "nd_null", "td_ik", "td_null"]
    jobs = [(k, s) for s in cases for k in kinds]
    for r in range(rounds):
        t0 = time.perf_counter()
        for j in range(len(jobs)):
            k, s = jobs[(j + r) % len(jobs)]  # rotated each round
            times.setdefault(f"{s}/{k}", []).append(run(k, s))
        log(f"RTB ik_LM vs ade_ik (ctypes): round {r + 1}/{rounds} ({time.perf_counter() - t0:.1f} s)")
    res: dict = {"n": n, "rounds": rounds, "times": times}
    for name, qs in sols.items():
        q = np.array(qs)
        e = np.linalg.norm(derive.where(q, ARM)[:, :3, 3] - cases[name][2], axis=1)
        res[f"{name}/ok"] = float(np.mean((e <= 1e-9) & np.all((q >= lo) & (q <= hi), axis=1)))
    return res


# ---------------------------------------------------------------- report

def _fmt_ns(v: float) -> str:
    return f"{v:,.0f}" if v >= 100 else f"{v:.1f}"


def _fmt_ir(v: float | None) -> str:
    if v is None or not np.isfinite(v):
        return "-"
    return f"{v / 1000:.1f}k" if v >= 10000 else f"{v:,.0f}"


def m4f_rows() -> str:
    """ade_ik on the emulated Cortex-M4F, float -Os, before (BASELINE) and now: mean (max) instructions over
    the calls of tests/firmware/icount.c (QEMU -icount, tests/firmware/fwbuild.py); "" without the ARM
    toolchain or QEMU (a note says so)."""
    sys.path.insert(0, str(ROOT / "tests" / "firmware"))
    import fwbuild  # noqa: E402 (tests/firmware: the harness the firmware tests use)
    if fwbuild.missing_tools():
        return f"M4F rows left out: {fwbuild.toolchain_message(fwbuild.missing_tools())}"
    work = Path(tempfile.mkdtemp(prefix="ade_bench_m4f_"))
    res, keep = {}, fwbuild.LIB_DIR
    try:
        src_before = work / "before"
        src_before.mkdir()
        for f in GEN.glob("*"):
            shutil.copy(f, src_before / f.name)
        for name in ("ade_arm.c", "ade_arm.h"):
            (src_before / name).write_text(_baseline_text(name))
        for tag, src in (("before", src_before), ("new", GEN)):
            if tag == "before" and not HAVE_BASELINE:
                continue
            log(f"M4F: float -Os, {tag} (QEMU icount)")
            fwbuild.LIB_DIR = src
            res[tag] = fwbuild.count_instructions(work / tag, fwbuild.compile_library(work / tag, "float", "-Os"))
    finally:
        fwbuild.LIB_DIR = keep
        shutil.rmtree(work, ignore_errors=True)
    out = [f"| M4F float -Os (QEMU icount, mean (max) over the calls of tests/firmware/icount.c) | before ({BASELINE}) | new | goal |",
           "| --- | ---: | ---: | --- |"]
    goals = {"ade_ik_random": "<= 20k", "ade_ik_tracking": "<= 4k"}
    for name, goal in goals.items():
        cells = [f"{res[t][name][0]:,.0f} ({res[t][name][1]:,.0f})" if t in res else "-" for t in ("before", "new")]
        out.append(f"| `{name}` | {cells[0]} | {cells[1]} | {goal} |")
    return "\n".join(out)


def report(ns: dict[str, list[float]], ir: dict[str, float], ok: dict[str, dict[str, float]], rtb: dict | None,
           checks: dict[str, float], args: argparse.Namespace, wall: float, m4f: str = "") -> str:
    med = {c: float(np.median(v)) for c, v in ns.items()}
    mn = {c: float(np.min(v)) for c, v in ns.items()}
    rtb_net = {}
    if rtb:
        t = {k: float(np.median(v)) for k, v in rtb["times"].items()}
        for s in ("random", "tracking"):
            rtb_net[s] = {"rtb": t[f"{s}/rtb"] - t[f"{s}/rtb_overhead"], "rtb_raw": t[f"{s}/rtb"],
                          "rtb_overhead": t[f"{s}/rtb_overhead"], "nd": t[f"{s}/nd_ik"] - t[f"{s}/nd_null"],
                          "td": t[f"{s}/td_ik"] - t[f"{s}/td_null"], "nd_raw": t[f"{s}/nd_ik"], "ctypes": t[f"{s}/nd_null"]}
    rows = [f"| | before ({BASELINE}) Ir | before ns | new Ir (double) | new ns (double) | new Ir (float) | new ns (float) | peer ns | ratio before -> new (double) | goal |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- | --- | --- |"]
    heads = [("ik_random", "`ade_ik`, random in-limit seeds"), ("ik_tracking", "`ade_ik`, tracking seeds"),
             ("where", "`ade_where`"), ("jacobian", "`ade_jacobian`"), ("gravity", "`ade_gravity`")]
    for g, label in heads:
        t, d, f = med[f"{g}/today"], med[f"{g}/new_double"], med[f"{g}/new_float"]
        if g.startswith("ik_"):
            s = g[3:]
            # RTB against ade_ik called the same way (from Python, both overheads subtracted)
            peers = [("RTB C++ ik_LM", rtb_net[s]["rtb"], rtb_net[s]["td"], rtb_net[s]["nd"])] if s in rtb_net else []
            peers.append(("KDL LMA", med[f"{g}/kdl_lma"], t, d))
            if f"{g}/dls_1start" in med:  # the generic damped least squares from the seed alone (bench/c/ik_dls.c)
                peers.append((f"DLS 1 start ({_fmt_ir(ir.get(f'{g}/dls_1start'))} Ir)", med[f"{g}/dls_1start"], t, d))
        else:
            peers = [("Pinocchio", med[f"{g}/pinocchio"], t, d)]
        peer = "; ".join(f"{p} {_fmt_ns(v)}" for p, v, _, _ in peers)
        ratio = "; ".join(f"{p}: {v / vt:.2f}x -> {v / vd:.1f}x" for p, v, vt, vd in peers)
        before = (f"{_fmt_ir(ir.get(f'{g}/today'))} | {_fmt_ns(t)}" if HAVE_BASELINE else "- | -")
        if not HAVE_BASELINE:
            ratio = "; ".join(f"{p}: {v / vd:.1f}x" for p, v, _, vd in peers)
        rows.append(f"| {label} | {before} | {_fmt_ir(ir.get(f'{g}/new_double'))} | {_fmt_ns(d)} | "
                    f"{_fmt_ir(ir.get(f'{g}/new_float'))} | {_fmt_ns(f)} | {peer} | {ratio} | {GOALS[g]} |")
    n_k, n_ik = args.n, args.n_ik
    if not HAVE_BASELINE:
        rows.append(f"\nNo git history (or no commit {BASELINE}): the before column is left out.")
    if m4f:
        rows += ["", m4f]
    lines = ["\n".join(rows), "",
             f"One process (bench/c/bench_all.cpp, gcc/g++ {OPT}, x86-64), left arm; {args.rounds} interleaved rounds, every case over "
             f"the same inputs each round (order rotated): ns = median of the rounds' ns per call ({n_k} random in-limit configurations "
             f"for the kernels, {n_ik} targets per IK set). Ir = callgrind instructions per call (Ir of k calls - Ir of 0 calls, "
             f"over the first k inputs, k = {args.cg_kernel} for the kernels, {args.cg_ik} per IK case; same binary). Ratios = peer ns / ours (> 1: ours is faster). "
             "RTB: C++ ik_LM called from Python, its ns and ratios against ade_ik called from Python too (ctypes), both call "
             "overheads subtracted (table below); KDL: ChainIkSolverPos_LMA in this process. "
             "`ade_gravity` with no payload (the peers' models carry none).", "",
             "| case | ns min | ns median | Ir/call | success (model) | farther than q_true | notes |",
             "| --- | ---: | ---: | ---: | ---: | ---: | --- |"]
    for case in ns:
        o = ok.get(case)
        succ = f"{o['ok']:.2%}" if o else "-"
        far = f"{o['far']:.2%}" if o and np.isfinite(o["far"]) else "-"
        note = []
        if o and "dishonest" in o:
            note.append(f"UNREACHABLE {o['unreachable']}, OK beyond tol {o['dishonest']}")
        if o and "starts" in o:
            note.append(f"mean starts {o['starts']:.2f}")
        if case in checks:
            note.append(f"max diff vs new double {checks[case]:.1e}")
        rows_ir = _fmt_ir(ir.get(case))
        lines.append(f"| {case.replace('/today', '/before')} | {_fmt_ns(mn[case])} | {_fmt_ns(med[case])} | {rows_ir} | {succ} | {far} | {'; '.join(note)} |")
    lines += ["", "IK success is judged by the model (derive.where; |dp| <= 1e-9 m double, 1e-5 m float, measured in double) and "
              "the joint limits, not by the solver's flag; `farther than q_true`: share of the successes farther from the seed "
              "than the configuration that generated the target (margins of tests/test_c_ik_boundary.py). IK sets: random "
              "(uniform q_true, uniform seeds), tracking (seed = q_true + N(0, 0.01 rad), clipped), boundary sets at1..at3 (1-3 "
              "joints exactly at a limit), near (one joint within 1e-6 rad of a limit), elbow (theta4 at a limit), random seeds. "
              "KDL LMA: weights (1,1,1,0,0,0), eps 1e-10, 100 iterations per start, the seed then up to 20 random in-limit "
              "restarts until |dp| <= 1e-9 m in the limits. DLS: bench/c/ik_dls.c on the new double build. fk/dh_chain: four "
              "4x4 DH products to frame 4 (bench/c/dh_chain.c)."]
    if rtb:
        lines += ["", f"Robotics Toolbox ik_LM (C++ core called from Python) vs ade_ik through ctypes, same process, {rtb['rounds']} "
                  f"interleaved rounds, first {rtb['n']} targets of the random and tracking sets, medians of the rounds (ns per call):", "",
                  "| seeds | RTB raw | RTB call overhead | RTB net | RTB success | ade_ik new (ctypes raw) | ctypes overhead | ade_ik new net | ade_ik today net | RTB net / new net | RTB net / new (C++ harness) |",
                  "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
        for s, v in rtb_net.items():
            lines.append(f"| {s} | {_fmt_ns(v['rtb_raw'])} | {_fmt_ns(v['rtb_overhead'])} | {_fmt_ns(v['rtb'])} | {rtb[f'{s}/ok']:.2%} | "
                         f"{_fmt_ns(v['nd_raw'])} | {_fmt_ns(v['ctypes'])} | {_fmt_ns(v['nd'])} | {_fmt_ns(v['td'])} | "
                         f"{v['rtb'] / v['nd']:.1f}x | {v['rtb'] / med[f'ik_{s}/new_double']:.1f}x |")
        lines += ["", "RTB: up to 100 searches of 30 iterations, position-only mask, joint limits on, tol 1e-20; its overhead = the "
                  "same call on a target its seed already solves (slimit 1). ade_ik's ctypes overhead = the same call with an invalid "
                  "arm (the argument check returns at once)."]
    lines += ["", f"Wall time of this run: {wall:.0f} s."]
    return "\n".join(lines) + "\n"


def kernel_report(ns: dict[str, list[float]], ir: dict[str, float]) -> str:
    """The kernel rows: old (KERNEL_BASELINE) beside new (double, float) and Pinocchio, instructions and
    ns from this run, with each kernel's floating-point operations counted on its emitted expressions
    (derive.emit.codegen.kernel_ops) and the goal."""
    from derive.emit.codegen import kernel_ops
    ops = kernel_ops()
    med = {c: float(np.median(v)) for c, v in ns.items()}
    rows = ["| kernel | old Ir | new Ir (double) | new Ir (float) | Pinocchio Ir | Pinocchio / new | flops (+ sin/cos pairs) | "
            "new Ir / flop | old ns | new ns | Pinocchio ns | goal | met |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- | --- |"]
    for g, (fn, goal_ir, goal_ratio) in KERNELS.items():
        n_old, n_new, n_f, n_pin = (ir.get(f"{g}/{w}") for w in ("old", "new_double", "new_float", "pinocchio"))
        count, pairs = ops[fn]
        ratio = n_pin / n_new if n_pin and n_new else None
        if goal_ir is not None:
            goal, met = f"<= {goal_ir} instr", (n_new is not None and n_new <= goal_ir)
        else:
            goal, met = f">= {goal_ratio:g}x Pinocchio", (ratio is not None and ratio >= goal_ratio)
        t = [med.get(f"{g}/{w}") for w in ("old", "new_double", "pinocchio")]
        rows.append(f"| `{fn}` | {_fmt_ir(n_old)} | {_fmt_ir(n_new)} | {_fmt_ir(n_f)} | {_fmt_ir(n_pin)} | "
                    f"{f'{ratio:.2f}x' if ratio else '-'} | {count.flops} (+ {pairs}) | "
                    f"{f'{n_new / count.flops:.2f}' if n_new else '-'} | "
                    + " | ".join(_fmt_ns(v) if v is not None else "-" for v in t)
                    + f" | {goal} | {'yes' if met else ('NO' if n_new else '-')} |")
    note = (f"Kernels, left arm, no payload, the same run and binary: old = generated/c at {KERNEL_BASELINE} (the kernels "
            "before the 2026-12-20 kernel work), linked into this process with its symbols prefixed (objcopy)"
            + ("" if any(c.endswith("/old") for c in ns) else "; NOT BUILT in this run (no git history)")
            + ". flops: the floating-point operations of the bodies each kernel evaluates, counted on their CSE output "
            "(derive.emit.opcount: additions, multiplications, divisions, square roots; constant products folded), "
            "plus the joint sine/cosine pairs of its one ade_sincos4_near call (four, about 45 instructions per angle, "
            "two angles at a time in SSE2). Ir / flop: the distance to the op-count limit (1 instruction per operation, "
            "before the sines, the argument checks, the loads and the stores). Inverse dynamics: q, qd, qdd uniform within the joint and "
            "actuator limits; Pinocchio: rnea on the same model.")
    return "\n".join(["", "\n".join(rows), "", note]) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="smoke run: small N, 3 rounds, few callgrind calls")
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--n", type=int, default=1000, help="kernel configurations (default 1000)")
    ap.add_argument("--n-ik", type=int, default=1000, help="targets per IK set (default 1000)")
    ap.add_argument("--n-rtb", type=int, default=300, help="targets per set for RTB ik_LM (default 300)")
    ap.add_argument("--cg-kernel", type=int, default=500, help="calls per kernel case under callgrind")
    ap.add_argument("--cg-ik", type=int, default=100, help="calls per IK case under callgrind")
    ap.add_argument("--no-callgrind", action="store_true")
    ap.add_argument("--no-rtb", action="store_true", help="skip Robotics Toolbox's ik_LM")
    ap.add_argument("--no-m4f", action="store_true", help="skip the Cortex-M4F rows (QEMU)")
    ap.add_argument("--out", type=Path, default=None, help="also write the Markdown report here")
    args = ap.parse_args(argv)
    if args.quick:
        args.rounds, args.n, args.n_ik, args.n_rtb, args.cg_kernel, args.cg_ik = 3, 200, 100, 30, 50, 10
    t_start = time.perf_counter()
    cc = os.environ.get("CC", "gcc")
    exe, sos = build_all(cc)
    work = Path(tempfile.mkdtemp(prefix="ade_bench_c_run_"))
    try:
        log("writing inputs (IK sets, URDF, Pinocchio model)")
        sets = ik_sets(args.n_ik)
        data, urdf = work / "data.bin", work / f"{ARM}.urdf"
        write_data(data, args.n, sets)
        urdf.write_text(kdl_urdf())
        checks = {ln.split()[1]: float(ln.split()[2]) for ln in _run([str(exe), str(data), str(urdf), "check"]).splitlines()}
        bad = {c: v for c, v in checks.items() if v > (1e-4 if c.endswith("new_float") else 1e-9) and "dh_chain" not in c}
        if bad:
            raise SystemExit(f"bench_c: peers disagree with the model: {bad}")
        log("IK solutions for the success rates")
        subprocess.run([str(exe), str(data), str(urdf), "solve", str(work / "sol.bin")], check=True)
        ok = judge(read_records(work / "sol.bin"), sets)
        log(f"timing: {args.rounds} interleaved rounds")
        ns = time_rounds(exe, data, urdf, args.rounds)
        ir: dict[str, float] = {}
        if not args.no_callgrind and shutil.which("valgrind"):
            log("callgrind: instructions per call, every case in one run")
            ir = callgrind(exe, data, urdf, work, args.cg_kernel, args.cg_ik)
        rtb = None if args.no_rtb else rtb_compare(sets, sos, min(args.n_rtb, args.n_ik), args.rounds)
        m4f = "" if args.no_m4f else m4f_rows()
        table = report(ns, ir, ok, rtb, checks, args, time.perf_counter() - t_start, m4f) + kernel_report(ns, ir)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(table)
    if args.out:
        args.out.write_text(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
