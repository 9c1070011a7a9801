"""Explicit conversions between the arm's sensor readings and the toolkit's conventions.

Model data (``[sensors]`` of the model file, docs/identify.md):

* position: ``q = position_sign * sensor + position_offset`` (rad). The document (p. 5): the tilt
  joint turns opposite to its position sensor on both arms, the roll joint opposite to its sensor on
  the right arm. Position offsets are 0 by default (stated; derive identify does not fit them).
* torque: ``tau = torque_sign * torque_nm_per_unit * (raw - torque_offset_units)``, where ``tau`` is
  the toolkit's HOLDING torque (N*m, tau = dV/dq, docs/conventions.md) and ``raw`` the sensor reading
  in its own units (0.00086029 N*m per unit on axes 1-2, 0.000546185 on axes 3-4, p. 21). A sign of
  +1 means the sensor reads the holding torque, -1 that it reads the torque gravity applies (the
  document's M). Which signs the data decide is reported in generated/verification.md.

Nothing in the toolkit applies these silently.
"""

from __future__ import annotations

import numpy as np

from derive.model.parse import ArmModel
from derive.numeric.api import as_joint_array
from derive.symbolic.arms import resolve


def _v(arm: str | ArmModel, field: str) -> np.ndarray:
    return np.array(getattr(resolve(arm), field), dtype=float)


def _finite(x: np.ndarray, name: str) -> np.ndarray:
    if not np.all(np.isfinite(x)):
        raise ValueError(f"{name}: the conversion overflows (result not finite)")
    return x


def joint_from_sensor(sensor_rad: object, arm: str | ArmModel = "left") -> np.ndarray:
    """Joint angles q (rad, document DH convention) from position-sensor angles (rad), (4,) or (N, 4):
    q = position_sign * sensor + position_offset."""
    a, single = as_joint_array(sensor_rad, "sensor_rad")
    q = _finite(a * _v(arm, "position_sign") + _v(arm, "position_offset"), "sensor_rad")
    return q[0] if single else q


def sensor_from_joint(q: object, arm: str | ArmModel = "left") -> np.ndarray:
    """Position-sensor angles (rad) for joint angles q (rad): (q - position_offset) * position_sign,
    the inverse of :func:`joint_from_sensor` (each sign is +-1)."""
    a, single = as_joint_array(q, "q")
    s = _finite((a - _v(arm, "position_offset")) * _v(arm, "position_sign"), "q")
    return s[0] if single else s


def torque_from_sensor_units(units: object, arm: str | ArmModel = "left") -> np.ndarray:
    """Torque-sensor readings (sensor units) to N*m in the SENSOR's own sign, no offset removed:
    raw * torque_nm_per_unit, (4,) or (N, 4). This is the document's 'measured' N*m column (p. 21).
    For the holding torque use :func:`holding_torque_from_sensor_units`."""
    a, single = as_joint_array(units, "units")
    nm = a * _v(arm, "torque_nm_per_unit")
    return nm[0] if single else nm


def holding_torque_from_sensor_units(raw: object, arm: str | ArmModel = "left") -> np.ndarray:
    """Holding torque tau (N*m, the toolkit's sign: what the motors apply to hold the arm) from raw
    torque-sensor readings, (4,) or (N, 4): tau = torque_sign * torque_nm_per_unit * (raw - offset)."""
    a, single = as_joint_array(raw, "raw")
    k = _v(arm, "torque_sign") * _v(arm, "torque_nm_per_unit")
    tau = _finite((a - _v(arm, "torque_offset_units")) * k, "raw")
    return tau[0] if single else tau


def torque_to_sensor_units(tau_hold_nm: object, arm: str | ArmModel = "left") -> np.ndarray:
    """The raw readings the arm's torque sensors give for the holding torque tau (N*m, toolkit sign),
    (4,) or (N, 4): raw = tau / (torque_sign * torque_nm_per_unit) + offset. The inverse of
    :func:`holding_torque_from_sensor_units`."""
    a, single = as_joint_array(tau_hold_nm, "tau_hold_nm")
    k = _v(arm, "torque_sign") * _v(arm, "torque_nm_per_unit")
    raw = _finite(a / k + _v(arm, "torque_offset_units"), "tau_hold_nm")
    return raw[0] if single else raw
