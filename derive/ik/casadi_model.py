"""CasADi functions of the arm model, converted from the SymPy expressions (never re-typed).

A small tree walker (:func:`to_casadi`) maps each SymPy node (Add, Mul, Pow, sin, cos, atan2, ...)
to the same CasADi SX operation, after the model numbers of the arm are substituted
(:func:`derive.symbolic.symbols.parameter_values`). The resulting functions therefore compute exactly the
expressions of :mod:`derive.symbolic.kinematics` and :mod:`derive.symbolic.gravity`:

- ``where_function(arm)``: q (4x1, rad) -> 0_TT (4x4): the tool frame in the base frame (m).
- ``jacobian_function(arm, frame)``: q -> 6x4; "base": rows (vx, vy, vz, wx, wy, wz) in the base
  frame; "tool": the document's form, rows (wx, wy, wz, vx, vy, vz) in the tool frame.
- ``gravity_function(arm)``: (q, payload_kg) -> holding torque tau = dV/dq (4x1, N*m).
- ``fk_function(arm)``: q -> 0_4T (4x4).

Each function is built once per arm (cached) and is differentiable by CasADi's AD (used by the IK).
For the shipped model the four functions are built from the committed generated code instead
(generated/python/ade_model.py: the same SymPy expressions, printed by ``derive all``), evaluated on SX
symbols, so that building an IK problem imports no SymPy and derives nothing (derive.numeric.generated).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Callable, Iterable, Sequence

from typing import TYPE_CHECKING

import casadi as ca

from derive.model.parse import ArmModel
from derive.numeric import generated
from derive.symbolic.arms import resolve

if TYPE_CHECKING:
    import sympy as sp


@lru_cache(maxsize=None)
def _unary() -> dict[type, Callable[[ca.SX], ca.SX]]:
    import sympy as sp

    return {sp.sin: ca.sin, sp.cos: ca.cos, sp.tan: ca.tan, sp.asin: ca.asin, sp.acos: ca.acos, sp.atan: ca.atan,
            sp.exp: ca.exp, sp.log: ca.log, sp.Abs: ca.fabs, sp.sinh: ca.sinh, sp.cosh: ca.cosh, sp.tanh: ca.tanh}


class _Walker:
    """Memoised SymPy -> CasADi SX conversion (shared subtrees are converted once)."""

    def __init__(self, symbols: dict[sp.Symbol, ca.SX]) -> None:
        self.memo: dict[sp.Basic, ca.SX] = dict(symbols)

    def __call__(self, e: sp.Basic) -> ca.SX:
        hit = self.memo.get(e)
        if hit is None:
            hit = self._convert(e)
            self.memo[e] = hit
        return hit

    def _convert(self, e: sp.Basic) -> ca.SX:
        import sympy as sp

        if e.is_Number or isinstance(e, sp.NumberSymbol):
            return ca.SX(float(e))
        if e.is_Symbol:
            raise ValueError(f"to_casadi: free symbol {e} has no CasADi counterpart (substitute its value)")
        if e.is_Add:
            return _fold(ca.SX.__add__, (self(a) for a in e.args))
        if e.is_Mul:
            return _fold(ca.SX.__mul__, (self(a) for a in e.args))
        if e.is_Pow:
            return self._pow(e)
        if isinstance(e, (sp.Max, sp.Min)):
            op = ca.fmax if isinstance(e, sp.Max) else ca.fmin
            return _fold(op, (self(a) for a in e.args))
        if isinstance(e, sp.atan2):
            return ca.atan2(self(e.args[0]), self(e.args[1]))
        fn = _unary().get(type(e))
        if fn is not None:
            return fn(self(e.args[0]))
        raise ValueError(f"to_casadi: unsupported SymPy node {type(e).__name__}: {e}")

    def _pow(self, e: sp.Pow) -> ca.SX:
        import sympy as sp

        base, expo = e.args
        b = self(base)
        if expo == sp.Rational(1, 2):
            return ca.sqrt(b)
        if expo == sp.Rational(-1, 2):
            return 1 / ca.sqrt(b)
        if expo.is_Integer:
            n = int(expo)
            return ca.constpow(b, n) if n >= 0 else 1 / ca.constpow(b, -n)
        return ca.power(b, self(expo))


def _fold(op: Callable[[ca.SX, ca.SX], ca.SX], items: Iterable[ca.SX]) -> ca.SX:
    it = iter(items)
    acc = next(it)
    for x in it:
        acc = op(acc, x)
    return acc


def to_casadi(exprs: sp.Matrix, symbols: Sequence[sp.Symbol], sx: Sequence[ca.SX]) -> ca.SX:
    """Convert a SymPy matrix whose only free symbols are ``symbols`` into an SX matrix of the same
    shape, with ``symbols[i]`` replaced by the scalar SX ``sx[i]``."""
    walker = _Walker(dict(zip(symbols, sx)))
    rows, cols = exprs.shape
    out = ca.SX.zeros(rows, cols)
    for r in range(rows):
        for c in range(cols):
            out[r, c] = walker(exprs[r, c])
    return out


def matrix_function(name: str, expr: sp.Matrix, symbols: Sequence[sp.Symbol], arm: str) -> ca.Function:
    """A casadi.Function of one vector input (the ``symbols``, in order) returning ``expr`` with the
    model numbers of ``arm`` substituted."""
    x = ca.SX.sym("x", len(symbols))
    out = to_casadi(numeric_expr(expr, arm), symbols, [x[i] for i in range(len(symbols))])
    return ca.Function(f"{name}_{resolve(arm).arm}", [x], [out])


def numeric_expr(expr: sp.Matrix, arm: str) -> sp.Matrix:
    """``expr`` with the model numbers of ``arm`` substituted (only joint/payload symbols remain)."""
    from derive.symbolic.symbols import parameter_values

    return expr.xreplace(parameter_values(resolve(arm)))


def _q_sx() -> ca.SX:
    return ca.SX.sym("q", 4)


def _generated_function(name: str, arm: ArmModel, with_payload: bool) -> ca.Function | None:
    """``name`` from the committed generated code on SX symbols, or None when ``arm`` is not the shipped model."""
    fn = generated.function(arm, name)
    if fn is None:
        return None
    q = _q_sx()
    inputs = [q] + ([ca.SX.sym("payload_kg")] if with_payload else [])
    rows, cols = generated.shape(name)
    entries = [ca.SX(e) for e in fn(*inputs, ca)]
    out = ca.reshape(ca.vertcat(*entries), cols, rows).T  # row-major entries
    return ca.Function(f"{name}_{arm.arm}", inputs, [out], ["q", "payload_kg"][: len(inputs)], [name])


def _function(name: str, build: Callable[[ArmModel], sp.Matrix], arm: ArmModel, with_payload: bool = False) -> ca.Function:
    """q (and payload) -> the matrix ``name``: generated code for the shipped model, else converted from
    the SymPy expression ``build(arm)``."""
    fast = _generated_function(name, arm, with_payload)
    if fast is not None:
        return fast
    from derive.symbolic.symbols import PAYLOAD, Q

    expr = build(arm)
    q = _q_sx()
    symbols: list[sp.Symbol] = list(Q)
    scalars = [q[i] for i in range(4)]
    inputs = [q]
    if with_payload:
        m = ca.SX.sym("payload_kg")
        symbols.append(PAYLOAD)
        scalars.append(m)
        inputs.append(m)
    out = to_casadi(numeric_expr(expr, arm), symbols, scalars)
    names = ["q", "payload_kg"][: len(inputs)]
    return ca.Function(f"{name}_{resolve(arm).arm}", inputs, [out], names, [name])


def _kin(name: str) -> Callable[[ArmModel], sp.Matrix]:
    """The derivation of ``name`` (SymPy route only: imported when a model other than the shipped one is used)."""
    from derive.symbolic import gravity as grav
    from derive.symbolic import kinematics as kin

    return {"where": kin.where, "fk": kin.fk, "jacobian_base": kin.jacobian_base, "jacobian_tool": kin.jacobian_tool,
            "gravity": grav.gravity_torque}[name]


@lru_cache(maxsize=None)
def where_function(arm: str | ArmModel = "left") -> ca.Function:
    """Craig's WHERE (station = base): q (rad) -> 0_TT, the tool frame in the base frame (4x4, m)."""
    return _function("where", lambda m: _kin("where")(m), resolve(arm))


@lru_cache(maxsize=None)
def fk_function(arm: str | ArmModel = "left") -> ca.Function:
    """q (rad) -> 0_4T, frame 4 in the base frame (4x4, m)."""
    return _function("fk", lambda m: _kin("fk")(m), resolve(arm))


@lru_cache(maxsize=None)
def jacobian_function(arm: str | ArmModel = "left", frame: str = "base") -> ca.Function:
    """q (rad) -> 6x4 Jacobian. frame="base": rows (vx, vy, vz, wx, wy, wz), base frame;
    frame="tool": the document's form, rows (wx, wy, wz, vx, vy, vz), tool frame."""
    if frame not in ("base", "tool"):
        raise ValueError(f"frame must be 'base' or 'tool', got {frame!r}")
    name = f"jacobian_{frame}"
    return _function(name, lambda m: _kin(name)(m), resolve(arm))


@lru_cache(maxsize=None)
def gravity_function(arm: str | ArmModel = "left") -> ca.Function:
    """(q rad, payload_kg) -> holding torque tau = dV/dq (4x1, N*m); payload is a point mass at the
    tool origin. The document's M_i is -tau."""
    return _function("gravity", lambda m: _kin("gravity")(m), resolve(arm), with_payload=True)
