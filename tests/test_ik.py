"""Position IK (derive.ik.position: solve_ik, solve_ik_batch), checked with the NumPy model (derive.where,
derive.jacobian: an evaluation route independent of the CasADi functions the solver uses)."""

import numpy as np
import pytest

import derive
from derive.ik import position as ik
from tests.conftest import random_q
from tests.ik_support import limits, position, run_cli


def test_round_trip_reachable_targets(arm):
    lb, ub = limits(arm)
    q_true = random_q(arm, 50, seed=11)
    targets = position(q_true, arm)
    results = ik.solve_ik_batch(targets, arm)
    q = np.array([r.q for r in results])
    assert all(r.success for r in results)
    assert np.linalg.norm(position(q, arm) - targets, axis=1).max() <= 1e-8
    assert np.all(q >= lb) and np.all(q <= ub)
    errors = np.array([r.position_error_m for r in results])
    assert np.allclose(errors, np.linalg.norm(position(q, arm) - targets, axis=1), atol=1e-15)


def test_single_target_equals_batch_row(arm):
    targets = position(random_q(arm, 3, seed=12), arm)
    batch = derive.solve_ik(targets, arm)
    for t, b in zip(targets, batch):
        assert np.array_equal(derive.solve_ik(t, arm).q, b.q)


def test_q0_that_reaches_is_returned(arm):
    """The secondary objective 1/2|q - q0|^2 is zero at q0 itself when q0 reaches the target."""
    for q0 in random_q(arm, 5, seed=13):
        r = derive.solve_ik(position(q0, arm), arm, q0=q0)
        assert r.success and np.abs(r.q - q0).max() < 1e-6 and r.start == "closed-form"


def test_solution_is_stationary_for_the_secondary_objective(arm):
    """First-order optimality on the solution family: q - q_ref has no component along the null space
    of the 3x4 position Jacobian (unless a joint sits on a limit)."""
    lb, ub = limits(arm)
    checked = 0
    for q_true in random_q(arm, 20, seed=14):
        r = derive.solve_ik(position(q_true, arm), arm)
        if np.any(np.isclose(r.q, lb, atol=1e-7) | np.isclose(r.q, ub, atol=1e-7)):
            continue
        jp = derive.jacobian(r.q, arm)[:3]
        null = np.linalg.svd(jp)[2][3]
        assert abs(null @ (r.q - np.array(ik.REST_POSTURE))) < 1e-6
        checked += 1
    assert checked >= 5


def test_rest_posture_is_inside_limits(arm):
    lb, ub = limits(arm)
    assert np.all(np.array(ik.REST_POSTURE) >= lb) and np.all(np.array(ik.REST_POSTURE) <= ub)


def _reach_bound(arm):
    """An upper bound of |p_T| (triangle inequality over the fixed offsets of the chain), m."""
    m = derive.load_model(arm)
    d = m.distances
    return abs(d["d2"]) + abs(d["d3"]) + abs(d["a3"]) + abs(d["d4"]) + np.linalg.norm(m.frames["tool"].origin)


@pytest.mark.parametrize("target", [(1.0, 1.0, 1.0), (0.0, 0.0, 0.0), (0.0, 0.0, -0.9)])
def test_unreachable_targets_are_recognised(arm, target):
    t = np.array(target)
    r = derive.solve_ik(t, arm)
    assert not r.success
    reached = position(r.q, arm)
    assert np.isclose(r.position_error_m, np.linalg.norm(reached - t), atol=1e-12)
    lb, ub = limits(arm)
    assert np.all(r.q >= lb) and np.all(r.q <= ub)
    # the closest configuration is at least as close as the best of a dense random sample
    sample = position(random_q(arm, 20000, seed=15), arm)
    assert r.position_error_m <= np.linalg.norm(sample - t, axis=1).min() + 1e-9
    assert r.position_error_m >= np.linalg.norm(t) - _reach_bound(arm) - 1e-12


def test_bad_input():
    for bad in ([0.1, np.nan, 0.2], [np.inf, 0, 0], [0.1, 0.2], [[0.1, 0.2, 0.3, 0.4]], "abc"):
        with pytest.raises(ValueError):
            derive.solve_ik(bad)
    with pytest.raises(ValueError, match="q0"):
        derive.solve_ik([0.2, 0.3, -0.3], q0=[0, 0, 0])
    with pytest.raises(ValueError, match="q0"):
        derive.solve_ik([0.2, 0.3, -0.3], q0=[0, 0, np.nan, 0])
    with pytest.raises(ValueError, match="arm"):
        derive.solve_ik([0.2, 0.3, -0.3], arm="middle")
    with pytest.raises(ValueError, match="q0"):
        ik.solve_ik_batch(np.zeros((3, 3)), q0=np.zeros((2, 4)))


def test_result_is_json_ready():
    import json

    d = derive.solve_ik([0.2, 0.3, -0.3]).to_dict()
    assert json.loads(json.dumps(d))["success"] is True and len(d["q"]) == 4


# --- CLI ----------------------------------------------------------------------------------------------


def test_cli_ik(capsys):
    import json

    q = np.array([0.2, 0.5, 0.1, 0.7])
    target = position(q, "right")
    rc, out = run_cli(["ik", *map(str, target), "--arm", "right", "--json"], capsys)
    d = json.loads(out.out)
    assert rc == 0 and d["success"] and d["arm"] == "right"
    assert np.linalg.norm(position(np.array(d["q"]), "right") - target) <= 1e-8
    rc, out = run_cli(["ik", "1", "1", "1"], capsys)
    assert rc == 1 and "UNREACHABLE" in out.out
    rc, out = run_cli(["ik", "0.1", "nan", "0"], capsys)
    assert rc == 2 and "not a finite number: 'nan'" in out.err
    rc, out = run_cli(["ik", *map(str, target), "--arm", "right", "--q0", *map(str, q)], capsys)
    assert rc == 0 and "start closed-form" in out.out


def test_cli_ik_batch_file(tmp_path, capsys):
    import json

    targets = position(random_q("left", 3, seed=41), "left")
    f = tmp_path / "targets.txt"
    np.savetxt(f, targets)
    rc, out = run_cli(["ik", "--file", str(f), "--json"], capsys)
    rows = json.loads(out.out)
    assert rc == 0 and len(rows) == 3 and all(r["success"] for r in rows)

