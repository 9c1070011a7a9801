"""Explicit conversions between the arm's sensor readings and the toolkit's conventions.

The document (p. 5, p. 21) states: the tilt joint turns opposite to its position sensor on both arms,
the roll joint opposite to its sensor on the right arm; torque sensors read in units of
0.00086029 N*m (axes 1-2) and 0.000546185 N*m (axes 3-4). These live in the model data
(`[sensors]`); nothing in the toolkit applies them silently.
"""

from __future__ import annotations

import numpy as np

from derive.model.parse import check_arm

from derive.symbolic.arms import load_model
from derive.numeric.api import as_joint_array


def _signs(arm: str) -> np.ndarray:
    return np.array(load_model(check_arm(arm)).position_sign)


def joint_from_sensor(sensor_rad: object, arm: str = "left") -> np.ndarray:
    """Joint angles q (rad, document DH convention) from position-sensor angles (rad), (4,) or (N, 4)."""
    a, single = as_joint_array(sensor_rad, "sensor_rad")
    q = a * _signs(arm)
    return q[0] if single else q


def sensor_from_joint(q: object, arm: str = "left") -> np.ndarray:
    """Position-sensor angles (rad) for joint angles q (rad); the inverse of :func:`joint_from_sensor`."""
    return joint_from_sensor(q, arm)  # each sign is +-1: the map is its own inverse


def torque_from_sensor_units(units: object, arm: str = "left") -> np.ndarray:
    """Torque-sensor readings (sensor units) to N*m, per axis, (4,) or (N, 4). The sign is the
    sensor's own; generated/verification.md (gravity.table.measured) reports how it compares with
    the holding torque axis by axis."""
    a, single = as_joint_array(units, "units")
    nm = a * np.array(load_model(check_arm(arm)).torque_nm_per_unit)
    return nm[0] if single else nm
