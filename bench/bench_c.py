"""Benchmark of the generated C library (not a test): ns per call (-O2, double and float) against a
hand-written 4x4 DH matrix chain (bench/c/dh_chain.c), Pinocchio (C++, same arm built from the model
numbers) and a general-purpose damped-least-squares IK with restarts (bench/c/ik_dls.c), plus
valgrind/callgrind instruction counts per call (stable on a noisy machine). All in one run.

    .venv/bin/python bench/bench_c.py [--n 1000] [--no-pin] [--no-callgrind] [--no-rtb] [--out FILE.md]

Pinocchio: `pip install pin` in the venv (the wheel ships the C++ headers and libraries under
site-packages/cmeel.prefix; Eigen and urdfdom headers come from cmeel-eigen / cmeel-urdfdom-headers).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import derive  # noqa: E402
from derive.symbolic import kinematics as kin  # noqa: E402
from derive.symbolic.symbols import Q, parameter_values  # noqa: E402

GEN = ROOT / "generated" / "c"
BENCH_C = ROOT / "bench" / "c"
ARM = "left"
CFLAGS = ["-O2", "-std=c99"]
NAMES = ["fk", "where", "jacobian", "jacobian_tool", "gravity", "point", "check_limits", "ik"]
COUNT_CALLS = {"ik": 50, "ik_dls_1start": 50, "ik_dls_20restarts": 20}


def _run(cmd: list[str], cwd: Path | None = None) -> str:
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))}\n{proc.stdout}\n{proc.stderr}")
    return proc.stdout


def _c_array(name: str, a: np.ndarray, ctype: str = "double") -> str:
    rows = ",\n".join("{" + ", ".join(repr(float(v)) for v in row) + "}" for row in np.atleast_2d(a))
    dims = "".join(f"[{d}]" for d in a.shape)
    return f"static const {ctype} {name}{dims} = {{\n{rows}\n}};\n"


def _c_vec(name: str, v: object) -> str:
    return f"static const double {name}[] = {{{', '.join(repr(float(x)) for x in v)}}};\n"


def problem(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    m = derive.load_model(ARM)
    rng = np.random.default_rng(7)
    q = rng.uniform(m.q_min, m.q_max, (n, 4))
    seeds = rng.uniform(m.q_min, m.q_max, (n, 4))
    return q, derive.where(q, ARM)[:, :3, 3], seeds


def write_data(build: Path, n: int) -> None:
    m = derive.load_model(ARM)
    q, tgt, seeds = problem(n)
    dh = []
    for row in m.dh:
        dh.append([row.alpha, row.a.evaluate(m.distances), row.d.evaluate(m.distances), row.theta_offset])
    text = f"#define BENCH_N {n}\n#define BENCH_ARM ADE_{ARM.upper()}\n"
    text += _c_array("BENCH_Q", q) + _c_array("BENCH_TGT", tgt) + _c_array("BENCH_SEED", seeds)
    text += "#ifndef ADE_SINGLE_PRECISION\n"
    text += "static const dh_row BENCH_DH[4] = {" + ", ".join("{" + ", ".join(repr(v) for v in r) + "}" for r in dh) + "};\n"
    text += f"static const double BENCH_LO[4] = {{{', '.join(map(repr, m.q_min))}}};\n"
    text += f"static const double BENCH_HI[4] = {{{', '.join(map(repr, m.q_max))}}};\n#endif\n"
    (build / "bench_data.h").write_text(text)


def write_pin_model(build: Path, n: int) -> None:
    """pin_model.h: joint placements = link transforms at q = 0 (modified DH: T(q) = T(0) RotZ(q)),
    link inertias (about the COM, in the link frame) and the tool frame, from the model."""
    m = derive.load_model(ARM)
    values = parameter_values(m)
    zero = {s: 0 for s in Q}
    placements = [np.array(t.xreplace(zero).xreplace(values), dtype=float) for t in kin.link_transforms(ARM)]
    tool = np.array(kin.fixed_frame(ARM, "tool").xreplace(values), dtype=float)
    bodies = [m.bodies[b] for b in m.gravity_links]
    assert [b.frame for b in bodies] == ["1", "2", "3", "4"]
    q, _, _ = problem(n)
    text = f"#define PIN_N {n}\n#define PIN_G {m.gravity_g!r}\n"
    text += _c_array("PIN_PLACEMENT", np.array([p.reshape(16) for p in placements]))
    text += _c_vec("PIN_TOOL", tool.reshape(16)) + _c_vec("PIN_MASS", [b.mass for b in bodies])
    text += _c_array("PIN_COM", np.array([b.com for b in bodies]))
    text += _c_array("PIN_INERTIA", np.array([np.array(b.inertia).reshape(9) for b in bodies]))
    text += _c_array("PIN_Q", q)
    (build / "pin_model.h").write_text(text)


def build_c(build: Path, precision: str, cc: str, extra: tuple[str, ...] = (), tag: str = "") -> Path:
    exe = build / f"bench_{precision}{tag}"
    defs = (["-DADE_SINGLE_PRECISION"] if precision == "float" else []) + list(extra)
    srcs = [BENCH_C / "bench_main.c", GEN / "ade_arm.c"]
    if precision == "double":
        srcs += [BENCH_C / "dh_chain.c", BENCH_C / "ik_dls.c"]
    _run([cc, *CFLAGS, *defs, "-I", str(GEN), "-I", str(BENCH_C), "-I", str(build), *map(str, srcs), "-o", str(exe), "-lm"])
    return exe


def pin_prefix() -> Path | None:
    p = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
    return p if (p / "include" / "pinocchio").is_dir() else None


def build_pin(build: Path) -> Path | None:
    prefix = pin_prefix()
    if prefix is None or shutil.which("g++") is None:
        return None
    exe = build / "bench_pin"
    inc = [f"-I{prefix / 'include'}", f"-I{prefix / 'include' / 'eigen3'}", f"-I{build}"]
    lib = [f"-L{prefix / 'lib'}", f"-Wl,-rpath,{prefix / 'lib'}", "-lpinocchio_default"]
    # compile definitions exported by pinocchio's CMake config (INTERFACE_COMPILE_DEFINITIONS)
    defs = ["-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30", "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
            "-DBOOST_FUSION_INVOKE_MAX_ARITY=12", "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION"]
    _run(["g++", "-O2", "-std=c++17", "-DNDEBUG", *defs, *inc, str(BENCH_C / "bench_pin.cpp"), "-o", str(exe), *lib])
    return exe


def parse_times(text: str) -> dict[str, float]:
    return {k: float(v) for k, v in (line.split() for line in text.strip().splitlines())}


def callgrind_ir(exe: Path, name: str, calls: int, build: Path) -> float:
    """Instructions per call: (Ir with `calls` calls - Ir with 0 calls) / calls."""
    def ir(n: int) -> int:
        out = build / f"cg.{name}.{n}.out"
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", str(exe), "count", name, str(n)],
                       capture_output=True, text=True, check=True)
        m = re.search(r"^summary:\s+(\d+)", out.read_text(), re.M)
        return int(m.group(1))
    return (ir(calls) - ir(0)) / calls


def object_size(build: Path, cc: str) -> dict[str, int]:
    out = {}
    for precision, defs in (("double", []), ("float", ["-DADE_SINGLE_PRECISION"])):
        obj = build / f"ade_arm_{precision}.o"
        _run([cc, "-O2", "-std=c99", *defs, "-c", str(GEN / "ade_arm.c"), "-o", str(obj)])
        text, data, bss = (int(v) for v in _run(["size", str(obj)]).splitlines()[1].split()[:3])
        out[precision] = text + data + bss
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=1000, help="configurations / targets (default 1000)")
    ap.add_argument("--no-pin", action="store_true")
    ap.add_argument("--no-callgrind", action="store_true")
    ap.add_argument("--no-rtb", action="store_true", help="skip Robotics Toolbox's ik_LM")
    ap.add_argument("--out", type=Path, default=None, help="also write the Markdown table here")
    args = ap.parse_args(argv)
    cc = os.environ.get("CC", "gcc")
    build = Path(tempfile.mkdtemp(prefix="ade_bench_c_"))
    write_data(build, args.n)
    write_pin_model(build, args.n)
    exes = {p: build_c(build, p, cc) for p in ("double", "float")}
    pin = None if args.no_pin else build_pin(build)
    times = {p: parse_times(_run([str(e), "time"])) for p, e in exes.items()}
    pin_times = parse_times(_run([str(pin), "time"])) if pin else {}
    stats = parse_times(_run([str(exes["double"]), "ik_stats"]))
    stats_f = parse_times(_run([str(exes["float"]), "ik_stats"]))
    irs: dict[str, dict[str, float]] = {"double": {}, "float": {}, "pin": {}}
    if not args.no_callgrind and shutil.which("valgrind"):
        for p, e in exes.items():
            for name in times[p]:
                irs[p][name] = callgrind_ir(e, name, COUNT_CALLS.get(name, 500), build)
        if pin:
            for name in pin_times:
                irs["pin"][name] = callgrind_ir(pin, name, 500, build)
    check = pin_check(pin) if pin else ""
    sizes = object_size(build, cc)
    variants = ik_variants(build, cc, not args.no_callgrind and shutil.which("valgrind") is not None)
    rtb = None if args.no_rtb else rtb_ik(min(args.n, 300))
    table = report(times, pin_times, irs, stats, stats_f, sizes, check, args.n, rtb) + variants
    print(table)
    if args.out:
        args.out.write_text(table)
    shutil.rmtree(build, ignore_errors=True)
    return 0


IK_VARIANTS = [("default: 13 samples, no Brent, no crossings, libm atan2, 4 branches moved along the curve", ()),
               ("Brent 6 (+0.8 KiB .text)", ("-DADE_IK_BRENT=6",)),
               ("Brent 6, crossings (+1.4 KiB .text)", ("-DADE_IK_BRENT=6", "-DADE_IK_SECANT=6")),
               ("polynomial atan2 (+0.2 KiB .text)", ("-DADE_IK_FAST_ATAN2=1",)),
               ("9 samples", ("-DADE_IK_SAMPLES=9",)),
               ("17 samples, Brent 14", ("-DADE_IK_SAMPLES=17", "-DADE_IK_BRENT=14")),
               ("2 branches refined", ("-DADE_IK_REFINE=2",))]


def ik_variants(build: Path, cc: str, callgrind: bool) -> str:
    """ade_ik tunings (compile-time macros): success on the bench targets, ns and instructions per call."""
    rows = ["", "| ade_ik tuning | success | farther than q_true | ns/call | Ir/call |", "| --- | ---: | ---: | ---: | ---: |"]
    for k, (label, extra) in enumerate(IK_VARIANTS):
        exe = build_c(build, "double", cc, extra, tag=f"_ik{k}")
        st = parse_times(_run([str(exe), "ik_stats"]))
        ns = parse_times(_run([str(exe), "time"]))["ik"]
        ir = callgrind_ir(exe, "ik", COUNT_CALLS["ik"], build) if callgrind else float("nan")
        rows.append(f"| {label} | {st['ik_ok'] / st['n']:.2%} | {st['ik_worse'] / st['n']:.2%} | {ns:.0f} | {ir:.0f} |")
    return "\n".join(rows) + "\n"


def pin_check(pin: Path) -> str:
    """Pinocchio vs derive at the first configuration: the bench's URDF-free model is the same arm."""
    lines = {ln.split()[0]: np.array(ln.split()[1:], dtype=float) for ln in _run([str(pin), "check"]).splitlines()}
    q, _, _ = problem(1)
    dp = np.abs(lines["p"] - derive.where(q[0], ARM)[:3, 3]).max()
    dj = np.abs(lines["J"].reshape(6, 4) - derive.jacobian(q[0], ARM, "base")).max()
    dg = np.abs(lines["g"] - derive.gravity_torque(q[0], ARM)).max()
    return f"Pinocchio model vs derive at one configuration: |dp| = {dp:.1e} m, |dJ| = {dj:.1e}, |dtau| = {dg:.1e} N*m"


def rtb_ik(n: int) -> dict[str, float] | None:
    """Robotics Toolbox's C++ ik_LM (called from Python: the figures include the Python call overhead,
    estimated by a call on a target its seed already reaches). The arm as an ETS from the same DH rows
    and tool frame; position-only mask, joint limits on. Success = in limits and |dp| <= 1e-9 m (checked
    with derive.where)."""
    try:
        import roboticstoolbox as rtb
        from spatialmath import SE3
    except ImportError:
        return None
    import time
    m = derive.load_model(ARM)
    ets = None
    for j, r in enumerate(m.dh):
        e = rtb.ET.Rx(r.alpha) * rtb.ET.tx(r.a.evaluate(m.distances)) * rtb.ET.Rz(r.theta_offset) * rtb.ET.Rz(jindex=j) * rtb.ET.tz(r.d.evaluate(m.distances))
        ets = e if ets is None else ets * e
    tool = np.eye(4)
    tool[:3, :3], tool[:3, 3] = np.array(m.frames["tool"].rotation), m.frames["tool"].origin
    robot = rtb.Robot(ets * rtb.ET.SE3(SE3(tool, check=False)))
    robot.qlim = np.array([m.q_min, m.q_max])
    q, tgt, seeds = problem(n)
    assert np.abs(robot.fkine(q[0]).A - derive.where(q[0], ARM)).max() < 1e-12
    lo, hi = np.array(m.q_min), np.array(m.q_max)
    mask = np.array([1.0, 1, 1, 0, 0, 0])
    out: dict[str, float] = {}
    for label, slimit in (("1start", 1), ("100searches", 100)):
        ok, iters, elapsed = 0, 0, 0.0
        for i in range(n):
            tep = np.eye(4)
            tep[:3, 3] = tgt[i]
            t0 = time.perf_counter()
            sol = robot.ik_LM(tep, q0=seeds[i], ilimit=30, slimit=slimit, tol=1e-20, mask=mask, joint_limits=True)
            elapsed += time.perf_counter() - t0
            err = np.linalg.norm(derive.where(sol.q, ARM)[:3, 3] - tgt[i]) if sol.q is not None else np.inf
            ok += bool(err <= 1e-9 and np.all((sol.q >= lo) & (sol.q <= hi)))
            iters += sol.iterations
        out[f"rtb_ik_LM_{label}_us"] = elapsed / n * 1e6
        out[f"rtb_ik_LM_{label}_ok"] = ok / n
        out[f"rtb_ik_LM_{label}_iters"] = iters / n
    t0 = time.perf_counter()
    for i in range(n):
        tep = np.eye(4)
        tep[:3, 3] = tgt[i]
        robot.ik_LM(tep, q0=q[i], ilimit=30, slimit=1, tol=1e-20, mask=mask, joint_limits=True)
    out["rtb_call_overhead_us"] = (time.perf_counter() - t0) / n * 1e6
    out["n"] = n
    return out


def report(times, pin_times, irs, stats, stats_f, sizes, check, n, rtb=None) -> str:
    base = times["double"].get("dh_chain_fk")
    pin_map = {"where": "pin_fk_frame", "jacobian": "pin_frame_jacobian", "gravity": "pin_gravity"}
    rows = ["| function | double ns | float ns | double Ir | float Ir | vs DH chain (ns) | vs Pinocchio (ns) | vs Pinocchio (Ir) |",
            "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    fmt = lambda v, f="{:.0f}": f.format(v) if v is not None else "-"  # noqa: E731
    for name in NAMES:
        d, f = times["double"].get(name), times["float"].get(name)
        pn = pin_map.get(name)
        pt, pir = pin_times.get(pn), irs["pin"].get(pn)
        rows.append(f"| ade_{name} | {fmt(d, '{:.1f}')} | {fmt(f, '{:.1f}')} | {fmt(irs['double'].get(name))} | {fmt(irs['float'].get(name))} | "
                    f"{fmt(base / d if base and name in ('fk', 'where') else None, '{:.2f}x')} | "
                    f"{fmt(pt / d if pt else None, '{:.1f}x')} | {fmt(pir / irs['double'][name] if pir and name in irs['double'] else None, '{:.1f}x')} |")
    for name in ("dh_chain_fk", "ik_dls_1start", "ik_dls_20restarts"):
        rows.append(f"| {name} (bench/c) | {fmt(times['double'].get(name), '{:.1f}')} | - | {fmt(irs['double'].get(name))} | - | - | - | - |")
    for name, v in pin_times.items():
        rows.append(f"| {name} (C++) | {v:.1f} | - | {fmt(irs['pin'].get(name))} | - | - | - | - |")
    ik = stats["ik_ok"] / stats["n"]
    lines = ["\n".join(rows), "",
             f"IK success on {int(stats['n'])} reachable targets (left arm, random in-limit seeds): ade_ik {ik:.2%} (double), "
             f"{stats_f['ik_ok'] / stats_f['n']:.2%} (float); generic DLS from the seed only {stats['ik_dls_1start_ok'] / stats['n']:.2%} "
             f"(mean {stats['ik_dls_1start_iters'] / stats['n']:.1f} iterations), with up to 20 random restarts "
             f"{stats['ik_dls_20restarts_ok'] / stats['n']:.2%} (mean {stats['ik_dls_20restarts_iters'] / stats['n']:.1f} iterations).",
             f"ade_arm.o (x86-64, gcc -O2): {sizes['double']} bytes (double), {sizes['float']} bytes (float).",
             f"ns: median of 7 timing trials over {n} random in-limit configurations; Ir: callgrind instructions per call. "
             "Ratios > 1 mean ade_arm is faster.",
             check]
    if rtb:
        lines.append(
            f"Robotics Toolbox ik_LM (C++ core called from Python; {int(rtb['n'])} targets, 30 iterations per search): one search "
            f"{rtb['rtb_ik_LM_1start_ok']:.2%} success, {rtb['rtb_ik_LM_1start_us']:.0f} us/call; up to 100 searches "
            f"{rtb['rtb_ik_LM_100searches_ok']:.2%}, {rtb['rtb_ik_LM_100searches_us']:.0f} us/call (mean "
            f"{rtb['rtb_ik_LM_100searches_iters']:.0f} iterations as reported by RTB); Python call overhead ~{rtb['rtb_call_overhead_us']:.0f} us "
            f"(a call whose seed already solves the target). ade_ik: {times['double']['ik'] / 1000:.1f} us/call.")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.exit(main())
