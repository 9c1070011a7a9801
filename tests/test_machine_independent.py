"""generated/ and the notebooks are the same on another machine: regenerated under another
floating-point path (tests/other_machine.py: one-ulp libm noise, NumPy's SIMD dispatch and glibc's FMA
variants off, another OpenBLAS core), every committed file comes out byte-identical.

This is what a fresh clone on another CPU sees: a figure printed at its round-off, a sampled statistic
that a last-ulp change reclassifies, or a tie broken by round-off shows up here as a differing file.
"""

from __future__ import annotations

import difflib
import subprocess
import sys
from pathlib import Path

import pytest

from tests import other_machine
from derive.emit import notebooks as nbs
from derive.native.resources import is_build_product

REPO = Path(__file__).resolve().parent.parent
TIMEOUT_S = 900  # a hang guard (the report takes about a minute, a notebook under half a minute)


@pytest.fixture(scope="session")
def env(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    try:
        shim = other_machine.build_shim(tmp_path_factory.mktemp("fpnoise"))
    except RuntimeError as e:
        pytest.skip(str(e))
    return other_machine.environment(shim)


def _run(env: dict[str, str], *args: str) -> None:
    done = subprocess.run([sys.executable, str(Path(other_machine.__file__)), *args], env=env, cwd=REPO,
                          capture_output=True, text=True, timeout=TIMEOUT_S)
    assert done.returncode == 0, done.stderr[-3000:]


def _difference(committed: Path, fresh: Path, limit: int = 12) -> str:
    """The first differing lines of two text files (unified diff, long lines cut)."""
    a = committed.read_text(encoding="utf-8").splitlines()
    b = fresh.read_text(encoding="utf-8").splitlines()
    lines = [l[:300] for l in difflib.unified_diff(a, b, "committed", "other machine", n=0, lineterm="")]
    return "\n".join(lines[2:2 + limit])


def test_the_other_machine_computes_differently(env: dict[str, str]) -> None:
    """The check is not vacuous: under the environment NumPy's and CasADi's results do change."""
    probe = ("import hashlib, numpy as np, casadi as ca; x = np.linspace(0.1, 3.0, 1000); "
             "f = ca.Function('f', [s := ca.SX.sym('s')], [ca.sin(s) * ca.exp(s)]); "
             "print(hashlib.sha256(np.sin(x).tobytes()).hexdigest(), "
             "hashlib.sha256(np.array([float(f(v)) for v in x[:50]]).tobytes()).hexdigest(), repr(float(np.sin(x).sum())))")
    here = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout.split()
    there = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, check=True).stdout.split()
    assert here[0] != there[0], "NumPy's sin is unchanged under the other machine's environment"
    assert here[1] != there[1], "CasADi's sin/exp are unchanged under the other machine's environment"
    assert float(here[2]) == pytest.approx(float(there[2]), rel=1e-13)  # ... by round-off only


def test_generated_is_the_same_on_another_machine(env: dict[str, str], tmp_path: Path) -> None:
    _run(env, "report", str(tmp_path))
    fresh_root, committed_root = tmp_path / "generated", REPO / "generated"
    fresh = {p.relative_to(fresh_root) for p in fresh_root.rglob("*") if p.is_file()}
    committed = {p.relative_to(committed_root) for p in committed_root.rglob("*")
                 if p.is_file() and not is_build_product(p, committed_root)}
    assert fresh == committed, f"missing: {sorted(fresh - committed)}, extra: {sorted(committed - fresh)}"
    differ = [p for p in sorted(fresh) if (fresh_root / p).read_bytes() != (committed_root / p).read_bytes()]
    assert not differ, "differ on another machine (or stale: run `make all`): " + "; ".join(
        f"generated/{p}:\n{_difference(committed_root / p, fresh_root / p)}" for p in differ)


@pytest.mark.parametrize("name", [p.stem for p in nbs.sources()])
def test_notebook_is_the_same_on_another_machine(env: dict[str, str], tmp_path: Path, name: str) -> None:
    _run(env, "notebook", name, str(tmp_path))
    committed, fresh = nbs.NOTEBOOK_DIR / f"{name}.ipynb", tmp_path / f"{name}.ipynb"
    assert fresh.read_bytes() == committed.read_bytes(), (
        f"notebooks/{name}.ipynb differs on another machine (or is stale: run `make all`):\n"
        + _difference(committed, fresh))

