"""Floating-point operation counts of the emitted C bodies, counted on the SymPy expressions after CSE
(the expressions the C printer prints), so that a kernel's instruction count can be set beside the
arithmetic it cannot avoid.

What counts as one operation, as the printed C evaluates it (derive.emit.cprinter):
  * an n-term sum: n - 1 additions or subtractions (a negated term is a subtraction, free);
  * an n-factor product: n - 1 multiplications; a factor -1 is free (it turns a neighbouring addition
    into a subtraction, or is one sign flip), a factor made only of named constants (ADE_LEFT_A3 *
    ADE_LEFT_TOOL_X, a compile-time product) is not counted: the compiler folds the leading constants
    of a product;
  * x^n for an integer 2 <= |n| <= 4: |n| - 1 multiplications, and a division when n < 0;
    x^(1/2): one square root; any other function (atan2, acos, ...): one call;
  * a number, a symbol, a copy: nothing.
The sines and cosines of the joints (ade_sincos4_near, hand-written C) are not expressions here: a
kernel's count is its bodies' operations plus its sine-cosine pairs (bench/bench_c.py prints both).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import sympy as sp


@dataclass(frozen=True)
class OpCount:
    """Operations of a body: additions/subtractions, multiplications, divisions, square roots and other
    function calls (atan2, acos, ...)."""

    add: int = 0
    mul: int = 0
    div: int = 0
    sqrt: int = 0
    call: int = 0

    @property
    def flops(self) -> int:
        """Every arithmetic operation (additions, multiplications, divisions, square roots; calls not)."""
        return self.add + self.mul + self.div + self.sqrt

    def __add__(self, other: "OpCount") -> "OpCount":
        return OpCount(self.add + other.add, self.mul + other.mul, self.div + other.div, self.sqrt + other.sqrt,
                       self.call + other.call)


def _is_constant(e: sp.Expr) -> bool:
    """A number or a product of named constants and numbers (a C macro name ADE_*): folded by the compiler."""
    return all(s.name.startswith("ADE_") for s in e.free_symbols)


def expr_ops(e: sp.Expr) -> OpCount:
    """Operations of one expression as the C printer evaluates it (module docstring)."""
    if e.is_Atom:
        return OpCount()
    if _is_constant(e):
        return OpCount()
    own = OpCount()
    args = e.args
    if e.is_Add:
        own = OpCount(add=len(args) - 1)
    elif e.is_Mul:
        consts = [a for a in args if _is_constant(a)]
        rest = [a for a in args if not _is_constant(a)]
        folded = 1 if any(c not in (sp.S.NegativeOne, sp.S.One) for c in consts) else 0
        own = OpCount(mul=len(rest) + folded - 1)
        args = tuple(rest)
    elif e.is_Pow:
        n = e.exp
        if n == sp.Rational(1, 2):
            own = OpCount(sqrt=1)
        elif n == -sp.Rational(1, 2):
            own = OpCount(sqrt=1, div=1)
        elif n.is_Integer and 2 <= abs(int(n)) <= 4:
            own = OpCount(mul=abs(int(n)) - 1, div=1 if n < 0 else 0)
        elif n == -1:
            own = OpCount(div=1)
        else:
            raise ValueError(f"opcount: power {e} has no exact C form")
        args = (e.base,)
    elif isinstance(e, sp.Function):
        own = OpCount(call=1)
    else:
        raise ValueError(f"opcount: no count for {type(e).__name__} in {e}")
    total = own
    for a in args:
        total = total + expr_ops(a)
    return total


def cse_ops(temps: Iterable[tuple[sp.Symbol, sp.Expr]], outputs: Iterable[sp.Expr]) -> OpCount:
    """Operations of a CSE result (sympy.cse's replacements and reduced expressions): each shared
    subexpression counted once, where it is defined."""
    total = OpCount()
    for _, e in temps:
        total = total + expr_ops(e)
    for e in outputs:
        total = total + expr_ops(e)
    return total
