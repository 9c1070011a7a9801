"""Tool pointing (derive.ik.tool_pointing), checked with the NumPy model (derive.where: an evaluation
route independent of the CasADi functions the solver uses)."""

import numpy as np
import pytest

import derive
from derive.ik import tool_pointing
from tests.ik_support import pointable_targets, run_cli


def test_tool_points_at_far_targets(arm):
    for target in pointable_targets(arm, 15, seed=31):
        r = tool_pointing.point_tool(target, arm)
        t = derive.where(r.q, arm)
        ray = target - t[:3, 3]
        angle = np.arctan2(np.linalg.norm(np.cross(t[:3, 0], ray)), t[:3, 0] @ ray)
        assert r.success and angle <= 1e-6 and np.isclose(angle, r.angular_error_rad, atol=1e-9)
        assert r.q[2] == 0.0 and r.q[3] == 0.0
        assert r.document_error_rad > 1e-3  # the document's y_2 pointing misses by the offsets


def test_tool_pointing_with_a_bent_elbow(arm):
    target = np.array([0.5, 0.4 if arm == "left" else -0.4, -0.8])
    r = tool_pointing.point_tool(target, arm, roll=0.3, elbow=0.5)
    assert r.success and r.q[2] == 0.3 and r.q[3] == 0.5
    assert tool_pointing.pointing_error(r.q, target, arm) <= 1e-6


def test_tool_pointing_bad_input():
    with pytest.raises(ValueError, match="elbow"):
        tool_pointing.point_tool([0.5, 0.5, -0.5], elbow=3.0)
    with pytest.raises(ValueError, match="non-finite"):
        tool_pointing.point_tool([0.5, np.nan, -0.5])
    with pytest.raises(ValueError, match="solution"):
        tool_pointing.point_tool([0.5, 0.5, -0.5], solution=3)


def test_tool_pointing_near_the_pan_axis(arm):
    """Within |d2| of the pan axis the document's pointing has no solution; the full model may."""
    target = np.array([0.0, 0.01, -0.9])
    with pytest.raises(ValueError, match="pan axis"):
        derive.point(target, arm)
    r = tool_pointing.point_tool(target, arm)
    assert r.start.removeprefix("closest:").startswith("grid") and np.isnan(r.document_error_rad)
    assert np.isclose(r.angular_error_rad, tool_pointing.pointing_error(r.q, target, arm), atol=1e-12)
    assert r.success == (r.angular_error_rad <= 1e-6)


def test_cli_point(capsys):
    import json

    target = pointable_targets("left", 1, seed=42)[0]
    rc, out = run_cli(["point", *map(str, target), "--tool", "--json"], capsys)
    d = json.loads(out.out)
    assert rc == 0 and d["success"] and d["angular_error_rad"] <= 1e-6
    rc, out = run_cli(["point", *map(str, target)], capsys)
    assert rc == 0 and "solution 1" in out.out and "solution 2" in out.out
