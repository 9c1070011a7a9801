"""The libFuzzer harnesses of every public C function (tests/fuzz/fuzz_ade.c, docs/testing.md), in double and
in float, under AddressSanitizer and UBSan: each harness runs RUNS executions from the committed corpus
and the regression inputs of past findings; a crash or a breach of the contract fails the test with
the finding. One test per harness, so pytest-xdist spreads them (the slowest first: ade_ik, then the trajectory
planner's and the controller's); the executions and time of each are listed at the end of the run. FUZZ_VARIANTS (comma
separated, default "double,float") adds the firmware's float -Os build ("float-Os"), which `make fuzz`
always runs.

Skipped, naming the packages, where clang or its libFuzzer runtime is missing; with CI=true that is a
failure (CI installs them: .ci/run)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "fuzz"))
import fuzz  # noqa: E402

#: executions per harness (libFuzzer -runs): the CI bound
RUNS = 200_000
#: the variants run here (CI's time budget: the three ade_ik harnesses alone take as long as all others)
VARIANTS = os.environ.get("FUZZ_VARIANTS", "double,float").split(",")
HARNESSES = fuzz.harnesses(VARIANTS)
#: the slow harnesses first (ade_ik; then the planner's, 1-2 ms per execution under the sanitizers), so
#: pytest-xdist does not leave one for last
SLOW = ("ik/", "traj_plan/", "traj_sample/", "ctrl_step/")
ORDER = sorted(HARNESSES, key=lambda h: (next((k for k, s in enumerate(SLOW) if h.startswith(s)), len(SLOW)),
                                         HARNESSES.index(h)))


@pytest.fixture(scope="session")
def fuzz_bins() -> Path:
    cc = fuzz.find_clang()
    if cc is None:
        why = "clang with libFuzzer not found (Debian: apt-get install clang libclang-rt-14-dev)"
        if os.environ.get("CI") == "true":
            pytest.fail(why)
        pytest.skip(why)
    # one build for every xdist worker (fuzz.build locks the directory), keyed by the sources and flags
    return fuzz.build(fuzz.cache_dir(cc), cc=cc, only=HARNESSES)


@pytest.mark.parametrize("harness", ORDER)
def test_fuzz_harness(fuzz_bins: Path, harness: str, tmp_path: Path, record_property) -> None:
    rc, executed, out = fuzz.run_one(fuzz_bins, harness, runs=RUNS, work=tmp_path / "work",
                                     crashes=tmp_path / "crashes")
    record_property("fuzz_executions", executed)  # listed at the end of the run (tests/conftest.py)
    crashes = sorted(str(p) for p in (tmp_path / "crashes").glob("*"))
    assert rc == 0, f"{harness} after {executed} executions (input: {crashes}):\n{fuzz._finding(out)}"
    assert executed >= RUNS, f"{harness}: {executed} executions < {RUNS}"


def test_every_public_function_has_a_harness() -> None:
    """The harness list is the header's list of public functions."""
    import re

    header = (fuzz.LIB_DIR / "ade_arm.h").read_text()
    public = set(re.findall(r"^ade_status ade_(\w+)\(", header, flags=re.M))
    assert public == set(fuzz.FUNCTIONS)
    source = fuzz.HARNESS.read_text()
    assert all(f'{{"{f}", fuzz_{f}}}' in source for f in fuzz.FUNCTIONS)
