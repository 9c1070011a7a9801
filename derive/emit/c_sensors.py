"""Context of the generated C unit ade_sensors.c: each arm's sensor conventions as named constant
tables (the ``[sensors]`` model data, derive.numeric.sensors for the formulas and signs)."""

from __future__ import annotations

from typing import Mapping

from derive.model.parse import ARMS, ArmModel


def _row(values: tuple[float, ...]) -> str:
    return ", ".join(f"ADE_R({float(v)!r})" for v in values)


def sensors_context(models: Mapping[str, ArmModel]) -> dict[str, object]:
    """Per arm of ``models`` ({"left": ..., "right": ...}): position sign/offset, torque sign x scale
    (N*m per unit) and torque offset (units)."""
    arms = []
    for arm in ARMS:
        m = models[arm]
        arms.append({
            "name": arm,
            "upper": arm.upper(),
            "position_sign": _row(m.position_sign),
            "position_offset": _row(m.position_offset),
            "torque_gain": _row(tuple(s * k for s, k in zip(m.torque_sign, m.torque_nm_per_unit))),
            "torque_offset": _row(m.torque_offset_units),
        })
    return {"sensor_arms": arms}
