"""What verification.md says about each item: the cause in one sentence, the printed and the correct
expressions (typeset with sympy.latex), and the numbers that decide the status.

Everything here is computed from the report item (the document's strings are re-parsed with
derive.verify.document, the derived strings are in the same notation) and, for the matrix items, from
derive.verify.explain's search of the smallest edits. Nothing is looked up in a list of known answers.
"""

from __future__ import annotations

from typing import Any, Callable, Mapping

import numpy as np
import sympy as sp

from derive.symbolic.pointing import TARGET
from derive.symbolic.symbols import FRAME_ORIGIN, Q
from derive.verify import document as docmod
from derive.verify.explain import Explanation, smallest_edits

Item = Mapping[str, Any]
Formula = tuple[str, str, str]  # (label, printed LaTeX, correct LaTeX)

_DISPLAY = {**{sp.cos(q): sp.Symbol(f"C_{i}") for i, q in enumerate(Q, 1)},
            **{sp.sin(q): sp.Symbol(f"S_{i}") for i, q in enumerate(Q, 1)},
            **{q: sp.Symbol(f"theta_{i}") for i, q in enumerate(Q, 1)},
            **dict(zip(FRAME_ORIGIN["tool"], sp.symbols("d_x d_y d_z"))),
            **dict(zip(TARGET, sp.symbols("x_a y_a z_a")))}


def tex(e: sp.Expr | str) -> str:
    """LaTeX of an expression in the document's notation (C_i, S_i, d_x.., x_a..), products with a centre dot."""
    e = docmod.parse(e) if isinstance(e, str) else e
    return sp.latex(e.xreplace(_DISPLAY), mul_symbol="dot")


def _plain(e: sp.Expr) -> str:
    """Short text form (C1·S3·C4) of an expression, for the cause sentence."""
    names = {**{sp.cos(q): sp.Symbol(f"C{i}") for i, q in enumerate(Q, 1)},
             **{sp.sin(q): sp.Symbol(f"S{i}") for i, q in enumerate(Q, 1)},
             **dict(zip(FRAME_ORIGIN["tool"], sp.symbols("dx dy dz")))}
    return str(e.xreplace(names)).replace("**", "^").replace("*", "·")


# ----------------------------------------------------------------------------- matrix items
def _edit_words(x: Explanation) -> str:
    """'S1·S2·C4 should be S1·S3·C4' / 'the sign of ... is wrong' / 'term ... is missing' for one explanation."""
    words = []
    for e in x.edits:
        if e.kind == "substitute":
            words.append(f"{_plain(e.before)} where {_plain(e.after)} belongs")
        elif e.kind == "sign":
            words.append(f"the sign of {_plain(e.before)} is wrong")
        elif e.kind == "extra":
            words.append(f"the factor {_plain(e.before)} does not belong")
        elif e.kind == "drop":
            words.append(f"the term {_plain(e.before)} does not belong")
        else:
            words.append(f"the term {_plain(e.after)} is missing")
    return " and ".join(words)


def _substitution_context(x: Explanation, printed: sp.Expr) -> str:
    """For a one-letter substitution: the printed term containing it and that term corrected."""
    e = x.edits[0]
    if len(x.edits) != 1 or e.kind != "substitute":
        return _edit_words(x)
    for term in sp.Add.make_args(sp.expand(printed)):
        fixed = term.xreplace({e.before: e.after})
        if term.has(e.before) and fixed in sp.Add.make_args(sp.expand(x.edited)):
            return f"{_plain(term)} should be {_plain(fixed)}"
    return _edit_words(x)


def matrix_explanations(item: Item, rng: np.random.Generator) -> list[dict[str, Any]]:
    """Per differing entry of every matrix field: printed and correct SymPy, and the smallest edits."""
    out: list[dict[str, Any]] = []
    differing = item["derived"].get("differing_entries", {})
    if not isinstance(differing, dict):  # a formula evaluated to a matrix (jacobian/gravity): no printed entries
        return out
    for label, entries in differing.items():
        doc_rows, our_rows = item["document"].get(label), item["derived"].get(label)
        if doc_rows is None or our_rows is None:
            continue
        for r, c in entries:
            if isinstance(doc_rows, str) or isinstance(our_rows, str):
                printed, ours = docmod.parse(doc_rows), docmod.parse(our_rows)
            else:
                printed, ours = docmod.parse(doc_rows[r - 1][c - 1]), docmod.parse(our_rows[r - 1][c - 1])
            out.append({"label": label, "entry": (r, c), "printed": printed, "correct": ours,
                        "explanations": smallest_edits(printed, ours, rng)})
    return out


def _matrix_cause(item: Item, found: list[dict[str, Any]]) -> str:
    if not found:
        if item["status"] != "match":
            return _first_clause(item)
        return "The printed expression equals the derived one, symbolically and at random points."
    parts, unexplained = [], []
    for f in found:
        where = "" if f["label"] == "expr" else f"entry ({f['entry'][0]},{f['entry'][1]}): "
        if f["explanations"]:
            x = f["explanations"][0]
            n = len(x.edits)
            parts.append(where + _substitution_context(x, f["printed"]) + ("" if n == 1 else f" ({n} edits)"))
        else:
            unexplained.append(f["entry"])
    head = ("One typo: " if len(parts) == 1 and not unexplained else
            f"{len(found)} differing entr{'y' if len(found) == 1 else 'ies'}: ")
    tail = ""
    if unexplained:
        tail = ("; no edit of at most two letters, signs or terms explains entr"
                + ("y " if len(unexplained) == 1 else "ies ") + ", ".join(f"({r},{c})" for r, c in unexplained))
    if not parts:
        return _first_clause(item)[:-1] + " (no edit of at most two letters, signs or terms explains it)."
    return head + "; ".join(parts) + tail + "."


def _matrix_formulas(found: list[dict[str, Any]]) -> list[Formula]:
    return [("" if f["label"] == "expr" else f"{f['label']} entry ({f['entry'][0]},{f['entry'][1]})", tex(f["printed"]),
             tex(f["correct"])) for f in found]


def _printed_matrices(item: Item) -> list[Formula]:
    """The printed matrices (or expression) of a matching item, typeset once: printed = correct."""
    out = []
    for label, value in item["document"].items():
        if isinstance(value, list) and value and all(isinstance(r, list) for r in value):
            out.append((label, tex(docmod.matrix(item["document"], label)), "the same"))
        elif label == "expr":
            out.append(("", tex(value), "the same"))
    return out


# ----------------------------------------------------------------------------- other items
def _pointing(item: Item) -> tuple[str, list[Formula], list[str]]:
    d, doc = item["derived"], item["document"]
    theirs = d["document_formula"]
    hyp = d["hypotheses"]
    fixes = [k for k, v in hyp.items() if v["fraction_ok"] == 1.0]
    fails = [k for k, v in theirs["per_quadrant"].items() if v < 1.0]
    if not fails:
        cause = "The printed formulas point y_2 at every target."
    elif fixes:
        steps = {"atan(a/b) -> atan2(a, b)": "atan(a/b) loses the quadrant (it needs atan2)",
                 "atan2 and sqrt restored in the tilt denominator": "the tilt's denominator lacks its square root "
                 "(and atan needs atan2)"}
        cause = (f"The printed formula points at {theirs['fraction_ok']:.0%} of the targets because "
                 f"{steps.get(fixes[0], fixes[0])}: with that correction it points at all of them.")
    else:
        cause = f"The printed formula points at {theirs['fraction_ok']:.0%} of the targets and no tested correction fixes it."
    formulas = [("pan", tex(doc["pan"]), tex(hyp[fixes[0]]["pan"]) if fixes else "")]
    formulas.append(("tilt", tex(doc["tilt"]), tex(hyp[fixes[0]]["tilt"]) if fixes else ""))
    numbers = [f"targets pointed at (angle < {d['tolerance_rad']:g} rad): printed {theirs['fraction_ok']:.1%} of "
               f"{theirs['targets']}, per quadrant " + ", ".join(f"{k} {v:.0%}" for k, v in theirs["per_quadrant"].items()),
               f"derive.symbolic.pointing: {d['derived_formula']['fraction_ok']:.1%}"]
    numbers += [f"correction '{k}': {v['fraction_ok']:.1%}" for k, v in hyp.items()]
    return cause, formulas, numbers


def _workspace(item: Item) -> tuple[str, list[Formula], list[str]]:
    d, doc = item["derived"], item["document"]
    printed, exact, closed = doc["value"], d["distance_m"], d["document_closed_form_m"]
    which = "minimum" if item["id"].endswith("xmin") else "maximum"
    rounds = round(closed, 3) == printed
    if item["status"] == "match":
        cause = f"The printed {printed} m is the exact {which} {exact:.6f} m rounded to the printed digits."
    elif item["status"] == "approximate":
        cause = (f"A correct approximation: the printed {printed} m is " +
                 (f"the document's own approximate closed form ({closed:.6f} m) rounded, " if rounds else "")
                 + f"{abs(d['difference_m']) * 1e3:.2f} mm from the exact {which} {exact:.6f} m.")
    else:
        cause = f"The printed {printed} m is {abs(d['difference_m']) * 1e3:.2f} mm from the exact {which} {exact:.6f} m."
    formulas = [("x (printed closed form)", tex(doc["x"]), f"{exact:.6f}\\ \\mathrm{{m}}")]
    numbers = [f"printed {printed} m; the printed closed form with its numbers {closed:.6f} m "
               f"({'rounds' if rounds else 'does not round'} to it)",
               f"exact {which} {exact:.6f} m at θ3, θ4 = {d['q_deg'][2]}°, {d['q_deg'][3]}° (dense grid "
               f"{d['grid_distance_m']:.6f} m); difference {d['difference_m'] * 1e3:+.2f} mm"]
    return cause, formulas, numbers


def _first_clause(item: Item) -> str:
    text = item["detail"].split("; ")[0]
    return text[:1].upper() + text[1:] + ("" if text.endswith(".") else ".")


def _gravity_model(item: Item) -> tuple[str, list[Formula], list[str]]:
    d = item["derived"]
    best = d["best_variant"]
    any_variant = d["reproduced_by_any_variant"]
    largest = float(np.nanmax(np.abs(np.array(item["document"]["rows"], dtype=float)[:, 4:]
                                      - np.array(d["M_minus_tau_Nm"], dtype=float))))
    cause = ("The printed model table follows from the printed mass properties." if d["reproduced_from_printed_parameters"]
             else f"The printed model table does not follow from the printed mass properties (up to {largest:.3f} N·m off), "
             + ("but a variant reproduces it." if any_variant else f"and none of the {len(d['variants'])} variants tried "
                "(link-4 body × angle signs × gravity sign, sign fitted per axis) reproduces it."))
    numbers = [f"best of {len(d['variants'])} variants: {best['link4']}, angles {best['angles']}, g {best['gravity']}, "
               "rms per axis " + ", ".join(f"{r:.3f}" for r in best["rms_per_axis"]) + " N·m",
               f"tolerance {d['tolerance_relative']:g} relative"]
    return cause, [], numbers


def sensor_sign_hypothesis(item: Item) -> list[str]:
    """Per axis of gravity.table.measured: the sign the least-squares fit prefers and the residual under each
    sign choice (N·m), worded as a hypothesis with the number of poses used."""
    out = []
    for a in item["derived"]["axes"]:
        plus, minus = a.get("rms_if_sign_plus"), a.get("rms_if_sign_minus")
        if a["sign_vs_our_M"] == 0:
            out.append(f"{a['axis']}: undetermined (our model is zero at every pose), {a['cells_used']} pose(s)")
            continue
        reads = "M (the torque gravity applies)" if a["sign_vs_our_M"] > 0 else "τ = −M (the holding torque)"
        ratio = (max(plus, minus) / min(plus, minus)) if plus is not None and min(plus, minus) > 0 else float("inf")
        out.append(f"{a['axis']}: reads {reads}? rms {plus:.3f} N·m if +M, {minus:.3f} N·m if −M "
                   f"({ratio:.1f}× apart), {a['cells_used']} pose(s)")
    return out


def _reversals(item: Item) -> str:
    """Which fitted sensor signs the documented sensor reversals (model data position_sign: joint angle =
    sign * sensor angle) predict, if an unreversed sensor reads M."""
    from derive.symbolic.arms import load_model
    from derive.verify.common import ARM

    signs = load_model(ARM).position_sign
    fitted = [(a["axis"], a["sign_vs_our_M"], s) for a, s in zip(item["derived"]["axes"], signs) if a["sign_vs_our_M"]]
    agree = [ax for ax, f, s in fitted if f == s]
    differ = [ax for ax, f, s in fitted if f != s]
    return ("reading M except where the document reports a reversed sensor predicts the sign of "
            + (", ".join(agree) if agree else "no axis")
            + (f" but not {', '.join(differ)}" if differ else ""))


def _gravity_measured(item: Item) -> tuple[str, list[Formula], list[str]]:
    d = item["derived"]
    poses = len(item["document"]["rows"])
    cause = (_first_clause(item)[:-1] + f"; the per-axis sensor sign is a hypothesis from {poses} poses "
             f"({d['unknown_cells_excluded']} cell '???'), and {_reversals(item)}.")
    return cause, [], sensor_sign_hypothesis(item)


def _ik(item: Item) -> tuple[str, list[Formula], list[str]]:
    d = item["derived"]
    dr = d["derived_route_simplified_ik"]
    p = d["printed_pairing"]
    cause = (f"An approximation, as the document says: neglecting a3, d4 and dz leaves the tool "
             f"{dr['rigid_offset_m'] * 1e3:.1f} mm off wherever the simplified arm reaches, within the "
             f"{d['tolerance_m'] * 1e3:.1f} mm bound |a3| + |d4| + |dz|." if item["status"] == "approximate" else
             f"The simplified IK misses by up to {p['max_m'] * 1e3:.1f} mm, beyond the bound {d['tolerance_m'] * 1e3:.1f} mm.")
    doc = item["document"]
    formulas = [("θ2 (solution 1)", tex(doc["theta2_solution1"]), ""), ("θ4 (solution 1)", tex(doc["theta4_solution1"]), "")]
    numbers = [f"full-model error over {d['targets']} targets: median {p['median_m'] * 1e3:.1f} mm, 95 % "
               f"{p['p95_m'] * 1e3:.1f} mm, max {p['max_m'] * 1e3:.1f} mm; bound {d['tolerance_m'] * 1e3:.1f} mm",
               f"swapped sign pairing: median {d['swapped_pairing']['median_m'] * 1e3:.1f} mm",
               f"acos clipped for {d['acos_clipped']} targets"]
    return cause, formulas, numbers


def _mass_block(item: Item) -> tuple[str, list[Formula], list[str]]:
    d = item["derived"]
    if not d["mass_holds"]:
        return _generic(item)
    cause = (f"The block is both fingers together: its mass is their sum exactly, and forearm + block land "
             f"{d['distance_forearm_mm']:.3f} mm from the forearm-with-gripper COM"
             + (f" (within {d['tolerance_com_mm']:g} mm, not exact)." if item["status"] == "approximate" else "."))
    numbers = [f"mass {item['document']['mass']} kg; fingers {d['sum_fingers_kg']:.8f} kg; forearm_with_gripper - forearm "
               f"{d['forearm_difference_kg']:.8f} kg",
               f"COM distance {d['distance_forearm_mm']:.3f} mm (match within {d['exact_com_mm']:g} mm, approximate within "
               f"{d['tolerance_com_mm']:g} mm)"]
    return cause, [], numbers


def _mass_fingers(item: Item) -> tuple[str, list[Formula], list[str]]:
    d = item["derived"]
    s, z = d["finger_orientation_search"], d["dz_shift"]
    if item["status"] != "mismatch":
        return _generic(item)
    cause = (f"With the assumed finger orientations the fingers' COM is {d['distance_mm']:.3f} mm from the block's, "
             f"{z['z_residual_inch']:+.4f} inch along z_4, i.e. {z['nearest_sixteenth_inch']} inch "
             f"(to {z['off_by_m'] * 1e6:.3f} µm); no axis-aligned orientation pair fits "
             f"({s['within_tolerance']} of {s['pairs']}), so the printed finger-origin dz or the fingers' COM z is off by "
             f"{z['nearest_sixteenth_inch']} inch." if not s["within_tolerance"] else _first_clause(item))
    numbers = [f"distance {d['distance_mm']:.3f} mm (tolerance {d['tolerance_com_mm']:g} mm)",
               f"with finger-origin dz {z['shifted_finger_dz_m']:.5f} m instead of {z['printed_finger_dz_m']:.5f} m: "
               f"{z['distance_with_shifted_dz_m'] * 1e3:.3f} mm from the printed block COM, "
               f"{z['distance_with_shifted_dz_to_forearm_implied_m'] * 1e3:.5f} mm from the one implied by the forearm masses",
               f"best axis-aligned orientation pair: {s['best_distance_m'] * 1e3:.3f} mm"]
    return cause, [], numbers


def _generic(item: Item) -> tuple[str, list[Formula], list[str]]:
    return _first_clause(item), [], [c for c in item["detail"].split("; ")[1:4]]


_SPECIAL: dict[str, Callable[[Item], tuple[str, list[Formula], list[str]]]] = {
    "pointing.": _pointing, "workspace.": _workspace, "gravity.table.model": _gravity_model,
    "gravity.table.measured": _gravity_measured, "ik.": _ik, "mass.gripper_block": _mass_block,
    "mass.finger_frames": _mass_fingers,
}


def _sym(name: str) -> sp.Symbol:
    return sp.Symbol(name)


def _relation_formulas(item: Item) -> list[Formula]:
    """The relations an item without printed matrices rests on, typeset by sympy.latex: the document's
    relation where it prints one (label, printed, "the same"), and the derived one ("", "", derived)."""
    i, j, n = sp.symbols("i j n", integer=True)
    m_i, tau_i, theta_i = _sym("M_i"), _sym("tau_i"), _sym("theta_i")
    potential = sp.Function("V")(*sp.symbols("theta_1:5"))  # V(q): a partial derivative per joint
    holding = ("holding torque", "", sp.latex(sp.Eq(tau_i, sp.Derivative(potential, theta_i))) + r",\quad "
               + sp.latex(sp.Eq(m_i, -tau_i)))
    k, raw, s, r0 = _sym("k_i"), _sym("r_i"), _sym("s_i"), _sym("r_{0,i}")
    m, c, e, io, ic = _sym("m"), sp.MatrixSymbol("c", 3, 1), sp.Identity(3), sp.MatrixSymbol("I_O", 3, 3), sp.MatrixSymbol("I_C", 3, 3)
    mg, cg = sp.symbols("m_GU m_GD"), sp.symbols("c_GU c_GD")
    ident = item["id"]
    if ident == "gravity.formula":
        cross = _sym(r"\left({}^{i}G_{j} \times {}^{i}g\right)")
        return [("moment", sp.latex(sp.Eq(m_i, sp.Sum(_sym("m_j") * cross, (j, i, n)))), "the same"), holding]
    if ident == "gravity.table.model":
        return [holding]
    if ident == "gravity.table.measured":
        return [("sensor units", sp.latex(sp.Eq(_sym("M_{iz}"), k * raw)), "the same"), holding]
    if ident == "mass.gripper_block":
        return [("mass", sp.latex(sp.Eq(_sym("m_{block}"), mg[0] + mg[1])), "the same"),
                ("centre of mass", "", sp.latex(sp.Eq(_sym("c_{forearm+block}"), (_sym("m_f") * _sym("c_f") + _sym("m_b") * _sym("c_b")) / (_sym("m_f") + _sym("m_b")))))]
    if ident == "mass.finger_frames":
        return [("centre of mass", "", sp.latex(sp.Eq(_sym("c_{block}"), (mg[0] * cg[0] + mg[1] * cg[1]) / (mg[0] + mg[1]))))]
    if ident == "mass.inertia_reference":
        return [("reference point", "", sp.latex(sp.Eq(ic, io - m * (_sym(r"\lVert c \rVert^{2}") * e - c * c.T)))),
                ("products", "", sp.latex(sp.Eq(_sym("I_{xy}"), -_sym(r"\int x y \, dm"))))]
    if ident == "sensors.torque_sign":
        return [("holding torque from a reading", "", sp.latex(sp.Eq(tau_i, s * k * (raw - r0))))]
    if ident == "regressor.base_parameters":
        arms = item["derived"].get("arms", [])
        out = []
        for a in arms[:1]:
            for bp in a.get("base_parameters", []):
                expr = sp.parse_expr(bp["expression"], local_dict={}, global_dict={"Symbol": sp.Symbol, "Integer": sp.Integer,
                                                                                   "Float": sp.Float, "Rational": sp.Rational})
                out.append((f"{a['arm']} arm", "", sp.latex(sp.Eq(_sym(bp["name"]), expr))))
        return out
    return []


def describe(item: Item, rng: np.random.Generator) -> dict[str, Any]:
    """{"cause": one sentence, "formulas": [(label, printed LaTeX, correct LaTeX)], "numbers": [str]}.
    An empty printed LaTeX marks a derived relation the document does not print."""
    for prefix, fn in _SPECIAL.items():
        if item["id"].startswith(prefix):
            cause, formulas, numbers = fn(item)
            return {"cause": cause, "formulas": formulas or _relation_formulas(item), "numbers": numbers}
    if not isinstance(item.get("document"), dict) or item["id"] in ("gravity.formula", "mass.inertia_reference"):
        cause, formulas, numbers = _generic(item)  # a table, readings or a textual formula: no printed matrices
        return {"cause": cause, "formulas": formulas or _relation_formulas(item), "numbers": numbers}
    found = matrix_explanations(item, rng)
    numbers = ["exact (symbolic) and numeric (random points) comparisons: " + item["detail"].split("; ")[0]]
    numbers += [c for c in item["detail"].split("; ")[1:] if "printed product" in c or "dx" in c or "DISAGREE" in c]
    if item["status"] == "match":
        return {"cause": _matrix_cause(item, found), "formulas": _printed_matrices(item), "numbers": numbers}
    return {"cause": _matrix_cause(item, found), "formulas": _matrix_formulas(found), "numbers": numbers}
