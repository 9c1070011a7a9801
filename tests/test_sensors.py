"""Sensor conversions: explicit, invertible, and consistent with the document's printed N*m table."""

import tomllib

import numpy as np
import pytest

from derive.numeric import sensors
from derive.model.parse import DATA_FILE
from tests.conftest import random_q


def test_joint_sensor_round_trip(arm):
    q = random_q(arm, 50, seed=14)
    np.testing.assert_array_equal(sensors.sensor_from_joint(sensors.joint_from_sensor(q, arm), arm), q)


def test_sign_conventions_follow_the_document():
    """Tilt opposite to its sensor on both arms; roll opposite only on the right arm (p. 5)."""
    one = np.ones(4)
    left, right = sensors.joint_from_sensor(one, "left"), sensors.joint_from_sensor(one, "right")
    assert left[1] == right[1] == -1
    assert left[2] == 1 and right[2] == -1
    assert left[0] == right[0] == left[3] == right[3] == 1


def test_torque_conversion_reproduces_document_rows():
    """Raw sensor rows of the document times the model's factors give its printed N*m rows
    (cells that the verification report flags as misprinted are excluded by that report; here we
    check the rows whose every cell is known)."""
    doc = tomllib.loads((DATA_FILE.parent / "document.toml").read_text(encoding="utf-8"))["items"]
    item = doc["gravity.table.measured"]
    raw, nm = np.array(item["rows"], dtype=object), np.array(item["rows_nm"], dtype=object)
    row = [float(v) for v in raw[1][4:]]  # second row: all four axes known
    np.testing.assert_allclose(sensors.torque_from_sensor_units(row), [float(v) for v in nm[1][4:]], rtol=1e-5)


def test_bad_input():
    with pytest.raises(ValueError, match="shape"):
        sensors.torque_from_sensor_units([1.0, 2.0])
    with pytest.raises(ValueError, match="non-finite"):
        sensors.joint_from_sensor([0.0, np.nan, 0.0, 0.0])


# ----------------------------------------------------------------------------- torque sign and offsets
def _with_offsets(arm: str):
    """The shipped model with non-zero position and torque offsets (as a calibration would set)."""
    import dataclasses

    return dataclasses.replace(derive_load(arm), position_offset=(0.01, -0.02, 0.03, -0.04),
                               torque_offset_units=(-472.0, 11.0, 157.5, -276.0))


def derive_load(arm: str):
    from derive.symbolic.arms import load_model

    return load_model(arm)


def test_holding_torque_and_raw_are_inverses(arm):
    model = _with_offsets(arm)
    tau = np.random.default_rng(3).normal(0, 5, (40, 4))
    raw = sensors.torque_to_sensor_units(tau, model)
    np.testing.assert_allclose(sensors.holding_torque_from_sensor_units(raw, model), tau, rtol=1e-12, atol=1e-12)
    q = random_q(arm, 40, seed=4)
    np.testing.assert_allclose(sensors.joint_from_sensor(sensors.sensor_from_joint(q, model), model), q, atol=1e-15)


def test_torque_formula_in_words(arm):
    """tau = torque_sign * N*m-per-unit * (raw - offset): a raw reading of offset + 1 unit is one
    scale step of torque in the direction of the sign."""
    model = _with_offsets(arm)
    raw = np.array(model.torque_offset_units) + 1.0
    expected = np.array(model.torque_sign) * np.array(model.torque_nm_per_unit)
    np.testing.assert_allclose(sensors.holding_torque_from_sensor_units(raw, model), expected, rtol=1e-9)
    np.testing.assert_allclose(sensors.joint_from_sensor(np.zeros(4), model), model.position_offset)


def test_model_signs_reproduce_the_documents_measured_signs():
    """With the shipped signs, the document's measured readings (p. 21) at tilt -90 deg have the sign of
    the holding torque that the printed mass properties give (axes 2 and 4; axis 3 where large)."""
    from derive.numeric.api import gravity_torque

    raw = np.array([-500, -17200, -590, -4190], float)  # row (0, -90, 0, 0)
    q = np.radians([0.0, -90.0, 0.0, 0.0])
    hold, model_tau = sensors.holding_torque_from_sensor_units(raw, "left"), gravity_torque(q, "left")
    assert np.sign(hold[1]) == np.sign(model_tau[1]) and np.sign(hold[3]) == np.sign(model_tau[3])
    raw3 = np.array([-490, -15650, -2340, 230], float)  # row (0, -90, -90, -80): |M3| = 2.1 N*m
    tau3 = gravity_torque(np.radians([0.0, -90.0, -90.0, -80.0]), "left")
    assert np.sign(sensors.holding_torque_from_sensor_units(raw3, "left")[2]) == np.sign(tau3[2])


def test_torque_conversion_bad_input():
    with pytest.raises(ValueError, match="non-finite"):
        sensors.torque_to_sensor_units([0.0, np.inf, 0.0, 0.0])
    with pytest.raises(ValueError, match="shape"):
        sensors.holding_torque_from_sensor_units([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="arm"):
        sensors.torque_to_sensor_units(np.zeros(4), "middle")


def test_sensor_fields_are_validated():
    from derive.model.parse import parse_model_data

    raw = tomllib.loads(DATA_FILE.read_text(encoding="utf-8"))
    raw["sensors"]["torque_sign"]["left"] = [1.0, 0.5, 1.0, 1.0]
    with pytest.raises(ValueError, match=r"sensors\.torque_sign\.left\[1\]"):
        parse_model_data(raw)
    raw = tomllib.loads(DATA_FILE.read_text(encoding="utf-8"))
    del raw["sensors"]["torque_offset_units"], raw["sensors"]["position_offset"], raw["sensors"]["torque_sign"]
    p = parse_model_data(raw)  # optional fields: offsets 0, signs +1, stated in derive.model.parse
    assert p["torque_offset_units"]["left"] == (0.0,) * 4 and p["torque_sign"]["right"] == (1.0,) * 4
