"""ADE arm toolkit: the Johnny-0 ADE arm model, rederived with SymPy and verified against its 2012 document.

Stable API: angles in rad, lengths in m, torques in N*m (holding torque tau = dV/dq). Every function
that takes ``arm`` accepts an arm name ("left"/"right") or an :class:`ArmModel` (for example one loaded
with ``load_model(arm, path=...)``).

Package stages, imports flowing one way: model (data) -> symbolic -> numeric, native -> ik -> verify
-> emit -> cli.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from derive.version import __version__

#: public name -> the module that defines it. Imported on first use (PEP 562), so ``import derive``
#: costs nothing and a query imports only what it needs (no SymPy, no CasADi for derive.where).
_EXPORTS = {
    "ArmModel": "derive.model.parse",
    "IKResult": "derive.ik.position",
    "load_model": "derive.symbolic.arms",
    "fk": "derive.numeric.api",
    "where": "derive.numeric.api",
    "jacobian": "derive.numeric.api",
    "gravity_torque": "derive.numeric.api",
    "point": "derive.numeric.api",
    "point_tool": "derive.ik.tool_pointing",
    "solve": "derive.ik.solve_pose",
    "solve_ik": "derive.ik.position",
    "inverse_dynamics": "derive.numeric.dynamics",
    "mass_matrix": "derive.numeric.dynamics",
    "bias": "derive.numeric.dynamics",
    "forward_dynamics": "derive.numeric.dynamics",
    "gripper_joints": "derive.numeric.gripper",
    "gripper_opening": "derive.numeric.gripper",
}

__all__ = ["ArmModel", "IKResult", "load_model", "fk", "where", "jacobian", "gravity_torque", "point",
           "point_tool", "sensors", "solve", "solve_ik", "inverse_dynamics", "mass_matrix", "bias",
           "forward_dynamics", "gripper_joints", "gripper_opening", "__version__"]

if TYPE_CHECKING:
    from derive.ik.position import IKResult, solve_ik
    from derive.ik.solve_pose import solve
    from derive.ik.tool_pointing import point_tool
    from derive.model.parse import ArmModel
    from derive.numeric import sensors
    from derive.numeric.api import fk, gravity_torque, jacobian, point, where
    from derive.numeric.dynamics import bias, forward_dynamics, inverse_dynamics, mass_matrix
    from derive.numeric.gripper import gripper_joints, gripper_opening
    from derive.symbolic.arms import load_model


def __getattr__(name: str) -> Any:
    """The public name ``name``, imported from its module on first access (then cached here)."""
    if name == "sensors":
        value: Any = import_module("derive.numeric.sensors")
    elif name in _EXPORTS:
        value = getattr(import_module(_EXPORTS[name]), name)
    else:
        raise AttributeError(f"module 'derive' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The public names (not this module's imports: ``annotations``, ``Any``, ``import_module``...)."""
    return sorted(__all__)
