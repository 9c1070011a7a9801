"""Static gravity torques of one arm (SymPy), by two independent routes.

Sign convention (docs/conventions.md): the toolkit's torque is the HOLDING torque tau = dV/dq (N*m) that the
motors must apply to hold the arm still. The document's M_i = sum r x m g (z component in frame i)
is the torque gravity applies, tau = -M. Links: pan, tilt, roll, forearm-with-gripper (frames 1-4),
plus an optional point payload (kg) at the tool origin. Gravity g along the model's direction in frame 0.
"""

from __future__ import annotations

import sympy as sp

from derive.symbolic.kinematics import simplify_matrix, base_transforms, where
from derive.symbolic.arms import per_structure, resolve
from derive.symbolic.symbols import COM, G, LINK_NAMES, MASS, PAYLOAD, Q


def gravity_vector(arm: str) -> sp.Matrix:
    """0g (m/s^2): g times the model's unit direction in the base frame."""
    direction = [sp.nsimplify(v, rational=True) for v in resolve(arm).gravity_direction]
    return G * sp.Matrix(direction)


def _point_masses(arm: str) -> list[tuple[int, sp.Expr, sp.Matrix]]:
    """(frame index 1..4, mass, position in that frame) of every weight the arm carries."""
    masses = [(i + 1, MASS[n], sp.Matrix(COM[n])) for i, n in enumerate(LINK_NAMES)]
    tool_origin = where(arm)[:3, 3]
    return masses + [(0, PAYLOAD, tool_origin)]


def _in_base(arm: str, frame: int, p: sp.Matrix) -> sp.Matrix:
    if frame == 0:
        return p
    t = base_transforms(arm)[frame - 1]
    return t[:3, :3] * p + t[:3, 3]


@per_structure
def potential_energy(arm: str) -> sp.Expr:
    """V(q) = -sum m_j 0g . 0p_j (J), zero at the base origin."""
    g0 = gravity_vector(arm)
    return sp.expand(-sum((m * g0.dot(_in_base(arm, f, p)) for f, m, p in _point_masses(arm)), sp.Integer(0)))


@per_structure
def torque_from_potential(arm: str) -> sp.Matrix:
    """Holding torque tau = dV/dq (4x1, N*m)."""
    v = potential_energy(arm)
    return simplify_matrix(sp.Matrix([v.diff(qi) for qi in Q]))


@per_structure
def document_moments(arm: str) -> sp.Matrix:
    """The document's recursive formula: M_i = [sum_{j>=i} iG_j x m_j ig]_z (4x1, N*m), with iG_j the
    COM of link j (or the payload) in frame i and ig = 0_iR^T 0g. This is the torque gravity applies."""
    g0 = gravity_vector(arm)
    frames = base_transforms(arm)
    moments = []
    for i in range(1, 5):
        t0i = frames[i - 1]
        r0i, o0i = t0i[:3, :3], t0i[:3, 3]
        g_i = r0i.T * g0
        total = sp.zeros(3, 1)
        for f, m, p in _point_masses(arm):
            if f != 0 and f < i:
                continue  # links before joint i do not load it
            g_ij = r0i.T * (_in_base(arm, f, p) - o0i)  # iG_j
            total += g_ij.cross(m * g_i)
        moments.append(total[2])
    return simplify_matrix(sp.Matrix(moments))


@per_structure
def gravity_torque(arm: str) -> sp.Matrix:
    """Holding torque tau(q, m_payload) (4x1, N*m) used downstream: minus the document's M."""
    return -document_moments(arm)
