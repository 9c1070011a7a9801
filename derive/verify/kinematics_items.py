"""Items fk.* (the printed link and chain transforms) and where.* (the tool frame in the base frame).

Left arm, document DH convention, lengths in m. The document's WHERE assumes the tool offset d_x = 0
(our model has dx from model.toml), so where.* compare with dx substituted by 0.
"""

from __future__ import annotations

import numpy as np
import sympy as sp

from derive.verify import document as docmod
from derive.symbolic import kinematics as kin
from derive.symbolic.algebra import is_zero
from derive.symbolic.symbols import FRAME_ORIGIN, Q
from derive.verify.common import Doc, left_model, make_item, num
from derive.verify.compare import verdict

LINK_IDS = ("fk.T01", "fk.T12", "fk.T23", "fk.T34")
POSITION_IDS = ("where.px", "where.py", "where.pz")


# ----------------------------------------------------------------------------- forward kinematics
def _fk_derived(item_id: str) -> sp.Matrix:
    """Our matrix for an fk.* id: a link transform, a partial chain, or 0_4T (at q = 0 for fk.T04.zero)."""
    links = kin.link_transforms(left_model())
    if item_id in LINK_IDS:
        return links[LINK_IDS.index(item_id)]
    if item_id == "fk.T24":
        return kin.simplify_matrix(links[2] * links[3])
    if item_id == "fk.T14":
        return kin.simplify_matrix(links[1] * links[2] * links[3])
    if item_id == "fk.T04.zero":
        return kin.fk(left_model()).subs({q: 0 for q in Q})
    return kin.fk(left_model())


def check_fk(item_id: str, doc: Doc, rng: np.random.Generator) -> dict:
    """The printed matrix (and its unsimplified form, when transcribed) vs ours."""
    it = docmod.item(doc, item_id)
    ours = _fk_derived(item_id)
    parts = [(key, docmod.matrix(it, key), ours) for key in ("rows", "rows_unsimplified") if key in it]
    status, derived, detail = verdict(parts, rng)
    document = {k: it[k] for k in ("rows", "rows_unsimplified") if k in it}
    return make_item(item_id, it, status, document, derived, detail)


# ----------------------------------------------------------------------------- WHERE
def _tool_dx0() -> sp.Matrix:
    """4_T T with the tool offset dx = 0 (the document's assumption)."""
    return kin.fixed_frame(left_model(), "tool").subs(FRAME_ORIGIN["tool"][0], 0)


def check_where_t04(doc: Doc, rng: np.random.Generator) -> dict:
    """The three printed factors of WHERE: 0_4T, the tool transform (dx = 0) and the station inverse (I)."""
    it = docmod.item(doc, "where.T04")
    parts = [("rows", docmod.matrix(it), kin.fk(left_model())),
             ("tool_rows", docmod.matrix(it, "tool_rows"), _tool_dx0()),
             ("station_inv_rows", docmod.matrix(it, "station_inv_rows"), sp.eye(4))]
    status, derived, detail = verdict(parts, rng)
    dx = left_model().frames["tool"].origin[0]
    detail += f"; model tool offset dx = {num(dx)} m (document: d_x = 0 for this arm)"
    document = {k: it[k] for k in ("rows", "tool_rows", "station_inv_rows")}
    return make_item("where.T04", it, status, document, derived, detail)


def check_where_rotation(doc: Doc, rng: np.random.Generator) -> dict:
    """The printed rotation of 0_T T (and the printed result matrix with the printed px, py, pz)."""
    it = docmod.item(doc, "where.rotation")
    t = kin.where(left_model())
    parts = [("rows", docmod.matrix(it), t[:3, :3])]
    if "result_rows" in it:
        p = sp.Matrix([docmod.parse(v) for v in ("px", "py", "pz")])
        parts.append(("result_rows", docmod.matrix(it, "result_rows"), kin.homogeneous(t[:3, :3], p)))
    status, derived, detail = verdict(parts, rng)
    detail += "; " + _where_self_consistency(doc)
    document = {k: it[k] for k in ("rows", "result_rows") if k in it}
    return make_item("where.rotation", it, status, document, derived, detail)


def _where_self_consistency(doc: Doc) -> str:
    """Does the printed product (printed 0_4T times printed tool transform) give the printed result?"""
    try:
        w = docmod.item(doc, "where.T04")
        product = (docmod.matrix(w, "station_inv_rows") * docmod.matrix(w) * docmod.matrix(w, "tool_rows"))[:3, :3]
        printed = docmod.matrix(docmod.item(doc, "where.rotation"))
    except ValueError as exc:
        return f"self-consistency not checked ({exc})"
    bad = [(r + 1, c + 1) for r in range(3) for c in range(3) if not is_zero(product[r, c] - printed[r, c])]
    if not bad:
        return "the printed product of the printed matrices gives the printed rotation"
    return "the printed product of the printed matrices differs from the printed rotation at " + ", ".join(
        f"({r},{c})" for r, c in bad)


def check_where_position(item_id: str, doc: Doc, rng: np.random.Generator) -> dict:
    """The printed px / py / pz of the tool origin (base frame, m, dx = 0) vs ours."""
    it = docmod.item(doc, item_id)
    k = POSITION_IDS.index(item_id)
    ours = kin.where(left_model())[k, 3].subs(FRAME_ORIGIN["tool"][0], 0)
    d = docmod.parse(it["expr"])
    status, derived, detail = verdict([("expr", sp.Matrix([[d]]), sp.Matrix([[ours]]))], rng)
    if status == "mismatch":
        detail = _offset_free_part(d, ours, k) + "; " + detail
    return make_item(item_id, it, status, {"expr": it["expr"]}, derived, detail + " (dx = 0 as the document states)")


def _offset_free_part(d: sp.Expr, ours: sp.Expr, k: int) -> str:
    """Which entry of 0_4T the document's offset-free part equals (the correct one is row k+1, col 4)."""
    t04 = kin.fk(left_model())
    rest = d - (ours - t04[k, 3])  # the document's expression minus our offset terms
    for r in range(3):
        for c in range(4):
            if is_zero(rest - t04[r, c]):
                if (r, c) == (k, 3):
                    return "the non-offset part is the correct 0_4T entry; the dy/dz terms are wrong"
                return f"the part without dy/dz is 0_4T entry ({r + 1},{c + 1}) instead of ({k + 1},4)"
    return "the part without dy/dz equals no entry of 0_4T"
