"""The static-gravity regressor and its base parameters (SymPy), for either arm.

The holding torque (docs/conventions.md, tau = dV/dq, N*m) is linear in the dynamic parameters

    theta = (m_j, m_j c_jx, m_j c_jy, m_j c_jz for j = pan, tilt, roll, forearm; m_payload)

(masses in kg, first moments m*c in kg*m, c in the link's own DH frame): tau(q) = Y(q) theta.
Not every direction of theta changes tau: the BASE PARAMETERS are the identifiable combinations
beta = theta_B + K theta_D, with theta_B a subset of theta whose columns of Y are independent and K
the constant matrix that writes the other columns on them (Y_D = Y_B K for every q).

Route: every entry of Y is rewritten as a polynomial in c_i = cos(theta_i), s_i = sin(theta_i) with
s_i^2 -> 1 - c_i^2, so the monomials are linearly independent functions of q; the coefficient matrix W
(rows: joint x monomial; entries over g and the model's distances) has the rank of the regressor over
all poses. The independent columns are picked greedily in ``PREFERRED_ORDER`` on the numeric W, and K
is solved symbolically on independent rows, then checked on every row.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from derive.model.parse import ArmModel
from derive.symbolic.arms import per_model, resolve
from derive.symbolic.gravity import gravity_torque
from derive.symbolic.symbols import COM, LINK_NAMES, MASS, PAYLOAD, Q, parameter_values

#: First moments m*c (kg*m) of the four moving links, in each link's DH frame.
MOMENT = {n: sp.symbols(f"mc_{n}_x mc_{n}_y mc_{n}_z", real=True) for n in LINK_NAMES}
#: The standard parameters theta, in this order.
PARAMETERS: tuple[sp.Symbol, ...] = tuple(p for n in LINK_NAMES for p in (MASS[n], *MOMENT[n])) + (PAYLOAD,)
#: Greedy order for picking independent columns: distal first moments first, then masses, so that a
#: base parameter reads "a first moment plus what it absorbs" (a convention: any order is valid).
PREFERRED_ORDER: tuple[sp.Symbol, ...] = (
    tuple(p for n in reversed(LINK_NAMES) for p in MOMENT[n])
    + tuple(MASS[n] for n in reversed(LINK_NAMES)) + (PAYLOAD,)
)
_C = sp.symbols("c1:5", real=True)
_S = sp.symbols("s1:5", real=True)


@dataclass(frozen=True)
class BaseParameters:
    """The identifiable combinations of theta for one arm.

    ``names[i]`` labels beta_i by its leading standard parameter; ``expressions[i]`` is beta_i over the
    symbols of PARAMETERS and the model's distances; ``regressor`` is Y_B(q) (4 x r, over Q and g and
    the distances), so tau = Y_B beta; ``dependent`` are the parameters folded into others and
    ``unidentifiable`` those whose columns vanish (they never change a static torque).
    """

    names: tuple[str, ...]
    independent: tuple[sp.Symbol, ...]
    expressions: tuple[sp.Expr, ...]
    regressor: sp.Matrix
    dependent: tuple[sp.Symbol, ...]
    unidentifiable: tuple[sp.Symbol, ...]
    k_matrix: sp.Matrix


@per_model
def standard_regressor(arm: str | ArmModel) -> sp.Matrix:
    """Y(q) (4 x 17): tau = Y theta, over Q, g, the distances and the tool-frame origin."""
    sub = {c: mc / MASS[n] for n in LINK_NAMES for c, mc in zip(COM[n], MOMENT[n])}
    tau = sp.expand(gravity_torque(arm).xreplace(sub))
    y = tau.jacobian(PARAMETERS)
    if sp.expand(y * sp.Matrix(PARAMETERS) - tau) != sp.zeros(4, 1):
        raise ArithmeticError("gravity torque is not linear in the standard parameters")
    return y


def _trig_polynomial(expr: sp.Expr) -> dict[tuple[int, ...], sp.Expr]:
    """``expr`` as {monomial exponents over (c1..c4, s1..s4): coefficient}, with s_i^2 -> 1 - c_i^2."""
    e = sp.expand(expr.xreplace({sp.cos(q): c for q, c in zip(Q, _C)} | {sp.sin(q): s for q, s in zip(Q, _S)}))
    if e.free_symbols & set(Q):
        raise ArithmeticError(f"regressor entry is not a polynomial in cos/sin of the joints: {expr}")
    poly = sp.Poly(e, *_C, *_S)
    while any(m[4 + i] >= 2 for m in poly.monoms() for i in range(4)):
        e = sp.expand(poly.as_expr().subs({s**2: 1 - c**2 for c, s in zip(_C, _S)}))
        poly = sp.Poly(e, *_C, *_S)
    return dict(poly.as_dict())


def coefficient_matrix(y: sp.Matrix) -> sp.Matrix:
    """W: one row per (joint, trigonometric monomial), one column per standard parameter."""
    rows: list[list[sp.Expr]] = []
    for i in range(y.rows):
        per_col = [_trig_polynomial(y[i, j]) for j in range(y.cols)]
        for mono in sorted({m for d in per_col for m in d}):
            rows.append([d.get(mono, sp.Integer(0)) for d in per_col])
    return sp.Matrix(rows)


def _greedy_independent(w: np.ndarray, order: list[int], tol: float = 1e-9) -> list[int]:
    """Indices (in ``order``) of columns that each raise the numeric rank of w."""
    chosen: list[int] = []
    scale = max(np.linalg.norm(w), 1.0)
    for j in order:
        trial = w[:, chosen + [j]]
        if np.linalg.matrix_rank(trial, tol=tol * scale) == len(chosen) + 1:
            chosen.append(j)
    return chosen


def _label(sym: sp.Symbol) -> str:
    return f"beta_{sym.name}"


@per_model
def base_parameters(arm: str | ArmModel) -> BaseParameters:
    """The base parameters of ``arm`` (see the module docstring for the route)."""
    model = resolve(arm)
    y = standard_regressor(model)
    w = coefficient_matrix(y)
    values = parameter_values(model)
    wn = np.array(w.xreplace(values), dtype=float)
    idx = {p: k for k, p in enumerate(PARAMETERS)}
    zero = [p for p in PARAMETERS if not np.any(wn[:, idx[p]])]
    order = [idx[p] for p in PREFERRED_ORDER if p not in zero]
    b = _greedy_independent(wn, order)
    d = [idx[p] for p in PREFERRED_ORDER if p not in zero and idx[p] not in b]
    rows = _greedy_independent(wn[:, b].T, list(range(wn.shape[0])))
    wb, wd = w.extract(list(range(w.rows)), b), w.extract(list(range(w.rows)), d)
    k = sp.simplify(wb.extract(rows, list(range(len(b)))).inv() * wd.extract(rows, list(range(len(d)))))
    if sp.simplify(wb * k - wd) != sp.zeros(w.rows, len(d)):
        raise ArithmeticError("base parameters: the dependent columns are not combinations of the base ones")
    indep = [PARAMETERS[j] for j in b]
    dep = [PARAMETERS[j] for j in d]
    exprs = tuple(sp.expand(indep[i] + sum((k[i, j] * dep[j] for j in range(len(dep))), sp.Integer(0)))
                  for i in range(len(indep)))
    return BaseParameters(
        names=tuple(_label(p) for p in indep),
        independent=tuple(indep),
        expressions=exprs,
        regressor=y.extract([0, 1, 2, 3], b),
        dependent=tuple(dep),
        unidentifiable=tuple(zero),
        k_matrix=k,
    )


def standard_values(model: ArmModel, payload_kg: float = 0.0) -> dict[sp.Symbol, float]:
    """theta of ``model`` (masses and first moments of its gravity links) plus the model numbers."""
    values = parameter_values(model)
    out = dict(values)
    for n in LINK_NAMES:
        out.update({mc: values[MASS[n]] * values[c] for c, mc in zip(COM[n], MOMENT[n])})
    out[PAYLOAD] = float(payload_kg)
    return out


def base_values(arm: str | ArmModel, payload_kg: float = 0.0) -> np.ndarray:
    """beta of the model (kg or kg*m), in the order of ``base_parameters(arm).names``."""
    model = resolve(arm)
    vals = standard_values(model, payload_kg)
    return np.array([float(e.xreplace(vals)) for e in base_parameters(model).expressions])
