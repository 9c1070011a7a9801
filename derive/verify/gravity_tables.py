"""Items gravity.table.model and gravity.table.measured: the printed torque tables (N*m).

Angles in the tables are degrees; torques are the document's M = -tau (torque gravity applies; tau =
dV/dq is the toolkit's holding torque). The model table is recomputed from the printed mass properties
(left arm, link 4 = forearm with gripper, g = 9.81 m/s^2 along -z0) and, to explain a mismatch, for
every variant of link-4 body x angle signs x gravity sign with a least-squares sign per axis. The
measured table's N*m cells are checked against raw * factor and compared with our M.
"""

from __future__ import annotations

import json
from typing import Any, Callable, Mapping

import numpy as np
import sympy as sp

from derive.model.parse import ArmModel
from derive.symbolic.arms import per_structure
from derive.verify import document as docmod
from derive.symbolic import gravity as grav
from derive.symbolic.symbols import COM, MASS, PAYLOAD, G, Q, model_symbols, parameter_values
from derive.verify.common import Doc, combine_bodies, left_model, make_item, num

TABLE_TOLERANCE_REL = 1e-5
LINK4_VARIANTS = {
    "forearm_with_gripper": ("forearm_with_gripper",),
    "forearm (no gripper)": ("forearm",),
    "forearm + tool-frame gripper block": ("forearm", "gripper_block"),
    "forearm + both fingers (theta_G = 0)": ("forearm", "finger_upper", "finger_lower"),
}


# ----------------------------------------------------------------------------- torques
@per_structure
def _tau_function(model: ArmModel) -> tuple[Callable[..., list], tuple[sp.Symbol, ...]]:
    syms = tuple(model_symbols()) + (PAYLOAD,)
    expr = grav.torque_from_potential(model)
    return sp.lambdify((*Q, *syms), list(expr), modules="numpy", cse=True), syms


def holding_torque(q: np.ndarray, overrides: Mapping[sp.Symbol, float] | None = None) -> np.ndarray:
    """tau = dV/dq (N*m), (N, 4), with the model numbers of the left arm, some replaced by ``overrides``."""
    f, syms = _tau_function(left_model())
    values = {**parameter_values(left_model()), PAYLOAD: 0.0, **(overrides or {})}
    out = f(*np.asarray(q, float).T, *(values[s] for s in syms))
    return np.column_stack([np.broadcast_to(np.asarray(v, float), (len(q),)) for v in out])


def _variant_moments(angles_deg: np.ndarray, link4: str, angle_signs: str, g_sign: float) -> np.ndarray:
    """Document-convention M = -tau (N*m) for one variant of the printed parameters."""
    mass, com = combine_bodies(LINK4_VARIANTS[link4])
    signs = np.array(left_model().position_sign) if angle_signs == "sensor" else np.ones(4)
    over = {MASS["forearm"]: mass, **dict(zip(COM["forearm"], com)), G: g_sign * left_model().gravity_g}
    return -holding_torque(np.radians(angles_deg) * signs, over)


def our_moments(angles_deg: np.ndarray) -> np.ndarray:
    """M = -tau (N*m) from the printed parameters as they are (link 4 = forearm with gripper, g along -z0)."""
    return _variant_moments(angles_deg, "forearm_with_gripper", "as printed", 1.0)


# ----------------------------------------------------------------------------- fitting
def _fit_sign(target: np.ndarray, model: np.ndarray) -> tuple[float, float, float]:
    """(sign, rms residual, max |residual|) of target - sign*model, sign in {+1, -1} by least squares
    (ties -> +1); sign 0 (undetermined) when the model column is zero; NaN cells of target ignored."""
    ok = np.isfinite(target)
    if np.all(np.abs(model[ok]) < 1e-9):
        r = target[ok] - model[ok]
        return 0.0, float(np.sqrt(np.mean(r**2))), float(np.max(np.abs(r)))
    best = None
    for s in (1.0, -1.0):
        r = target[ok] - s * model[ok]
        cand = (float(np.sqrt(np.mean(r**2))), float(np.max(np.abs(r))), s)
        if best is None or cand[0] < best[0] - 1e-15:
            best = cand
    assert best is not None
    return best[2], best[0], best[1]


def _table(it: Mapping[str, Any], key: str = "rows") -> tuple[np.ndarray, np.ndarray]:
    """(angles deg (N,4), torques (N,4) with '???' as NaN)."""
    rows = it[key]
    vals = np.array([[np.nan if v == "???" else float(v) for v in r] for r in rows], dtype=float)
    return vals[:, :4], vals[:, 4:]


def _reproduces(target: np.ndarray, model: np.ndarray) -> bool:
    ok = np.isfinite(target)
    return bool(np.all(np.abs(target[ok] - model[ok]) <= TABLE_TOLERANCE_REL * np.maximum(1.0, np.abs(target[ok]))))


def _variant(angles: np.ndarray, table: np.ndarray, link4: str, angle_signs: str, g_sign: float) -> dict[str, Any]:
    m = _variant_moments(angles, link4, angle_signs, g_sign)
    fits = [_fit_sign(table[:, k], m[:, k]) for k in range(4)]
    signs = np.array([f[0] for f in fits])
    return {"link4": link4, "angles": angle_signs, "gravity": "-z0" if g_sign > 0 else "+z0",
            "axis_signs": signs.tolist(), "rms_per_axis": [f[1] for f in fits],
            "max_per_axis": [f[2] for f in fits], "total_rms": float(np.sqrt(np.mean([f[1] ** 2 for f in fits]))),
            "reproduces": _reproduces(table, m * signs), "moments": (m * signs).tolist()}


def gravity_variants(angles: np.ndarray, table: np.ndarray) -> list[dict[str, Any]]:
    """Every variant with its per-axis fitted sign and residuals (N*m), best total rms first."""
    out = [_variant(angles, table, link4, angle_signs, g_sign) for link4 in LINK4_VARIANTS
           for angle_signs in ("as printed", "sensor") for g_sign in (1.0, -1.0)]
    return sorted(out, key=lambda v: v["total_rms"])


def _g_redundant(variants: list[dict[str, Any]]) -> bool:
    """True when every +z0 variant has the residuals of its -z0 twin with every sign flipped."""
    key = {(v["link4"], v["angles"], v["gravity"]): v for v in variants}
    for (link4, angles, g), v in key.items():
        twin = key[(link4, angles, "+z0" if g == "-z0" else "-z0")]
        if not np.allclose(v["rms_per_axis"], twin["rms_per_axis"], rtol=0, atol=1e-12):
            return False
    return True


# ----------------------------------------------------------------------------- model table
def _best_per_axis(variants: list[dict[str, Any]]) -> list[dict[str, Any]]:
    out = []
    for k in range(4):
        v = min(variants, key=lambda x: x["rms_per_axis"][k])
        out.append({"axis": f"M{k + 1}z", "variant": f"{v['link4']}, angles {v['angles']}, g {v['gravity']}",
                    "sign": v["axis_signs"][k], "rms": v["rms_per_axis"][k], "max": v["max_per_axis"][k]})
    return out


def _model_detail(plain: bool, largest: float, variants: list[dict], per_axis: list[dict]) -> str:
    best, any_rep = variants[0], [v for v in variants if v["reproduces"]]
    head = ("reproduced from the printed parameters" if plain else
            f"cannot be reproduced from the printed parameters (largest difference {largest:.3f} N*m"
            + (", no variant reproduces it either)" if not any_rep else ", but a variant does)"))
    reproduced = ("reproduced by: " + "; ".join(f"{v['link4']}/{v['angles']}/{v['gravity']}" for v in any_rep)
                  if any_rep else "no variant reproduces it: the table cannot be reproduced from the printed parameters")
    return (head + "; "
            f"M = -tau from the printed mass properties (left arm, link 4 = forearm with gripper, g = 9.81 along -z0) "
            f"{'reproduces' if plain else 'does NOT reproduce'} the table (tolerance {TABLE_TOLERANCE_REL:g} relative, "
            f"largest difference {largest:.3f} N*m); best of {len(variants)} variants (link 4 body x angle "
            f"signs x gravity sign, per-axis sign fitted): {best['link4']}, angles {best['angles']}, g {best['gravity']}, "
            f"axis signs {best['axis_signs']}, rms per axis " + ", ".join(f"{r:.3f}" for r in best["rms_per_axis"])
            + " N*m; best per axis: " + ", ".join(f"{a['axis']} {a['variant']} sign {a['sign']:+.0f} rms {a['rms']:.3f}"
                                                 for a in per_axis)
            + "; reversing gravity "
            + ("only flips every fitted sign (identical residuals)" if _g_redundant(variants) else "changes the residuals")
            + "; " + reproduced)


def check_gravity_model_table(doc: Doc) -> dict:
    """match iff our M reproduces the printed model table (relative tolerance TABLE_TOLERANCE_REL)."""
    it = docmod.item(doc, "gravity.table.model")
    angles, table = _table(it)
    ours = our_moments(angles)
    plain = _reproduces(table, ours)
    variants = gravity_variants(angles, table)
    per_axis = _best_per_axis(variants)
    best = variants[0]
    detail = _model_detail(plain, float(np.nanmax(np.abs(table - ours))), variants, per_axis)
    derived = {"correct": "M = -tau (N*m, rows as printed): " + json.dumps([[num(v, 6) for v in r] for r in ours]),
               "M_minus_tau_Nm": ours.tolist(), "reproduced_from_printed_parameters": plain,
               "reproduced_by_any_variant": any(v["reproduces"] for v in variants),
               "best_variant": {k: best[k] for k in best if k != "moments"},
               "best_per_axis": per_axis, "variants": [{k: v[k] for k in v if k != "moments"} for v in variants],
               "tolerance_relative": TABLE_TOLERANCE_REL}
    status = "match" if plain else "mismatch"
    return make_item("gravity.table.model", it, status, {"columns": it["columns"], "rows": it["rows"]}, derived, detail)


# ----------------------------------------------------------------------------- measured table
def _factor_problems(it: Mapping[str, Any], factors: np.ndarray) -> list[str]:
    problems = []
    if not np.allclose(factors, left_model().torque_nm_per_unit, rtol=0, atol=0):
        problems.append(f"factors {factors.tolist()} differ from the model data {list(left_model().torque_nm_per_unit)}")
    if factors[0] != float(it["conversion_axes_1_2"]) or factors[2] != float(it["conversion_axes_3_4"]):
        problems.append("per-axis factors differ from the printed axis 1-2 / 3-4 factors")
    return problems


def _flag_cells(conv: np.ndarray, printed: np.ndarray) -> list[dict[str, Any]]:
    """Cells where the printed N*m value differs from raw*factor (or only one of them is known)."""
    flagged = []
    for r, c in zip(*np.nonzero(np.isfinite(conv) | np.isfinite(printed))):
        a, b = conv[r, c], printed[r, c]
        if not (np.isfinite(a) and np.isfinite(b)) or abs(a - b) > TABLE_TOLERANCE_REL * max(abs(a), 1e-3):
            sign_error = np.isfinite(a) and np.isfinite(b) and abs(a + b) < abs(a - b)
            flagged.append({"row": int(r) + 1, "axis": f"M{c + 1}z", "raw_times_factor": a, "printed": b,
                            "note": "sign error" if sign_error else "value"})
    return flagged


def _conversion_check(it: Mapping[str, Any]) -> tuple[np.ndarray, list[dict[str, Any]], list[str]]:
    """(converted N*m table from raw*factor, flagged cells, problems with the factors)."""
    _, raw = _table(it)
    _, printed = _table(it, "rows_nm")
    factors = np.array([float(v) for v in it["conversion"]])
    problems = _factor_problems(it, factors)
    conv = raw * factors
    return conv, _flag_cells(conv, printed), problems


def _axis_fits(conv: np.ndarray, ours: np.ndarray, doc_model: np.ndarray) -> list[dict[str, Any]]:
    """Per axis: fitted sign, rms and max residual of the measured table vs our M and vs the printed model."""
    axes = []
    for k in range(4):
        s_ours, rms_ours, max_ours = _fit_sign(conv[:, k], ours[:, k])
        s_doc, rms_doc, max_doc = _fit_sign(conv[:, k], doc_model[:, k])
        raw_rms = float(np.sqrt(np.nanmean((conv[:, k] - ours[:, k]) ** 2)))
        flipped = float(np.sqrt(np.nanmean((conv[:, k] + ours[:, k]) ** 2)))
        axes.append({"axis": f"M{k + 1}z", "sign_vs_our_M": s_ours, "rms_vs_our_M": rms_ours, "max_vs_our_M": max_ours,
                     "rms_vs_our_M_without_sign_fit": raw_rms, "rms_if_sign_plus": raw_rms, "rms_if_sign_minus": flipped,
                     "sign_vs_document_model": s_doc,
                     "rms_vs_document_model": rms_doc, "max_vs_document_model": max_doc,
                     "cells_used": int(np.sum(np.isfinite(conv[:, k])))})
    return axes


def _measured_detail(flagged: list[dict], problems: list[str], unknown: int, axes: list[dict], poses: int) -> str:
    return ((f"{len(flagged)} printed N*m cell(s) differ from raw*factor: "
             + ", ".join(f"row {f['row']} {f['axis']}" for f in flagged) if flagged else
             "every printed N*m cell equals raw*factor (relative tolerance 1e-5)")
            + ("; " + "; ".join(problems) if problems else "")
            + f"; {unknown} unknown cell(s) '???' excluded; the sensor sign per axis is a HYPOTHESIS from "
            f"{poses} poses: measured vs our M (= -tau), rms residual under each sign choice (+1: the sensor reads M, "
            "the torque gravity applies; -1: it reads the holding torque tau; 0: model is zero there, sign "
            "undetermined): "
            + ", ".join(f"{a['axis']} sign {a['sign_vs_our_M']:+.0f} (rms {a['rms_if_sign_plus']:.3f} if +1, "
                        f"{a['rms_if_sign_minus']:.3f} if -1)" for a in axes)
            + " N*m; vs the document's model table: "
            + ", ".join(f"{a['axis']} sign {a['sign_vs_document_model']:+.0f} rms {a['rms_vs_document_model']:.3f}"
                        for a in axes)
            + " N*m")


def _model_table(doc: Doc, angles: np.ndarray) -> np.ndarray:
    """The printed model table's torques, checked to be at the measured table's angles."""
    m_angles, doc_model = _table(docmod.item(doc, "gravity.table.model"))
    if not np.array_equal(m_angles, angles):
        raise ValueError("gravity tables: the measured and model tables are at different angles")
    return doc_model


def check_gravity_measured_table(doc: Doc) -> dict:
    """match iff every printed N*m cell equals raw * factor and the factors are the model's."""
    it = docmod.item(doc, "gravity.table.measured")
    angles, _ = _table(it)
    conv, flagged, problems = _conversion_check(it)
    ours = our_moments(angles)
    axes = _axis_fits(conv, ours, _model_table(doc, angles))
    unknown = int(np.sum(~np.isfinite(conv)))
    status = "mismatch" if flagged or problems else "match"
    derived = {"correct": "N*m = raw * factor" + (" (as printed)" if status == "match" else ": " + ", ".join(
                   f"row {f['row']} {f['axis']} = {num(f['raw_times_factor'], 7)}" for f in flagged)),
               "converted_Nm": [[None if not np.isfinite(v) else v for v in r] for r in conv.tolist()],
               "flagged_cells": flagged, "factor_problems": problems, "axes": axes, "unknown_cells_excluded": unknown,
               "our_M_Nm": ours.tolist()}
    document = {k: it[k] for k in ("columns", "rows", "rows_nm", "conversion")}
    return make_item("gravity.table.measured", it, status, document, derived, _measured_detail(flagged, problems,
                                                                                                  unknown, axes, len(conv)))
