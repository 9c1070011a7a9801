"""Benchmark of `derive identify` against the campaign size (not a test).

For each size N, a synthetic campaign of N rows (random in-limit poses of the left arm, the shipped
model's torques plus 0.05 N*m noise, 5 % of the cells missing) is written as CSV; then:

- ``identify --json``: wall time of ``python -m derive.cli identify FILE --json`` in a fresh process
  (start-up, SymPy derivation of the regressor, reading, fit, leave-one-pose-out, sign checks, JSON);
- ``8 rows``: the same command on an 8-row campaign, i.e. the part that does not grow with N;
- ``loo``: derive.calibrate.analysis.loo alone, in this process, after a warm-up;
- ``refits``: the brute-force route, one fit on the other rows per row (only for N <= --refits-max).

    .venv/bin/python bench/bench_identify.py [--sizes 1000 10000 100000] [--refits-max 1000]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from derive.calibrate import analysis  # noqa: E402
from derive.calibrate.fit import fit, measured_nm, predict_nm  # noqa: E402
from derive.calibrate.readings import format_readings, read_readings  # noqa: E402
from derive.numeric import sensors  # noqa: E402
from derive.numeric.api import gravity_torque  # noqa: E402
from derive.symbolic.arms import load_model  # noqa: E402


def campaign(n: int, path: Path, seed: int = 0) -> None:
    m = load_model("left")
    rng = np.random.default_rng(seed)
    q = rng.uniform(m.q_min, m.q_max, (n, 4))
    raw = sensors.torque_to_sensor_units(gravity_torque(q, m) + rng.normal(0, 0.05, (n, 4)), m)
    raw[rng.random((n, 4)) < 0.05] = np.nan
    path.write_text(format_readings("left", q, raw), encoding="utf-8")


def command_wall(path: Path) -> float:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "derive.cli", "identify", str(path), "--json"], env=env, check=True,
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def refits(q: np.ndarray, z: np.ndarray, sigma: float) -> np.ndarray:
    m = load_model("left")
    out = np.full(z.shape, np.nan)
    for i in range(len(q)):
        keep = np.arange(len(q)) != i
        out[i] = z[i] - predict_nm(m, fit(m, q[keep], z[keep], sigma_nm=sigma), q[i:i + 1])[0]
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 10000, 100000])
    ap.add_argument("--refits-max", type=int, default=1000, help="largest N timed by the brute-force route")
    args = ap.parse_args()
    m = load_model("left")
    models = {"left": m, "right": load_model("right")}
    with tempfile.TemporaryDirectory() as tmp:
        small = Path(tmp) / "small.csv"
        campaign(8, small, seed=1)
        command_wall(small)  # warm: byte code, caches
        base = command_wall(small)
        print(f"| rows | `identify --json` (s) | 8 rows (s) | `loo` alone (s) | refits (s) | max diff loo - refits (N*m) |")
        print("| --- | --- | --- | --- | --- | --- |")
        for n in args.sizes:
            path = Path(tmp) / f"r{n}.csv"
            campaign(n, path)
            wall = command_wall(path)
            r = read_readings(path, models)
            z = measured_nm(m, r.raw)
            sigma = fit(m, r.q, z).sigma_nm
            analysis.loo(m, r.q[:50], z[:50], sigma)  # warm
            start = time.perf_counter()
            lo = analysis.loo(m, r.q, z, sigma)
            t_loo = time.perf_counter() - start
            brute, diff = "-", "-"
            if n <= args.refits_max:
                start = time.perf_counter()
                ref = refits(r.q, z, sigma)
                brute = f"{time.perf_counter() - start:.1f}"
                ok = lo.determined
                diff = f"{np.nanmax(np.abs(lo.residual[ok] - ref[ok])):.1e}"
            print(f"| {n} | {wall:.1f} | {base:.1f} | {t_loo:.2f} | {brute} | {diff} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
