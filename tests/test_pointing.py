"""Pointing: the y_2 axis of frame 2 passes through the target, in every quadrant, for both solutions."""

import numpy as np
import pytest

import derive
from derive.symbolic import kinematics
from derive.numeric import api as numeric
from derive.symbolic.symbols import Q


def _frame2(arm):
    return numeric.compile_matrix(kinematics.base_transforms(arm)[1], Q, arm)


@pytest.mark.parametrize("solution", [1, 2])
def test_y2_axis_hits_target_in_all_quadrants(arm, solution):
    rng = np.random.default_rng(13)
    angle = rng.uniform(-np.pi, np.pi, 2000)
    radius = rng.uniform(0.15, 0.8, 2000)
    target = np.c_[radius * np.cos(angle), radius * np.sin(angle), rng.uniform(-0.6, 0.6, 2000)]
    pan_tilt = derive.point(target, arm, solution)
    q = np.c_[pan_tilt, np.zeros((2000, 2))]
    t02 = _frame2(arm)(*q.T)
    ray = target - t02[:, :3, 3]
    cos = np.einsum("ni,ni->n", ray, t02[:, :3, 1]) / np.linalg.norm(ray, axis=1)
    assert np.all(cos > 1 - 1e-15)  # angle below ~4e-8 rad, at every target
    assert np.all(np.abs(pan_tilt[:, 0]) <= np.pi)


def test_two_solutions_differ(arm):
    a = derive.point([0.3, 0.4, -0.2], arm, 1)
    b = derive.point([0.3, 0.4, -0.2], arm, 2)
    assert np.abs(a - b).max() > 0.1


def test_point_rejects_bad_input():
    with pytest.raises(ValueError, match="pan axis"):
        derive.point([0.01, 0.02, 0.5])
    with pytest.raises(ValueError, match="solution"):
        derive.point([0.3, 0.3, 0.0], solution=3)
    with pytest.raises(ValueError, match="shape"):
        derive.point([0.3, 0.3])
    with pytest.raises(ValueError, match="non-finite"):
        derive.point([0.3, np.nan, 0.0])
