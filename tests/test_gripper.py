"""The gripper's opening angle against the finger joints, checked through the model's finger frames."""

from __future__ import annotations

import numpy as np
import pytest

import derive
from derive.numeric.gripper import opening_range


def _finger_directions(arm: str, theta_gu: float, theta_gd: float) -> tuple[np.ndarray, np.ndarray]:
    """Each finger's x axis (along the finger) in frame 4 after its joint turns by theta about the
    finger frame's own z axis: R_4F Rz(theta) e_x (the URDF's revolute joint on axis z)."""
    m = derive.load_model(arm)
    out = []
    for name, th in (("finger_upper", theta_gu), ("finger_lower", theta_gd)):
        r = np.array(m.frames[name].rotation)  # R_4X: its columns are the finger frame's axes in frame 4
        rz = np.array([[np.cos(th), -np.sin(th), 0], [np.sin(th), np.cos(th), 0], [0, 0, 1]])
        out.append(r @ rz @ np.array([1.0, 0.0, 0.0]))
    return out[0], out[1]


@pytest.mark.parametrize("opening", [0.0, 0.3, 1.2, np.pi, -0.5])
def test_opening_is_the_angle_between_the_fingers(arm, opening):
    gu, gd = derive.gripper_joints(opening, arm)
    u, d = _finger_directions(arm, gu, gd)
    m = derive.load_model(arm)
    tips = np.array(m.frames["finger_upper"].origin) - np.array(m.frames["finger_lower"].origin)
    angle = np.arccos(np.clip(u @ d, -1.0, 1.0))
    assert angle == pytest.approx(abs(opening), abs=1e-12)
    # a positive opening spreads the tips apart: the fingers' directions diverge along the line between them
    assert np.sign(np.round((u - d) @ tips, 12)) == np.sign(opening)
    assert derive.gripper_opening(gu, gd, arm) == pytest.approx(opening, abs=1e-15)


def test_opening_range_is_the_finger_limits(arm):
    m = derive.load_model(arm)
    lo, hi = opening_range(arm)
    assert (lo, hi) == pytest.approx((-2 * m.gripper_max[0], -2 * m.gripper_min[0]))
    for edge in (lo, hi):
        gu, gd = derive.gripper_joints(edge, arm)
        assert m.gripper_min[0] <= gu <= m.gripper_max[0] and m.gripper_min[1] <= gd <= m.gripper_max[1]


@pytest.mark.parametrize("bad", [np.nan, np.inf, 4.0, -1.0, "wide", None])
def test_bad_opening_is_refused(bad):
    with pytest.raises(ValueError, match="opening_rad"):
        derive.gripper_joints(bad)


def test_finger_angles_outside_their_limits_are_refused():
    with pytest.raises(ValueError, match="theta_gd"):
        derive.gripper_opening(0.0, 0.5)
    with pytest.raises(ValueError, match="theta_gu"):
        derive.gripper_opening(float("nan"), 0.0)
