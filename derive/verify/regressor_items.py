"""Extra items on gravity identification (docs/identify.md), computed for the shipped model:

- regressor.base_parameters: the base parameters of both arms (derive.symbolic.regressor), checked by
  an independent numeric route: the rank of the standard regressor stacked over random poses equals
  their number, and Y_B(q) beta(theta) = Y(q) theta at random poses for random parameters theta.
  Also what the document's five measured poses (p. 21, 19 readings) identify, the residuals before
  and after a fit to them, the leave-one-pose-out residuals, whether a plausible parameter set
  reproduces the document's "model" table, and the conditioning of planned poses against theirs.
- sensors.torque_sign: per axis, the residual of the measured table under each torque-sensor sign;
  the model data's sign must be the one the data prefer wherever the data decide it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import sympy as sp

from derive.calibrate import analysis
from derive.calibrate.fit import fit, measured_nm
from derive.calibrate.plan import conditioning, plan_poses
from derive.model.parse import ARMS
from derive.numeric.api import compile_matrix
from derive.symbolic.arms import load_model
from derive.symbolic.regressor import PARAMETERS, base_parameters, base_values, standard_regressor
from derive.symbolic.symbols import Q
from derive.verify.common import FIT_DIGITS, below, ARM, Doc, left_model, make_item

SECTION = "Valeurs calculées vs valeurs mesurées, p. 21"
N_RANDOM_POSES = 200
AGREE_TOL = 1e-10  # N*m
PLAN_POSES = 8


def _measured(doc: Doc) -> tuple[np.ndarray, np.ndarray, Any]:
    """(q rad, raw units with NaN for '???') of the document's measured table."""
    it = doc["gravity.table.measured"]
    rows = [[np.nan if v == "???" else float(v) for v in r] for r in it["rows"]]
    a = np.array(rows, dtype=float)
    return np.radians(a[:, :4]), a[:, 4:], it["rows"]


def _routes_agree(arm: str, rng: np.random.Generator) -> dict[str, Any]:
    model = load_model(arm)
    bp = base_parameters(model)
    q = rng.uniform(np.array(model.q_min), np.array(model.q_max), size=(N_RANDOM_POSES, 4))
    y = compile_matrix(standard_regressor(model), tuple(Q), model)(*q.T).reshape(-1, len(PARAMETERS))
    yb = compile_matrix(bp.regressor, tuple(Q), model)(*q.T)
    theta = rng.normal(size=len(PARAMETERS))
    beta = np.array([float(e.xreplace(dict(zip(PARAMETERS, theta)) | _distances(model))) for e in bp.expressions])
    diff = float(np.max(np.abs(y @ theta - (yb @ beta).ravel())))
    sv = np.linalg.svd(y, compute_uv=False)
    rank = int(np.sum(sv > 1e-9 * sv[0]))
    return {"arm": arm, "count": len(bp.names), "numeric_rank": rank, "max_difference_nm": diff,
            "agree": rank == len(bp.names) and diff <= AGREE_TOL,
            "base_parameters": [{"name": n, "expression": str(e), "cad_value": float(v)}
                                for n, e, v in zip(bp.names, bp.expressions, base_values(model))],
            "never_identifiable": [s.name for s in bp.unidentifiable]}


def _distances(model: Any) -> dict[sp.Symbol, float]:
    from derive.symbolic.symbols import parameter_values

    return {k: v for k, v in parameter_values(model).items() if k not in PARAMETERS}


def _document_data(doc: Doc) -> dict[str, Any]:
    model = left_model()
    q, raw, _ = _measured(doc)
    z = measured_nm(model, raw)
    f = fit(model, q, z)
    lo = analysis.loo(model, q, z)
    loo = lo.residual
    nb = f.n_base
    table = analysis.model_table_source(model)
    return {
        "readings": f.cells, "poses": len(q), "rank": f.rank, "unknowns": len(f.names),
        "identified": [n for n, ok in zip(f.names, f.identifiable) if ok],
        "not_identified": [n for n, ok in zip(f.names, f.identifiable) if not ok],
        "rms_before_nm": f.rms_before.tolist(), "rms_after_nm": f.rms_after.tolist(),
        # null: a missing reading, or a pose without which the others do not determine it
        "leave_one_pose_out_nm": [[None if np.isnan(v) else float(v) for v in row] for row in loo],
        "leave_one_pose_out_determined": lo.determined.tolist(),
        "rms_leave_one_pose_out_nm": [float(np.sqrt(np.nanmean(loo[:, j] ** 2))) for j in range(4)],
        "fitted": {n: [float(x), float(u)] for n, x, u in zip(f.names, f.x, f.uncertainty)},
        "offsets_nm": f.offsets_nm.tolist(), "sigma_nm": f.sigma_nm, "warnings": f.warnings,
        "model_table": table, "n_base": nb,
    }


def check_base_parameters(doc: Doc, rng: np.random.Generator) -> dict:
    """regressor.base_parameters (see the module docstring)."""
    arms = [_routes_agree(a, rng) for a in ARMS]
    data = _document_data(doc)
    model = left_model()
    plan = conditioning(model, plan_poses(model, PLAN_POSES))
    q, _, _ = _measured(doc)
    docc = conditioning(model, q)
    ok = all(a["agree"] for a in arms)
    left = arms[0]
    t = data["model_table"]
    detail = (
        f"{left['count']} base parameters per arm (symbolic, checked numerically: rank over "
        f"{N_RANDOM_POSES} random poses and Y_B beta = Y theta to {below(max(a['max_difference_nm'] for a in arms), 1e-9, 'N*m')}): "
        + "; ".join(f"{p['name']} = {p['expression']}" for p in left["base_parameters"])
        + f"; never identifiable from static torques: {', '.join(left['never_identifiable'])}. "
        f"The document's {data['poses']} poses ({data['readings']} readings) with 4 torque offsets: rank "
        f"{data['rank']} of {data['unknowns']}; identified: {', '.join(data['identified'])}; not separately: "
        f"{', '.join(data['not_identified'])}. rms per joint before (model, no offsets) "
        + ", ".join(f"{v:.3f}" for v in data["rms_before_nm"]) + " N*m, after the fit "
        + ", ".join(f"{v:.3f}" for v in data["rms_after_nm"]) + " N*m, leave-one-pose-out "
        + ", ".join(f"{v:.3f}" for v in data["rms_leave_one_pose_out_nm"])
        + f" N*m (over the {sum(data['leave_one_pose_out_determined'])} poses that the other poses predict; "
        f"{data['poses'] - sum(data['leave_one_pose_out_determined'])} undetermined: without it the others excite "
        "fewer directions). "
        f"The document's model table: base parameters reproduce it to {t['max_residual_nm']:.1e} N*m "
        f"(the printed parameters miss by {t['max_residual_before_nm']:.3f}); the least-change set keeps the "
        f"printed masses and moves the COMs by up to {t['largest_com_shift_mm']:.1f} mm, "
        + ("inside" if t["plausible"] else "NOT inside")
        + f" the assumed link boxes (padding {analysis.BOX_PAD_M} m). Conditioning (unit-norm columns): "
        f"{PLAN_POSES} planned poses {plan['condition_number']:.3g} (rank {plan['rank']}), the document's 5 poses "
        + ("inf" if docc["condition_number"] is None else f"{docc['condition_number']:.3g}") + f" (rank {docc['rank']})"
    )
    derived = {"correct": "the base parameters of derive.symbolic.regressor", "arms": arms,
               "document_data": data, "plan": plan, "document_poses": docc}
    return make_item("regressor.base_parameters", {"section": SECTION}, "match" if ok else "mismatch",
                     doc["gravity.table.measured"]["rows"], derived, detail, digits=FIT_DIGITS)


def check_torque_sign(doc: Doc) -> dict:
    """sensors.torque_sign (see the module docstring)."""
    model = left_model()
    q, raw, rows = _measured(doc)
    choices = analysis.sign_choices(model, q, measured_nm(model, raw))
    wrong = [c["joint"] for c in choices if c["decided_by_data"] and not c["data_prefer_model_sign"]]
    hyp = [c["joint"] for c in choices if not c["decided_by_data"]]
    parts = [f"axis {c['joint']} sign {c['model_sign']:+.0f}: rms after fit {c['rms_fit_model_sign_nm']:.3f} vs "
             f"{c['rms_fit_flipped_nm']:.3f} flipped (model parameters + offset: {c['rms_cad_model_sign_nm']:.3f} vs "
             f"{c['rms_cad_flipped_nm']:.3f}) -> " + ("decided by the data" if c["decided_by_data"] else "HYPOTHESIS")
             for c in choices]
    detail = (f"left arm, sensor reads sign * holding torque; decided where the other sign leaves >= "
              f"{analysis.SIGN_RATIO:g}x the rms: " + "; ".join(parts)
              + (f"; axes {hyp} are hypotheses (the right arm's signs are all hypotheses: no data)" if hyp else ""))
    derived = {"correct": "torque_sign of the model data", "choices": choices, "hypothesis_axes": hyp,
               "contradicted_axes": wrong, "model_torque_sign": {a: list(load_model(a).torque_sign) for a in ARMS}}
    return make_item("sensors.torque_sign", {"section": SECTION}, "mismatch" if wrong else "match", rows, derived, detail,
                     digits=FIT_DIGITS)
