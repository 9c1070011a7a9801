"""Exact algebra on the trigonometric polynomials of the arm: a canonical form and an equality test.

Every kinematic and gravity expression of a revolute arm is a polynomial in cos(theta_i), sin(theta_i)
and the model symbols. Writing c_i, s_i for them and reducing modulo c_i^2 + s_i^2 - 1 (so that no s_i
appears squared) gives a canonical form: two expressions are equal as functions of q exactly when
their canonical forms are identical. This is much faster than trigsimp and never guesses.
"""

from __future__ import annotations

import sympy as sp

from derive.symbolic.symbols import Q, QG

_ANGLES = tuple(Q) + tuple(QG)
_C = sp.symbols(f"c_1:{len(_ANGLES) + 1}", real=True)
_S = sp.symbols(f"s_1:{len(_ANGLES) + 1}", real=True)
_TO_POLY = {f(a): v for a, cs, ss in zip(_ANGLES, _C, _S) for f, v in ((sp.cos, cs), (sp.sin, ss))}
_FROM_POLY = {v: k for k, v in _TO_POLY.items()}


def _reduce_squares(poly: sp.Poly) -> sp.Expr:
    """Rewrite every s_i^k (k >= 2) as s_i^(k mod 2) (1 - c_i^2)^(k div 2)."""
    gens = poly.gens
    index = {g: i for i, g in enumerate(gens)}
    out = sp.Integer(0)
    for monom, coeff in poly.terms():
        term = coeff
        for g, k in zip(gens, monom):
            if g in _S and k >= 2:
                c = _C[_S.index(g)]
                term *= g ** (k % 2) * (1 - c**2) ** (k // 2)
            else:
                term *= g**k
        out += term
    del index
    return sp.expand(out)


def canonical(expr: sp.Expr) -> sp.Expr:
    """Canonical polynomial form of ``expr`` in c_i = cos(theta_i), s_i = sin(theta_i) (see module doc)."""
    e = sp.expand(sp.expand_trig(sp.sympify(expr)).xreplace(_TO_POLY))
    bad = [a for a in e.atoms(sp.Function) if isinstance(a, (sp.sin, sp.cos))]
    if bad:
        raise ValueError(f"canonical: trigonometric terms not in c_i/s_i form: {bad[:3]}")
    gens = [g for g in (*_S, *_C) if e.has(g)]
    if not gens:
        return e
    return _reduce_squares(sp.Poly(e, *gens))


def is_zero(expr: sp.Expr) -> bool:
    """True when ``expr`` vanishes identically in q (exact, symbolic)."""
    return canonical(expr) == 0


def to_trig(expr: sp.Expr) -> sp.Expr:
    """Back from c_i/s_i symbols to cos/sin(theta_i)."""
    return expr.xreplace(_FROM_POLY)
