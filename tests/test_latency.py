"""Latency of the query path (the figures are bench/bench_cli.py's; these are loose bounds, asked for by the
issue): every CLI query answers within 3x its goal of 0.5 s, the first API call of a process within 3x
0.3 s, and no query imports SymPy (the structural reason they are fast: no derivation at call time).

The bounds are scaled by how loaded the machine is, measured in the same test: the wall time of a
process that only imports NumPy (the floor of every query), against 0.15 s on an idle machine. A query
that fell back to deriving (importing SymPy costs more than the whole goal) still fails them."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
CLI_GOAL_S, FIRST_CALL_GOAL_S, SLACK = 0.5, 0.3, 3.0
#: Wall time of `python -c "import numpy"` on an idle machine (s): the unit of the load factor.
IDLE_NUMPY_PROCESS_S = 0.15
QUERIES = {
    "ik": ["ik", "0.2", "0.3", "-0.3"],
    "solve": ["solve", "1", "0", "0", "0", "0", "1", "0", "0", "0", "0", "1", "0", "0", "0", "0", "1"],
    "point": ["point", "0.3", "0.2", "-0.1"],
    "point --tool": ["point", "0.3", "0.2", "-0.1", "--tool"],
    "fk": ["fk", "0.1", "0.2", "0.3", "0.4"],
    "where": ["where", "0.1", "0.2", "0.3", "0.4", "--arm", "right"],
    "jacobian": ["jacobian", "0.1", "0.2", "0.3", "0.4", "--frame", "tool"],
    "gravity": ["gravity", "0.1", "0.2", "0.3", "0.4", "--payload", "0.2"],
}


def _env() -> dict[str, str]:
    """A warm install's environment: byte-code caching on, this checkout first on the path."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    return dict(env, PYTHONPATH=str(REPO))


def _run(code: str) -> tuple[float, str]:
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code], env=_env(), capture_output=True, text=True, cwd=REPO)
    wall = time.perf_counter() - start
    assert proc.returncode in (0, 1), proc.stderr
    return wall, proc.stdout


@pytest.fixture(scope="module")
def load_factor() -> float:
    """max(1, wall of a NumPy-only process / its idle value): > 1 on a loaded machine."""
    floor = min(_run("import numpy")[0] for _ in range(3))
    return max(1.0, floor / IDLE_NUMPY_PROCESS_S)


def _cli(argv: list[str]) -> str:
    return f"import sys; from derive.cli import main; rc = main({argv!r}); sys.stdout.flush(); sys.exit(rc)"


def test_queries_import_no_sympy():
    """One process runs every query command and the first API calls, then reports the heavy modules loaded."""
    calls = "; ".join(f"main({argv!r})" for argv in QUERIES.values())
    code = (f"import sys, io; from derive.cli import main; import derive; sys.stdout = io.StringIO(); {calls}; "
            "derive.jacobian([0.1, 0.2, 0.3, 0.4], 'right', frame='tool'); derive.gravity_torque([0, 0, 0, 0]); "
            "derive.solve_ik([0.2, 0.3, -0.3], 'right'); sys.stdout = sys.__stdout__; "
            "print(sorted(m for m in ('sympy', 'jinja2') if m in sys.modules))")
    _, out = _run(code)
    assert out.strip().splitlines()[-1] == "[]"


def test_api_without_ik_imports_no_casadi():
    _, out = _run("import sys, derive; derive.where([0, 0, 0, 0], 'right'); derive.point([0.3, 0.2, -0.1]); "
                  "print('casadi' in sys.modules, 'sympy' in sys.modules)")
    assert out.split() == ["False", "False"]


@pytest.mark.parametrize("name", list(QUERIES))
def test_cli_query_latency(name, load_factor):
    _run(_cli(QUERIES[name]))  # warm: byte-code caches
    wall, _ = _run(_cli(QUERIES[name]))
    assert wall <= SLACK * CLI_GOAL_S * load_factor, f"derive {name}: {wall:.2f} s (load factor {load_factor:.1f})"


def test_first_api_call_latency(load_factor):
    code = ("import time; t = time.perf_counter(); import derive; derive.jacobian([0.1, 0.2, 0.3, 0.4], frame='tool'); "
            "print(time.perf_counter() - t)")
    _run(code)
    first = float(_run(code)[1].split()[-1])
    assert first <= SLACK * FIRST_CALL_GOAL_S * load_factor, f"first call {first:.2f} s (load factor {load_factor:.1f})"
