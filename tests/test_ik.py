"""Position IK, SOLVE and tool pointing (derive.ik), checked with the NumPy model (derive.where,
derive.jacobian: an evaluation route independent of the CasADi functions the solvers use)."""

import numpy as np
import pytest

import derive
from derive import ik
from tests.conftest import random_q


def _limits(arm):
    m = derive.load_model(arm)
    return np.array(m.q_min), np.array(m.q_max)


def _position(q, arm):
    return derive.where(q, arm)[..., :3, 3]


def test_round_trip_reachable_targets(arm):
    lb, ub = _limits(arm)
    q_true = random_q(arm, 50, seed=11)
    targets = _position(q_true, arm)
    results = ik.solve_ik_batch(targets, arm)
    q = np.array([r.q for r in results])
    assert all(r.success for r in results)
    assert np.linalg.norm(_position(q, arm) - targets, axis=1).max() <= 1e-8
    assert np.all(q >= lb) and np.all(q <= ub)
    errors = np.array([r.position_error_m for r in results])
    assert np.allclose(errors, np.linalg.norm(_position(q, arm) - targets, axis=1), atol=1e-15)


def test_single_target_equals_batch_row(arm):
    targets = _position(random_q(arm, 3, seed=12), arm)
    batch = derive.solve_ik(targets, arm)
    for t, b in zip(targets, batch):
        assert np.array_equal(derive.solve_ik(t, arm).q, b.q)


def test_q0_that_reaches_is_returned(arm):
    """The secondary objective 1/2|q - q0|^2 is zero at q0 itself when q0 reaches the target."""
    for q0 in random_q(arm, 5, seed=13):
        r = derive.solve_ik(_position(q0, arm), arm, q0=q0)
        assert r.success and np.abs(r.q - q0).max() < 1e-6 and r.start == "q0"


def test_solution_is_stationary_for_the_secondary_objective(arm):
    """First-order optimality on the solution family: q - q_ref has no component along the null space
    of the 3x4 position Jacobian (unless a joint sits on a limit)."""
    lb, ub = _limits(arm)
    checked = 0
    for q_true in random_q(arm, 20, seed=14):
        r = derive.solve_ik(_position(q_true, arm), arm)
        if np.any(np.isclose(r.q, lb, atol=1e-7) | np.isclose(r.q, ub, atol=1e-7)):
            continue
        jp = derive.jacobian(r.q, arm)[:3]
        null = np.linalg.svd(jp)[2][3]
        assert abs(null @ (r.q - np.array(ik.REST_POSTURE))) < 1e-6
        checked += 1
    assert checked >= 5


def test_rest_posture_is_inside_limits(arm):
    lb, ub = _limits(arm)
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
    reached = _position(r.q, arm)
    assert np.isclose(r.position_error_m, np.linalg.norm(reached - t), atol=1e-12)
    lb, ub = _limits(arm)
    assert np.all(r.q >= lb) and np.all(r.q <= ub)
    # the closest configuration is at least as close as the best of a dense random sample
    sample = _position(random_q(arm, 20000, seed=15), arm)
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


# --- SOLVE ---------------------------------------------------------------------------------------


def test_solve_recovers_attainable_poses(arm):
    for q_true in random_q(arm, 12, seed=21):
        t_goal = derive.where(q_true, arm)
        r = derive.solve(t_goal, arm)
        assert r.attainable
        assert r.position_error_m <= 1e-8 and r.orientation_error_rad <= 1e-8
        t = derive.where(r.q, arm)
        assert np.abs(t - t_goal).max() < 1e-8


def test_solve_unattainable_pose_is_a_compromise(arm):
    """A pose with the tool origin reachable but an orientation the arm cannot take: not attainable,
    and SOLVE's cost is no worse than the position-IK solution's (a feasible point of the same problem)."""
    t_goal = np.eye(4)
    t_goal[:3, 3] = _position(np.array([0.3, 0.6, 0.2, 0.8]), arm)
    r = derive.solve(t_goal, arm)
    assert not r.attainable and r.orientation_error_rad > 1e-3
    q_ik = derive.solve_ik(t_goal[:3, 3], arm).q
    t_ik = derive.where(q_ik, arm)
    w_p, w_r = r.weights
    cost_ik = w_p * np.sum((t_ik[:3, 3] - t_goal[:3, 3]) ** 2) + w_r * (3 - np.trace(t_goal[:3, :3].T @ t_ik[:3, :3]))
    assert r.cost <= cost_ik + 1e-12
    t = derive.where(r.q, arm)
    assert np.isclose(r.position_error_m, np.linalg.norm(t[:3, 3] - t_goal[:3, 3]), atol=1e-12)
    cos_angle = (np.trace(t_goal[:3, :3].T @ t[:3, :3]) - 1) / 2
    assert np.isclose(np.cos(r.orientation_error_rad), cos_angle, atol=1e-9)


def test_solve_weights_trade_position_for_orientation():
    t_goal = np.eye(4)
    t_goal[:3, 3] = _position(np.array([0.3, 0.6, 0.2, 0.8]), "left")
    heavy_r = derive.solve(t_goal, weights=(1.0, 100.0))
    heavy_p = derive.solve(t_goal, weights=(100.0, 1e-4))
    assert heavy_r.orientation_error_rad < heavy_p.orientation_error_rad
    assert heavy_p.position_error_m < heavy_r.position_error_m


def test_solve_bad_input():
    with pytest.raises(ValueError, match="4, 4"):
        derive.solve(np.eye(3))
    with pytest.raises(ValueError, match="non-finite"):
        derive.solve(np.full((4, 4), np.nan))
    bad = np.eye(4)
    bad[0, 0] = 2.0
    with pytest.raises(ValueError, match="rotation"):
        derive.solve(bad)
    with pytest.raises(ValueError, match="weights"):
        derive.solve(np.eye(4), weights=(1.0, -1.0))


# --- tool pointing ---------------------------------------------------------------------------------


def _pointable_targets(arm, n, seed):
    """Targets on the +x_T ray of random straight-arm postures, 0.3 to 1.5 m from the tool origin."""
    rng = np.random.default_rng(seed)
    lb, ub = _limits(arm)
    pan_tilt = rng.uniform(lb[:2] + 0.05, ub[:2] - 0.05, (n, 2))
    t = derive.where(np.c_[pan_tilt, np.zeros((n, 2))], arm)
    return t[:, :3, 3] + rng.uniform(0.3, 1.5, (n, 1)) * t[:, :3, 0]


def test_tool_points_at_far_targets(arm):
    for target in _pointable_targets(arm, 15, seed=31):
        r = ik.point_tool(target, arm)
        t = derive.where(r.q, arm)
        ray = target - t[:3, 3]
        angle = np.arctan2(np.linalg.norm(np.cross(t[:3, 0], ray)), t[:3, 0] @ ray)
        assert r.success and angle <= 1e-6 and np.isclose(angle, r.angular_error_rad, atol=1e-9)
        assert r.q[2] == 0.0 and r.q[3] == 0.0
        assert r.document_error_rad > 1e-3  # the document's y_2 pointing misses by the offsets


def test_tool_pointing_with_a_bent_elbow(arm):
    target = np.array([0.5, 0.4 if arm == "left" else -0.4, -0.8])
    r = ik.point_tool(target, arm, roll=0.3, elbow=0.5)
    assert r.success and r.q[2] == 0.3 and r.q[3] == 0.5
    assert ik.pointing_error(r.q, target, arm) <= 1e-6


def test_tool_pointing_bad_input():
    with pytest.raises(ValueError, match="elbow"):
        ik.point_tool([0.5, 0.5, -0.5], elbow=3.0)
    with pytest.raises(ValueError, match="non-finite"):
        ik.point_tool([0.5, np.nan, -0.5])
    with pytest.raises(ValueError, match="solution"):
        ik.point_tool([0.5, 0.5, -0.5], solution=3)


def test_tool_pointing_near_the_pan_axis(arm):
    """Within |d2| of the pan axis the document's pointing has no solution; the full model may."""
    target = np.array([0.0, 0.01, -0.9])
    with pytest.raises(ValueError, match="pan axis"):
        derive.point(target, arm)
    r = ik.point_tool(target, arm)
    assert r.start.removeprefix("closest:").startswith("grid") and np.isnan(r.document_error_rad)
    assert np.isclose(r.angular_error_rad, ik.pointing_error(r.q, target, arm), atol=1e-12)
    assert r.success == (r.angular_error_rad <= 1e-6)


# --- CLI ----------------------------------------------------------------------------------------------


def _cli(argv, capsys):
    from derive.cli import main

    rc = main(argv)
    return rc, capsys.readouterr()


def test_cli_ik(capsys):
    import json

    q = np.array([0.2, 0.5, 0.1, 0.7])
    target = _position(q, "right")
    rc, out = _cli(["ik", *map(str, target), "--arm", "right", "--json"], capsys)
    d = json.loads(out.out)
    assert rc == 0 and d["success"] and d["arm"] == "right"
    assert np.linalg.norm(_position(np.array(d["q"]), "right") - target) <= 1e-8
    rc, out = _cli(["ik", "1", "1", "1"], capsys)
    assert rc == 1 and "UNREACHABLE" in out.out
    rc, out = _cli(["ik", "0.1", "nan", "0"], capsys)
    assert rc == 2 and "non-finite" in out.err
    rc, out = _cli(["ik", *map(str, target), "--arm", "right", "--q0", *map(str, q)], capsys)
    assert rc == 0 and "start q0" in out.out


def test_cli_ik_batch_file(tmp_path, capsys):
    import json

    targets = _position(random_q("left", 3, seed=41), "left")
    f = tmp_path / "targets.txt"
    np.savetxt(f, targets)
    rc, out = _cli(["ik", "--file", str(f), "--json"], capsys)
    rows = json.loads(out.out)
    assert rc == 0 and len(rows) == 3 and all(r["success"] for r in rows)


def test_cli_solve_and_point(tmp_path, capsys):
    import json

    t_goal = derive.where(np.array([0.3, 0.4, -0.2, 0.5]), "left")
    rc, out = _cli(["solve", *map(str, t_goal.ravel()), "--json"], capsys)
    assert rc == 0 and json.loads(out.out)["attainable"]
    f = tmp_path / "pose.json"
    f.write_text(json.dumps(t_goal.tolist()))
    rc, out = _cli(["solve", "--file", str(f)], capsys)
    assert rc == 0 and "attainable" in out.out
    rc, out = _cli(["solve", "1", "2", "3"], capsys)
    assert rc == 2 and "16 numbers" in out.err
    target = _pointable_targets("left", 1, seed=42)[0]
    rc, out = _cli(["point", *map(str, target), "--tool", "--json"], capsys)
    d = json.loads(out.out)
    assert rc == 0 and d["success"] and d["angular_error_rad"] <= 1e-6
    rc, out = _cli(["point", *map(str, target)], capsys)
    assert rc == 0 and "solution 1" in out.out and "solution 2" in out.out
