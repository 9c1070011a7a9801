"""The SymPy -> C99 printer shared by every generated C unit: precision-generic literals (ADE_R(x)),
math through the ADE_* macros of ade_arm.h (float or double functions by ADE_SINGLE_PRECISION), small
integer and half-integer powers as exact products and square roots."""

from __future__ import annotations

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
