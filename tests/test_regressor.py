"""The gravity regressor and its base parameters (derive.symbolic.regressor), against the gravity
torque computed by the independent routes of derive.symbolic.gravity / derive.numeric.api."""

import dataclasses

import numpy as np
import pytest

from derive.calibrate.fit import base_regressor
from derive.model.parse import Body
from derive.numeric.api import gravity_torque
from derive.symbolic.arms import load_model
from derive.symbolic.regressor import base_parameters, base_values
from tests.conftest import random_q


def test_regressor_times_base_values_is_the_gravity_torque(arm):
    q = random_q(arm, 60, seed=21)
    np.testing.assert_allclose(base_regressor(arm, q) @ base_values(arm), gravity_torque(q, arm), atol=1e-12)


def test_payload_folds_into_the_base_parameters(arm):
    q = random_q(arm, 30, seed=22)
    np.testing.assert_allclose(base_regressor(arm, q) @ base_values(arm, 0.7), gravity_torque(q, arm, 0.7), atol=1e-12)


def test_base_regressor_has_full_column_rank(arm):
    y = base_regressor(arm, random_q(arm, 80, seed=23)).reshape(-1, len(base_parameters(arm).names))
    assert np.linalg.matrix_rank(y) == y.shape[1]


def _moved(model, changes: dict[str, tuple[float, tuple[float, float, float]]]):
    bodies = dict(model.bodies)
    for name, (mass, com) in changes.items():
        b = bodies[name]
        bodies[name] = Body(b.name, b.frame, mass, com, b.inertia)
    return dataclasses.replace(model, bodies=bodies)


def test_a_change_outside_the_base_parameters_changes_no_torque():
    """Moving the pan link, or the tilt link's mass and COM z, changes no static torque (they are not
    in any base parameter); moving the forearm's COM x does."""
    m = load_model("left")
    tilt, fore = m.bodies["tilt"], m.bodies["forearm_with_gripper"]
    q = random_q("left", 20, seed=24)
    same = _moved(m, {"pan": (2.0, (0.1, -0.2, 0.3)), "tilt": (tilt.mass * 1.3, (tilt.com[0] / 1.3, tilt.com[1] / 1.3, 0.2))})
    np.testing.assert_allclose(gravity_torque(q, same), gravity_torque(q, m), atol=1e-12)
    other = _moved(m, {"forearm_with_gripper": (fore.mass, (fore.com[0] + 0.01, fore.com[1], fore.com[2]))})
    assert np.max(np.abs(gravity_torque(q, other) - gravity_torque(q, m))) > 1e-3
    assert {s.name for s in base_parameters("left").unidentifiable} == {
        "m_pan", "mc_pan_x", "mc_pan_y", "mc_pan_z", "m_tilt", "mc_tilt_z"}


@pytest.mark.parametrize("arm_name", ["left", "right"])
def test_base_parameters_are_stated_symbolically(arm_name):
    bp = base_parameters(arm_name)
    assert len(bp.names) == len(bp.expressions) == bp.regressor.shape[1]
    for e, p in zip(bp.expressions, bp.independent):
        assert e.coeff(p) == 1  # each reads "its leading parameter + what it absorbs"


def test_normalized_condition_is_numpys_condition_of_the_unit_column_matrix():
    """derive.calibrate.fit.normalized_condition (QR, then the SVD of R) against NumPy's 2-norm
    condition number of the same matrix with its columns scaled to unit norm (an SVD of the whole)."""
    from derive.calibrate.fit import normalized_condition

    rng = np.random.default_rng(8)
    for cond in (1.0, 10.0, 1e3, 1e6):
        u, _ = np.linalg.qr(rng.normal(size=(40, 5)))
        v, _ = np.linalg.qr(rng.normal(size=(5, 5)))
        a = u @ np.diag(np.geomspace(1.0, 1.0 / cond, 5)) @ v.T * rng.uniform(0.1, 10.0, 5)  # columns of any scale
        want = np.linalg.cond(a / np.linalg.norm(a, axis=0))
        assert normalized_condition(a) == pytest.approx(want, rel=1e-9)
    a = rng.normal(size=(40, 5))
    a[:, 4] = a[:, 0] - 2 * a[:, 1]  # rank 4
    assert normalized_condition(a) == float("inf")
    assert normalized_condition(rng.normal(size=(3, 5))) == float("inf")  # fewer rows than columns


def test_per_joint_rms_ignores_the_missing_cells():
    """derive.calibrate.analysis._rms: per column, the root mean square of the readings that exist
    (NaN = no reading), None for a column without any; against NumPy's nanmean."""
    from derive.calibrate.analysis import _rms

    r = np.array([[1.0, np.nan, 3.0, np.nan], [-2.0, 4.0, np.nan, np.nan], [2.0, -1.0, 0.5, np.nan]])
    got = _rms(r)
    want = np.sqrt(np.nanmean(r[:, :3] ** 2, axis=0))
    assert got[3] is None
    np.testing.assert_allclose(got[:3], want, rtol=1e-15)
