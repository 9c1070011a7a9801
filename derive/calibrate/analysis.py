"""What a campaign of readings can and cannot say: leave-one-pose-out residuals, the torque-sensor sign
under each choice, and whether the document's "model" torque table has a physically plausible source.

Torques in N*m; readings z in the model's holding-torque sign (derive.calibrate.fit.measured_nm).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from derive.calibrate.calibrated import first_moments  # the same least-change map as calibration
from derive.calibrate.fit import RANK_TOL, Decomposition, Problem, base_regressor, fit_problem, problem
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


@dataclass(frozen=True)
class LeaveOnePoseOut:
    """Leave-one-pose-out residuals of a campaign: ``residual`` (N, 4) N*m, the reading of pose i
    minus the prediction of the fit on every other pose (NaN where the cell is missing or the pose is
    undetermined); ``determined`` (N,) False where the other poses do not excite every direction
    the whole campaign excites (the pose alone determines one: nothing predicts it from the others);
    ``sigma_nm`` the noise level of the prior weight, held at the whole campaign's."""

    residual: np.ndarray
    determined: np.ndarray
    sigma_nm: float


def leave_one_pose_out(model: ArmModel, q: np.ndarray, z: np.ndarray) -> np.ndarray:
    """(N, 4) residual z - prediction of each pose by a fit on the other poses (NaN where missing or
    undetermined): :func:`loo` ``.residual``."""
    return loo(model, q, z).residual


def loo(model: ArmModel, q: np.ndarray, z: np.ndarray, sigma_nm: float | None = None) -> LeaveOnePoseOut:
    """Leave-one-pose-out of the fit (derive.calibrate.fit), in closed form: linear in the number of poses.

    The fit is the posterior mean of a linear Gaussian model; with the noise level sigma held at the
    whole campaign's (``sigma_nm``, default: estimated as the fit does) it is the least-squares
    solution of the data rows stacked on the prior rows. Deleting the rows g of one pose then changes
    the residual of those rows exactly to (I - H_gg)^-1 e_g, e the residual of the whole fit and H_gg
    the block of its hat matrix H = U diag(sv^2 / (sv^2 + sigma^2)) U^T (U, sv: the SVD of the scaled
    design on its excited directions). A pose is undetermined when the design without it excites
    fewer directions (the fit's own test: eigenvalues of B^T B - B_g^T B_g below RANK_TOL of the
    largest, B the design on the excited directions), since the others' fit then rests on the prior there.
    """
    pb = problem(model, q, z)
    return loo_problem(pb, np.asarray(z).shape, sigma_nm)


def loo_problem(pb: Problem, shape: tuple[int, ...], sigma_nm: float | None = None,
                d: Decomposition | None = None) -> LeaveOnePoseOut:
    """:func:`loo` of a :class:`Problem` of readings of shape ``shape`` (N, 4) (``d``: its
    decomposition, when already computed)."""
    n_pose = shape[0]
    d = pb.decomposition if d is None else d
    r0 = pb.r0
    if sigma_nm is None:
        sigma_nm = fit_problem(pb, d=d).sigma_nm
    sigma = float(sigma_nm)
    shrink = d.sv**2 / (d.sv**2 + sigma**2)
    e = r0 - d.u @ (shrink * (d.u.T @ r0))  # the residual of the fit
    i, j = pb.cells[:, 0], pb.cells[:, 1]
    ug = np.zeros((n_pose, 4, d.rank))  # the rows of U of each pose, zero where a cell is missing
    ug[i, j] = d.u
    eg = np.zeros((n_pose, 4))
    eg[i, j] = e
    present = np.zeros((n_pose, 4), bool)
    present[i, j] = True
    determined = _determined(ug, d.sv) & present.any(axis=1)
    # (I - H_gg) r_g = e_g per pose; a missing cell's row and column are the identity's
    m = np.eye(4) - (ug * shrink) @ ug.transpose(0, 2, 1)
    m[~determined] = np.eye(4)
    res = np.linalg.solve(m, eg[..., None])[..., 0]
    res[~present | ~determined[:, None]] = np.nan
    return LeaveOnePoseOut(residual=res, determined=determined, sigma_nm=sigma)


def _determined(ug: np.ndarray, sv: np.ndarray) -> np.ndarray:
    """Per pose, whether the design without its rows still excites every direction (the fit's test:
    the eigenvalues of B^T B - B_g^T B_g = S (I - U_g^T U_g) S all above RANK_TOL of the largest).
    Cheap sufficient test first: those eigenvalues are >= sv_min^2 (1 - |U_g|_F^2) and the largest
    is <= sv_max^2; the exact eigenvalues only for the poses it leaves in doubt."""
    n, _, r = ug.shape
    if r == 0:
        return np.zeros(n, bool)
    lev = np.sum(ug**2, axis=(1, 2))  # >= the largest eigenvalue of U_g U_g^T
    sure = sv[-1] ** 2 * (1.0 - lev) > 2 * RANK_TOL * sv[0] ** 2
    out = sure.copy()
    doubt = np.flatnonzero(~sure)
    if doubt.size:
        u = ug[doubt]
        rest = (np.eye(r) - u.transpose(0, 2, 1) @ u) * sv[None, :, None] * sv[None, None, :]
        ev = np.linalg.eigvalsh(rest)
        out[doubt] = (ev[:, -1] > 0) & (ev[:, 0] > RANK_TOL * ev[:, -1])
    return out


def _rms(r: np.ndarray) -> list[float | None]:
    out = []
    for j in range(r.shape[1]):
        c = r[~np.isnan(r[:, j]), j]
        out.append(float(np.sqrt(np.mean(c**2))) if c.size else None)
    return out


def sign_choices(model: ArmModel, q: np.ndarray, z: np.ndarray, pb: Problem | None = None,
                 d: Decomposition | None = None) -> list[dict[str, Any]]:
    """Per axis: the rms residual of that axis after the fit with the model's torque sign and with it
    flipped, also with the model (CAD) parameters and only an offset fitted; and whether that decides
    the sign (ratio >= SIGN_RATIO in both, else the sign is a hypothesis). An axis without readings
    has None for its residuals and is never decided by the data. ``pb``, ``d``: the problem of
    (q, z) and its decomposition, when already computed (every fit here shares the design)."""
    pb = problem(model, q, z) if pb is None else pb
    d = pb.decomposition if d is None else d
    cond = pb.condition
    cad = np.einsum("nar,r->na", base_regressor(model, q), base_values(model))
    same = fit_problem(pb, d=d, condition=cond)
    out = []
    for j in range(4):
        row: dict[str, Any] = {"joint": j + 1, "model_sign": model.torque_sign[j]}
        on_axis = pb.cells[:, 1] == j
        for label, s in (("model_sign", 1.0), ("flipped", -1.0)):
            if not on_axis.any():
                row[f"rms_fit_{label}_nm"] = row[f"rms_cad_{label}_nm"] = None
                continue
            flipped = Problem(pb.a, pb.cells, np.where(on_axis, -pb.z, pb.z), pb.x0, pb.s, pb.names)
            f = same if s > 0 else fit_problem(flipped, d=d, condition=cond)
            row[f"rms_fit_{label}_nm"] = float(f.rms_after[j])
            c = s * z[:, j] - cad[:, j]
            c = c[~np.isnan(c)]
            row[f"rms_cad_{label}_nm"] = float(np.sqrt(np.mean((c - c.mean()) ** 2)))
        if not on_axis.any():
            row["decided_by_data"] = row["data_prefer_model_sign"] = False
            out.append(row)
            continue
        ratios = [row["rms_fit_flipped_nm"] / max(row["rms_fit_model_sign_nm"], 1e-12),
                  row["rms_cad_flipped_nm"] / max(row["rms_cad_model_sign_nm"], 1e-12)]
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
