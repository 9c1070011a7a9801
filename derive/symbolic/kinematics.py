"""Symbolic kinematics of one ADE arm (SymPy): link transforms, 0_4T, WHERE, finger frames, Jacobians.

Conventions (docs/conventions.md): modified (Craig) DH, T(i-1 -> i) = RotX(alpha) TransX(a) RotZ(theta) TransZ(d);
4x4 homogeneous transforms; frame 0 = base = station (unless a station transform is given);
T = tool frame. Expressions keep every model number as a symbol (derive.symbolic.symbols).
"""

from __future__ import annotations

import sympy as sp

from derive.symbolic.algebra import canonical, to_trig
from derive.symbolic.arms import per_structure, resolve
from derive.symbolic.dh import dh_chain, exact_angle, link_transform  # noqa: F401  (re-exported)
from derive.symbolic.symbols import FRAME_ORIGIN, Q, QG


def rot_z(theta: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(theta), sp.sin(theta)
    return sp.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def homogeneous(rotation: sp.Matrix, origin: sp.Matrix) -> sp.Matrix:
    return sp.Matrix.vstack(sp.Matrix.hstack(rotation, origin), sp.Matrix([[0, 0, 0, 1]]))


def simplify_matrix(m: sp.Matrix) -> sp.Matrix:
    """Entry-wise canonical trigonometric-polynomial form (derive.symbolic.algebra): exact, fast, and it
    cancels the cos^2 + sin^2 terms that matrix products leave behind."""
    return m.applyfunc(lambda e: to_trig(canonical(e)) if e.free_symbols else e)


@per_structure
def link_transforms(arm: str) -> tuple[sp.Matrix, ...]:
    """[0_1T, 1_2T, 2_3T, 3_4T] of ``arm``, functions of q = theta1..theta4."""
    return tuple(dh_chain(resolve(arm).dh))


@per_structure
def base_transforms(arm: str) -> tuple[sp.Matrix, ...]:
    """[0_1T, 0_2T, 0_3T, 0_4T]: each DH frame in the base frame."""
    out, acc = [], sp.eye(4)
    for t in link_transforms(arm):
        acc = simplify_matrix(acc * t)
        out.append(acc)
    return tuple(out)


def fk(arm: str) -> sp.Matrix:
    """0_4T(q): frame 4 in the base frame (m, rad)."""
    return base_transforms(arm)[3]


@per_structure
def fixed_frame(arm: str, name: str) -> sp.Matrix:
    """4_XT for a frame fixed to link 4 ("tool", "finger_upper", "finger_lower"), origin symbolic."""
    frame = resolve(arm).frames[name]
    rotation = sp.Matrix(frame.rotation).applyfunc(lambda v: sp.nsimplify(v, rational=True))
    return homogeneous(rotation, sp.Matrix(FRAME_ORIGIN[name]))


@per_structure
def where(arm: str) -> sp.Matrix:
    """Craig's WHERE with the station at the base: 0_TT(q) = 0_4T(q) 4_TT, the tool in the base frame."""
    return simplify_matrix(fk(arm) * fixed_frame(arm, "tool"))


def where_in_station(arm: str, station: sp.Matrix, tool: sp.Matrix | None = None) -> sp.Matrix:
    """Craig's WHERE: S_TT = (B_ST)^-1 B_WT W_TT, for a station frame B_ST and a tool frame W_TT (wrist = 4)."""
    tool = fixed_frame(arm, "tool") if tool is None else tool
    r, p = station[:3, :3], station[:3, 3]
    inverse = homogeneous(r.T, -r.T * p)
    return inverse * fk(arm) * tool


@per_structure
def finger_frames(arm: str) -> dict[str, sp.Matrix]:
    """0_GUT(q, theta_GU) and 0_GDT(q, theta_GD): the finger frames, each turning about its own z."""
    t04 = fk(arm)
    return {
        "finger_upper": t04 * fixed_frame(arm, "finger_upper") * rot_z(QG[0]),
        "finger_lower": t04 * fixed_frame(arm, "finger_lower") * rot_z(QG[1]),
    }


def _skew(p: sp.Matrix) -> sp.Matrix:
    return sp.Matrix([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])


@per_structure
def jacobian_base(arm: str) -> sp.Matrix:
    """6x4 geometric Jacobian, rows (vx, vy, vz, wx, wy, wz): tool-origin linear velocity (m/s per rad/s)
    and angular velocity (rad/s per rad/s), both in the base frame. Column i = [z_i x (p_T - o_i); z_i]."""
    p_t = where(arm)[:3, 3]
    cols = []
    for t in base_transforms(arm):
        z, o = t[:3, 2], t[:3, 3]
        cols.append(sp.Matrix.vstack(z.cross(p_t - o), z))
    return simplify_matrix(sp.Matrix.hstack(*cols))


@per_structure
def jacobian_tool(arm: str) -> sp.Matrix:
    """The document's Jacobian (Springer Handbook table 1.11): column i = [T_Z_i ; S(T_p_i) T_Z_i],
    rows (wx, wy, wz, vx, vy, vz): spatial velocity of the tool origin in the tool frame."""
    t0t = where(arm)
    cols = []
    for t in base_transforms(arm):
        t_ti = _inverse(t0t) * t  # frame i seen from the tool frame
        z, p = t_ti[:3, 2], t_ti[:3, 3]
        cols.append(sp.Matrix.vstack(z, _skew(p) * z))
    return simplify_matrix(sp.Matrix.hstack(*cols))


def _inverse(t: sp.Matrix) -> sp.Matrix:
    r, p = t[:3, :3], t[:3, 3]
    return homogeneous(r.T, -r.T * p)


@per_structure
def jacobian_from_where(arm: str) -> sp.Matrix:
    """6x4 Jacobian in the base form, by differentiating WHERE: v = d p_T/dq, and the angular part
    from the skew matrix dR/dq_i R^T. An independent route to :func:`jacobian_base`."""
    t = where(arm)
    r, p = t[:3, :3], t[:3, 3]
    cols = []
    for qi in Q:
        w = simplify_matrix(r.diff(qi) * r.T)
        cols.append(sp.Matrix.vstack(p.diff(qi), sp.Matrix([w[2, 1], w[0, 2], w[1, 0]])))
    return simplify_matrix(sp.Matrix.hstack(*cols))
