"""Benchmark (not a test): the real-time factor of the closed loop of `derive sim`, one arm and both arms,
the C controller in the loop, no rendering.

    .venv/bin/python bench/bench_sim.py [--rounds 7] [--precision double]

Real-time factor = simulated time / wall time of the loop (model loading, plans and figures excluded),
median and best over interleaved rounds, and simulated time / CPU time of this process in the loop (what
the loop costs, whatever else shares the machine: on a shared machine the wall-clock figure is lower). Rows: the hold (a joint reference: one inverse dynamics per cycle)
and the line (a Cartesian reference: one tracking ade_ik more), each with the cycle in MuJoCo's control
callback (what `derive sim` runs) and in the Python loop (what a controller other than the library's, or
an emulated firmware, plugs into), and MuJoCo alone (mj_step with zero torque, the plant's share).
The compiled-in library is the one `derive sim` calls: its ade_ik is the library's default -O2 build
(the fast variant, docs/c-ik.md), not the firmware's -Os one.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from statistics import median

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import mujoco  # noqa: E402

from derive.sim import loop, scenarios as sc  # noqa: E402
from derive.sim.plant import Plant  # noqa: E402
from derive.sim.run import Settings, _library, _run, _where, configure  # noqa: E402


def loop_rtf(scenario: str, arms: tuple[str, ...], which: str, precision: str) -> tuple[float, float]:
    """One run of ``scenario`` on ``arms``: simulated seconds per wall second and per CPU second of the loop."""
    lib = _library(precision, None)
    plant = Plant(arms)
    left = sc.plan(scenario, sc.DEFAULT_PAYLOAD_KG[scenario], plant.dt, lambda q: _where(lib, "left", q))
    signs, pmap = sc.mirror()
    plans = {a: left if a == "left" else sc.mirrored(left, signs, pmap) for a in arms}
    if which == "mujoco":
        plant.reset({a: pl.q0 for a, pl in plans.items()})
        c0, t0 = time.process_time(), time.perf_counter()
        mujoco.mj_step(plant.m, plant.d, left.n)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        return left.n * plant.dt / wall, left.n * plant.dt / max(cpu, 1e-9)
    configs = {a: configure(lib, a, Settings(), plans[a]) for a in arms}
    models = {a: plant.io[a].model for a in arms}
    trace, _, _ = _run(lib, plant, models, plans, configs, loop.run_native if which == "c" else loop.run)
    return left.n * plant.dt / trace.wall_s, left.n * plant.dt / max(trace.cpu_s, 1e-9)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--precision", choices=("double", "float"), default="double")
    args = ap.parse_args(argv)
    cases = [(s, arms, which) for arms in (("left",), ("left", "right")) for s in ("hold", "line")
             for which in ("c", "python", "mujoco")]
    results: dict[tuple, list[tuple[float, float]]] = {c: [] for c in cases}
    for _ in range(args.rounds):  # interleaved: every case once per round
        for c in cases:
            results[c].append(loop_rtf(c[0], c[1], c[2], args.precision))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"derive sim real-time factor ({args.precision} controller, 1 ms period, no rendering; {args.rounds} rounds, "
          f"load average {load:.1f} on {os.cpu_count()} cores)")
    print("| arms | scenario | loop | real-time factor (wall), median | best | per CPU second, median |")
    print("| --- | --- | --- | ---: | ---: | ---: |")
    names = {"c": "C (control callback, derive sim)", "python": "Python (step(frame) per cycle)", "mujoco": "MuJoCo alone"}
    for c in cases:
        wall, cpu = [v[0] for v in results[c]], [v[1] for v in results[c]]
        print(f"| {'one' if len(c[1]) == 1 else 'both'} | {c[0]} | {names[c[2]]} | {median(wall):.0f}x | {max(wall):.0f}x "
              f"| {median(cpu):.0f}x |")
    m = lambda k, i: median(v[i] for v in results[k])  # noqa: E731
    line, hold = ("line", ("left",), "c"), ("hold", ("left",), "c")
    print(f"goal >= 100x real time for one arm: line (the costlier cycle) {m(line, 0):.0f}x wall, {m(line, 1):.0f}x per "
          f"CPU second; hold {m(hold, 0):.0f}x wall, {m(hold, 1):.0f}x per CPU second")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
