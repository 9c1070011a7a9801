"""Item jacobian.formula: the printed column formula [TZ_i ; S(Tp_i) TZ_i] vs the derivative of WHERE.

Left arm; the document's Jacobian is in the TOOL frame with rows in its printed order (wx, wy, wz,
vx, vy, vz), v in m/s per rad/s, omega in rad/s per rad/s.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np
import sympy as sp

from derive.model.parse import ArmModel
from derive.symbolic.arms import per_structure
from derive.verify import document as docmod
from derive.symbolic import kinematics as kin
from derive.verify.common import Doc, inverse_transform, left_model, make_item
from derive.verify.compare import verdict


def tool_in_frames() -> tuple[sp.Matrix, ...]:
    """i_T T for i = 1..4 (the tool frame in frame i), built from the link transforms and 4_T T
    (equal to (0_iT)^-1 0_TT, but much cheaper to simplify)."""
    return _tool_in_frames(left_model())


@per_structure
def _tool_in_frames(model: ArmModel) -> tuple[sp.Matrix, ...]:
    links = kin.link_transforms(model)
    acc = kin.fixed_frame(model, "tool")
    out = []
    for t in reversed(links[1:]):
        out.append(acc)
        acc = kin.simplify_matrix(t * acc)
    out.append(acc)
    return tuple(reversed(out))


def _skew_of(it: Mapping[str, Any]):
    """p -> the printed skew matrix S with (px, py, pz) replaced by p."""
    skew = docmod.matrix(it, "skew_rows")
    px, py, pz = (docmod.parse(v) for v in ("px", "py", "pz"))
    return lambda p: skew.subs({px: p[0], py: p[1], pz: p[2]}, simultaneous=True)


def document_jacobian(it: Mapping[str, Any]) -> sp.Matrix:
    """The printed column formula evaluated symbolically: column i from ``column`` (strings in TZ_i,
    Tp_i and the printed skew matrix S), with Tp_i = position part of (iT_T)^-1 (frame i seen from
    the tool frame) and TZ_i = (iT R)^-1 Z_i; rows in the document's order ``rows_order``."""
    z = sp.Matrix([docmod.parse(v) for v in it["Z_i"]])
    s_of = _skew_of(it)
    cols = []
    for t_it in tool_in_frames():
        t_ti = kin.simplify_matrix(inverse_transform(t_it))
        tz = kin.simplify_matrix(t_it[:3, :3].T * z)
        local = {"S": s_of, "Tp_i": t_ti[:3, 3], "TZ_i": tz}
        parts = [docmod.safe_parse(s, local) for s in it["column"]]
        cols.append(sp.Matrix.vstack(*parts))
    return kin.simplify_matrix(sp.Matrix.hstack(*cols))


def where_jacobian_in_tool(rows_order: list[str]) -> sp.Matrix:
    """Derivative of WHERE (kinematics.jacobian_from_where, base frame, rows v; w) rotated into the
    tool frame: omega_T = R^T omega, v_T = R^T v, rows arranged as ``rows_order`` (e.g. wx..vz)."""
    j = kin.jacobian_from_where(left_model())
    r = kin.where(left_model())[:3, :3]
    v_t, w_t = r.T * j[:3, :], r.T * j[3:, :]
    rows = {f"v{a}": v_t[k, :] for k, a in enumerate("xyz")} | {f"w{a}": w_t[k, :] for k, a in enumerate("xyz")}
    unknown = [n for n in rows_order if n not in rows]
    if unknown:
        raise ValueError(f"jacobian.formula: unknown row names {unknown}")
    return kin.simplify_matrix(sp.Matrix.vstack(*(rows[n] for n in rows_order)))


def check_jacobian(doc: Doc, rng: np.random.Generator) -> dict:
    """The printed column formula vs the derivative of WHERE, both in the tool frame."""
    it = docmod.item(doc, "jacobian.formula")
    ours = where_jacobian_in_tool(list(it["rows_order"]))
    mine = document_jacobian(it)
    status, derived, detail = verdict([("J", mine, ours)], rng)
    derived = {"correct": derived["correct"] if status == "mismatch" else "as printed",
               "J_from_where_tool_frame": derived["J"], "differing_entries": derived["differing_entries"]["J"]}
    detail = ("the printed column formula [TZ_i ; S(Tp_i) TZ_i] (Tp_i from the inverse transform) vs the derivative "
              "of WHERE in the tool frame, rows " + "/".join(it["rows_order"]) + ": " + detail)
    document = {k: it[k] for k in ("column", "rows_order", "Z_i", "skew_rows", "p_definition", "z_definition")}
    return make_item("jacobian.formula", it, status, document, derived, detail)
