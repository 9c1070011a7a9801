"""Shared Pinocchio helpers of the URDF/dynamics tests: models built from the generated URDF text."""

from __future__ import annotations

import numpy as np

from derive.emit.urdf import render_urdf

ARM_JOINTS = ("pan", "tilt", "roll", "elbow")
FINGER_JOINTS = ("finger_upper", "finger_lower")


def build(arm: str, payload_kg: float = 0.0):
    """(pinocchio model, data, index of q1..q4 then the two finger joints in pinocchio's q) of
    ``arm``'s URDF, with an optional point payload (kg) at the tool origin added to link 4."""
    import pinocchio as pin

    model = pin.buildModelFromXML(render_urdf(arm))
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    idx = [model.joints[model.getJointId(f"{arm}_{n}_joint")].idx_q for n in ARM_JOINTS + FINGER_JOINTS]
    if payload_kg:
        tool = model.frames[model.getFrameId(f"{arm}_tool")]
        elbow = model.getJointId(f"{arm}_elbow_joint")
        p = tool.placement.translation  # tool origin in the elbow joint frame (= DH frame 4)
        model.inertias[elbow] = model.inertias[elbow] + pin.Inertia(payload_kg, p, np.zeros((3, 3)))
    return model, model.createData(), idx


def full_q(model, idx, q4, fingers=(0.0, 0.0)) -> np.ndarray:
    """Pinocchio configuration from the four arm joints and the two finger angles."""
    q = np.zeros(model.nq)
    q[idx] = np.concatenate([q4, fingers])
    return q
