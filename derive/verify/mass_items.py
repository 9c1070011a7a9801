"""Items on the document's second 'PINCE HAUT' block (p. 31: 0.40952242 kg, COM in the tool frame).

Masses in kg, COMs in m; every COM is compared in frame 4 (the block's tool-frame COM is moved with
4_T T of model.toml, the fingers' with their frames at theta_G = 0). Left arm.

- mass.gripper_block: the claim "the block is both fingers together", from printed data only:
  its mass = finger_upper + finger_lower = forearm_with_gripper - forearm (MASS_TOLERANCE_KG), and
  forearm + block combine to forearm_with_gripper's COM (match within COM_EXACT_M, approximate within
  COM_TOLERANCE_M).
- mass.finger_frames: an ASSUMPTION-dependent check: the two fingers' COMs, placed with the finger
  frame orientations chosen in model.toml (the document only draws them), combine to the block's COM
  (same COM tolerances). Also searches every axis-aligned orientation pair and tests a whole-inch-
  fraction shift of the printed finger-origin dz (the document's dimensions are inch-based).
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Any, Mapping

import numpy as np

from derive.verify import document as docmod
from derive.verify.common import Doc, combine_bodies, left_model, make_item

MASS_TOLERANCE_KG = 1e-8
COM_TOLERANCE_M = 1e-3
COM_EXACT_M = 1e-8
INCH_M = 0.0254
FINGERS = ("finger_upper", "finger_lower")
FINGER_SECTION = "Pince Bas / Pince Haut, p. 28-31; finger frame origins, p. 33-34"


def _mm3(v: list[float]) -> str:
    """A vector (mm) as '(x, y, z)' with 3 decimals and no '-0.000'."""
    return "(" + ", ".join(f"{round(x, 3) + 0.0:.3f}" for x in v) + ")"


def com_status(distance_m: float) -> str:
    """match within COM_EXACT_M (printed-digit level), approximate within COM_TOLERANCE_M, else mismatch."""
    return "match" if distance_m <= COM_EXACT_M else "approximate" if distance_m <= COM_TOLERANCE_M else "mismatch"


def _block(it: Mapping[str, Any]) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass kg, COM in the tool frame m, COM in frame 4 m) of the printed block."""
    tool = left_model().frames["tool"]
    com_t = np.array([float(v) for v in it["com"]])
    return float(it["mass"]), com_t, np.array(tool.rotation) @ com_t + np.array(tool.origin)


def _forearm_plus(mass: float, com4: np.ndarray) -> np.ndarray:
    """Combined COM (frame 4, m) of the forearm block and a body of ``mass`` at ``com4``."""
    b = left_model().bodies["forearm"]
    return (b.mass * np.array(b.com) + mass * com4) / (b.mass + mass)


def forearm_implied_com4(mass: float) -> np.ndarray:
    """The COM (frame 4, m) a body of ``mass`` must have for forearm + it to have forearm_with_gripper's COM:
    (m_fwg c_fwg - m_forearm c_forearm) / mass."""
    b = left_model().bodies
    fwg, fa = b["forearm_with_gripper"], b["forearm"]
    return (fwg.mass * np.array(fwg.com) - fa.mass * np.array(fa.com)) / mass


# ----------------------------------------------------------------------------- mass.gripper_block
def _gripper_figures(mass: float, com4: np.ndarray) -> dict[str, Any]:
    b = left_model().bodies
    combined = _forearm_plus(mass, com4)
    implied = forearm_implied_com4(mass)
    tool = left_model().frames["tool"]
    sum_fingers = b["finger_upper"].mass + b["finger_lower"].mass
    diff_forearm = b["forearm_with_gripper"].mass - b["forearm"].mass
    return {"sum_fingers_kg": sum_fingers, "forearm_difference_kg": diff_forearm,
            "mass_ok": abs(mass - sum_fingers) <= MASS_TOLERANCE_KG and abs(mass - diff_forearm) <= MASS_TOLERANCE_KG,
            "com_in_frame4_m": com4.tolist(), "forearm_plus_block_com_m": combined.tolist(),
            "forearm_with_gripper_com_m": list(b["forearm_with_gripper"].com),
            "distance_forearm_m": float(np.linalg.norm(combined - np.array(b["forearm_with_gripper"].com))),
            "forearm_implied_com_frame4_m": implied.tolist(),
            "forearm_implied_com_tool_frame_m": (np.array(tool.rotation).T @ (implied - np.array(tool.origin))).tolist(),
            "printed_minus_implied_frame4_mm": ((com4 - implied) * 1e3).tolist()}


def _gripper_detail(mass: float, f: dict[str, Any], model_copy: bool) -> str:
    d = f["distance_forearm_m"] * 1e3
    return (f"mass = finger_upper + finger_lower = forearm_with_gripper - forearm {'holds' if f['mass_ok'] else 'FAILS'}"
            f" and forearm + block combine to {d:.3f} mm from forearm_with_gripper's COM; mass {mass} kg vs "
            f"finger_upper + finger_lower = {f['sum_fingers_kg']:.8f} kg and forearm_with_gripper - forearm = "
            f"{f['forearm_difference_kg']:.8f} kg (tolerance {MASS_TOLERANCE_KG:g} kg); forearm (frame 4) + this block "
            f"(tool frame, via 4_T of the model) -> COM {d:.3f} mm from the forearm-with-gripper COM (match within "
            f"{COM_EXACT_M * 1e3:g} mm, approximate within {COM_TOLERANCE_M * 1e3:g} mm), i.e. the printed block COM is "
            f"{np.linalg.norm(f['printed_minus_implied_frame4_mm']):.3f} mm from the COM implied by forearm_with_gripper"
            f" - forearm (frame 4 difference {_mm3(f['printed_minus_implied_frame4_mm'])} mm); {_data_used()}; "
            f"{_model_name()}'s gripper_block {'equals' if model_copy else 'DIFFERS FROM'} this "
            "transcription; whether the fingers' own COMs recombine to the block's is mass.finger_frames")


#: The bodies mass.gripper_block reads from the model (the block itself comes from the transcription).
_BODIES_USED = ("forearm", "forearm_with_gripper", "finger_upper", "finger_lower")


def _model_name() -> str:
    """"model.toml" for the shipped model data, else "the model"."""
    from derive.numeric.generated import is_shipped

    return "model.toml" if is_shipped(left_model()) else "the model"


def _data_used() -> str:
    """Which data the item compares: the printed ones (the shipped model's bodies are the document's
    printed values), or, for another model, which of its bodies differ from them."""
    from derive.symbolic.arms import load_model

    shipped, model = load_model("left").bodies, left_model().bodies
    changed = [n for n in _BODIES_USED if (model[n].mass, tuple(model[n].com)) != (shipped[n].mass, tuple(shipped[n].com))]
    if not changed:
        return "uses printed data only (no finger frame orientation)"
    one = len(changed) == 1
    return (f"uses no finger frame orientation, and this model's {', '.join(changed)}, whose mass or COM "
            f"differ{'s' if one else ''} from the printed value{'' if one else 's'}: the distance measures this model "
            "against the printed block and forearm, not the document against itself")


def check_gripper_block(doc: Doc) -> dict:
    """The block is both fingers together (mass sums, forearm COM recombination)."""
    it = docmod.item(doc, "mass.gripper_block")
    mass, com_t, com4 = _block(it)
    f = _gripper_figures(mass, com4)
    status = "mismatch" if not f["mass_ok"] else com_status(f["distance_forearm_m"])
    gb = left_model().bodies["gripper_block"]
    model_copy = gb.mass == mass and tuple(gb.com) == tuple(com_t)
    implied_t = ", ".join(f"{v:.8f}" for v in f["forearm_implied_com_tool_frame_m"])
    correct = ("both fingers together, in the tool frame" if status != "mismatch" else
               f"both fingers together: mass {f['sum_fingers_kg']:.8f} kg, COM (tool frame) [{implied_t}] m "
               "(implied by forearm_with_gripper - forearm)")
    derived = {"correct": correct, **{k: v for k, v in f.items() if k not in ("mass_ok", "distance_forearm_m")},
               "mass_holds": f["mass_ok"], "distance_forearm_mm": f["distance_forearm_m"] * 1e3,
               "tolerance_com_mm": COM_TOLERANCE_M * 1e3, "exact_com_mm": COM_EXACT_M * 1e3}
    document = {"mass": mass, "com": it["com"], "frame": it.get("frame", "")}
    return make_item("mass.gripper_block", it, status, document, derived, _gripper_detail(mass, f, model_copy))


# ----------------------------------------------------------------------------- mass.finger_frames
def _proper_signed_permutations() -> list[np.ndarray]:
    """The 24 rotation matrices whose rows are signed unit axes (det = +1)."""
    out = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1.0, -1.0), repeat=3):
            r = np.zeros((3, 3))
            r[range(3), perm] = signs
            if np.linalg.det(r) > 0:
                out.append(r)
    return out


def _finger_parts() -> list[tuple[float, np.ndarray, np.ndarray]]:
    """(mass kg, COM in the finger frame m, finger frame origin in frame 4 m) of the two fingers."""
    m = left_model()
    parts = []
    for name in FINGERS:
        body, frame = m.bodies[name], m.frames[name]
        parts.append((body.mass, np.array(body.com), np.array(frame.origin)))
    return parts


def finger_orientation_search(block_com4: np.ndarray) -> dict[str, Any]:
    """Combined COM (m, frame 4) of the two fingers for every pair of axis-aligned finger frame
    orientations (24 x 24 proper signed permutations, origins as in the model): how many pairs put it
    within COM_TOLERANCE_M of the block's COM, and the best pair."""
    parts = _finger_parts()
    total = parts[0][0] + parts[1][0]
    rots = _proper_signed_permutations()
    best, count = None, 0
    for ru in rots:
        for rl in rots:
            c = sum(mass * (r @ com + o) for (mass, com, o), r in zip(parts, (ru, rl))) / total
            d = float(np.linalg.norm(c - block_com4))
            count += d <= COM_TOLERANCE_M
            if best is None or d < best[0]:
                best = (d, ru, rl)
    assert best is not None
    return {"pairs": len(rots) ** 2, "within_tolerance": int(count), "best_distance_m": best[0],
            "best_upper": best[1].astype(int).tolist(), "best_lower": best[2].astype(int).tolist()}


def inch_fraction(length_m: float, denominator: int = 16) -> tuple[Fraction, float]:
    """(nearest multiple of 1/denominator inch, as a Fraction of an inch; |length - it| in m)."""
    k = Fraction(round(length_m / INCH_M * denominator), denominator)
    return k, abs(length_m - float(k) * INCH_M)


def _dz_shift_test(residual4: np.ndarray, fingers_com4: np.ndarray, block: tuple[float, np.ndarray]) -> dict[str, Any]:
    """The z_4 residual as an inch fraction, and the distance after moving both finger origins by it
    (``block`` = (mass kg, COM in frame 4 m))."""
    mass, block_com4 = block
    frac, off = inch_fraction(-residual4[2])
    shift = float(frac) * INCH_M
    shifted = fingers_com4 + np.array([0.0, 0.0, shift])
    dz = left_model().frames["finger_upper"].origin[2]
    return {"z_residual_inch": float(residual4[2] / INCH_M), "nearest_sixteenth_inch": str(frac),
            "off_by_m": off, "shift_m": shift, "printed_finger_dz_m": dz, "shifted_finger_dz_m": dz + shift,
            "distance_with_shifted_dz_m": float(np.linalg.norm(shifted - block_com4)),
            "distance_with_shifted_dz_to_forearm_implied_m": float(np.linalg.norm(shifted - forearm_implied_com4(mass))),
            "block_shift_instead_forearm_distance_m": _block_shift_instead(mass, block_com4, shift)}


def _block_shift_instead(mass: float, block_com4: np.ndarray, shift: float) -> float:
    """Distance (m) of forearm + block from forearm_with_gripper's COM if the BLOCK were moved by -shift
    along z_4 instead (to meet the fingers): tells whether the block or the fingers carry the offset."""
    b = left_model().bodies
    combined = _forearm_plus(mass, block_com4 - np.array([0.0, 0.0, shift]))
    return float(np.linalg.norm(combined - np.array(b["forearm_with_gripper"].com)))


def _finger_figures(mass: float, com4: np.ndarray) -> dict[str, Any]:
    _, fingers_com = combine_bodies(FINGERS)
    residual = fingers_com - com4
    return {"block_com_in_frame4_m": com4.tolist(), "fingers_com_in_frame4_m": fingers_com.tolist(),
            "fingers_minus_block_frame4_mm": (residual * 1e3).tolist(),
            "distance_m": float(np.linalg.norm(residual)), "finger_orientation_search": finger_orientation_search(com4),
            "dz_shift": _dz_shift_test(residual, fingers_com, (mass, com4))}


def _finger_detail(f: dict[str, Any]) -> str:
    s, z = f["finger_orientation_search"], f["dz_shift"]
    r = _mm3(f["fingers_minus_block_frame4_mm"])
    return (f"with model.toml's finger frame orientations (an ASSUMPTION: the document only draws them) the two "
            f"fingers' combined COM (theta_G = 0) is {f['distance_m'] * 1e3:.3f} mm from the block's (tolerance "
            f"{COM_TOLERANCE_M * 1e3:g} mm); residual fingers - block in frame 4 = {r} mm"
            f", i.e. {z['z_residual_inch']:+.6f} inch along z_4, {z['off_by_m'] * 1e6:.3f} µm from "
            f"{z['nearest_sixteenth_inch']} inch; over all {s['pairs']} pairs of axis-aligned finger orientations {s['within_tolerance']} fit within "
            f"the tolerance, best {s['best_distance_m'] * 1e3:.3f} mm (upper R_4GU rows {s['best_upper']}, lower R_4GD "
            f"rows {s['best_lower']}){', so no orientation choice explains it' if not s['within_tolerance'] else ''}; "
            f"with both finger origins at dz = {z['shifted_finger_dz_m']:.5f} m instead of the printed "
            f"{z['printed_finger_dz_m']:.5f} m the model's orientations give "
            f"{z['distance_with_shifted_dz_m'] * 1e3:.3f} mm from the printed block COM and "
            f"{z['distance_with_shifted_dz_to_forearm_implied_m'] * 1e3:.5f} mm from the COM implied by "
            f"forearm_with_gripper - forearm, while moving the block instead would put forearm + "
            f"block {z['block_shift_instead_forearm_distance_m'] * 1e3:.3f} mm from forearm_with_gripper's COM: the "
            f"residual points at the printed finger-origin dz (p. 33-34) or the fingers' COM z values (p. 28-29)")


def _finger_correct(status: str, f: dict[str, Any]) -> str:
    s, z = f["finger_orientation_search"], f["dz_shift"]
    if status != "mismatch":
        return "as modelled (model.toml's finger frame orientations)"
    if s["best_distance_m"] <= COM_TOLERANCE_M:
        return f"finger frames R_4GU rows {s['best_upper']}, R_4GD rows {s['best_lower']} (best axis-aligned fit)"
    return (f"no axis-aligned finger orientation fits; finger-origin dz = {z['shifted_finger_dz_m']:.5f} m "
            f"(printed + {z['nearest_sixteenth_inch']} inch) would give {z['distance_with_shifted_dz_m'] * 1e3:.3f} mm "
            f"from the printed block COM and {z['distance_with_shifted_dz_to_forearm_implied_m'] * 1e3:.5f} mm from the "
            "one implied by forearm_with_gripper - forearm (or the fingers' COM z values carry that offset)")


def check_finger_frames(doc: Doc) -> dict:
    """The fingers (model.toml's assumed orientations) recombined vs the block's COM (frame 4)."""
    it = docmod.item(doc, "mass.gripper_block")
    mass, _, com4 = _block(it)
    f = _finger_figures(mass, com4)
    status = com_status(f["distance_m"])
    m = left_model()
    fingers = {n: {"mass": m.bodies[n].mass, "com": list(m.bodies[n].com), "origin": list(m.frames[n].origin),
                   "rotation_rows_assumed": [list(r) for r in m.frames[n].rotation]} for n in FINGERS}
    document = {"block_com_tool_frame": it["com"], "block_mass": float(it["mass"]), "fingers_from_model_toml": fingers}
    derived = {"correct": _finger_correct(status, f), **f, "distance_mm": f["distance_m"] * 1e3,
               "tolerance_com_mm": COM_TOLERANCE_M * 1e3,
               "assumption": "finger frame orientations: drawn in the document, chosen in model.toml"}
    return make_item("mass.finger_frames", {"section": FINGER_SECTION}, status, document, derived, _finger_detail(f))
