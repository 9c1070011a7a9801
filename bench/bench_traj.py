"""Benchmark of the generated trajectory unit (generated/c/ade_traj.c, double, -O2) beside Ruckig's
Python binding (not a test), in ONE process with interleaved rounds.

Cases (tests/traj_support.py, the model's limits): "rest" (rest to rest) and "moving" (any start
within the limits: re-planning during a move), N of each. Per round, in an order rotated each round:
ade_traj_plan over the N cases and ade_traj_sample over N times (one ctypes call per batch: the C
loop times itself), Ruckig's calculate over the same N inputs, built beforehand, and Trajectory.at_time
over N times. Ruckig's call overheads, measured the same way and subtracted: InputParameter.validate
on the same inputs (one call into the binding with the input object, and the input check that
calculate also makes), at_time on a trajectory of zero duration (the same arguments and results).
Reported: the minimum and the median of the rounds' ns per call, and callgrind instructions per call
(ours: the harness bench/c/bench_traj.c, k calls minus 0 calls; Ruckig: a Python process making k
calls minus one making k overhead calls, so the interpreter's share cancels). Progress on stderr.

    .venv/bin/python bench/bench_traj.py [--n 2000] [--rounds 15] [--cg-calls 300] [--no-callgrind]

Needs a C compiler, ruckig (the traj extra), valgrind for the instruction counts.
"""

from __future__ import annotations

import argparse
import ctypes
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from derive.native.clib import TRAJ_REALS  # noqa: E402
from traj_support import limits_array, random_cases  # noqa: E402

GEN = ROOT / "generated" / "c"
HARNESS = ROOT / "bench" / "c" / "bench_traj.c"
D = ctypes.POINTER(ctypes.c_double)


def log(msg: str) -> None:
    print(f"[bench_traj] {msg}", file=sys.stderr, flush=True)


def build(work: Path) -> tuple[Path, Path]:
    cc = os.environ.get("CC", "cc")
    src = [str(GEN / "ade_traj.c"), str(HARNESS)]
    so, exe = work / "libbench_traj.so", work / "bench_traj"
    base = [cc, "-std=c99", "-O2", "-I", str(GEN)]
    subprocess.run([*base, "-fPIC", "-shared", *src, "-o", str(so), "-lm"], check=True)
    subprocess.run([*base, *src, "-o", str(exe), "-lm"], check=True)
    return so, exe


def cases(n: int) -> dict[str, dict[str, np.ndarray]]:
    return {"rest": random_cases(n, "rest", seed=101, limits="model"),
            "moving": random_cases(n, "general", seed=102, limits="model")}


class Ours:
    def __init__(self, so: Path, case: dict[str, np.ndarray]) -> None:
        self.lib = ctypes.CDLL(str(so))
        self.lib.bench_traj_plan.restype = ctypes.c_double
        self.lib.bench_traj_sample.restype = ctypes.c_double
        self.n = len(case["q0"])
        self.lim = np.ascontiguousarray(limits_array(case).reshape(self.n, 20))
        self.x = [np.ascontiguousarray(case[k]) for k in ("q0", "qd0", "qdd0", "q_goal")]
        self.traj = np.zeros((self.n, TRAJ_REALS))
        self.fails = ctypes.c_int(0)
        self.plan()
        dur = self.traj[:, 0]
        self.t = np.ascontiguousarray(dur * np.random.default_rng(5).uniform(0, 1, self.n))
        self.out = np.zeros((1024, 4))

    def plan(self) -> float:
        return self.lib.bench_traj_plan(ctypes.c_long(self.n), self.lim.ctypes.data_as(D), *(x.ctypes.data_as(D) for x in self.x),
                                        self.traj.ctypes.data_as(D), ctypes.byref(self.fails))

    def sample(self) -> float:
        return self.lib.bench_traj_sample(ctypes.c_long(self.n), self.traj.ctypes.data_as(D), self.t.ctypes.data_as(D),
                                          self.out.ctypes.data_as(D), ctypes.byref(self.fails))


class Theirs:
    def __init__(self, case: dict[str, np.ndarray]) -> None:
        from ruckig import InputParameter, Ruckig, Trajectory

        self.otg, self.traj, self.trivial_traj = Ruckig(4), Trajectory(4), Trajectory(4)
        self.inputs, self.trivial = [], []
        for i in range(len(case["q0"])):
            for target, store in ((case["q_goal"][i], self.inputs), (case["q0"][i], self.trivial)):
                inp = InputParameter(4)
                inp.current_position, inp.target_position = case["q0"][i], target
                inp.current_velocity = case["qd0"][i] if store is self.inputs else [0.0] * 4
                inp.current_acceleration = case["qdd0"][i] if store is self.inputs else [0.0] * 4
                inp.max_velocity, inp.max_acceleration, inp.max_jerk = case["vel"][i], case["acc"][i], case["jerk"][i]
                store.append(inp)
        self.otg.calculate(self.inputs[0], self.traj)
        self.otg.calculate(self.trivial[0], self.trivial_traj)
        self.t = (self.traj.duration * np.random.default_rng(5).uniform(0, 1, len(self.inputs))).tolist()

    def plan(self, trivial: bool = False) -> float:
        calc, traj, inputs = self.otg.calculate, self.traj, self.inputs
        t0 = time.perf_counter_ns()
        if trivial:  # the overhead: one call into the binding with the input, and its check
            for inp in inputs:
                inp.validate(False, False)
        else:
            for inp in inputs:
                calc(inp, traj)
        return (time.perf_counter_ns() - t0) / len(inputs)

    def sample(self, trivial: bool = False) -> float:
        traj = self.trivial_traj if trivial else self.traj
        at = traj.at_time
        ts = [0.0] * len(self.t) if trivial else self.t
        t0 = time.perf_counter_ns()
        for t in ts:
            at(t)
        return (time.perf_counter_ns() - t0) / len(ts)


def callgrind_ours(exe: Path, case: dict[str, np.ndarray], work: Path, k: int) -> dict[str, float]:
    n = len(case["q0"])
    data = work / "cases.bin"
    rows = np.concatenate([limits_array(case).reshape(n, 20), case["q0"], case["qd0"], case["qdd0"], case["q_goal"]], axis=1)
    rows.astype(np.float64).tofile(data)
    out = {}
    for what in ("plan", "sample"):
        ir = []
        for calls in (0, k):
            f = work / f"cg.{what}.{calls}"
            subprocess.run(["valgrind", "-q", "--tool=callgrind", f"--callgrind-out-file={f}", str(exe), str(data), what, str(calls)],
                           check=True, capture_output=True)
            ir.append(_total_ir(f))
        out[what] = (ir[1] - ir[0]) / k
    return out


_RUCKIG_SCRIPT = """
import sys
sys.path.insert(0, {tests!r})
import numpy as np
from ruckig import InputParameter, Ruckig, Trajectory
from traj_support import random_cases
case = random_cases({n}, {kind!r}, seed={seed}, limits="model")
what, trivial, k = sys.argv[1], sys.argv[2] == "1", int(sys.argv[3])
otg, traj = Ruckig(4), Trajectory(4)
inputs = []
for i in range({n}):
    inp = InputParameter(4)
    inp.current_position = case["q0"][i]
    inp.target_position = case["q_goal"][i]
    inp.current_velocity, inp.current_acceleration = case["qd0"][i], case["qdd0"][i]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = case["vel"][i], case["acc"][i], case["jerk"][i]
    inputs.append(inp)
otg.calculate(inputs[0], traj)
ts = [traj.duration * (i % 97) / 96.0 for i in range(k)]
zero, z = Trajectory(4), InputParameter(4)
z.current_position = z.target_position = case["q0"][0]
z.max_velocity, z.max_acceleration, z.max_jerk = case["vel"][0], case["acc"][0], case["jerk"][0]
otg.calculate(z, zero)  # a trajectory of zero duration
if what == "plan" and trivial:
    for i in range(k):
        inputs[i % {n}].validate(False, False)
elif what == "plan":
    for i in range(k):
        otg.calculate(inputs[i % {n}], traj)
else:
    done = zero if trivial else traj
    for t in ts:
        done.at_time(0.0 if trivial else t)
"""


def callgrind_ruckig(kind: str, seed: int, work: Path, k: int, n: int = 100) -> dict[str, float]:
    """Ruckig's instructions per call: (Ir(k calls) - Ir(0 calls)) / k, for the real calls less the
    same for the overhead calls (validate; at_time of a zero-duration trajectory), each a Python
    process of its own with a fixed hash seed (so that its start-up costs the same every run)."""
    script = work / f"ruckig_{kind}.py"
    script.write_text(_RUCKIG_SCRIPT.format(tests=str(ROOT / "tests"), n=n, kind=kind, seed=seed), encoding="utf-8")
    env = dict(os.environ, PYTHONHASHSEED="0")
    out = {}
    for what in ("plan", "sample"):
        per = {}
        for trivial in ("0", "1"):
            ir = []
            for calls in (0, k):
                f = work / f"cgr.{kind}.{what}.{trivial}.{calls}"
                subprocess.run(["valgrind", "-q", "--tool=callgrind", f"--callgrind-out-file={f}", sys.executable, str(script),
                                what, trivial, str(calls)], check=True, capture_output=True, env=env)
                ir.append(_total_ir(f))
            per[trivial] = (ir[1] - ir[0]) / k
        out[what] = per["0"] - per["1"]
        out[what + "_overhead"] = per["1"]
    return out


def _total_ir(path: Path) -> float:
    for line in path.read_text(errors="replace").splitlines():
        if line.startswith("summary:") or line.startswith("totals:"):
            return float(line.split()[1])
    raise RuntimeError(f"{path}: no totals")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000)
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--cg-calls", type=int, default=300)
    ap.add_argument("--no-callgrind", action="store_true")
    args = ap.parse_args(argv)
    work = Path(tempfile.mkdtemp(prefix="bench_traj_"))
    try:
        so, exe = build(work)
        cs = cases(args.n)
        ours = {k: Ours(so, c) for k, c in cs.items()}
        theirs = {k: Theirs(c) for k, c in cs.items()}
        jobs = [(k, who, what) for k in cs for who in ("ours", "ruckig", "ruckig_overhead") for what in ("plan", "sample")]
        times: dict[tuple[str, str, str], list[float]] = {j: [] for j in jobs}
        for r in range(args.rounds):
            for j in range(len(jobs)):
                k, who, what = jobs[(j + r) % len(jobs)]
                if who == "ours":
                    v = getattr(ours[k], what)()
                else:
                    v = getattr(theirs[k], what)(trivial=who == "ruckig_overhead")
                times[k, who, what].append(v)
            log(f"round {r + 1}/{args.rounds}")
        assert all(o.fails.value == 0 for o in ours.values())
        ir_ours, ir_rk = {}, {}
        if not args.no_callgrind and shutil.which("valgrind"):
            for k, seed in (("rest", 101), ("moving", 102)):
                log(f"callgrind: {k}")
                ir_ours[k] = callgrind_ours(exe, cs[k], work, args.cg_calls)
                ir_rk[k] = callgrind_ruckig({"rest": "rest", "moving": "general"}[k], seed, work, args.cg_calls)
        print(f"ade_traj (generated C, double, -O2) vs Ruckig {_ruckig_version()} (Python binding, call overhead subtracted); "
              f"{args.n} cases per set, {args.rounds} interleaved rounds, ns per call min / median; Ir = callgrind instructions per call")
        print()
        print("| case | ade_traj ns | ade_traj Ir | Ruckig ns | Ruckig Ir | Ruckig / ade_traj (median ns) |")
        print("| --- | ---: | ---: | ---: | ---: | ---: |")
        for k in cs:
            for what in ("plan", "sample"):
                o = np.array(times[k, "ours", what])
                rk = np.array(times[k, "ruckig", what]) - np.median(times[k, "ruckig_overhead", what])
                io = ir_ours.get(k, {}).get(what)
                ir = ir_rk.get(k, {}).get(what)
                # on a loaded machine the overhead's median can exceed the call's: no timing is then
                # given (a negative time is noise, not a measurement); the instruction counts stand
                timed = np.median(rk) > 0
                print(f"| {k} {what} | {o.min():.0f} / {np.median(o):.0f} | {io:,.0f} |" if io is not None else f"| {k} {what} | {o.min():.0f} / {np.median(o):.0f} | - |",
                      (f"{rk.min():.0f}" if rk.min() > 0 else "-") + f" / {np.median(rk):.0f} |" if timed else "below the timing noise |",
                      # the overhead's instructions (at_time of a zero-duration trajectory) can exceed a call's
                      (f"{ir:,.0f} |" if ir > 0 else "below the overhead |") if ir is not None else "- |",
                      f"{np.median(rk) / np.median(o):.1f} |" if timed else "- |")
        over = {w: np.median(times["rest", "ruckig_overhead", w]) for w in ("plan", "sample")}
        print()
        cg = ir_rk.get("rest", {})
        print(f"Ruckig call overheads subtracted (median): calculate (validate) {over['plan']:.0f} ns, at_time {over['sample']:.0f} ns"
              + (f"; {cg['plan_overhead']:,.0f} and {cg['sample_overhead']:,.0f} instructions." if cg else "."))
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


def _ruckig_version() -> str:
    from importlib.metadata import version

    return version("ruckig")


if __name__ == "__main__":
    sys.exit(main())
