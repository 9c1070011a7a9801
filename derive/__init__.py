"""ADE arm toolkit: the Johnny-0 ADE arm model, rederived with SymPy and verified against its 2012 document.

Stable API (SPEC §6): angles in rad, lengths in m, torques in N*m (holding torque tau = dV/dq).
"""

from derive.ik import IKResult, solve_ik
from derive.model import ArmModel, load_model
from derive.numeric import fk, gravity_torque, jacobian, point, where
from derive.solve_pose import solve
from derive.tool_pointing import point_tool

__all__ = ["ArmModel", "IKResult", "load_model", "fk", "where", "jacobian", "gravity_torque", "point",
           "point_tool", "solve", "solve_ik"]
__version__ = "0.1.0"
