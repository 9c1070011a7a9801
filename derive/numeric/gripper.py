"""The two-finger gripper: its opening angle and the finger joint angles of the URDF.

Each finger turns on its joint in the plane of x_4 and y_4: the upper finger (GU) about +z_4, the
lower one (GD) about -z_4 (the model's finger frames, docs/conventions.md). A positive finger angle
turns that finger's tip inward, towards the other finger; at 0 both fingers are parallel to y_4.
The opening is the angle between the two fingers' directions, positive when they spread apart:

    opening = -(theta_GU + theta_GD)        (rad; 0: parallel, > 0: open, < 0: tips closing in)

and a symmetric opening has theta_GU = theta_GD = -opening / 2. Both finger joints have the limits
of the model file's [gripper] table ("Limitations des axes", p. 5: -pi/2 <= theta_G <= pi/10), so
the opening spans [-2 pi/10, pi] for the shipped model.
"""

from __future__ import annotations

import numpy as np

from derive.model.parse import ArmModel
from derive.numeric import inputs
from derive.symbolic.arms import resolve


def opening_range(arm: str | ArmModel = "left") -> tuple[float, float]:
    """(smallest, largest) symmetric opening (rad) within the finger joints' limits."""
    m = resolve(arm)
    lo = max(m.gripper_min)  # both fingers at -opening/2 must stay in [min, max]
    hi = min(m.gripper_max)
    return -2.0 * hi, -2.0 * lo


def gripper_joints(opening_rad: float, arm: str | ArmModel = "left") -> tuple[float, float]:
    """(theta_GU, theta_GD) in rad of a symmetric ``opening_rad`` (see the module docstring).
    ValueError if the opening is not finite or needs a finger beyond its joint limits."""
    opening = inputs.real_scalar(opening_rad, "opening_rad")
    lo, hi = opening_range(arm)
    if not lo <= opening <= hi:
        raise ValueError(f"opening_rad must be within the finger joint limits, [{lo:.6g}, {hi:.6g}] rad; "
                         f"got {opening!r}")
    return -opening / 2.0, -opening / 2.0


def gripper_opening(theta_gu: float, theta_gd: float, arm: str | ArmModel = "left") -> float:
    """The opening (rad) of finger joint angles (rad) ``theta_gu``, ``theta_gd``: -(theta_GU + theta_GD).
    ValueError if an angle is not finite or outside its joint's limits."""
    m = resolve(arm)
    q = np.array([inputs.real_scalar(theta_gu, "theta_gu"), inputs.real_scalar(theta_gd, "theta_gd")])
    for k, name in enumerate(("theta_gu", "theta_gd")):
        if not m.gripper_min[k] <= q[k] <= m.gripper_max[k]:
            raise ValueError(f"{name} must be within [{m.gripper_min[k]:.6g}, {m.gripper_max[k]:.6g}] rad, got {q[k]!r}")
    return float(-(q[0] + q[1]))
