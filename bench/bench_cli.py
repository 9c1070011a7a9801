"""Benchmark of CLI wall time and first-call API latency (not a test; tests/test_latency.py holds loose bounds).

Each query command runs as a fresh process (``python -c "from derive.cli import main; ..."``, what
the ``derive`` console script does) on a warm install (one untimed run first, so byte-code caches
exist), ``--rounds`` times, the commands interleaved round by round; the median and the maximum wall
time per command are printed. ``--compare DIR`` also times another source tree (for example an
exported older commit: ``git archive <rev> | tar -x -C DIR``, plus the compiled modules copied into
DIR/derive/native), interleaved with this one in the same rounds, so that a loaded machine slows
both alike and the ratio stays meaningful. The ``ik --file`` row solves 10^4 reachable targets (this
tree only). The floor row (a process that only imports NumPy) shows how loaded the machine is.

    .venv/bin/python bench/bench_cli.py [--rounds 5] [--compare /tmp/base] [--skip-file] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
#: The query commands of the goals: (label, argv).
QUERIES = [
    ("ik", ["ik", "0.2", "0.3", "-0.3"]),
    ("solve", ["solve", *map(str, np.eye(4).ravel()[:12]), "0", "0", "0", "1"]),
    ("point", ["point", "0.3", "0.2", "-0.1"]),
    ("point --tool", ["point", "0.3", "0.2", "-0.1", "--tool"]),
    ("fk", ["fk", "0.1", "0.2", "0.3", "0.4"]),
    ("where", ["where", "0.1", "0.2", "0.3", "0.4"]),
    ("jacobian", ["jacobian", "0.1", "0.2", "0.3", "0.4", "--frame", "tool"]),
    ("gravity", ["gravity", "0.1", "0.2", "0.3", "0.4", "--payload", "0.2"]),
]
#: First API call of a process: import derive, one call, report the seconds it took.
FIRST_CALLS = {
    "first derive.jacobian(q, frame='tool')": "derive.jacobian([0.1, 0.2, 0.3, 0.4], frame='tool')",
    "first derive.where(q, 'right')": "derive.where([0.1, 0.2, 0.3, 0.4], 'right')",
    "first derive.solve_ik(p)": "derive.solve_ik([0.2, 0.3, -0.3])",
}


def _env(tree: Path) -> dict[str, str]:
    """The environment of a run from ``tree``: byte-code caching on (a warm install has its .pyc files,
    even where PYTHONDONTWRITEBYTECODE is set for development)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    return dict(env, PYTHONPATH=str(tree))


def cli_wall(tree: Path, argv: list[str]) -> float:
    """Wall time (s) of one CLI run from source tree ``tree`` (exit 0 or 1 accepted)."""
    env = _env(tree)
    code = f"import sys; from derive.cli import main; sys.exit(main({argv!r}))"
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code], env=env, cwd=tempfile.gettempdir(), capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode not in (0, 1):
        raise SystemExit(f"{tree}: derive {' '.join(argv)} failed ({proc.returncode}): {proc.stderr[-500:]}")
    return wall


def first_call(tree: Path, call: str) -> float:
    """Seconds from the start of ``import derive`` to the end of ``call`` in a fresh process."""
    code = f"import time; t = time.perf_counter(); import derive; {call}; print(time.perf_counter() - t)"
    proc = subprocess.run([sys.executable, "-c", code], env=_env(tree), cwd=tempfile.gettempdir(),
                          capture_output=True, text=True, check=True)
    return float(proc.stdout.split()[-1])


def raw_wall(tree: Path, code: str) -> float:
    """Wall time (s) of ``python -c code`` (the floor every query pays: interpreter + NumPy)."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], env=_env(tree), cwd=tempfile.gettempdir(), check=True)
    return time.perf_counter() - start


def _job(tree: Path, kind: str, what: object) -> float:
    if kind == "cli":
        return cli_wall(tree, what)  # type: ignore[arg-type]
    return first_call(tree, what) if kind == "api" else raw_wall(tree, what)  # type: ignore[arg-type]


def target_file(n: int = 10_000) -> Path:
    """n reachable targets of the left arm (tool origin at uniform in-limit joints, fixed seed), one per line."""
    sys.path.insert(0, str(REPO))
    import derive

    m = derive.load_model("left")
    p = derive.where(np.random.default_rng(2012).uniform(m.q_min, m.q_max, (n, 4)), "left")[:, :3, 3]
    path = Path(tempfile.gettempdir()) / f"bench_cli_targets_{os.getpid()}.txt"
    path.write_text("\n".join(" ".join(f"{v:.17g}" for v in row) for row in p) + "\n", encoding="utf-8")
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--compare", type=Path, help="another source tree to time in the same rounds")
    parser.add_argument("--skip-file", action="store_true", help="skip the ik --file row (10^4 targets)")
    parser.add_argument("--json", help="also write the figures to this JSON file")
    args = parser.parse_args()
    trees = {"this tree": REPO} | ({"compare": args.compare.resolve()} if args.compare else {})
    jobs = [(label, "cli", argv) for label, argv in QUERIES] + [(label, "api", call) for label, call in FIRST_CALLS.items()]
    jobs.append(("floor: a process that imports NumPy only", "raw", "import numpy"))
    for tree in trees.values():  # warm: byte-code caches, the run-time C build if any
        for _, kind, what in jobs:
            _job(tree, kind, what)
    times: dict[tuple[str, str], list[float]] = {}
    for r in range(args.rounds):
        for k, (label, kind, what) in enumerate(jobs):
            for name, tree in (list(trees.items()) if (r + k) % 2 == 0 else list(trees.items())[::-1]):
                t = _job(tree, kind, what)
                times.setdefault((label, name), []).append(t)
    if not args.skip_file:
        path = target_file()
        for name, tree in trees.items():
            times[("ik --file (10^4 targets)", name)] = [cli_wall(tree, ["ik", "--file", str(path)])] if name == "this tree" else []
        path.unlink()
    names = list(trees)
    print(f"\n{args.rounds} interleaved rounds; wall time in s (median / max); fresh process per run\n")
    print("| command | " + " | ".join(names) + (" | ratio |" if len(names) > 1 else ""))
    print("| --- |" + " --- |" * (len(names) + (len(names) > 1)))
    rows = []
    for label in dict.fromkeys(lbl for lbl, _ in times):
        cells, meds = [], []
        for name in names:
            v = times.get((label, name), [])
            meds.append(statistics.median(v) if v else float("nan"))
            cells.append(f"{meds[-1]:.3f} / {max(v):.3f}" if v else "-")
        ratio = f" | {meds[1] / meds[0]:.1f}x" if len(names) > 1 and np.isfinite(meds[1]) else (" | -" if len(names) > 1 else "")
        print(f"| {label} | " + " | ".join(cells) + ratio + (" |" if len(names) > 1 else " |"))
        rows.append({"command": label, **{n: times.get((label, n), []) for n in names}})
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2), encoding="utf-8")


if __name__ == "__main__":
    main()
