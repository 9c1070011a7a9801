"""The SymPy -> C99 printer shared by every generated C unit: precision-generic literals (ADE_R(x)),
math through the ADE_* macros of ade_arm.h (float or double functions by ADE_SINGLE_PRECISION), small
integer and half-integer powers as exact products and square roots; and the substitution of each
joint's sine and cosine by one fused ade_sincos call (:func:`fuse_joint_trig`)."""

from __future__ import annotations

from typing import Sequence

import sympy as sp
from sympy.printing.c import C99CodePrinter

_FUNCS = {"sin": "ADE_SIN", "cos": "ADE_COS", "atan2": "ADE_ATAN2", "acos": "ADE_ACOS", "sqrt": "ADE_SQRT"}


class AdePrinter(C99CodePrinter):
    """C99 printer for precision-generic code: literals as ADE_R(x), math through ADE_* macros."""

    def __init__(self) -> None:
        super().__init__({"user_functions": _FUNCS})

    def _print_Float(self, expr: sp.Float) -> str:
        return f"ADE_R({float(expr)!r})"

    def _print_Integer(self, expr: sp.Integer) -> str:
        return f"ADE_R({float(int(expr))!r})"

    def _print_Rational(self, expr: sp.Rational) -> str:
        return f"(ADE_R({float(expr.p)!r})/ADE_R({float(expr.q)!r}))"

    def _print_Pi(self, expr: sp.Expr) -> str:
        return "ADE_PI"

    def _print_Pow(self, expr: sp.Pow) -> str:
        base, exp = expr.base, expr.exp
        b = self.parenthesize(base, 100)
        if exp == sp.Rational(1, 2):
            return f"ADE_SQRT({self._print(base)})"
        if exp == -sp.Rational(1, 2):
            return f"(ADE_R(1.0)/ADE_SQRT({self._print(base)}))"
        if exp.is_Integer and 1 < int(exp) <= 4:
            return "(" + "*".join([b] * int(exp)) + ")"
        if exp.is_Integer and -4 <= int(exp) < 0:
            return "(ADE_R(1.0)/(" + "*".join([b] * -int(exp)) + "))"
        raise ValueError(f"codegen: power {expr} has no exact C form")


#: A fused sine/cosine of one joint in a C body: (C argument, sine variable, cosine variable), for
#: ``ade_sincos(arg, &s, &c)`` (templates/c/ade_sincos.c) in the body's prologue.
SinCos = tuple[str, str, str]


def fuse_joint_trig(exprs: Sequence[sp.Expr], joints: Sequence[tuple[sp.Symbol, str]]) -> tuple[list[sp.Expr], tuple[SinCos, ...]]:
    """``exprs`` with sin(theta_i) and cos(theta_i) of each joint symbol in ``joints`` ((symbol, C
    argument) pairs, joint i + 1 at position i) replaced by the symbols s<i+1> and c<i+1>, and the
    ade_sincos calls that define them, one per joint that occurs (in joint order): each joint's sine
    and cosine are then computed once per body, by one range reduction. Before CSE, so that the
    products of these symbols are shared like any other subexpression."""
    exprs = [sp.sympify(e) for e in exprs]
    taken = {str(s) for e in exprs for s in e.free_symbols}
    mapping: dict[sp.Expr, sp.Symbol] = {}
    calls: list[SinCos] = []
    for i, (q, arg) in enumerate(joints):
        s_name, c_name = f"s{i + 1}", f"c{i + 1}"
        if taken & {s_name, c_name}:
            raise ValueError(f"codegen: the names {s_name}/{c_name} of joint {q}'s sine/cosine are taken")
        if any(e.has(sp.sin(q)) or e.has(sp.cos(q)) for e in exprs):
            mapping[sp.sin(q)] = sp.Symbol(s_name, real=True)
            mapping[sp.cos(q)] = sp.Symbol(c_name, real=True)
            calls.append((arg, s_name, c_name))
    fused = [e.xreplace(mapping) for e in exprs]
    left = [f for e in fused for f in e.atoms(sp.sin, sp.cos) if f.free_symbols & {q for q, _ in joints}]
    if left:
        raise ValueError(f"codegen: joint trigonometry other than sin/cos of a joint angle: {sorted(map(str, left))}")
    return fused, tuple(calls)
