"""Pointing (pan/tilt that aim the frame-2 y axis at a point) and the document's simplified IK (SymPy).

Pointing: the y_2 axis, a ray from the frame-2 origin, passes through the target A = (xa, ya, za)
given in the base frame (m). Frame 2 sits at (0, delta, 0) in frame 1 (delta = +d2 left, -d2 right)
and y_2 = (-sin theta2, 0, -cos theta2) in frame 1, so with rho = sqrt(xa^2 + ya^2) > |delta|:
    pan  = -atan2(xa, ya) +/- acos(delta / rho)        (solution 1: +, solution 2: -)
    tilt = atan2(-/+ sqrt(rho^2 - delta^2), -za)
valid in every quadrant (the document's atan(xa/ya) is not), angles in rad, pan wrapped to (-pi, pi].

Simplified IK (document, a3 = d4 = dz = 0, theta3 = 0): with l = |A - O_2|, the upper arm d3 and the
forearm ty (the tool offset along y_4),
    theta4 = +/-(pi - acos((ty^2 + d3^2 - l^2) / (2 ty d3))),  theta2 = tilt -/+ acos((l^2 + d3^2 - ty^2) / (2 l d3))
(solution 1 'natural': elbow positive; solution 2: elbow reversed). Outside the simplified arm's reach
(l not in [|d3 - ty|, d3 + ty]) the acos arguments leave [-1, 1] and the numeric result is NaN.
"""

from __future__ import annotations

import sympy as sp

from derive.symbolic.arms import per_structure
from derive.symbolic.kinematics import base_transforms
from derive.symbolic.symbols import FRAME_ORIGIN, Q

TARGET = sp.symbols("x_a y_a z_a", real=True)


def frame2_offset(arm: str) -> sp.Expr:
    """delta: the y coordinate (m) of the frame-2 origin in frame 1 (independent of q)."""
    o2_in_1 = (base_transforms(arm)[0][:3, :3].T * (base_transforms(arm)[1][:3, 3] - base_transforms(arm)[0][:3, 3]))
    o2 = o2_in_1.applyfunc(sp.simplify)
    if o2[0] != 0 or o2[2] != 0 or o2[1].has(*Q):
        raise ValueError(f"pointing: frame-2 origin is not on the y_1 axis at a fixed offset: {list(o2)}")
    return o2[1]


def _wrap(angle: sp.Expr) -> sp.Expr:
    return sp.atan2(sp.sin(angle), sp.cos(angle))


@per_structure
def pointing(arm: str) -> dict[int, tuple[sp.Expr, sp.Expr]]:
    """{solution: (pan, tilt)} as functions of the target (x_a, y_a, z_a) in the base frame (m -> rad)."""
    xa, ya, za = TARGET
    delta = frame2_offset(arm)
    rho = sp.sqrt(xa**2 + ya**2)
    h = sp.sqrt(rho**2 - delta**2)
    out = {}
    for solution, sign in ((1, 1), (2, -1)):
        pan = _wrap(-sp.atan2(xa, ya) + sign * sp.acos(delta / rho))
        tilt = sp.atan2(-sign * h, -za)
        out[solution] = (pan, tilt)
    return out


@per_structure
def simplified_ik(arm: str) -> dict[int, tuple[sp.Expr, sp.Expr, sp.Expr, sp.Expr]]:
    """{solution: (theta1..theta4)} of the document's simplified IK, functions of the target (m -> rad)."""
    xa, ya, za = TARGET
    d3 = sp.Symbol("d3", real=True)
    ty = FRAME_ORIGIN["tool"][1]
    o2 = base_transforms(arm)[1][:3, 3]
    out = {}
    for solution, sign in ((1, 1), (2, -1)):
        pan, tilt = pointing(arm)[1]  # the arm plane contains the pointing ray (solution 1 keeps pan in range)
        o2_at = o2.subs(Q[0], pan)
        l = sp.sqrt(sum((a - b) ** 2 for a, b in zip(TARGET, o2_at)))
        theta4p = sp.acos((ty**2 + d3**2 - l**2) / (2 * ty * d3))
        theta2pp = sp.acos((l**2 + d3**2 - ty**2) / (2 * l * d3))
        out[solution] = (pan, tilt - sign * theta2pp, sp.Integer(0), sign * (sp.pi - theta4p))
    return out
