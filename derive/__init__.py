"""ADE arm toolkit: the Johnny-0 ADE arm model, rederived with SymPy and verified against its 2012 document.

Stable API (SPEC §6): angles in rad, lengths in m, torques in N*m (holding torque tau = dV/dq).
"""

from derive.model import ArmModel, load_model
from derive.numeric import fk, gravity_torque, jacobian, point, where
from derive.ik import IKResult, solve, solve_ik  # optimization-based IK and SOLVE (issue 4)

__all__ = ["ArmModel", "load_model", "fk", "where", "jacobian", "gravity_torque", "point"]
__version__ = "0.1.0"
