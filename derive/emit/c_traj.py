"""Context of the generated C unit ade_traj.c (templates/c/ade_traj.c.j2, .h.j2): jerk-limited,
time-synchronised joint trajectories. The unit's algorithm is model-independent; its only model
numbers are each arm's joint and actuator limits, which it reads from the macros of ade_arm.h
(codegen.public_constants). Registered in derive.emit.codegen.EXTRA_UNITS.
"""

from __future__ import annotations

from typing import Mapping

from derive.model.parse import ARMS, ArmModel


def traj_context(models: Mapping[str, ArmModel]) -> dict[str, object]:
    """The arms whose limit macros ade_traj_limits_of reads, in ade_arm enum order."""
    return {"traj_arms": [models[a].arm.upper() for a in ARMS]}
