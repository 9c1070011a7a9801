"""Craig's modified Denavit-Hartenberg link transform and the chain of a DH table (SymPy).

T(i-1 -> i) = RotX(alpha_{i-1}) TransX(a_{i-1}) RotZ(theta_i) TransZ(d_i); lengths in m, angles in rad.
Depends on nothing but the model data types, so both the kinematics and the mirror build on it.
"""

from __future__ import annotations

import sympy as sp

from derive.model.expr import BinOp, LengthExpr, Name, Neg, Node, Num
from derive.model.parse import DHRow
from derive.symbolic.symbols import DISTANCES, Q


def exact_angle(value: float) -> sp.Expr:
    """A model angle (rad) as an exact multiple of pi when it is one (to 1e-12), else a Float."""
    ratio = sp.nsimplify(value / float(sp.pi), tolerance=1e-12, rational=True)
    if ratio.q <= 12:
        return ratio * sp.pi
    return sp.Float(value)


def length_sympy(expr: LengthExpr) -> sp.Expr:
    """A DH length expression of the model data (derive.model.expr) as SymPy over the distance symbols
    (derive.symbolic.symbols.DISTANCES); integer literals stay exact, decimals become Floats."""
    return _node_sympy(expr.tree)


def _node_sympy(node: Node) -> sp.Expr:
    if isinstance(node, Num):
        return sp.Integer(int(node.text)) if node.is_integer else sp.Float(node.text)
    if isinstance(node, Name):
        return DISTANCES[node.name]
    if isinstance(node, Neg):
        return -_node_sympy(node.operand)
    assert isinstance(node, BinOp)
    a, b = _node_sympy(node.left), _node_sympy(node.right)
    if node.op == "+":
        return a + b
    if node.op == "-":
        return a - b
    return a * b if node.op == "*" else a / b


def link_transform(alpha: sp.Expr, a: sp.Expr, theta: sp.Expr, d: sp.Expr) -> sp.Matrix:
    """Craig's modified-DH link transform RotX(alpha) TransX(a) RotZ(theta) TransZ(d)."""
    ca, sa, ct, st = sp.cos(alpha), sp.sin(alpha), sp.cos(theta), sp.sin(theta)
    return sp.Matrix(
        [
            [ct, -st, 0, a],
            [st * ca, ct * ca, -sa, -sa * d],
            [st * sa, ct * sa, ca, ca * d],
            [0, 0, 0, 1],
        ]
    )


def dh_chain(dh: tuple[DHRow, ...], q: tuple[sp.Expr, ...] = Q) -> list[sp.Matrix]:
    """The link transforms [0_1T, 1_2T, 2_3T, 3_4T] of a DH table at joint angles ``q``."""
    return [link_transform(exact_angle(r.alpha), length_sympy(r.a), exact_angle(r.theta_offset) + qi, length_sympy(r.d))
            for r, qi in zip(dh, q)]
