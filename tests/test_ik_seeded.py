"""The seeded position IK (derive.ik.position): closed-form C seed + one NLP solve, against the multistart it
replaces (an independent route: other starts, IPOPT only), the two NLP solvers against each other, the C
search alone (closed_form_ik) against the NumPy model, and the model-object path (the shipped model
equal by content; another model, which the C does not know, through the multistart)."""

from __future__ import annotations


import numpy as np
import pytest

import derive
from derive.ik import position as ik
from derive.model.parse import DATA_FILE
from tests.conftest import random_q
from tests.ik_support import limits, position


def _targets_and_refs(arm: str, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    return position(random_q(arm, n, seed=seed), arm), random_q(arm, n, seed=seed + 1)


def test_seeded_matches_or_beats_the_multistart(arm):
    """Same secondary objective 1/2|q - q0|^2 within 1e-6 (or better) and the target reached in the limits."""
    lb, ub = limits(arm)
    targets, refs = _targets_and_refs(arm, 12, 40)
    model = derive.load_model(arm)
    for t, r in zip(targets, refs):
        fast = derive.solve_ik(t, arm, q0=r)
        slow = ik._solve_one(t, model, r, ik.POSITION_TOL, seed=None)  # the multistart alone
        assert fast.start == "closed-form" and fast.starts_tried == 1
        assert fast.success and np.linalg.norm(position(fast.q, arm) - t) <= 1e-8
        assert np.all(fast.q >= lb) and np.all(fast.q <= ub)
        assert fast.objective <= slow.objective + 1e-6
        assert np.isclose(fast.objective, 0.5 * np.sum((fast.q - r) ** 2), atol=1e-15)


def test_both_solvers_reach_the_same_solution(arm):
    targets, refs = _targets_and_refs(arm, 8, 50)
    for t, r in zip(targets, refs):
        a = derive.solve_ik(t, arm, q0=r, solver="ipopt")
        b = derive.solve_ik(t, arm, q0=r, solver="sqpmethod")
        assert a.success and b.success
        assert abs(a.objective - b.objective) <= 1e-6 and np.abs(a.q - b.q).max() <= 1e-4


@pytest.mark.parametrize("bad", ["SQP", "", None, 3])
def test_unknown_solver_is_refused(bad):
    with pytest.raises(ValueError, match="solver"):
        derive.solve_ik([0.2, 0.3, -0.3], solver=bad)


def test_closed_form_ik_reaches_by_the_numpy_model(arm):
    lb, ub = limits(arm)
    targets, refs = _targets_and_refs(arm, 200, 60)
    results = ik.closed_form_ik(targets, arm, q0=refs)
    q = np.array([r.q for r in results])
    assert all(r.success and r.status == "ADE_OK" and r.start == "closed-form-only" for r in results)
    assert np.linalg.norm(position(q, arm) - targets, axis=1).max() <= 1e-8
    assert np.all(q >= lb) and np.all(q <= ub)


def test_unreachable_target_falls_back_to_the_closest_configuration():
    r = derive.solve_ik([1.0, 1.0, 1.0])
    assert not r.success and r.start.startswith("closest:") and r.position_error_m > 0.5


def test_model_object_equal_to_the_shipped_one_is_seeded(tmp_path):
    copy = tmp_path / "model.toml"
    copy.write_bytes(DATA_FILE.read_bytes())
    model = derive.load_model("right", path=copy)
    t = position(random_q("right", 1, seed=70), "right")[0]
    r = derive.solve_ik(t, arm=model)
    assert r.success and r.start == "closed-form"
    assert np.array_equal(r.q, derive.solve_ik(t, "right").q)


def test_other_model_goes_through_the_multistart(tmp_path):
    """A recalibrated file (d3 1 mm longer): the compiled C does not know it, the multistart solves it on
    its own model, and the query functions follow that model too (SymPy route)."""
    other = tmp_path / "model.toml"
    text = DATA_FILE.read_text(encoding="utf-8")
    assert "d3 = 0.31623 " in text
    other.write_text(text.replace("d3 = 0.31623 ", "d3 = 0.31723 "), encoding="utf-8")
    model = derive.load_model("left", path=other)
    q_true = random_q("left", 1, seed=71)[0]
    t = derive.where(q_true, model)[:3, 3]
    assert np.linalg.norm(t - derive.where(q_true, "left")[:3, 3]) > 1e-4  # it is another model
    assert ik.closed_form_ik(t, model) is None
    r = derive.solve_ik(t, arm=model)
    assert r.success and r.start != "closed-form"
    assert np.linalg.norm(derive.where(r.q, model)[:3, 3] - t) <= 1e-8


def test_ik_file_by_the_compiled_search(tmp_path, capsys):
    from tests.ik_support import run_cli

    targets = position(random_q("left", 5, seed=80), "left")
    f = tmp_path / "t.txt"
    f.write_text("\n".join(" ".join(f"{v:.17g}" for v in row) for row in targets) + "\n")
    rc, out = run_cli(["ik", "--file", str(f)], capsys)
    assert rc == 0 and out.out.count("start closed-form-only") == 5
    rc, out = run_cli(["ik", "--file", str(f), "--polish"], capsys)
    assert rc == 0 and out.out.count("start closed-form,") == 5
