"""ade_ik at the joint limits and when tracking, on the generated C library (derive.native.cbridge).

Coverage, unreachable verdicts, float honesty and closeness are judged by the NumPy model
(derive.where), independently of the solver's status: boundary sets of >= 20k targets per arm and set
(the generator of tests/test_c_ik_boundary.py), uniform targets with random and tracking seeds. Then
time and instructions per call of ade_ik from random and tracking seeds (bench/c/ik_track.c): min and
median over interleaved rounds (double, float), callgrind instructions. Progress goes to stderr.

    python bench/bench_ik_boundary.py [N_PER_SET]
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import derive  # noqa: E402
from derive.native import cbridge  # noqa: E402
from ik_support import CLOSE_EPS, TOL, boundary_sets  # noqa: E402


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


def judge(arm: str, precision: str, q_true: np.ndarray, seeds: np.ndarray) -> tuple[int, int, int, int, float]:
    """(misses, unreachable verdicts, dishonest OKs, n, share farther than q_true) for targets of q_true."""
    lib = cbridge.load(precision)
    t = derive.where(q_true, arm)[:, :3, 3].astype(lib.dtype)
    s = seeds.astype(lib.dtype)
    q, _, st = lib.ik(t, s, arm)
    q = q.astype(float)
    err = np.linalg.norm(derive.where(q, arm)[:, :3, 3] - t.astype(float), axis=1)
    ok = (st == 0) & (err <= TOL[precision])
    far = np.linalg.norm(q - s, axis=1) > np.linalg.norm(q_true - s.astype(float), axis=1) + CLOSE_EPS[precision]
    return int((~ok).sum()), int((st == 4).sum()), int(((st == 0) & (err > TOL[precision])).sum()), len(t), float(far[ok].mean())


def coverage(n: int) -> list[str]:
    rows = ["| arm | precision | set | targets | misses | UNREACHABLE | dishonest OK | farther than q_true |",
            "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: |"]
    for arm in ("left", "right"):
        m = derive.load_model(arm)
        lo, hi = np.array(m.q_min), np.array(m.q_max)
        sets = boundary_sets(arm, n, seed=51)
        rng = np.random.default_rng(52)
        q_u = rng.uniform(lo, hi, (n, 4))
        sets_seeds = {k: rng.uniform(lo, hi, (n, 4)) for k in sets}
        cases = [(k, v, sets_seeds[k]) for k, v in sets.items()]
        cases += [("uniform, random seed", q_u, rng.uniform(lo, hi, (n, 4))),
                  ("uniform, tracking seed", q_u, np.clip(q_u + rng.normal(0, 0.01, (n, 4)), lo, hi))]
        for precision in ("double", "float"):
            for name, q_true, seeds in cases:
                log(f"coverage: {arm} {precision} {name} ({n} targets)")
                miss, unr, dis, cnt, far = judge(arm, precision, q_true, seeds)
                rows.append(f"| {arm} | {precision} | {name} | {cnt} | {miss} | {unr} | {dis} | {far:.2%} |")
    return rows


def timing(rounds: int = 9, n: int = 2000) -> list[str]:
    cc = cbridge.find_cc()
    build = Path(tempfile.mkdtemp(prefix="ade_ikbench_"))
    src = ROOT / "generated" / "c"
    exes = {}
    for precision, flags in (("double", []), ("float", ["-DADE_SINGLE_PRECISION"])):
        exe = build / f"ik_track_{precision}"
        subprocess.run([cc, "-O2", "-std=c99", *flags, "-I", str(src), str(ROOT / "bench" / "c" / "ik_track.c"),
                        str(src / "ade_arm.c"), "-lm", "-o", str(exe)], check=True)
        exes[precision] = exe
    times: dict[tuple[str, int], list[float]] = {}
    for r in range(rounds):  # interleaved rounds: every variant once per round, same inputs
        log(f"timing: round {r + 1}/{rounds}")
        for precision, exe in exes.items():
            for mode in (0, 1):
                out = subprocess.run([str(exe), str(mode), str(n), "1"], capture_output=True, text=True, check=True).stdout
                times.setdefault((precision, mode), []).append(float(out.split()[1]))
    rows = ["| ade_ik (left arm) | precision | ns/call min | ns/call median | instructions/call (callgrind) |",
            "| --- | --- | ---: | ---: | ---: |"]
    for (precision, mode), ts in times.items():
        ir = float("nan")
        if shutil.which("valgrind"):
            log(f"callgrind: {precision} mode {mode}")
            counts = []
            for calls in (200, 400):  # difference of two runs removes the set-up cost
                cg = build / "cg.out"
                subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}", str(exes[precision]),
                                str(mode), str(calls)], capture_output=True, check=True)
                summary = [ln for ln in cg.read_text().splitlines() if ln.startswith("summary:") or ln.startswith("totals:")]
                counts.append(int(summary[-1].split()[1]))
            ir = (counts[1] - counts[0]) / 200
        label = "random in-limit seeds" if mode == 0 else "tracking (seed = q_true + noise of 0.01 rad)"
        rows.append(f"| {label} | {precision} | {min(ts):.0f} | {float(np.median(ts)):.0f} | {ir:,.0f} |")
    return rows


def main(argv: list[str]) -> int:
    n = int(argv[0]) if argv else 20000
    print("\n".join(coverage(n)))
    print()
    print("\n".join(timing()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
