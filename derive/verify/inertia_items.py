"""mass.inertia_reference: how the document's inertia tensors must be read, decided by computation.

The document prints six inertia numbers per body "relative to the same frames" as the COMs. For each
of the four readings (reference point COM or frame origin) x (printed product = tensor entry or
+integral(x y dm)) this item computes, on the printed left-arm data of model.toml:

- redundancy: the forearm (frame 4) and the gripper block (tool frame, moved with 4_T T) must add up
  to the forearm-with-gripper block (frame 4), both taken about the frame-4 origin: the residual is
  the largest entry of the 3x3 difference (kg*m^2), also relative to the largest entry;
- physics: every body's COM tensor is positive definite and obeys the triangle inequality;
- parallel-axis plausibility: the forearm's largest radius of gyration about its COM against the
  distance from frame 4 to the tool origin (a radius beyond half of it is implausible for a forearm
  whose mass sits between the elbow and the gripper).

Verdict: among the physical readings, the one with the smallest redundancy residual, if it beats the
runner-up by RATIO. Status: mismatch when model.toml declares another reading (or no verdict), else
approximate (the residual is within RELATIVE_TOLERANCE of the tensor, not at printing level), or match.
"""

from __future__ import annotations

import numpy as np

from derive.symbolic.arms import load_model
from derive.symbolic.inertia import READINGS, Reading, about_com, about_origin, declared, parallel_axis, physical
from derive.verify.common import ARM, Doc, make_item

SECTION = "Propriétés de masse, p. 21-31"
#: The verdict must beat the runner-up's residual by this factor.
RATIO = 10.0
#: Residual (relative to the largest tensor entry) accepted as "approximate".
RELATIVE_TOLERANCE = 1e-2
#: Printing resolution of the tensors (8 decimals): below it a residual is a "match".
PRINT_RESOLUTION = 1e-8


def _block_about_o4(reading: Reading) -> np.ndarray:
    """Gripper block inertia about the frame-4 origin, frame-4 axes."""
    model = load_model(ARM)
    block, tool = model.bodies["gripper_block"], model.frames["tool"]
    r, p = np.array(tool.rotation), np.array(tool.origin)
    com4 = r @ np.array(block.com) + p
    return r @ about_com(block, reading) @ r.T + parallel_axis(block.mass, com4)


def redundancy_residual(reading: Reading) -> np.ndarray:
    """forearm + block - forearm_with_gripper, about the frame-4 origin (3x3, kg*m^2)."""
    b = load_model(ARM).bodies
    total = about_origin(b["forearm"], reading) + _block_about_o4(reading)
    return total - about_origin(b["forearm_with_gripper"], reading)


def _evidence(reading: Reading) -> dict:
    model = load_model(ARM)
    b = model.bodies
    res = redundancy_residual(reading)
    worst_eig, worst_tri, bad = np.inf, np.inf, []
    for name, body in sorted(b.items()):
        eig, tri = physical(about_com(body, reading))
        worst_eig, worst_tri = min(worst_eig, eig), min(worst_tri, tri)
        if eig <= 0 or tri < 0:
            bad.append(name)
    fwg = about_origin(b["forearm_with_gripper"], reading)
    fa = b["forearm"]
    gyr = float(np.sqrt(max(np.linalg.eigvalsh(about_com(fa, reading))[-1], 0.0) / fa.mass))
    reach = float(np.linalg.norm(model.frames["tool"].origin))
    return {"reference": reading.reference, "products": reading.products,
            "residual_kgm2": float(np.abs(res).max()), "residual_relative": float(np.abs(res).max() / np.abs(fwg).max()),
            "residual_diagonal_kgm2": np.diag(res).tolist(),
            "min_principal_kgm2": worst_eig, "min_triangle_margin_kgm2": worst_tri, "unphysical_bodies": bad,
            "forearm_gyration_radius_m": gyr, "forearm_half_reach_m": reach / 2, "plausible": gyr <= reach / 2}


def verdict(evidence: list[dict]) -> tuple[Reading | None, float]:
    """(the decided reading or None, residual ratio runner-up / best) among the physical readings."""
    ok = sorted((e for e in evidence if not e["unphysical_bodies"]), key=lambda e: e["residual_kgm2"])
    if not ok:
        return None, 0.0
    ratio = ok[1]["residual_kgm2"] / ok[0]["residual_kgm2"] if len(ok) > 1 else np.inf
    best = Reading(ok[0]["reference"], ok[0]["products"])
    return (best if ratio >= RATIO else None), float(ratio)


def check_inertia_reference(doc: Doc) -> dict:
    """The verification item (see the module docstring)."""
    evidence = [_evidence(r) for r in READINGS]
    found, ratio = verdict(evidence)
    stated = declared(load_model(ARM))
    best = min(evidence, key=lambda e: e["residual_kgm2"] if not e["unphysical_bodies"] else np.inf)
    if found is None or found != stated:
        status = "mismatch"
    elif best["residual_kgm2"] <= PRINT_RESOLUTION:
        status = "match"
    else:
        status = "approximate" if best["residual_relative"] <= RELATIVE_TOLERANCE else "mismatch"
    name = (f"about the {found.reference.replace('_', ' ')}, printed product = "
            f"{'+integral(x y dm) (tensor entry = -printed)' if found.products == 'integral' else 'tensor entry'}"
            if found else "undecided")
    lines = "; ".join(
        f"{e['reference']}/{e['products']}: residual {e['residual_kgm2']:.3g} kg*m^2 ({e['residual_relative']:.2%}), "
        f"{'physical' if not e['unphysical_bodies'] else 'unphysical: ' + ', '.join(e['unphysical_bodies'])}, "
        f"forearm gyration radius {e['forearm_gyration_radius_m'] * 1e3:.0f} mm"
        f" ({'plausible' if e['plausible'] else 'implausible'})"
        for e in evidence)
    detail = (f"verdict: {name}; the runner-up's redundancy residual is {ratio:.3g}x larger; model.toml declares "
              f"{stated.reference}/{stated.products}. Forearm + gripper block vs forearm with gripper, about O_4: "
              f"{lines}. Half of the frame-4-to-tool distance: {evidence[0]['forearm_half_reach_m'] * 1e3:.0f} mm.")
    derived = {"correct": name, "ratio_to_runner_up": ratio, "declared": list(stated), "readings": evidence,
               "tolerance_relative": RELATIVE_TOLERANCE}
    document = {"inertia_unit": "kg*m (as printed)", "reference": "relative to the same frames as the COM"}
    return make_item("mass.inertia_reference", {"section": SECTION}, status, document, derived, detail)
