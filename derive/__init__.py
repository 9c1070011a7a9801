"""ADE arm toolkit: the Johnny-0 ADE arm model, rederived with SymPy and verified against its 2012 document.

Stable API: angles in rad, lengths in m, torques in N*m (holding torque tau = dV/dq). Every function
that takes ``arm`` accepts an arm name ("left"/"right") or an :class:`ArmModel` (for example one loaded
with ``load_model(arm, path=...)``).

Package stages, imports flowing one way: model (data) -> symbolic -> numeric, native -> ik -> verify
-> emit -> cli.
"""

from derive.ik.position import IKResult, solve_ik
from derive.ik.solve_pose import solve
from derive.ik.tool_pointing import point_tool
from derive.model.parse import ArmModel
from derive.numeric import sensors
from derive.numeric.api import fk, gravity_torque, jacobian, point, where
from derive.symbolic.arms import load_model
from derive.version import __version__

__all__ = ["ArmModel", "IKResult", "load_model", "fk", "where", "jacobian", "gravity_torque", "point",
           "point_tool", "sensors", "solve", "solve_ik", "__version__"]
