"""Benchmark of model loading (not a test): what a model file costs before any derivation.

Measured in one process, interleaved rounds, medians (microseconds per call):

- parse:    parse_blob on the shipped model.toml's bytes, cache cleared (TOML + every check + grammar)
- sympify:  the previous route for the eight DH strings alone (sympy.sympify with the distance symbols)
- grammar:  the eight DH strings through derive.model.expr.parse_length
- load:     derive.load_model("left", path) on an unchanged file (read + content-cache hit)
- resolve:  derive.symbolic.arms.resolve("left") and resolve(model): what every API call pays

    .venv/bin/python bench/bench_model.py [--rounds 15]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path
from typing import Callable

import sympy as sp

import derive
from derive.model.expr import parse_length
from derive.model.parse import DATA_FILE, DISTANCE_NAMES, parse_blob
from derive.symbolic.arms import resolve


def _per_call_us(fn: Callable[[], object], n: int) -> float:
    t = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - t) / n * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=15)
    args = ap.parse_args()
    blob = DATA_FILE.read_bytes()
    path = Path(tempfile.mkdtemp()) / "model.toml"
    path.write_bytes(blob)
    model = derive.load_model("left", path)
    strings = [s for r in model.dh + derive.load_model("right").dh for s in (r.a.text, r.d.text)]
    syms = {n: sp.Symbol(n, real=True) for n in DISTANCE_NAMES}

    def parse() -> None:
        parse_blob.cache_clear()
        parse_blob(blob)

    cases: dict[str, tuple[Callable[[], object], int]] = {
        "parse": (parse, 20),
        "sympify": (lambda: [sp.sympify(s, locals=syms) for s in strings], 20),
        "grammar": (lambda: [parse_length(s, DISTANCE_NAMES, "f") for s in strings], 200),
        "load": (lambda: derive.load_model("left", path), 200),
        "resolve name": (lambda: resolve("left"), 20000),
        "resolve model": (lambda: resolve(model), 20000),
    }
    times: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(args.rounds):
        for name, (fn, n) in cases.items():
            times[name].append(_per_call_us(fn, n))
    for name, ts in times.items():
        print(f"{name:>14}: {statistics.median(ts):10.2f} us  (median of {args.rounds} rounds)")


if __name__ == "__main__":
    main()
