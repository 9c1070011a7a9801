"""Keeps the README's generated blocks (between `<!-- NAME:begin -->` and `<!-- NAME:end -->`) in sync."""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def _pattern(name: str) -> re.Pattern[str]:
    return re.compile(rf"(<!-- {name}:begin -->\n)(.*?)(<!-- {name}:end -->)", re.S)


def block(text: str, name: str) -> str:
    """The current content of block ``name`` in ``text`` (ValueError if the markers are missing)."""
    m = _pattern(name).search(text)
    if not m:
        raise ValueError(f"README has no '{name}' block markers")
    return m.group(2)


def sync_block(name: str, content: str, path: Path = README) -> bool:
    """Replace block ``name`` of ``path`` with ``content``; returns True when the file changed."""
    text = path.read_text(encoding="utf-8")
    block(text, name)
    new = _pattern(name).sub(lambda m: m.group(1) + content.rstrip("\n") + "\n" + m.group(3), text)
    if new != text:
        path.write_text(new, encoding="utf-8")
    return new != text


def findings_markdown(items: list[dict]) -> str:
    """The README's 'what the computation found' bullets, from the verification items and the mirror map."""
    from derive.symbolic.arms import mirror_map

    by_id = {i["id"]: i for i in items}
    counts = {s: sum(i["status"] == s for i in items) for s in ("match", "mismatch", "approximate")}
    lo, hi = by_id["workspace.xmin"]["derived"], by_id["workspace.xmax"]["derived"]
    mm = mirror_map()
    lines = [
        f"- {len(items)} items checked: {counts['match']} match, {counts['mismatch']} mismatch, "
        f"{counts['approximate']} approximate ([full report](generated/verification.md)).",
        f"- Exact workspace (tool origin to base origin, within the limits): min {lo['distance_m']:.6f} m at "
        f"θ3, θ4 = {lo['q_deg'][2]:g}°, {lo['q_deg'][3]:g}°; max {hi['distance_m']:.6f} m at "
        f"θ3, θ4 = {hi['q_deg'][2]:g}°, {hi['q_deg'][3]:g}° (θ1, θ2 do not change it); "
        f"the document says 0.406 / 0.603 m.",
        f"- Gravity, the document's model table: {by_id['gravity.table.model']['detail'].split(';')[0]}.",
        f"- Gravity, measured table: {by_id['gravity.table.measured']['detail'].split(';')[0]}; "
        f"against our model the torque sensors read, per axis, {_sensor_signs(by_id['gravity.table.measured'])}.",
        f"- Gripper block: {by_id['mass.gripper_block']['detail'].split(';')[0]}.",
        f"- Sagittal mirror (derived from the two DH tables): base axis {mm.plane_normal} flips, joint signs "
        f"{list(mm.joint_signs)}, frame axis flips D_0..D_4 = {[list(f) for f in mm.frame_flips]}.",
    ]
    return "\n".join(lines)


def _sensor_signs(item: dict) -> str:
    """'M1z: undetermined, M2z: the holding torque (rms 0.55 N*m), ...' from the fitted per-axis signs."""
    words = {1.0: "the torque gravity applies (M)", -1.0: "the holding torque (τ = −M)", 0.0: "undetermined (model zero)"}
    return ", ".join(f"{a['axis']}: {words[a['sign_vs_our_M']]}, rms {a['rms_vs_our_M']:.2f} N·m" for a in item["derived"]["axes"])
