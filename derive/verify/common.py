"""Shared pieces of the verification: constants, report numbers, the document's notation, item records.

Conventions used by every item module:
- the document's matrices are for the LEFT arm (table 1), so every check uses the left arm,
  :func:`left_model`: the shipped model data's, or another model file's inside :func:`using_model`;
- lengths in m, masses in kg, angles in rad, torques in N*m;
- an item is {"id", "section", "status" (match|mismatch|approximate), "document", "derived", "detail"};
  "derived" always has "correct" (the correct expression or value, in the document's notation:
  C_i/S_i = cos/sin(theta_i), dx/dy/dz = tool offsets in frame 4).
"""

from __future__ import annotations

from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, Iterator, Mapping

import numpy as np
import sympy as sp

from derive.symbolic import kinematics as kin
from derive.symbolic.algebra import canonical, to_trig
from derive.model.parse import ArmModel
from derive.symbolic.arms import load_model
from derive.symbolic.symbols import FRAME_ORIGIN, Q

ARM = "left"
SEED = 20120122
STATUSES = ("match", "mismatch", "approximate")

Doc = Mapping[str, Mapping[str, Any]]

#: The left-arm model being verified; None: the shipped model data.
_MODEL: ContextVar[ArmModel | None] = ContextVar("derive_verify_model", default=None)


def left_model() -> ArmModel:
    """The left arm under verification: the shipped model data, or the one set by :func:`using_model`."""
    m = _MODEL.get()
    return load_model(ARM) if m is None else m


@contextmanager
def using_model(model: ArmModel) -> Iterator[ArmModel]:
    """Verify ``model`` (a left arm, e.g. ``load_model("left", path)``) inside the ``with`` block.
    A context variable rather than a parameter threaded through every item's helpers."""
    if model.arm != ARM:
        raise ValueError(f"the document's equations are for the left arm; got a {model.arm!r} model")
    token = _MODEL.set(model)
    try:
        yield model
    finally:
        _MODEL.reset(token)


# ----------------------------------------------------------------------------- report numbers
#: The report's figures must not depend on the machine: another CPU's libm, SIMD kernels or BLAS differ
#: in the last ulp, so every figure is printed at a resolution far above its floating-point noise.
#: Significant digits of a figure (round-off of the arithmetic here is ~1e-16 relative).
DIGITS = 9
#: Digits of a least-squares fit's figures: one-ulp perturbations of libm move those of the document's
#: 5 poses by up to 4e-12 relative (its conditioning), five orders below 1e-6.
FIT_DIGITS = 6
#: Absolute resolution (SI units: m, rad, kg, N*m, kg*m^2) of every figure; below it a figure is 0. A
#: difference of two larger numbers is round-off below it, whatever its significant digits say.
ROUND_OFF = 1e-12
_ROUND_OFF_DECIMALS = 12


def num(x: float, digits: int = DIGITS) -> float | None:
    """A report figure: ``digits`` significant digits at most and a resolution of ROUND_OFF (so
    |x| < ROUND_OFF is 0, with no negative zero); None (JSON null) for NaN; an infinity raises
    ValueError (a report never claims one)."""
    x = float(x)
    if x != x:
        return None
    if x in (float("inf"), float("-inf")):
        raise ValueError("a report figure is infinite")
    v = float(f"{round(x, _ROUND_OFF_DECIMALS):.{digits}g}")
    return 0.0 if v == 0 else v


def below(x: float, bound: float, unit: str = "") -> str:
    """Text for a figure expected at round-off level: "< bound" when it is (its noise is never printed),
    else its value at two digits. ``bound`` must sit orders of magnitude above the figure's noise."""
    suffix = f" {unit}" if unit else ""
    return f"< {bound:g}{suffix}" if abs(x) < bound else f"{x:.1e}{suffix}"


def clean(obj: Any, digits: int = DIGITS) -> Any:
    """``obj`` with NumPy scalars/arrays-as-lists turned into JSON types and floats passed through num()."""
    if isinstance(obj, dict):
        return {str(k): clean(v, digits) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v, digits) for v in obj]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return num(obj, digits)
    return obj


# ----------------------------------------------------------------------------- notation
_NOTATION = {
    **{sp.cos(q): sp.Symbol(f"C{i}") for i, q in enumerate(Q, 1)},
    **{sp.sin(q): sp.Symbol(f"S{i}") for i, q in enumerate(Q, 1)},
    **dict(zip(FRAME_ORIGIN["tool"], sp.symbols("dx dy dz"))),
}


def notation(expr: sp.Expr) -> str:
    """``expr`` as a string in the document's notation (C_i, S_i, dx, dy, dz)."""
    e = sp.sympify(expr)
    if e.has(sp.cos, sp.sin):
        e = to_trig(canonical(e)) if _is_trig_poly(e) else e
    return str(e.xreplace(_NOTATION))


def _is_trig_poly(e: sp.Expr) -> bool:
    return not e.has(sp.atan, sp.acos, sp.atan2, sp.sqrt) and all(
        a.args[0] in Q for a in e.atoms(sp.cos, sp.sin))


def matrix_rows(m: sp.Matrix) -> list[list[str]]:
    """The entries of ``m`` as rows of strings in the document's notation."""
    return [[notation(m[r, c]) for c in range(m.cols)] for r in range(m.rows)]


# ----------------------------------------------------------------------------- items
def make_item(item_id: str, doc_item: Mapping[str, Any], status: str, document: Any, derived: dict,
              detail: str, digits: int = DIGITS) -> dict:
    """The report record of one item (ValueError for an unknown status or a missing 'correct'); the
    derived figures at ``digits`` significant digits (see num)."""
    if status not in STATUSES:
        raise ValueError(f"{item_id}: status {status!r} not in {STATUSES}")
    if "correct" not in derived:
        raise ValueError(f"{item_id}: derived needs a 'correct' field")
    return {"id": item_id, "section": str(doc_item.get("section", "")), "status": status,
            "document": clean(document), "derived": clean(derived, digits), "detail": detail}


# ----------------------------------------------------------------------------- transforms and bodies
def inverse_transform(t: sp.Matrix) -> sp.Matrix:
    """Inverse of a 4x4 homogeneous transform (R^T, -R^T p)."""
    return kin.homogeneous(t[:3, :3].T, -t[:3, :3].T * t[:3, 3])


def body_in_frame4(body_name: str) -> tuple[float, np.ndarray]:
    """(mass kg, COM in frame 4 m) of a body fixed to link 4 (finger frames at theta_G = 0), placed
    with the frame origin and rotation rows R_4X of model.toml."""
    m = left_model()
    body = m.bodies[body_name]
    com = np.array(body.com)
    if body.frame == "4":
        return body.mass, com
    frame = m.frames[body.frame]
    return body.mass, np.array(frame.rotation) @ com + np.array(frame.origin)


def combine_bodies(names: tuple[str, ...]) -> tuple[float, np.ndarray]:
    """(total mass kg, combined COM in frame 4 m) of bodies fixed to link 4."""
    parts = [body_in_frame4(n) for n in names]
    mass = sum(p[0] for p in parts)
    return mass, sum(p[0] * p[1] for p in parts) / mass
