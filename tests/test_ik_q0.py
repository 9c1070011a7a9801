"""The seed semantics of the Python and CLI IK routes: q0 is clamped to the joint limits (as ade_ik
clamps its seed, docs/c-ik.md), so any finite q0 gives a finite objective, with no NumPy or CasADi
warning, and a q0 within the limits is used as given."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

import derive
from derive.cli import main
from derive.ik.position import closed_form_ik
from tests.ik_support import limits

#: the fuzzer's report: a reachable target and a seed pan of -1.79e308 rad
TARGET = (-0.0758, -0.5127, -0.0231)
HUGE = [[-1.79e308, 0, 0, 0], [1.79e308, -1e300, 1e300, 5.0], [5e9, 0, 0, 0], [0, 7.0, 0, -7.0]]


@pytest.mark.parametrize("q0", HUGE)
def test_solve_ik_clamps_q0(q0: list[float], capfd) -> None:
    lo, hi = limits("left")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a NumPy overflow warning fails the test
        r = derive.solve_ik(TARGET, "left", q0=q0)
    assert r.success and np.isfinite(r.objective)
    assert np.array_equal(r.q_ref, np.clip(q0, lo, hi))
    assert np.isclose(r.objective, 0.5 * np.sum((r.q - r.q_ref) ** 2), atol=1e-12)
    assert capfd.readouterr().err == ""  # no CasADi warning either


def test_in_limit_q0_is_used_as_given() -> None:
    q0 = np.array([0.3, 0.2, -0.4, 0.5])
    r = derive.solve_ik(TARGET, "left", q0=q0)
    assert np.array_equal(r.q_ref, q0)
    (fast,) = closed_form_ik([TARGET], "left", q0=q0)
    assert np.array_equal(fast.q_ref, q0)


def test_batch_routes_clamp_per_row() -> None:
    lo, hi = limits("right")
    q0 = np.array([[1e300, 0, 0, 0], [0.1, 0.2, 0.3, 0.4]])
    targets = np.array([[-0.0758, 0.5127, -0.0231]] * 2)
    for results in (derive.solve_ik(targets, "right", q0=q0), closed_form_ik(targets, "right", q0=q0)):
        assert all(r.success and np.isfinite(r.objective) for r in results)
        assert np.array_equal(np.array([r.q_ref for r in results]), np.clip(q0, lo, hi))


@pytest.mark.parametrize("route", [[], ["--file"]])
def test_cli_huge_q0_answers_finitely(route: list[str], tmp_path, capfd) -> None:
    """`derive ik -0.0758 -0.5127 -0.0231 --q0 ' -1.79e308' 0 0 0 --json`: exit 0, valid JSON (no Infinity),
    nothing on stderr."""
    if route:
        f = tmp_path / "t.txt"
        f.write_text(" ".join(map(str, TARGET)) + "\n")
        argv = ["ik", "--file", str(f)]
    else:
        argv = ["ik", *map(str, TARGET)]
    code = main([*argv, "--q0", " -1.79e308", "0", "0", "0", "--json"])
    out, err = capfd.readouterr()
    assert code == 0 and err == ""
    assert "Infinity" not in out and "NaN" not in out
    d = json.loads(out)
    d = d[0] if route else d
    assert d["success"] and d["q_ref"][0] == limits("left")[0][0] and np.isfinite(d["objective"])
