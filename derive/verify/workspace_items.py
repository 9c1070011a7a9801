"""Items workspace.xmin / workspace.xmax: the printed extreme distances of the tool origin from the
base origin (m) vs the exact optimum within the joint limits (derive.ik.workspace). Left arm.

Status: match within the printed rounding ROUNDING_M, approximate within WORKSPACE_TOLERANCE_M,
otherwise mismatch.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any, Mapping

import numpy as np
import sympy as sp

from derive.model.parse import ArmModel
from derive.verify import document as docmod
from derive.ik import workspace as ws
from derive.symbolic.symbols import parameter_values
from derive.verify.common import Doc, below, left_model, make_item

WORKSPACE_TOLERANCE_M = 0.005
ROUNDING_M = 0.0005


@lru_cache(maxsize=None)
def _workspace(model: ArmModel) -> dict[str, Any]:
    return ws.workspace_bounds(model)


def document_closed_form(it: Mapping[str, Any]) -> float:
    """The printed x(theta) evaluated with the printed numbers: d2 -> the item's d2_effective, d5 =
    |tool origin| in frame 4 (m), theta from theta_expr (alpha1 from the printed alpha1)."""
    m = left_model()
    values = parameter_values(m)
    d2_eff = docmod.parse(it["d2_effective"]).xreplace(values)
    d5 = float(np.linalg.norm(m.frames["tool"].origin))
    alpha1_sym, d5_sym, theta_sym = (sp.Symbol(n, real=True) for n in ("alpha1", "d5", "theta"))
    d2 = docmod.parse("d2")
    alpha1 = docmod.parse(it["alpha1"]).xreplace({d2: d2_eff}).xreplace(values)
    theta = docmod.parse(it["theta_expr"]).xreplace({alpha1_sym: alpha1})
    x = docmod.parse(it["x"]).xreplace({d2: d2_eff, alpha1_sym: alpha1, d5_sym: d5, theta_sym: theta})
    return float(x.xreplace(values).evalf())


def _rounds_to(value: float, printed: str | float) -> bool:
    """Does ``value`` rounded to the printed number of decimals give the printed number?"""
    text = str(printed)
    decimals = len(text.split(".")[1]) if "." in text else 0
    return round(value, decimals) == float(text)


def _free_joints(q: Any) -> list[float | None]:
    """``q`` (rad) with theta1 and theta2 as None: they do not change the distance (tested by the
    invariance check), so the optimiser's or the grid's values for them are arbitrary, not results."""
    return [None, None, *(float(v) for v in q[2:])]


def _status(diff: float) -> str:
    return "match" if abs(diff) <= ROUNDING_M else "approximate" if abs(diff) <= WORKSPACE_TOLERANCE_M else "mismatch"


def _workspace_detail(which: str, opt: Any, printed: float, closed: float, w: dict[str, Any]) -> str:
    diff = opt.distance - printed
    qdeg = [round(math.degrees(v), 3) for v in opt.q]
    head = (f"the printed {printed} m is the document's approximate closed form ({closed:.6f} m) rounded, "
            f"{abs(diff) * 1e3:.2f} mm from the exact {which} {opt.distance:.6f} m" if _rounds_to(closed, printed)
            and _status(diff) == "approximate" else f"exact {which} {opt.distance:.4f} m vs printed {printed} m "
            f"({diff * 1e3:+.2f} mm)")
    detail = (head + "; "
              f"exact {which} distance of the tool origin from the base origin within the limits: {opt.distance:.6f} m "
              f"at theta3 = {qdeg[2]} deg, theta4 = {qdeg[3]} deg (theta1, theta2 do not change it: max change "
              f"{below(max(w['invariance'].values()), 1e-12, 'm')} over random redraws); printed {printed} m, difference "
              f"{diff * 1e3:+.2f} mm (match if within the printed rounding {ROUNDING_M * 1e3} mm, approximate within "
              f"{WORKSPACE_TOLERANCE_M * 1e3} mm); the printed closed form with its numbers gives {closed:.6f} m; "
              f"grid check {w['grid'][which].distance:.6f} m")
    if which == "max":
        other = w["optimum"]["min"].distance
        detail += (f"; thickness xmax - xmin = {(opt.distance - other) * 100:.1f} cm "
                   "(document: 'une vingtaine de centimètres')")
    return detail


def check_workspace(item_id: str, doc: Doc) -> dict:
    """The printed value vs the exact optimum (and the printed closed form evaluated, for the record)."""
    it = docmod.item(doc, item_id)
    which = "min" if item_id.endswith("xmin") else "max"
    w = _workspace(left_model())
    opt, grid = w["optimum"][which], w["grid"][which]
    printed = float(it["value"])
    closed = document_closed_form(it)
    qdeg = [round(math.degrees(v), 3) for v in opt.q]
    derived = {"correct": f"{opt.distance:.6f} m at theta3 = {qdeg[2]} deg, theta4 = {qdeg[3]} deg (any theta1, theta2)",
               "distance_m": opt.distance, "q_rad": _free_joints(opt.q),
               "q_deg": _free_joints(qdeg), "grid_distance_m": grid.distance, "grid_q_rad": _free_joints(grid.q),
               "grid_tolerance_m": w["grid_tolerance"], "invariance_m": w["invariance"],
               "document_closed_form_m": closed, "difference_m": opt.distance - printed,
               "document_closed_form_rounds_to_printed": _rounds_to(closed, it["value"])}
    detail = _workspace_detail(which, opt, printed, closed, w)
    document = {"value": printed, "unit": it.get("unit", "m"), "x": it["x"]}
    return make_item(item_id, it, _status(opt.distance - printed), document, derived, detail)
