"""Timed joint trajectories of the ADE arms (docs/trajectories.md):

* :func:`joint_move`: state to state in joint space, jerk-limited and time-synchronised across the
  4 joints within the model's per-joint velocity, acceleration and jerk limits. Engine: Ruckig
  (the package ``ruckig``; the firmware's own generator, the generated C unit ade_traj.c, is
  checked against it and available here as ``engine="generated"`` for a goal at rest).
* :func:`line_move`: a straight tool path from the current pose to a target point, sampled through
  the compiled ade_ik (each point seeded by the previous: its tracking path), time-parameterised
  time-optimally under the joint velocity and acceleration limits and the joint torque limits,
  the torques from the toolkit's own inverse dynamics. Engine: TOPP-RA (the package ``toppra``).
  Where the path leaves the workspace, the joint range or the torque limits, it says so before any
  motion is produced (:class:`PathError`).

Both return a :class:`Trajectory` sampled every ``dt`` (t, q, qd, qdd and the inverse-dynamics
torque tau). The engines come with the ``traj`` extra: ``pip install 'derive-ade[traj]'``.
"""

from __future__ import annotations

from derive.trajectory.joint import Trajectory, joint_move
from derive.trajectory.cartesian import PathError, line_move, naive_line_duration

__all__ = ["Trajectory", "joint_move", "line_move", "naive_line_duration", "PathError"]
