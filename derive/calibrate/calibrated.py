"""From an identification to a complete calibrated model file.

The fit determines the base parameters beta, not every mass and centre of mass. The calibrated model
keeps every mass (kg) as printed and moves only the links' first moments m*c: the smallest change
(least squares in kg*m) of the first moments that reproduces the fitted beta exactly. Centres of mass
follow as c = (m c) / m; inertias about the COM, kinematics, sensor scales and signs stay as they
were. The fitted torque offsets become ``sensors.torque_offset_units`` of the identified arm.

The model file holds one set of mass properties, measured on the left arm; the right arm's are their
sagittal mirror. Calibrating the right arm therefore writes the mirrored (left-arm) values and changes
the left arm's model too; the file header says so.
"""

from __future__ import annotations

import copy
import hashlib
from pathlib import Path
from typing import Any

import numpy as np
import sympy as sp

from derive.calibrate.fit import Fit
from derive.model.parse import DATA_FILE, ArmModel, arm_model, parse_model_data
from derive.model.write import dump_model, read_raw
from derive.symbolic.arms import mirror_map
from derive.symbolic.mirror import mirror_model
from derive.symbolic.regressor import MOMENT, base_parameters, standard_values
from derive.symbolic.symbols import LINK_NAMES
from derive.version import __version__


def first_moments(model: ArmModel, beta: np.ndarray) -> dict[str, np.ndarray]:
    """First moments m*c (kg*m) per link: the least change from the model's that gives the base
    parameters ``beta``; links that no static torque sees keep theirs."""
    bp = base_parameters(model)
    vals = standard_values(model)
    free = [s for n in LINK_NAMES for s in MOMENT[n]]
    fixed = {k: v for k, v in vals.items() if k not in free}
    p = np.array([[float(sp.diff(e, s).xreplace(fixed)) for s in free] for e in bp.expressions])
    theta = np.array([vals[s] for s in free])
    target = np.asarray(beta, float) - np.array([float(e.xreplace(vals)) for e in bp.expressions])
    delta = p.T @ np.linalg.solve(p @ p.T, target)
    new = theta + delta
    return {n: new[3 * i: 3 * i + 3] for i, n in enumerate(LINK_NAMES)}


def calibrated_raw(model: ArmModel, f: Fit, source: str | Path = DATA_FILE) -> dict[str, Any]:
    """The raw mapping of the source model file with the identified quantities replaced."""
    raw = copy.deepcopy(read_raw(source))
    moments = first_moments(model, f.beta)
    flips = mirror_map(None if Path(source).resolve() == DATA_FILE else Path(source).resolve()).frame_flips
    for n, body_name in zip(LINK_NAMES, model.gravity_links):
        body = model.bodies[body_name]
        com = moments[n] / body.mass
        if model.arm == "right":  # the file holds the left arm's values: un-mirror (each flip is +-1)
            com = np.array(flips[int(body.frame)]) * com
        _keep_com_inertia(raw, body_name, com)
        raw["bodies"][body_name]["com"] = [float(c) for c in com]
    scale = np.array(model.torque_sign) * np.array(model.torque_nm_per_unit)
    raw["sensors"].setdefault("torque_offset_units", {"left": [0.0] * 4, "right": [0.0] * 4})
    raw["sensors"]["torque_offset_units"][model.arm] = [float(v) for v in f.offsets_nm / scale]
    return raw


_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _keep_com_inertia(raw: dict[str, Any], body_name: str, com: np.ndarray) -> None:
    """Rewrite ``body_name``'s printed inertia numbers so that its tensor about the COM is unchanged
    when the COM moves to ``com`` (m). Only needed when the file's [inertia] reading refers the
    printed tensors to the frame origin: I_origin = I_com + m (|c|^2 E - c c^T) moves with c."""
    reading = raw.get("inertia", {})
    if reading.get("reference", "com") != "frame_origin":
        return
    body = raw["bodies"][body_name]
    if np.array_equal(np.asarray(body["com"], float), np.asarray(com, float)):
        return  # an unmoved COM keeps the printed numbers (the round trip would add round-off to them)
    i = body["inertia"]
    printed = np.array([[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]], [i["ixz"], i["iyz"], i["izz"]]], float)
    flip = reading.get("products", "tensor") == "integral"  # printed products are +integral(xy dm)
    tensor = 2.0 * np.diag(np.diag(printed)) - printed if flip else printed
    m, c_old, c_new = float(body["mass"]), np.asarray(body["com"], float), np.asarray(com, float)
    parallel = lambda c: m * (np.dot(c, c) * np.eye(3) - np.outer(c, c))  # noqa: E731
    moved = tensor - parallel(c_old) + parallel(c_new)
    out = 2.0 * np.diag(np.diag(moved)) - moved if flip else moved
    body["inertia"] = {k: float(out[r, c]) for k, (r, c) in zip(_KEYS, ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)))}


def model_from_raw(raw: dict[str, Any], arm: str, text: str = "") -> ArmModel:
    """The ArmModel of ``arm`` described by a raw model mapping (right arm via the mirror)."""
    p = parse_model_data(raw, hashlib.sha256(text.encode()).hexdigest() if text else "")
    left = arm_model("left", p, p["frames"], p["bodies"])
    return left if arm == "left" else mirror_model(left, arm_model("right", p, p["frames"], p["bodies"]))


def header(model: ArmModel, f: Fit, readings_source: str, readings_sha: str, n_poses: int,
           source: str | Path, raw: dict[str, Any], old: dict[str, Any]) -> str:
    """The comment block of a calibrated file: what changed, from which data, what did not."""
    lines = [
        f"Calibrated ADE arm model, written by `derive identify` (derive {__version__}).",
        f"Readings: {readings_source} (sha256 {readings_sha}), {model.arm} arm, {f.cells} torque readings at {n_poses} poses.",
        f"Source model: {Path(source).name} (sha256 {model.data_hash or 'n/a'}).",
        "Changed (identified): the centres of mass of the gravity links, by the least change of their",
        "first moments m*c that reproduces the fitted base parameters; the torque offsets of this arm:",
    ]
    for body_name in model.gravity_links:
        new, was = raw["bodies"][body_name]["com"], old["bodies"][body_name]["com"]
        lines.append(f"  bodies.{body_name}.com = {new}" + ("  (unchanged)" if new == was else f"  (was {was})"))
    lines.append(f"  sensors.torque_offset_units.{model.arm} = {raw['sensors']['torque_offset_units'][model.arm]}")
    lines += [
        "Unchanged: masses, inertias about the COM, kinematics, limits, sensor scales and signs, the",
        "other bodies. The payload is not model data (it is an argument of the gravity functions).",
        "The file holds one set of mass properties (the left arm's; the right arm is their mirror):",
        "a calibration of either arm changes both arms' models.",
        "Base parameters (fitted +- standard uncertainty, model value before):",
    ]
    for n, x, u, x0 in zip(f.names, f.x, f.uncertainty, f.x_cad):
        lines.append(f"  {n} = {x + 0.0:.6g} +- {u:.2g} (was {x0 + 0.0:.6g})")  # + 0.0: never "-0"
    lines += [f"Warning: {w}" for w in f.warnings]
    return "\n".join(lines)


def calibrated_text(model: ArmModel, f: Fit, readings_source: str, readings_sha: str, n_poses: int,
                    source: str | Path = DATA_FILE) -> str:
    """The complete calibrated model file (TOML text)."""
    raw = calibrated_raw(model, f, source)
    return dump_model(raw, header(model, f, readings_source, readings_sha, n_poses, source, raw, read_raw(source)))
