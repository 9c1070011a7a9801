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
