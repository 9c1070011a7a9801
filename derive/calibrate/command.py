"""``derive identify``: fit the gravity parameters to a CSV of readings and write a calibrated model,
or (``--plan N``) propose the poses of the next measurement campaign. docs/identify.md explains the
CSV format and the report. Input errors: ValueError("FILE:LINE: ...") -> exit status 2.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from derive.calibrate import analysis
from derive.calibrate.calibrated import calibrated_text
from derive.calibrate.fit import Fit, fit, measured_nm, prior_scale
from derive.calibrate.plan import conditioning, plan_poses
from derive.calibrate.readings import Readings, read_readings
from derive.model.parse import ARMS, DATA_FILE, ArmModel
from derive.symbolic.arms import load_model
from derive.symbolic.regressor import base_parameters

#: The document's five poses (p. 21), deg: the reference of the plan's conditioning.
DOCUMENT_POSES_DEG = ((0, 0, 0, 0), (0, -90, 0, 0), (0, -90, -90, -80), (0, -90, -90, 0), (0, -90, 0, -80))


def _models(path: str | None) -> dict[str, ArmModel]:
    return {a: load_model(a, path) for a in ARMS}


def _num(v: float) -> float | None:
    return float(v) if math.isfinite(v) else None


def fit_report(model: ArmModel, r: Readings, f: Fit, sha: str) -> dict[str, Any]:
    """The JSON report of a fit (docs/identify.md, "Reading the report")."""
    z = measured_nm(model, r.raw)
    loo = analysis.leave_one_pose_out(model, r.q, z) if len(r.q) > 1 else np.full(z.shape, np.nan)
    scale = np.array(model.torque_sign) * np.array(model.torque_nm_per_unit)
    nb, u = f.n_base, f.uncertainty
    prior = prior_scale(f.x_cad[:nb])
    bp = base_parameters(model)
    signs = analysis.sign_choices(model, r.q, z)
    joints = [{
        "joint": j + 1, "rms_before_nm": _num(f.rms_before[j]), "rms_after_nm": _num(f.rms_after[j]),
        "rms_leave_one_pose_out_nm": _num(float(np.sqrt(np.nanmean(loo[:, j] ** 2)))) if np.any(~np.isnan(loo[:, j])) else None,
        "offset_nm": float(f.offsets_nm[j]), "offset_u_nm": float(u[nb + j]),
        "offset_raw": float(f.offsets_nm[j] / scale[j]), "offset_identifiable": bool(f.identifiable[nb + j]),
        "torque_sign": signs[j],
    } for j in range(4)]
    params = [{
        "name": n, "expression": str(e), "fitted": float(f.x[i]), "fitted_u": float(u[i]),
        "cad": float(f.x_cad[i]), "cad_prior_u": float(prior[i]),
        "identifiable": bool(f.identifiable[i]),
    } for i, (n, e) in enumerate(zip(bp.names, bp.expressions))]
    return {
        "arm": model.arm,
        "readings": {"file": r.source, "sha256": sha, "poses": len(r.q), "readings": f.cells,
                     "missing": int(np.isnan(r.raw).sum())},
        "sigma_nm": f.sigma_nm, "dof": f.dof, "rank": f.rank, "unknowns": len(f.names),
        "condition_number": _num(f.condition),
        "joints": joints, "base_parameters": params,
        "never_identifiable": [s.name for s in bp.unidentifiable],
        "folded_into_base_parameters": [s.name for s in bp.dependent],
        "leave_one_pose_out_nm": [{"line": ln, "residual_nm": [_num(v) for v in row]} for ln, row in zip(r.lines, loo)],
        "warnings": f.warnings,
    }


def _print_fit(rep: dict[str, Any]) -> None:
    rd = rep["readings"]
    print(f"{rep['arm']} arm: {rd['readings']} readings at {rd['poses']} poses ({rd['missing']} missing), "
          f"sigma {rep['sigma_nm']:.4f} N*m ({rep['dof']} dof), rank {rep['rank']}/{rep['unknowns']}, "
          f"condition {rep['condition_number'] if rep['condition_number'] is not None else 'inf (rank-deficient)'}")
    print("joint  rms before  rms after  leave-one-out  offset N*m (raw)        sign: rms fit model/flipped  decided")
    for j in rep["joints"]:
        s = j["torque_sign"]
        fmt = lambda v: "   -   " if v is None else f"{v:7.4f}"  # noqa: E731
        print(f"  {j['joint']}     {fmt(j['rms_before_nm'])}    {fmt(j['rms_after_nm'])}     {fmt(j['rms_leave_one_pose_out_nm'])}"
              f"    {j['offset_nm']:+.4f} +- {j['offset_u_nm']:.4f} ({j['offset_raw']:+.1f})"
              f"   {s['model_sign']:+.0f}: {s['rms_fit_model_sign_nm']:.4f} / {s['rms_fit_flipped_nm']:.4f}"
              f"  {'data' if s['decided_by_data'] else 'HYPOTHESIS'}")
    print("base parameter                  fitted +- u            CAD (prior u)        identifiable")
    for p in rep["base_parameters"]:
        print(f"  {p['name']:<28} {p['fitted']:+.5f} +- {p['fitted_u']:.5f}   {p['cad']:+.5f} ({p['cad_prior_u']:.3f})"
              f"   {'yes' if p['identifiable'] else 'NO'}")
    for w in rep["warnings"]:
        print(f"warning: {w}")


def _plan(args: argparse.Namespace) -> int:
    arm = args.arm or "left"
    model = load_model(arm, args.model)
    poses = plan_poses(model, args.plan)
    mine, doc = conditioning(model, poses), conditioning(model, np.radians(DOCUMENT_POSES_DEG))
    if args.json:
        print(json.dumps({"arm": arm, "poses_deg": np.degrees(poses).round(6).tolist(), "plan": mine,
                          "document_poses": doc}, indent=2, sort_keys=True))
        return 0
    print(f"{args.plan} poses for the {arm} arm (deg; q1 is free: the pan axis is vertical):")
    print("arm,q1_deg,q2_deg,q3_deg,q4_deg")
    for p in np.degrees(poses):
        print(f"{arm}," + ",".join(f"{v:g}" for v in p))
    show = lambda c: f"rank {c['rank']}/{c['unknowns']}, condition " + (  # noqa: E731
        f"{c['condition_number']:.3g}" if c["condition_number"] is not None else "inf (rank-deficient)")
    print(f"plan: {mine['readings']} readings, {show(mine)}")
    print(f"the document's 5 poses (all 4 axes read): {show(doc)}")
    return 0


def run(args: argparse.Namespace) -> int:
    """Run ``derive identify``: 0 on success, 2 on an input error (message on stderr)."""
    import sys

    try:
        if args.plan is not None:
            if args.plan < 1:
                raise ValueError(f"--plan: expected a positive number of poses, got {args.plan}")
            return _plan(args)
        if not args.csv:
            raise ValueError("identify: a CSV file of readings is needed (or --plan N)")
        models = _models(args.model)
        r = read_readings(args.csv, models, args.arm, check_limits=not args.allow_outside_limits)
        model = models[r.arm]
        sha = hashlib.sha256(Path(args.csv).read_bytes()).hexdigest()
        f = fit(model, r.q, measured_nm(model, r.raw))
        rep = fit_report(model, r, f, sha)
        if args.out:
            text = calibrated_text(model, f, Path(args.csv).name, sha, len(r.q), args.model or _default_source())
            Path(args.out).write_text(text, encoding="utf-8", newline="\n")
            rep["output"] = str(args.out)
    except ValueError as exc:
        print(f"derive identify: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(rep, indent=2, sort_keys=True))
    else:
        _print_fit(rep)
        if args.out:
            print(f"calibrated model: {args.out}")
    return 0


def _default_source() -> Path:
    return DATA_FILE
