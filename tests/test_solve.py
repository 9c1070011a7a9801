"""Craig's SOLVE (derive.solve), checked with the NumPy model (derive.where: an evaluation route
independent of the CasADi functions the solver uses)."""

import numpy as np
import pytest

import derive
from tests.conftest import random_q
from tests.ik_support import position, run_cli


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
    t_goal[:3, 3] = position(np.array([0.3, 0.6, 0.2, 0.8]), arm)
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
    t_goal[:3, 3] = position(np.array([0.3, 0.6, 0.2, 0.8]), "left")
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


def test_cli_solve(capsys, tmp_path):
    import json

    t_goal = derive.where(np.array([0.3, 0.4, -0.2, 0.5]), "left")
    rc, out = run_cli(["solve", *map(str, t_goal.ravel()), "--json"], capsys)
    assert rc == 0 and json.loads(out.out)["attainable"]
    f = tmp_path / "pose.json"
    f.write_text(json.dumps(t_goal.tolist()))
    rc, out = run_cli(["solve", "--file", str(f)], capsys)
    assert rc == 0 and "attainable" in out.out
    rc, out = run_cli(["solve", "1", "2", "3"], capsys)
    assert rc == 2 and "16 numbers" in out.err
