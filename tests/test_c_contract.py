"""Regression tests of the C library's contract at the edges of its input domain, one per defect found
by the fuzzer (tests/fuzz, docs/testing.md), in both precisions and both arms:

- ade_ik with a finite but huge seed: the seed is clamped into the joint limits (no undefined float ->
  int conversion in the pan grid; the answer is the one of the clamped seed, bit for bit);
"""

from __future__ import annotations

import shutil
import subprocess

import numpy as np
import pytest

import derive
from derive.native import cbridge
from tests.ik_support import limits, position

OK, E_ARG, E_NONFINITE, E_UNREACHABLE = 0, 1, 2, 4
SENTINEL = 12345.0
PRECISIONS = ("double", "float")
#: the target of the fuzzer's report, left arm (base frame, m); the right arm's is its mirror (y -> -y)
TARGET = {"left": (-0.0758, -0.5127, -0.0231), "right": (-0.0758, 0.5127, -0.0231)}


@pytest.fixture(scope="module", params=PRECISIONS)
def lib(request) -> cbridge.CLib:
    return cbridge.CLib(request.param, fill=SENTINEL)


def _huge_seeds(dtype: type) -> np.ndarray:
    """Seeds (N, 4) rad far outside the limits: the report's pans, every joint huge, the largest finite
    values, and angles 2 pi beyond a limit."""
    big = float(np.finfo(dtype).max)
    rows = [[p, 0, 0, 0] for p in (5e9, -5e9, 3e9, -3e9, 1e19, -1e19, big, -big)]
    rows += [[big, -big, big, -big], [-big, big, -big, big], [1e30, 1e30, -1e30, 1e30]]
    rows += [[2 * np.pi + 0.1, 0, 0, 0], [0, np.pi + 0.05, 0, 0], [0, 0, 0, -7.0]]
    return np.array(rows, dtype=dtype)


def test_ik_huge_seed_is_clamped_to_the_limits(lib: cbridge.CLib, arm: str) -> None:
    """Any finite seed: ADE_OK for the reachable target of the report, q_out in the limits within
    ADE_IK_TOL_M, and exactly the answer of the seed clamped to the limits."""
    lo, hi = limits(arm)
    seeds = _huge_seeds(lib.dtype)
    targets = np.tile(np.array(TARGET[arm], dtype=lib.dtype), (len(seeds), 1))
    q, err, st = lib.ik(targets, seeds, arm)
    assert np.all(st == OK), st
    assert np.all((q >= lo.astype(lib.dtype)) & (q <= hi.astype(lib.dtype)))
    assert np.all(err <= (1e-9 if lib.precision == "double" else 1e-5))
    reach = np.linalg.norm(position(q.astype(float), arm) - targets.astype(float), axis=1)
    assert reach.max() <= (1e-9 if lib.precision == "double" else 1e-5)
    clamped = np.clip(seeds, lo.astype(lib.dtype), hi.astype(lib.dtype))
    q2, err2, st2 = lib.ik(targets, clamped, arm)
    assert np.array_equal(q, q2) and np.array_equal(err, err2) and np.array_equal(st, st2)


def test_ik_random_out_of_limit_seeds_equal_their_clamp(lib: cbridge.CLib, arm: str) -> None:
    """Log-uniform seed magnitudes up to 1e30 rad, random targets (reachable or not): the answer depends
    on the seed only through its clamp into the limits."""
    rng = np.random.default_rng(91)
    lo, hi = limits(arm)
    n = 400
    seeds = (rng.choice([-1.0, 1.0], (n, 4)) * 10.0 ** rng.uniform(-3, 30, (n, 4))).astype(lib.dtype)
    m = derive.load_model(arm)
    targets = np.concatenate([position(rng.uniform(m.q_min, m.q_max, (n // 2, 4)), arm),
                              rng.uniform(-0.8, 0.8, (n - n // 2, 3))]).astype(lib.dtype)
    a = lib.ik(targets, seeds, arm)
    b = lib.ik(targets, np.clip(seeds, lo.astype(lib.dtype), hi.astype(lib.dtype)), arm)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert np.all(np.isin(a[2], (OK, E_UNREACHABLE))) and np.all(np.isfinite(a[0])) and np.all(np.isfinite(a[1]))


def _sanitizer_cc() -> tuple[str, list[str]] | None:
    """A compiler with UBSan including float -> int overflow checks (gcc needs it named), or None."""
    for cc, flags in (("clang", ["-fsanitize=undefined", "-fsanitize=float-cast-overflow"]),
                      ("gcc", ["-fsanitize=undefined", "-fsanitize=float-cast-overflow"])):
        if shutil.which(cc):
            return cc, flags + ["-fno-sanitize-recover=all"]
    return None


IK_PROGRAM = r"""
#include <float.h>
#include <stdio.h>
#include "ade_arm.h"
#ifdef ADE_SINGLE_PRECISION
#define BIG FLT_MAX
#else
#define BIG DBL_MAX
#endif
int main(void)
{
    const ade_real pans[] = {(ade_real)5e9, (ade_real)-5e9, (ade_real)3e9, BIG, -BIG};
    int a, i, bad = 0;
    for (a = 0; a < 2; ++a) {
        const ade_real t[3] = {(ade_real)-0.0758, (ade_real)(a ? 0.5127 : -0.5127), (ade_real)-0.0231};
        for (i = 0; i < 5; ++i) {
            const ade_real s[4] = {pans[i], 0, 0, 0};
            ade_real q[4], e;
            bad += ade_ik(a ? ADE_RIGHT : ADE_LEFT, t, s, q, &e) != ADE_OK;
        }
    }
    printf("not ok: %d\n", bad);
    return bad != 0;
}
"""


@pytest.mark.parametrize("precision", PRECISIONS)
def test_ik_huge_seed_has_no_undefined_behaviour(tmp_path, precision: str) -> None:
    """The report's repro under UBSan (float -> int overflow included), aborting on the first finding."""
    found = _sanitizer_cc()
    if found is None:
        pytest.skip("no clang or gcc for a UBSan build")
    cc, flags = found
    src = tmp_path / "ik_huge_seed.c"
    src.write_text(IK_PROGRAM)
    exe = tmp_path / "ik_huge_seed"
    defs = ["-DADE_SINGLE_PRECISION"] if precision == "float" else []
    units = [str(p) for p in sorted(cbridge.GENERATED_C.glob("ade_*.c"))]
    build = subprocess.run([cc, "-O1", "-g", *flags, *defs, "-I", str(cbridge.GENERATED_C), str(src), *units,
                            "-o", str(exe), "-lm"], capture_output=True, text=True)
    if build.returncode != 0 and "sanitize" in build.stderr:
        pytest.skip(f"{cc} cannot link UBSan here: {build.stderr[-200:]}")
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and "runtime error" not in run.stderr, run.stdout + run.stderr
