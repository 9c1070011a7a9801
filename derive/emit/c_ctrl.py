"""Context of the generated C unit ade_ctrl.c, the joint controller (templates/c/ade_ctrl.c.j2, .h.j2).

The law, references, statuses and hold are stated in the header fragment. What the generator puts in:
the names of the joint and effort limit macros of ade_arm.h (the controller clamps and saturates at the
named limits, never at copied numbers), the default gains' natural frequency and integral bound, and a
nominal inertia per joint for the PD defaults: the diagonal of M(q) at the middle of the joint ranges,
from the model's own dynamics, at 3 significant digits (a scale for gains, not a model quantity).
Registered in derive.emit.codegen.EXTRA_UNITS; rendered by codegen.write_c.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from derive.model.parse import ARMS, ArmModel
from derive.numeric import dynamics as nd

#: Default gains: the error's three poles at -OMEGA_RAD_S (computed torque: kp = 3 w^2, kd = 3 w, ki = w^3).
OMEGA_RAD_S = 20.0
#: Default bound of the computed-torque integral term (rad/s^2): 3 to 8 times what a 0.35 kg payload needs
#: at the tilt and elbow; times the nominal inertia for PD (N*m).
I_MAX_RAD_S2 = 30.0


def nominal_inertia(model: ArmModel) -> list[float]:
    """diag M(q_mid) (kg*m^2), q_mid the middle of the joint ranges, at 3 significant digits."""
    q_mid = (np.asarray(model.q_min) + np.asarray(model.q_max)) / 2.0
    return [float(f"{v:.3g}") for v in np.diag(nd.mass_matrix(q_mid, model))]


def _row(names: list[str]) -> str:
    return ", ".join(names)


def ctrl_context(models: Mapping[str, ArmModel]) -> dict[str, object]:
    """Per arm: the limit macro names and the nominal inertias; the default gains' constants."""
    arms = []
    for arm in ARMS:
        up = arm.upper()
        arms.append({"name": arm,
                     "q_min": _row([f"ADE_{up}_Q{i + 1}_MIN" for i in range(4)]),
                     "q_max": _row([f"ADE_{up}_Q{i + 1}_MAX" for i in range(4)]),
                     "effort": _row([f"ADE_{up}_Q{i + 1}_EFFORT_MAX" for i in range(4)]),
                     "inertia": _row([f"ADE_R({v!r})" for v in nominal_inertia(models[arm])])})
    return {"ctrl": {"arms": arms, "omega": repr(OMEGA_RAD_S), "i_max": repr(I_MAX_RAD_S2)}}
