"""What a campaign of readings can and cannot say: leave-one-pose-out residuals, the torque-sensor sign
under each choice, and whether the document's "model" torque table has a physically plausible source.

Torques in N*m; readings z in the model's holding-torque sign (derive.calibrate.fit.measured_nm).
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

import numpy as np

from derive.calibrate.calibrated import first_moments  # the same least-change map as calibration
from derive.calibrate.fit import base_regressor, fit
from derive.model.parse import ArmModel
from derive.symbolic.kinematics import base_transforms, where
from derive.symbolic.regressor import base_values
from derive.symbolic.symbols import LINK_NAMES, Q, parameter_values

#: A sign is decided by the data when the other choice leaves at least this factor more rms residual.
SIGN_RATIO = 2.0
#: Padding (m) of a link's bounding box around the segment between its joint origins: an ASSUMPTION
#: (the document gives no link geometry); the ADE arm's tubes and motors are about 5 cm in radius.
BOX_PAD_M = 0.05
DOCUMENT_TOML = Path(__file__).resolve().parents[1] / "model" / "data" / "document.toml"


def leave_one_pose_out(model: ArmModel, q: np.ndarray, z: np.ndarray) -> np.ndarray:
    """(N, 4) residual z - prediction of each pose by a fit on the other poses (NaN where missing)."""
    out = np.full(z.shape, np.nan)
    for i in range(len(q)):
        keep = np.arange(len(q)) != i
        f = fit(model, q[keep], z[keep])
        out[i] = z[i] - (base_regressor(model, q[i:i + 1])[0] @ f.beta + f.offsets_nm)
    return out


def _rms(r: np.ndarray) -> list[float | None]:
    out = []
    for j in range(r.shape[1]):
        c = r[~np.isnan(r[:, j]), j]
        out.append(float(np.sqrt(np.mean(c**2))) if c.size else None)
    return out


def sign_choices(model: ArmModel, q: np.ndarray, z: np.ndarray) -> list[dict[str, Any]]:
    """Per axis: the rms residual of that axis after the fit with the model's torque sign and with it
    flipped, also with the model (CAD) parameters and only an offset fitted; and whether that decides
    the sign (ratio >= SIGN_RATIO in both, else the sign is a hypothesis)."""
    cad = np.einsum("nar,r->na", base_regressor(model, q), base_values(model))
    out = []
    for j in range(4):
        row: dict[str, Any] = {"joint": j + 1, "model_sign": model.torque_sign[j]}
        for label, s in (("model_sign", 1.0), ("flipped", -1.0)):
            zj = z.copy()
            zj[:, j] *= s
            f = fit(model, q, zj)
            row[f"rms_fit_{label}_nm"] = float(f.rms_after[j])
            c = zj[:, j] - cad[:, j]
            c = c[~np.isnan(c)]
            row[f"rms_cad_{label}_nm"] = float(np.sqrt(np.mean((c - c.mean()) ** 2))) if c.size else None
        ratios = [row["rms_fit_flipped_nm"] / max(row["rms_fit_model_sign_nm"], 1e-12),
                  (row["rms_cad_flipped_nm"] or 0.0) / max(row["rms_cad_model_sign_nm"] or 0.0, 1e-12)]
        row["decided_by_data"] = bool(min(ratios) >= SIGN_RATIO)
        row["data_prefer_model_sign"] = bool(ratios[0] > 1.0 and ratios[1] > 1.0)
        out.append(row)
    return out


def link_boxes(model: ArmModel) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per gravity link, (lo, hi) of its ASSUMED bounding box in its own frame (m) at q = 0: the box
    around the origins of its own, the previous and the next frame (link 4: the tool origin), which
    the link joins, padded by BOX_PAD_M."""
    at_zero = parameter_values(model) | {qq: 0 for qq in Q}
    num = [np.eye(4)] + [np.array(t.xreplace(at_zero), dtype=float) for t in (*base_transforms(model), where(model))]
    boxes = {}
    for i, n in enumerate(LINK_NAMES):  # link i+1: frame num[i+1], between origins num[i] and num[i+2]
        inv = np.linalg.inv(num[i + 1])
        pts = np.array([(inv @ num[k])[:3, 3] for k in (i, i + 1, i + 2)])
        boxes[n] = (pts.min(axis=0) - BOX_PAD_M, pts.max(axis=0) + BOX_PAD_M)
    return boxes


def _document_model_table() -> tuple[np.ndarray, np.ndarray]:
    """(q rad (5, 4), holding torque tau = -M N*m (5, 4)) of the document's 'model' table (p. 21)."""
    item = tomllib.loads(DOCUMENT_TOML.read_text(encoding="utf-8"))["items"]["gravity.table.model"]
    rows = np.array(item["rows"], dtype=float)
    return np.radians(rows[:, :4]), -rows[:, 4:]


def model_table_source(model: ArmModel) -> dict[str, Any]:
    """Can base parameters reproduce the document's model table, and is the least-change physical set
    behind them plausible (masses as printed, so positive; COM inside the assumed link box)?"""
    q, tau = _document_model_table()
    y = base_regressor(model, q).reshape(-1, len(base_values(model)))
    beta0 = base_values(model)
    d, *_ = np.linalg.lstsq(y, tau.ravel() - y @ beta0, rcond=None)  # minimum-norm change
    beta = beta0 + d
    res = tau.ravel() - y @ beta
    moments = first_moments(model, beta)
    boxes = link_boxes(model)
    links = []
    for n, body_name in zip(LINK_NAMES, model.gravity_links):
        b = model.bodies[body_name]
        com = moments[n] / b.mass
        lo, hi = boxes[n]
        links.append({"link": n, "mass_kg": b.mass, "com_m": com.tolist(), "printed_com_m": list(b.com),
                      "shift_mm": float(np.linalg.norm(com - np.array(b.com)) * 1e3),
                      "inside_box": bool(np.all(com >= lo) and np.all(com <= hi)),
                      "box_lo_m": lo.tolist(), "box_hi_m": hi.tolist()})
    before = tau.ravel() - y @ beta0
    return {"max_residual_before_nm": float(np.max(np.abs(before))),
            "max_residual_nm": float(np.max(np.abs(res))), "reproduced": bool(np.max(np.abs(res)) <= 1e-3),
            "beta": beta.tolist(), "links": links,
            "plausible": bool(all(l["inside_box"] for l in links) and all(l["mass_kg"] > 0 for l in links)),
            "largest_com_shift_mm": max(l["shift_mm"] for l in links)}
