"""Benchmark (not a test): firmware in the loop (`derive sim --pil`), the full scenarios and 10,000 cycles.

    .venv/bin/python bench/bench_pil.py [--cycles 10000] [--opts Os,O2] [--scenarios hold,line,payload-step,both]

For each scenario at full length (hold 2 s, line 2.5 s, payload-step 2 s, both 2.5 s on two boards) and each
image (-Os, -O2): the SIL-PIL differences (max |q_PIL - q_host| over the run and the joints, against the host
float and double builds of the same controller, compiled into the package), the scenario's figures, the
instructions per control cycle counted by the firmware (mean, max; a lower bound on cycles), the image's
sizes and measured stack. Then the wall time of --cycles cycles (payload-step held on after its 2 s, -Os, one board):
lockstep costs one round trip over the emulated UART per cycle, byte by byte (the board's UART has a
one-byte receive buffer), so the wall time depends on how busy the machine is: the load average is printed.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from derive.sim.run import Settings, simulate  # noqa: E402


def scenario_rows(scenarios: list[str], opts: list[str]) -> list[str]:
    rows = ["| scenario | image | vs host float (rad) | vs host double (rad) | figure | instructions per cycle, "
            "mean (max) | ade_ctrl_step alone | wall |", "| --- | --- | ---: | ---: | --- | ---: | ---: | ---: |"]
    hosts = {s: (simulate(s, "left", Settings(precision="float")), simulate(s, "left", Settings(precision="double")))
             for s in scenarios}
    for s in scenarios:
        for opt in opts:
            t0 = time.perf_counter()
            r = simulate(s, "left", Settings(precision="float", pil=f"-{opt}"))
            wall = time.perf_counter() - t0
            d_f = max(np.abs(r.trace.arms[a].q - hosts[s][0].trace.arms[a].q).max() for a in r.arms)
            d_d = max(np.abs(r.trace.arms[a].q - hosts[s][1].trace.arms[a].q).max() for a in r.arms)
            f = r.figures["left"]
            if s == "hold":
                fig = f"hold {1e3 * f['steady_state_joint_error_rad']:.2g} mrad"
            elif s == "payload-step":
                fig = f"recovery {f['recovery_s']} s"
            else:
                fig = f"line {1e3 * max(x['max_tool_error_m'] for x in r.figures.values()):.2g} mm"
            cyc = np.concatenate([r.pil.instructions(a) for a in r.arms])
            stp = np.concatenate([r.pil.instructions(a, "step") for a in r.arms])
            faults = sum(x["faults"] + x["limit_violations"] for x in r.figures.values())
            rows.append(f"| {s} | -{opt} | {d_f:.1e} | {d_d:.1e} | {fig}{'' if not faults else f', {faults} faults'} | "
                        f"{cyc.mean():,.0f} ({cyc.max():,.0f}) | {stp.mean():,.0f} ({stp.max():,.0f}) | {wall:.0f} s |")
            if s == scenarios[0]:
                a = r.pil.reports["left"]
                print(f"image -{opt}: .text {r.pil.image.text} B, .data {r.pil.image.data} B, .bss {r.pil.image.bss} B, "
                      f"stack measured {a['stack_bytes']} B", flush=True)
            print(rows[-1], flush=True)
    return rows


def long_run(cycles: int) -> None:
    import resource

    load = os.getloadavg()[0]
    ru0 = [resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    t0 = time.perf_counter()
    r = simulate("payload-step", "left", Settings(precision="float", pil="-Os", cycles=cycles))
    wall = time.perf_counter() - t0
    ru1 = [resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    cpu = [(b.ru_utime + b.ru_stime) - (a.ru_utime + a.ru_stime) for a, b in zip(ru0, ru1)]
    loop = r.trace.wall_s
    print(f"{cycles:,} cycles (payload-step held on to {cycles / 1000:g} s, -Os, one board): {wall:.1f} s wall "
          f"(QEMU start and the host's plans included), the loop alone {loop:.1f} s ({1e3 * loop / cycles:.2f} ms "
          f"per cycle), {r.pil.reports['left']['frames']['ok']:,} frames accepted; load average before {load:.1f}, "
          f"after {os.getloadavg()[0]:.1f}; CPU: this process {cpu[0]:.1f} s, QEMU {cpu[1]:.1f} s")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cycles", type=int, default=10_000)
    ap.add_argument("--opts", default="Os,O2")
    ap.add_argument("--scenarios", default="hold,line,payload-step,both")
    a = ap.parse_args()
    if a.scenarios:
        scenario_rows(a.scenarios.split(","), a.opts.split(","))
    if a.cycles:
        long_run(a.cycles)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
