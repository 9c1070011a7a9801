"""Benchmark (not a test): generated C dynamics vs Pinocchio C++ rnea/crba, same process, interleaved
rounds, medians; plus callgrind instruction counts per call when valgrind is present.

    .venv/bin/python bench/bench_dynamics.py [--n 1000] [--rounds 15] [--no-callgrind]

Needs g++ and the Pinocchio wheel (`pin`) with cmeel-eigen and cmeel-urdfdom-headers (the `bench`
extra). Both sides at -O2; the C in double; left arm, no payload; Pinocchio's model is the generated
URDF with the (massless) finger joints locked out.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path
from statistics import median

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from derive.emit.urdf import render_urdf  # noqa: E402

GEN = ROOT / "generated" / "c"
PIN_DEFS = ["-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30", "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
            "-DBOOST_FUSION_INVOKE_MAX_ARITY=12", "-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "-DNDEBUG"]


def build(out: Path) -> Path:
    prefix = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
    obj = out / "ade.o"
    subprocess.run(["gcc", "-O2", "-std=c99", "-c", str(GEN / "ade_dynamics.c"), "-I", str(GEN), "-o", str(obj)], check=True)
    exe = out / "bench_dyn"
    cmd = ["g++", "-O2", "-std=c++17", *PIN_DEFS, f"-I{prefix / 'include'}", f"-I{prefix / 'include' / 'eigen3'}",
           f"-I{GEN}", str(ROOT / "bench" / "c" / "bench_dyn.cpp"), str(obj), "-o", str(exe),
           f"-L{prefix / 'lib'}", f"-Wl,-rpath,{prefix / 'lib'}", "-lpinocchio_default", "-lpinocchio_parsers", "-lm"]
    subprocess.run(cmd, check=True)
    return exe


NAMES = ("ade_inverse_dynamics", "pin_rnea", "ade_mass_matrix", "pin_crba")


def callgrind_ir(exe: Path, out: Path, name: str, rounds: int, n: int) -> float:
    """Instructions per call of one loop: (Ir with ``rounds`` rounds - Ir with 0) / (rounds n)."""
    def ir(r: int) -> int:
        cg = out / f"cg.{name}.{r}"
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}", str(exe), str(out / "left.urdf"),
                        str(out / "states.txt"), str(r), name], capture_output=True, check=True)
        return int(re.search(r"^summary:\s+(\d+)", cg.read_text(), re.M).group(1))
    return (ir(rounds) - ir(0)) / (rounds * n)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--no-callgrind", action="store_true")
    args = ap.parse_args(argv)
    out = Path(tempfile.mkdtemp(prefix="ade_bench_dyn_"))
    (out / "left.urdf").write_text(render_urdf("left"))
    import derive

    m = derive.load_model("left")
    rng = np.random.default_rng(7)
    states = np.hstack([rng.uniform(m.q_min, m.q_max, (args.n, 4)), rng.uniform(-3, 3, (args.n, 4)), rng.uniform(-10, 10, (args.n, 4))])
    np.savetxt(out / "states.txt", states, fmt="%.17g")
    exe = build(out)
    text = subprocess.run([str(exe), str(out / "left.urdf"), str(out / "states.txt"), str(args.rounds)],
                          capture_output=True, text=True, check=True).stdout
    times: dict[str, list[float]] = {}
    for line in text.splitlines():
        name, _, value = line.split()
        times.setdefault(name, []).append(float(value))
    med = {k: median(v) for k, v in times.items()}
    rows = ["| function | ns/call (median of %d rounds) | Pinocchio ns/call | ratio |" % args.rounds, "| --- | ---: | ---: | ---: |"]
    for ours, theirs in (("ade_inverse_dynamics", "pin_rnea"), ("ade_mass_matrix", "pin_crba")):
        rows.append(f"| {ours} vs {theirs} | {med[ours]:.1f} | {med[theirs]:.1f} | {med[theirs] / med[ours]:.1f}x |")
    rows.append(f"\nlargest |C - Pinocchio| over the {args.n} states: {times['check'][0]:.3g}")
    if not args.no_callgrind and shutil.which("valgrind"):
        ir = {name: callgrind_ir(exe, out, name, 3, args.n) for name in NAMES}
        rows.append("")
        rows.append("| function | Ir/call | Pinocchio Ir/call | ratio |")
        rows.append("| --- | ---: | ---: | ---: |")
        for ours, theirs in (("ade_inverse_dynamics", "pin_rnea"), ("ade_mass_matrix", "pin_crba")):
            rows.append(f"| {ours} vs {theirs} | {ir[ours]:.0f} | {ir[theirs]:.0f} | {ir[theirs] / ir[ours]:.1f}x |")
    print("\n".join(rows))
    shutil.rmtree(out, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
