"""``derive identify``: fit the gravity parameters to a CSV of readings and write a calibrated model,
or (``--plan N``) propose the poses of the next measurement campaign. docs/identify.md explains the
CSV format and the report. Input errors raise ValueError("FILE:LINE: ..." or "FILE: ..."), which the
command line prints as one line "derive: error: ..." with exit status 2; nothing is written then.
"""

from __future__ import annotations

import argparse
import hashlib
import io
import json
import math
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from derive.calibrate import analysis
from derive.calibrate.calibrated import calibrated_text
from derive.calibrate.fit import Fit, Problem, fit_problem, measured_nm, prior_scale, problem
from derive.calibrate.plan import conditioning, plan_poses
from derive.calibrate.readings import Readings, read_readings
from derive.model.parse import ARMS, DATA_FILE, ArmModel
from derive.native.resources import examples_dir
from derive.numeric.inputs import output_file
from derive.symbolic.arms import load_model, load_model_file
from derive.symbolic.regressor import base_parameters

#: The document's torque readings (examples/document_readings.csv, shipped with the package; `derive export`
#: writes a copy).
EXAMPLE = examples_dir() / "document_readings.csv"
#: The document's five poses (p. 21), deg: the reference of the plan's conditioning.
DOCUMENT_POSES_DEG = ((0, 0, 0, 0), (0, -90, 0, 0), (0, -90, -90, -80), (0, -90, -90, 0), (0, -90, 0, -80))


def _models(path: str | None) -> dict[str, ArmModel]:
    """Both arms of the shipped model, or of the model file ``path`` (errors name the file)."""
    return {a: load_model(a) if path is None else load_model_file(a, path) for a in ARMS}


def _num(v: float | None) -> float | None:
    """A finite float, or None (JSON null) for a value that is undetermined (NaN) or missing."""
    return float(v) + 0.0 if v is not None and math.isfinite(v) else None  # + 0.0: no negative zero


#: Top-level keys of the report whose list holds one entry per pose: written one entry per line.
_PER_POSE = ("leave_one_pose_out_nm",)


def dumps_json(obj: object) -> str:
    """Strict JSON (NaN or an infinity is never written: the report has null where a value is
    undetermined, so a non-finite float here is a bug, not an input error), indented, with the
    per-pose lists one pose per line (10^5 poses stay 10^5 lines, and quick to write)."""
    try:
        if not isinstance(obj, dict) or not any(isinstance(obj.get(k), list) for k in _PER_POSE):
            return json.dumps(obj, indent=2, sort_keys=True, allow_nan=False)
        marks = {k: f"\x00{k}\x00" for k in _PER_POSE if isinstance(obj.get(k), list)}
        text = json.dumps({**obj, **marks}, indent=2, sort_keys=True, allow_nan=False)
        for k, mark in marks.items():
            rows = [json.dumps(row, sort_keys=True, allow_nan=False) for row in obj[k]]
            text = text.replace(json.dumps(mark), "[\n" + ",\n".join("    " + r for r in rows) + "\n  ]" if rows else "[]")
        return text
    except ValueError as exc:
        raise RuntimeError(f"a non-finite number reached the JSON output: {exc}") from None


def check_determined(r: Readings, f: Fit) -> None:
    """Refuse a campaign whose readings leave no residual degree of freedom: then no noise level, so
    no uncertainty, is estimated from the data, and the fit would be the prior's guess along every
    direction the readings do not pin down exactly."""
    if f.dof < 1:
        raise ValueError(
            f"{r.source}: under-determined: {f.cells} reading(s) at {len(r.q)} pose(s) excite {f.rank} of the "
            f"{len(f.names)} unknowns and leave no residual to estimate the noise; nothing is identified "
            f"(more readings are needed; derive identify --plan N proposes poses)")


def fit_report(model: ArmModel, r: Readings, f: Fit, sha: str, pb: Problem | None = None) -> dict[str, Any]:
    """The JSON report of a fit (docs/identify.md, "Reading the report"); ``pb``: the fit's problem
    (derive.calibrate.fit.problem), when already built."""
    z = measured_nm(model, r.raw)
    pb = problem(model, r.q, z) if pb is None else pb
    lo = analysis.loo_problem(pb, z.shape, sigma_nm=f.sigma_nm)
    loo = lo.residual
    scale = np.array(model.torque_sign) * np.array(model.torque_nm_per_unit)
    nb, u = f.n_base, f.uncertainty
    prior = prior_scale(f.x_cad[:nb])
    bp = base_parameters(model)
    signs = analysis.sign_choices(model, r.q, z, pb=pb)
    joints = [{
        "joint": j + 1, "rms_before_nm": _num(f.rms_before[j]), "rms_after_nm": _num(f.rms_after[j]),
        "rms_leave_one_pose_out_nm": _num(float(np.sqrt(np.nanmean(loo[:, j] ** 2)))) if np.any(~np.isnan(loo[:, j])) else None,
        "offset_nm": _num(f.offsets_nm[j]), "offset_u_nm": _num(u[nb + j]),
        "offset_raw": _num(f.offsets_nm[j] / scale[j]), "offset_identifiable": bool(f.identifiable[nb + j]),
        "torque_sign": signs[j],
    } for j in range(4)]
    params = [{
        "name": n, "expression": str(e), "fitted": _num(f.x[i]), "fitted_u": _num(u[i]),
        "cad": _num(f.x_cad[i]), "cad_prior_u": _num(prior[i]),
        "identifiable": bool(f.identifiable[i]),
    } for i, (n, e) in enumerate(zip(bp.names, bp.expressions))]
    return {
        "arm": model.arm,
        "readings": {"file": r.source, "sha256": sha, "poses": len(r.q), "readings": f.cells,
                     "missing": int(np.isnan(r.raw).sum())},
        "sigma_nm": _num(f.sigma_nm), "dof": f.dof, "rank": f.rank, "unknowns": len(f.names),
        "condition_number": _num(f.condition),
        "joints": joints, "base_parameters": params,
        "never_identifiable": [s.name for s in bp.unidentifiable],
        "folded_into_base_parameters": [s.name for s in bp.dependent],
        "leave_one_pose_out_nm": [{"line": ln, "determined": ok, "residual_nm": [None if v != v else v for v in row]}
                                  for ln, ok, row in zip(r.lines, lo.determined.tolist(), loo.tolist())],
        "warnings": f.warnings + _loo_warnings(r, lo),
    }


def _loo_warnings(r: Readings, lo: analysis.LeaveOnePoseOut) -> list[str]:
    """The poses without a leave-one-pose-out residual, as one warning (lines of the file)."""
    lines = [ln for ln, ok in zip(r.lines, lo.determined) if not ok]
    if not lines:
        return []
    shown = ", ".join(map(str, lines[:10])) + (f" and {len(lines) - 10} more" if len(lines) > 10 else "")
    return [f"leave-one-pose-out undetermined for {len(lines)} pose(s) (line {shown}): without such a pose the "
            "others do not excite every direction the campaign determines, so nothing predicts it from them "
            "(null in the JSON report)"]


def _cond_text(c: float | None) -> str:
    return f"{c:.3g}" if c is not None else "not finite (rank-deficient)"


def _print_fit(rep: dict[str, Any]) -> None:
    rd = rep["readings"]
    print(f"{rep['arm']} arm: {rd['readings']} readings at {rd['poses']} poses ({rd['missing']} missing), "
          f"sigma {rep['sigma_nm']:.4f} N*m ({rep['dof']} dof), rank {rep['rank']}/{rep['unknowns']}, "
          f"condition {_cond_text(rep['condition_number'])}")
    print("joint  rms before  rms after  leave-one-out  offset N*m (raw)        sign: rms fit model/flipped  decided")
    fmt = lambda v, w=7: " " * (w - 4) + "n/a " if v is None else f"{v:{w}.4f}"  # noqa: E731
    for j in rep["joints"]:
        s = j["torque_sign"]
        decided = "data" if s["decided_by_data"] else ("HYPOTHESIS" if s["rms_fit_model_sign_nm"] is not None
                                                       else "HYPOTHESIS (no readings)")
        print(f"  {j['joint']}     {fmt(j['rms_before_nm'])}    {fmt(j['rms_after_nm'])}     {fmt(j['rms_leave_one_pose_out_nm'])}"
              f"    {j['offset_nm']:+.4f} +- {j['offset_u_nm']:.4f} ({j['offset_raw']:+.1f})"
              f"   {s['model_sign']:+.0f}: {fmt(s['rms_fit_model_sign_nm'], 6)} / {fmt(s['rms_fit_flipped_nm'], 6)}"
              f"  {decided}")
    print("base parameter                  fitted +- u            CAD (prior u)        identifiable")
    for p in rep["base_parameters"]:
        print(f"  {p['name']:<28} {p['fitted']:+.5f} +- {p['fitted_u']:.5f}   {p['cad']:+.5f} ({p['cad_prior_u']:.3f})"
              f"   {'yes' if p['identifiable'] else 'NO'}")
    for w in rep["warnings"]:
        print(f"warning: {w}")


def _plan(args: argparse.Namespace) -> int:
    arm = args.arm or "left"
    model = load_model(arm) if args.model is None else load_model_file(arm, args.model)
    poses = plan_poses(model, args.plan)
    mine, doc = conditioning(model, poses), conditioning(model, np.radians(DOCUMENT_POSES_DEG))
    if args.json:
        print(dumps_json({"arm": arm, "poses_deg": np.degrees(poses).round(6).tolist(), "plan": mine,
                          "document_poses": doc}))
        return 0
    print(f"{args.plan} poses for the {arm} arm (deg; q1 is free: the pan axis is vertical):")
    print("arm,q1_deg,q2_deg,q3_deg,q4_deg")
    for p in np.degrees(poses):
        print(f"{arm}," + ",".join(f"{v:g}" for v in p))
    show = lambda c: f"rank {c['rank']}/{c['unknowns']}, condition {_cond_text(c['condition_number'])}"  # noqa: E731
    print(f"plan: {mine['readings']} readings, {show(mine)}")
    print(f"the document's 5 poses (all 4 axes read): {show(doc)}")
    return 0


def run(args: argparse.Namespace) -> int:
    """Run ``derive identify``: 0 on success. An input error raises ValueError (the command line
    prints it as one line and exits with 2) before anything is written: the output path is checked
    first, the model file written only once the fit and the report are complete."""
    if args.plan is not None:
        if args.csv or args.out:
            raise ValueError("--plan N proposes poses: give no CSV file and no --out with it")
        return _plan(args)
    if not args.csv:
        raise ValueError("identify: a CSV file of readings is needed (or --plan N)")
    out = output_file(args.out, (args.csv, args.model), "--out") if args.out else None
    models = _models(args.model)
    r = read_readings(args.csv, models, args.arm, check_limits=not args.allow_outside_limits)
    model = models[r.arm]
    sha = hashlib.sha256(Path(args.csv).read_bytes()).hexdigest()
    pb = problem(model, r.q, measured_nm(model, r.raw))
    f = fit_problem(pb)
    check_determined(r, f)
    rep = fit_report(model, r, f, sha, pb)
    text = dumps_json(rep) if args.json else None  # any failure shows before the model file is written
    if out is not None:
        calibrated = calibrated_text(model, f, Path(args.csv).name, sha, len(r.q), args.model or _default_source())
        _write_atomically(out, calibrated)
        rep["output"] = str(args.out)
        text = dumps_json(rep) if args.json else None
    if text is not None:
        print(text)
    else:
        _print_fit(rep)
        if out is not None:
            print(f"calibrated model: {args.out}")
    return 0


def _write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same folder, renamed over it: a
    failure never leaves a partial file, and a reader never sees one. A symbolic link is written
    through (its target is replaced, the link kept). A stream (/dev/stdout, a path under /dev or
    /proc, a named pipe, anything that exists and is no regular file) is appended to directly: a
    shell's redirection of standard output must not be replaced by a new file."""
    if _is_stdout(path):  # through sys.stdout, in order with the report printed after it
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    stream = str(path.absolute()).startswith(("/dev/", "/proc/")) or str(path.resolve()).startswith("/proc/")
    if path.exists() and (stream or not path.is_file()):
        with open(path, "a", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        return
    path = path.resolve() if path.is_symlink() else path
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent if str(path.parent) else ".")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # the mode of a file opened for writing (mkstemp makes it 0600)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _is_stdout(path: Path) -> bool:
    """Whether ``path`` is this process's standard output (/dev/stdout, or the file it is redirected to)."""
    try:
        return path.exists() and os.path.samefile(path, f"/proc/self/fd/{sys.stdout.fileno()}")
    except (OSError, ValueError, AttributeError, io.UnsupportedOperation):
        return str(path) in ("/dev/stdout", "/dev/fd/1", "/proc/self/fd/1")


def _default_source() -> Path:
    return DATA_FILE
