"""Benchmark (not a test): how fast the arm of `derive view` follows its IK target under a scripted
mouse drag in a real headless browser (Debian's chromium, SwiftShader WebGL, tests/browser_support.py).

    .venv/bin/python bench/bench_view.py [--moves 40] [--timeout 1] [--quiet 0.3]

The right arm's target gizmo is dragged along its x arrow by mouse events (CDP Input.dispatchMouseEvent),
4 cm in --moves isolated moves: each waits until the previous update has been quiet for --quiet s, so the
first server update after a move is that move's (a move of less than a pixel sends none). Per move:
- drag -> scene: from the mouse event's dispatch (the CDP command returns once the browser has handled
  the input) to the end of the server's update (gizmo message received, ade_ik seeded at the current pose,
  the new pose put into the scene: the frame updates queued for the page);
- of which IK + scene: from the server's gizmo callback entry to the same end;
- ade_ik alone: the compiled call on the same targets, seeded the same way, in a loop.
The page's redraw after the scene update is not in the figure (it cannot be seen from the protocol without
instrumenting viser's client); SwiftShader draws a frame in ~10-30 ms here. Medians (and 90th percentiles)
over the moves; one process runs the server and drives the browser, so all times are on one clock.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from statistics import median, quantiles

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from derive.symbolic.arms import load_model  # noqa: E402
from derive.view import track  # noqa: E402
from derive.view.app import GIZMO_SCALE  # noqa: E402
from derive.view.command import serve, stop  # noqa: E402
from tests import browser_support as bs  # noqa: E402
from tests.test_view import project  # noqa: E402


def _stats(xs: list[float]) -> str:
    ms = [1e3 * x for x in xs]
    p90 = quantiles(ms, n=10)[-1] if len(ms) >= 10 else max(ms)
    return f"median {median(ms):.2f} ms, 90th percentile {p90:.2f} ms"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moves", type=int, default=40)
    ap.add_argument("--timeout", type=float, default=1.0, help="seconds to wait for a move's update")
    ap.add_argument("--quiet", type=float, default=0.3, help="seconds without an update before the next move")
    args = ap.parse_args()
    server, view = serve([load_model("left"), load_model("right")], np.zeros(4), port=0)
    panel = view.arms["right"]
    try:
        with bs.Browser() as b:
            b.open(f"http://127.0.0.1:{server.get_port()}")
            while not server.get_clients():
                time.sleep(0.1)
            b.wait_for("document.querySelectorAll('.mantine-NumberInput-input').length >= 8")
            time.sleep(3.0)
            w, h = b.eval("[innerWidth, innerHeight]")
            cam = next(iter(server.get_clients().values())).camera
            base = np.array([0.0, -0.15, 0.0])
            grab = base + np.array(panel.target.position) + np.array([0.7 * GIZMO_SCALE, 0.0, 0.0])
            start, end = project(cam, grab, w, h), project(cam, grab + np.array([0.04, 0.0, 0.0]), w, h)
            b.mouse("mouseMoved", *start, buttons=0)
            time.sleep(0.3)
            b.mouse("mousePressed", *start)
            drag, targets, seeds = [], [], []
            for k in range(1, args.moves + 1):
                n = len(panel.latency.done)
                seed = panel.scene.q.copy()
                t0 = time.perf_counter()
                b.mouse("mouseMoved", *(start + (end - start) * k / args.moves))
                while len(panel.latency.done) == n and time.perf_counter() - t0 < args.timeout:
                    time.sleep(0.0005)
                if len(panel.latency.done) > n:  # the first update after an isolated move is that move's
                    drag.append(panel.latency.done[n] - t0)
                    targets.append(np.array(panel.target.position, dtype=float))
                    seeds.append(seed)
                while time.perf_counter() - max([t0, *panel.latency.done[-1:]]) < args.quiet:
                    time.sleep(0.005)  # no update in flight before the next move
            b.mouse("mouseReleased", *end, buttons=0)
            time.sleep(1.0)
    finally:
        stop(server)
    if not drag:
        print("no move reached the server: the drag missed the gizmo")
        return 1
    ik = []
    for t, s in zip(targets, seeds):
        t0 = time.perf_counter()
        for _ in range(100):
            track.follow("right", t, s)
        ik.append((time.perf_counter() - t0) / 100)
    print(f"derive view, scripted drag: {len(drag)} target updates for {args.moves} mouse moves "
          f"(isolated: each after {args.quiet:g} s without an update), target moved {1e3 * (targets[-1][0] - targets[0][0]):.1f} mm")
    print(f"  drag -> scene update: {_stats(drag)}")
    print(f"  of which IK + scene (server callback): {_stats(panel.latency.samples)}")
    print(f"  ade_ik alone (compiled, tracking seed): {_stats(ik)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
