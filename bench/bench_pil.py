"""Benchmark (not a test): firmware in the loop (`derive sim --pil`), the full scenarios and 10,000 cycles.

    .venv/bin/python bench/bench_pil.py [--cycles 10000] [--opts Os,O2] [--scenarios hold,line,payload-step,both]
                                        [--links eth,uart] [--rounds 3] [--link-cycles 2000]

For each scenario at full length (hold 2 s, line 2.5 s, payload-step 2 s, both 2.5 s on two boards) and each
image (-Os, -O2): the SIL-PIL differences (max |q_PIL - q_host| over the run and the joints, against the host
float and double builds of the same controller, compiled into the package), the scenario's figures, the
instructions per control cycle counted by the firmware (mean, max; a lower bound on cycles), the image's
sizes and measured stack. Then the links compared: --rounds interleaved rounds of --link-cycles cycles over each of
--links (the board's Ethernet controller, a packet per frame; its UART, a byte per pass of QEMU's main loop), the
median wall time of each and the CPU of the host process and of QEMU per cycle. Then the wall time of --cycles cycles
(payload-step held on after its 2 s, -Os, one board, over Ethernet). Lockstep costs one round trip per cycle, so the
wall time depends on how busy the machine is: the load average is printed.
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

from derive.sim.pil import log_digest  # noqa: E402
from derive.sim.run import Settings, simulate  # noqa: E402


def scenario_rows(scenarios: list[str], opts: list[str]) -> list[str]:
    rows = ["| scenario | image | vs host float (rad) | vs host double (rad) | figure | instructions per cycle, "
            "mean (max) | ade_ctrl_step alone | wall |", "| --- | --- | ---: | ---: | --- | ---: | ---: | ---: |"]
    stacks: dict[str, int] = {}
    images: dict = {}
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
            stacks[opt] = max([stacks.get(opt, 0)] + [x["stack_bytes"] for x in r.pil.reports.values()])
            images[opt] = r.pil.image
            print(rows[-1], flush=True)
    for opt, im in images.items():
        print(f"image -{opt}: .text {im.text} B, .data {im.data} B, .bss {im.bss} B, stack measured {stacks[opt]} B "
              f"(the deepest over the scenarios)", flush=True)
    return rows


def timed(cycles: int, link: str = "eth"):  # type: ignore[no-untyped-def]
    """One PIL run of payload-step (held on after its 2 s), -Os, one board: (result, wall s, [CPU s of this
    process, of QEMU])."""
    import resource

    who = (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)
    ru0 = [resource.getrusage(w) for w in who]
    t0 = time.perf_counter()
    r = simulate("payload-step", "left", Settings(precision="float", pil="-Os", cycles=cycles, pil_link=link))
    wall = time.perf_counter() - t0
    ru1 = [resource.getrusage(w) for w in who]
    return r, wall, [(b.ru_utime + b.ru_stime) - (a.ru_utime + a.ru_stime) for a, b in zip(ru0, ru1)]


def compare_links(links: list[str], rounds: int, cycles: int) -> None:
    """Interleaved rounds over each link: the median wall time and CPU per cycle; the logs must agree."""
    walls: dict[str, list[float]] = {k: [] for k in links}
    cpus: dict[str, list[list[float]]] = {k: [] for k in links}
    digests = set()
    load = os.getloadavg()[0]
    for _ in range(rounds):
        for link in links:
            r, wall, cpu = timed(cycles, link)
            walls[link].append(wall)
            cpus[link].append(cpu)
            digests.add(log_digest(r.pil))
    for link in links:
        host, qemu = (float(np.median([c[i] for c in cpus[link]])) for i in (0, 1))
        print(f"link {link}: {cycles:,} cycles in {np.median(walls[link]):.1f} s wall (median of {rounds} interleaved "
              f"rounds: {', '.join(f'{w:.1f}' for w in walls[link])}), CPU per cycle: this process "
              f"{1e3 * host / cycles:.2f} ms, QEMU {1e3 * qemu / cycles:.2f} ms", flush=True)
    print(f"the same bytes on every link and round: {len(digests) == 1}; load average before {load:.1f}, after "
          f"{os.getloadavg()[0]:.1f}", flush=True)


def long_run(cycles: int) -> None:
    load = os.getloadavg()[0]
    r, wall, cpu = timed(cycles)
    loop = r.trace.wall_s
    print(f"{cycles:,} cycles (payload-step held on to {cycles / 1000:g} s, -Os, one board, Ethernet): {wall:.1f} s "
          f"wall (QEMU start and the host's plans included), the loop alone {loop:.1f} s ({1e3 * loop / cycles:.2f} ms "
          f"per cycle), {r.pil.reports['left']['frames']['ok']:,} frames accepted; load average before {load:.1f}, "
          f"after {os.getloadavg()[0]:.1f}; CPU: this process {cpu[0]:.1f} s, QEMU {cpu[1]:.1f} s")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cycles", type=int, default=10_000)
    ap.add_argument("--opts", default="Os,O2")
    ap.add_argument("--scenarios", default="hold,line,payload-step,both")
    ap.add_argument("--links", default="eth,uart")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--link-cycles", type=int, default=2000)
    a = ap.parse_args()
    from derive.sim import pil

    if pil.missing_tools():  # `make bench` on a machine without them
        print(f"bench_pil: not run, missing {', '.join(pil.missing_tools())} (apt-get install {pil.APT_PACKAGES})")
        return 0
    if a.scenarios:
        scenario_rows(a.scenarios.split(","), a.opts.split(","))
    if a.links and a.rounds and a.link_cycles:
        compare_links(a.links.split(","), a.rounds, a.link_cycles)
    if a.cycles:
        long_run(a.cycles)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
