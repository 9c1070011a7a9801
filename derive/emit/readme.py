"""Keeps the generated blocks of the README and docs/*.md (between `<!-- NAME:begin -->` and
`<!-- NAME:end -->`) in sync with the verification report, wherever each block lives.

Blocks owned by `derive all`: ``findings`` and ``errata`` (README: a short summary, one line per
erratum), ``errata-table`` and ``approximations`` (docs/verification.md). Each block must appear in
exactly one of the files of ``documents()``.
"""

from __future__ import annotations

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
README = REPO / "README.md"


def documents(repo: Path = REPO) -> list[Path]:
    """The files that may hold generated blocks: README.md and docs/*.md (sorted)."""
    return [repo / "README.md", *sorted((repo / "docs").glob("*.md"))]


def _pattern(name: str) -> re.Pattern[str]:
    return re.compile(rf"(<!-- {re.escape(name)}:begin -->\n)(.*?)(<!-- {re.escape(name)}:end -->)", re.S)


def block(text: str, name: str) -> str:
    """The current content of block ``name`` in ``text`` (ValueError if the markers are missing)."""
    m = _pattern(name).search(text)
    if not m:
        raise ValueError(f"no '{name}' block markers")
    return m.group(2)


def home(name: str, repo: Path = REPO) -> Path:
    """The one document holding block ``name`` (ValueError when none or several do)."""
    holders = [p for p in documents(repo) if p.exists() and _pattern(name).search(p.read_text(encoding="utf-8"))]
    if len(holders) != 1:
        raise ValueError(f"block '{name}' must be in exactly one of README.md, docs/*.md; found in {holders}")
    return holders[0]


def sync_block(name: str, content: str, path: Path | None = None) -> bool:
    """Replace block ``name`` of ``path`` (default: the document holding it) with ``content``; True when changed."""
    path = home(name) if path is None else path
    text = path.read_text(encoding="utf-8")
    block(text, name)
    new = _pattern(name).sub(lambda m: m.group(1) + content.rstrip("\n") + "\n" + m.group(3), text)
    if new != text:
        path.write_text(new, encoding="utf-8")
    return new != text


def owned_blocks(items: list[dict]) -> dict[str, str]:
    """{block name: content} of every block `derive all` owns, from the report items (with causes)."""
    from derive.verify import approximations_markdown, errata_markdown, errata_summary

    return {"findings": findings_markdown(items), "errata": errata_summary(items),
            "errata-table": errata_markdown(items), "approximations": approximations_markdown(items)}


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
        f"the document's approximations say 0.406 / 0.603 m.",
        f"- Torque sensors against our model (a hypothesis from {len(by_id['gravity.table.measured']['document']['rows'])} "
        f"poses, rms under each sign): {_sensor_signs(by_id['gravity.table.measured'])}.",
        f"- Sagittal mirror (derived from the two DH tables): base axis {mm.plane_normal} flips, joint signs "
        f"{list(mm.joint_signs)}.",
    ]
    return "\n".join(lines)


def _sensor_signs(item: dict) -> str:
    """'M2z reads τ = −M? (rms 25.65 if +M, 0.55 if −M N·m), ...' from the per-axis residuals."""
    out = []
    for a in item["derived"]["axes"]:
        if a["sign_vs_our_M"] == 0:
            out.append(f"{a['axis']} undetermined (model zero)")
        else:
            reads = "M" if a["sign_vs_our_M"] > 0 else "τ = −M"
            out.append(f"{a['axis']} reads {reads}? (rms {a['rms_if_sign_plus']:.2f} if +M, "
                       f"{a['rms_if_sign_minus']:.2f} if −M, N·m)")
    return "; ".join(out)
