"""The cost model of ade_ik (docs/c-ik.md, "Cost model"): callgrind per function over the IK sets of
bench/bench_c.py (left arm, gcc -O2), for this checkout and for the baseline commit of bench_c.py
(before; left out, with a note, without git history). Per set: instructions per call (an -O2 build,
the difference of K and 0 calls), and per call the closed-form pans, Jacobian evaluations, 3x3 solves,
curve steps, descents, critical pans and searches (an -O2 -fno-inline build of the same sources, so
that callgrind sees every helper as a function), with the inclusive cost of one pan and of one Jacobian
evaluation. Needs gcc, valgrind and the package. Progress goes to stderr.

    .venv/bin/python bench/bench_ik_cost.py [--calls 200] [--float]
"""

from __future__ import annotations

import argparse
import collections
import re
import shutil
import struct
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))
import bench_c  # noqa: E402 (the IK sets and the baseline commit)
import derive  # noqa: E402

HEAD = ("| set | Ir/call (-O2) | pans (4 branches) | Jacobian evaluations | LSQ steps (DLS + GN) | curve steps | "
        "descents | critical pans | searches | Ir per pan (incl.) | Ir per Jacobian eval (incl.) |")


def log(msg: str) -> None:
    print(f"[bench_ik_cost] {msg}", file=sys.stderr, flush=True)


def parse(path: Path) -> tuple[collections.Counter, collections.Counter]:
    """(calls per function, inclusive Ir of those calls) from a callgrind output file."""
    names: dict[str, str] = {}
    calls: collections.Counter = collections.Counter()
    incl: collections.Counter = collections.Counter()
    cfn, pending = None, False
    for ln in path.read_text().splitlines():
        m = re.match(r"^(c?fn)=\((\d+)\)(?: (.*))?$", ln)
        if m:
            kind, i, name = m.groups()
            if name:
                names[i] = name
            if kind == "cfn":
                cfn = names[i]
            continue
        if ln.startswith("calls="):
            calls[cfn] += int(ln[6:].split()[0])
            pending = True
        elif pending and ln and (ln[0].isdigit() or ln[0] in "+-*"):
            incl[cfn] += int(ln.split()[1])
            pending = False
    return calls, incl


def total(path: Path) -> int:
    return int([ln for ln in path.read_text().splitlines() if ln.startswith(("summary:", "totals:"))][-1].split()[1])


def callgrind(exe: Path, data: Path, k: int, work: Path) -> Path:
    out = work / f"cg_{exe.name}_{data.stem}_{k}.out"
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", str(exe), str(data), str(k)],
                   capture_output=True, check=True)
    return out


def table(src: Path, sets: dict, calls: int, flags: list[str], work: Path, tag: str) -> list[str]:
    """The cost-model rows of the library in src (ade_arm.c, ade_arm.h)."""
    exes = {}
    for kind, opt in (("o2", ["-O2"]), ("ni", ["-O2", "-fno-inline"])):
        exes[kind] = work / f"{tag}_{kind}"
        subprocess.run(["gcc", *opt, *flags, "-std=c99", "-I", str(src), str(ROOT / "bench" / "c" / "ik_drive.c"),
                        str(src / "ade_arm.c"), "-lm", "-o", str(exes[kind])], check=True)
    rows = [HEAD, "| --- |" + " ---: |" * 10]
    for name, (q_true, seeds) in sets.items():
        log(f"{tag}: {name}")
        data = work / f"{name}.bin"
        with data.open("wb") as f:
            f.write(struct.pack("<i", calls))
            f.write(np.hstack([derive.where(q_true[:calls], "left")[:, :3, 3], seeds[:calls]]).astype("<f8").tobytes())
        ir = (total(callgrind(exes["o2"], data, calls, work)) - total(callgrind(exes["o2"], data, 0, work))) / calls
        cnt, incl = parse(callgrind(exes["ni"], data, calls, work))
        c = {f: cnt.get(f, 0) / calls for f in ("ik_eval_pan", "jac_axes_left", "ik_curve_trial", "ik_descend",
                                                 "ik_critical", "ik_search")}
        # one 3x3 solve per LSQ step: ik_lsq_step where it exists (dls_step calls it), else dls_step
        lsq = cnt.get("ik_lsq_step", 0) / calls if "ik_lsq_step" in cnt else cnt.get("dls_step", 0) / calls
        per_pan = incl.get("ik_eval_pan", 0) / max(cnt.get("ik_eval_pan", 0), 1)
        per_jac = incl.get("pos_jac_error", 0) / max(cnt.get("pos_jac_error", 0), 1)
        rows.append(f"| {name} | {ir:,.0f} | {c['ik_eval_pan']:.2f} | {c['jac_axes_left']:.2f} | {lsq:.2f} | "
                    f"{c['ik_curve_trial']:.2f} | {c['ik_descend']:.2f} | {c['ik_critical']:.2f} | {c['ik_search']:.2f} | "
                    f"{per_pan:,.0f} | {per_jac:,.0f} |")
    return rows


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--calls", type=int, default=200, help="targets per set under callgrind (default 200)")
    ap.add_argument("--float", action="store_true", help="the float build (-DADE_SINGLE_PRECISION)")
    args = ap.parse_args(argv)
    if shutil.which("valgrind") is None:
        raise SystemExit("bench_ik_cost: needs valgrind")
    flags = ["-DADE_SINGLE_PRECISION"] if args.float else []
    sets = bench_c.ik_sets(max(args.calls, 1000))
    work = Path(tempfile.mkdtemp(prefix="ade_ik_cost_"))
    try:
        before = work / "before"
        before.mkdir()
        for name in ("ade_arm.c", "ade_arm.h"):
            (before / name).write_text(bench_c._baseline_text(name))
        out = []
        if bench_c.HAVE_BASELINE:
            out += [f"Before ({bench_c.BASELINE}):", ""] + table(before, sets, args.calls, flags, work, "before") + [""]
        else:
            out += [f"No git history (or no commit {bench_c.BASELINE}): the before table is left out.", ""]
        out += ["Now:", ""] + table(bench_c.GEN, sets, args.calls, flags, work, "new")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
