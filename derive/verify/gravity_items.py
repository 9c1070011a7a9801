"""Item gravity.formula: the printed recursive moment formula vs minus the gradient of the potential.

Sign convention: the document's M_i is the torque gravity applies (N*m); the toolkit's holding torque
is tau = dV/dq, so M = -tau. Left arm, gravity along -z0, payload (kg) at the tool origin.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np
import sympy as sp

from derive.verify import document as docmod
from derive.symbolic import gravity as grav
from derive.symbolic import kinematics as kin
from derive.symbolic.algebra import is_zero
from derive.symbolic.symbols import COM, FRAME_ORIGIN, MASS, PAYLOAD
from derive.verify.common import Doc, inverse_transform, left_model, make_item
from derive.verify.compare import verdict


def _bound(text: str, **values: int) -> int:
    """A printed summation/product bound (e.g. 'i + 1') evaluated at the given integers."""
    e = docmod.parse(str(text))
    return int(e.subs({sp.Symbol(k, real=True): v for k, v in values.items()}))


def _elements() -> dict[int, tuple[sp.Expr, sp.Matrix]]:
    """{j: (mass, COM in frame j)}: links 1..4, and element 5 = the payload at the tool origin."""
    names = ("pan", "tilt", "roll", "forearm")
    elements = {j + 1: (MASS[n], sp.Matrix(COM[n])) for j, n in enumerate(names)}
    elements[5] = (PAYLOAD, sp.Matrix(FRAME_ORIGIN["tool"]))
    return elements


def _moment(it: Mapping[str, Any], i: int, frames: list[sp.Matrix], g0: sp.Matrix) -> sp.Matrix:
    """The printed sum for joint i: sum_j m_j (iG_j x ig), a 3-vector in frame i."""
    elements, n = _elements(), int(it["n"])
    g_i = frames[_bound(it["rot_product_upper"], i=i) + 1][:3, :3].T * g0
    total = sp.zeros(3, 1)
    for j in range(_bound(it["sum_lower"], i=i), min(_bound(it["sum_upper"], i=i, n=n), n) + 1):
        mass, p = elements[j]
        a, b = _bound(it["G_product_lower"], i=i, j=j), _bound(it["G_product_upper"], i=i, j=j)
        t_ab = inverse_transform(frames[a]) * frames[b + 1]
        total += mass * (t_ab[:3, :3] * p + t_ab[:3, 3]).cross(g_i)
    return total


def document_gravity_formula(it: Mapping[str, Any]) -> sp.Matrix:
    """The printed recursive formula, 4x1 (N*m): M_i = [sum_{j=lower}^{upper} m_j (iG_j x ig)]_component
    with ig = [prod_{z=0}^{rot upper} z_{z+1}R]^-1 g0 and iG_j = prod_{z=G lower}^{G upper} z_{z+1}T jG_j.
    Elements j = 1..4 are the links of frames 1..4 (COM in frame j); element 5 is the payload at the
    tool origin, fixed to link 4 (its 'frame 5' coincides with frame 4)."""
    g0 = sp.Matrix([docmod.parse(v) for v in it["g0"]])
    frames = [sp.eye(4), *kin.base_transforms(left_model())]
    frames.append(frames[4])  # element 5 (payload) is fixed to link 4
    comp = "xyz".index(str(it["torque_component"]))
    return kin.simplify_matrix(sp.Matrix([_moment(it, i, frames, g0)[comp] for i in range(1, 5)]))


def check_gravity_formula(doc: Doc, rng: np.random.Generator) -> dict:
    """match iff the printed formula equals -dV/dq (symbolically and at random points)."""
    it = docmod.item(doc, "gravity.formula")
    mine = document_gravity_formula(it)
    minus_tau = -grav.torque_from_potential(left_model())
    status, derived, detail = verdict([("M", mine, minus_tau)], rng)
    same_impl = all(is_zero(a - b) for a, b in zip(mine, grav.document_moments(left_model())))
    detail = ("the printed recursive formula (bounds as transcribed, payload at the tool origin as element 5) vs "
              "minus the gradient of the potential energy (document M = -tau, tau = dV/dq the holding torque): "
              + detail + f"; derive.symbolic.gravity.document_moments {'agrees' if same_impl else 'DISAGREES'}")
    derived = {"correct": derived["correct"] if status == "mismatch" else "as printed (M_i = -dV/dq_i)",
               "minus_dV_dq": derived["M"], "differing_entries": derived["differing_entries"]["M"],
               "sign_convention": "M_i (document) = torque applied by gravity = -tau_i (holding torque)"}
    document = {k: it[k] for k in ("moment_text", "g0", "n", "sum_lower", "sum_upper", "rot_product_upper",
                                   "G_product_lower", "G_product_upper", "torque_component")}
    return make_item("gravity.formula", it, status, document, derived, detail)
