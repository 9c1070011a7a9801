"""Instructions per call of ade_ik on the emulated Cortex-M4F (QEMU mps2-an386, -icount shift=5,
SysTick; tests/firmware/icount.c): the float library's tracking IK fits a 1 kHz control loop.

A 168 MHz M4F has 168k cycles per millisecond for everything; the budget for one tracking IK call
(seed = the previous answer's neighbourhood: q_true + 0.01 rad on every joint) is 20k instructions.
Instruction counts are a lower bound on cycles (QEMU models no pipeline, wait states or FPU latency).
The full table: `.venv/bin/python tests/firmware/fwbuild.py icount`.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "firmware"))
from fwtest import fwbuild, require_library, require_toolchain  # noqa: E402

TRACKING_IK_BUDGET = 20_000  # instructions per call, float build, mean over the icount.c calls


@pytest.fixture(scope="module", params=fwbuild.OPTS)
def counts(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[float, float]]:
    require_toolchain()
    require_library()
    out = tmp_path_factory.mktemp(f"icount{request.param}")
    return fwbuild.count_instructions(out, fwbuild.compile_library(out, "float", request.param))


def test_every_function_is_counted(counts) -> None:
    """The counter works: every public function ran, and a call costs instructions (a broken SysTick
    reading gives zeros)."""
    for name in ("ade_fk", "ade_where", "ade_jacobian", "ade_gravity", "ade_ik_random", "ade_ik_tracking"):
        assert name in counts, f"{name} missing from {sorted(counts)}"
        assert counts[name][0] > 50, f"{name}: {counts[name]} instructions per call"


def test_tracking_ik_fits_a_1khz_loop(counts) -> None:
    mean, worst = counts["ade_ik_tracking"]
    assert mean <= TRACKING_IK_BUDGET, f"tracking ade_ik: {mean:,.0f} (max {worst:,.0f}) instructions per call"


def test_ik_is_the_costly_call(counts) -> None:
    """An independent sanity check of the counts: an IK (a search over many FK-sized evaluations) costs
    more than ten forward kinematics."""
    assert counts["ade_ik_random"][0] > 10 * counts["ade_fk"][0]
