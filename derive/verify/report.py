"""The verification report: generated/verification.json (items, sorted keys, floats via num()) and
verification.md (templates/verification.md.j2), the README errata table and a one-line summary.

Output is deterministic: no timestamps, fixed random seeds in the checks, sorted JSON keys.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Mapping

from derive.symbolic.arms import load_model
from derive.native.resources import templates_dir
from derive.verify.common import STATUSES, clean
from derive.verify.driver import verify_all

TEMPLATES = templates_dir()


def to_json(items: list[dict]) -> str:
    """The items as indented JSON with sorted keys and a final newline."""
    return json.dumps(clean(items), indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def _one_line(text: str, limit: int = 160) -> str:
    """The first '; '-separated clause of ``text`` outside brackets, cut to ``limit`` characters."""
    depth, first = 0, text
    for k, ch in enumerate(text):
        depth += ch in "([{"
        depth -= ch in ")]}"
        if depth == 0 and text.startswith("; ", k):
            first = text[:k]
            break
    return first if len(first) <= limit else first[: limit - 1] + "…"


def _md_cell(text: Any) -> str:
    s = text if isinstance(text, str) else json.dumps(text, sort_keys=True, ensure_ascii=False)
    return s.replace("|", "\\|").replace("\n", " ")


def errata_markdown(items: list[dict]) -> str:
    """Markdown table: id -> what is wrong -> correct expression, for mismatches and approximations."""
    lines = ["| id | status | what is wrong | correct |", "| --- | --- | --- | --- |"]
    for it in items:
        if it["status"] == "match":
            continue
        correct = it["derived"].get("correct", "")
        if not isinstance(correct, str):
            correct = "see generated/verification.json"
        lines.append(f"| `{it['id']}` | {it['status']} | {_md_cell(_one_line(it['detail'], 300))} | {_md_cell(correct)} |")
    return "\n".join(lines) + "\n"


def compact_json(obj: Any, indent: int = 0) -> str:
    """JSON with dicts indented and lists of scalars (matrix rows, vectors) on one line."""
    pad, inner = " " * indent, " " * (indent + 2)
    if isinstance(obj, dict):
        if not obj:
            return "{}"
        body = ",\n".join(f"{inner}{json.dumps(k, ensure_ascii=False)}: {compact_json(obj[k], indent + 2)}"
                          for k in sorted(obj))
        return "{\n" + body + "\n" + pad + "}"
    if isinstance(obj, list) and any(isinstance(v, (dict, list)) for v in obj):
        return "[\n" + ",\n".join(inner + compact_json(v, indent + 2) for v in obj) + "\n" + pad + "]"
    return json.dumps(obj, ensure_ascii=False)


def _torque_tables(by_id: Mapping[str, dict]) -> dict[str, list[list[str]]]:
    """Side-by-side gravity tables (N*m, document convention M): angles, printed model, ours, measured."""
    try:
        model, measured = by_id["gravity.table.model"], by_id["gravity.table.measured"]
        ours = model["derived"]["M_minus_tau_Nm"]
        conv = measured["derived"]["converted_Nm"]
        rows = model["document"]["rows"]
    except KeyError:
        return {}
    out = []
    for r, o, c in zip(rows, ours, conv):
        for k in range(4):
            cell = "???" if c[k] is None else f"{c[k]:.4f}"
            out.append([", ".join(str(a) for a in r[:4]), f"M{k + 1}z", f"{float(r[4 + k]):.4f}", f"{o[k]:.4f}", cell])
    return {"gravity": out}


def render_markdown(items: list[dict]) -> str:
    """verification.md from templates/verification.md.j2."""
    import jinja2

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), keep_trailing_newline=True,
                             undefined=jinja2.StrictUndefined, autoescape=False)
    env.filters["cell"] = _md_cell
    env.filters["one_line"] = _one_line
    env.filters["pretty"] = compact_json
    counts = {s: sum(1 for i in items if i["status"] == s) for s in STATUSES}
    tables = _torque_tables({i["id"]: i for i in items})
    return env.get_template("verification.md.j2").render(items=items, counts=counts, errata=errata_markdown(items),
                                                          tables=tables)


def write_reports(out_root: Path, model_path: str | Path | None = None) -> list[Path]:
    """Write verification.json and verification.md into ``out_root`` (deterministic) for the model file
    ``model_path`` (default: the shipped model data); return the paths."""
    out_root = Path(out_root)
    model = load_model("left", model_path) if model_path is not None else None
    out_root.mkdir(parents=True, exist_ok=True)
    items = clean(verify_all(model=model))
    j, m = out_root / "verification.json", out_root / "verification.md"
    j.write_text(to_json(items), encoding="utf-8")
    m.write_text(render_markdown(items), encoding="utf-8")
    return [j, m]


def summary_line(out_root: Path) -> str:
    """One line from ``out_root``/verification.json, e.g. 'verification: 24 items — 12 match, ...'."""
    path = Path(out_root) / "verification.json"
    if not path.exists():
        raise ValueError(f"{path} does not exist: run write_reports first")
    items = json.loads(path.read_text(encoding="utf-8"))
    c = {s: sum(1 for i in items if i["status"] == s) for s in STATUSES}
    return f"verification: {len(items)} items — {c['match']} match, {c['mismatch']} mismatch, {c['approximate']} approximate"
