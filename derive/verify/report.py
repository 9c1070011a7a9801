"""The verification report: generated/verification.json (items, sorted keys, floats via num()) and
verification.md (templates/verification.md.j2: per item the cause in one sentence, the printed and the
correct expressions typeset with sympy.latex, the numbers that decide the status; no JSON), the errata
tables of the README and docs/verification.md, and a one-line summary.

Output is deterministic: no timestamps, fixed random seeds in the checks and in the cause search
(derive.verify.explain), sorted JSON keys.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from derive.native.resources import templates_dir
from derive.symbolic.arms import load_model
from derive.verify.causes import describe
from derive.verify.common import SEED, STATUSES, clean, using_model
from derive.verify.driver import ITEM_IDS, verify_all

TEMPLATES = templates_dir()


def to_json(items: list[dict]) -> str:
    """The items as indented JSON with sorted keys and a final newline (strict JSON: an item holding
    NaN or an infinity raises; undetermined values are null)."""
    return json.dumps(clean(items), indent=2, sort_keys=True, ensure_ascii=False, allow_nan=False) + "\n"


def _md_cell(text: Any) -> str:
    s = text if isinstance(text, str) else json.dumps(text, sort_keys=True, ensure_ascii=False)
    return s.replace("|", "\\|").replace("\n", " ")


def errata_markdown(items: list[dict]) -> str:
    """Markdown table of the mismatches (the errata): id -> cause in one sentence."""
    lines = ["| id | cause |", "| --- | --- |"]
    lines += [f"| `{it['id']}` | {_md_cell(it['cause'])} |" for it in items if it["status"] == "mismatch"]
    return "\n".join(lines) + "\n"


def approximations_markdown(items: list[dict]) -> str:
    """Markdown table of the approximate items (correct as approximations): id -> cause."""
    lines = ["| id | what the approximation is |", "| --- | --- |"]
    lines += [f"| `{it['id']}` | {_md_cell(it['cause'])} |" for it in items if it["status"] == "approximate"]
    return "\n".join(lines) + "\n"


def errata_summary(items: list[dict]) -> str:
    """The README's short errata list: one line per mismatch, its cause."""
    return "\n".join(f"- `{it['id']}`: {it['cause']}" for it in items if it["status"] == "mismatch") + "\n"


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


def with_causes(items: list[dict]) -> list[tuple[dict, dict]]:
    """(item with its "cause" sentence added, its description: cause, formulas, numbers) for every item;
    the cause search of each item draws from its own generator (SEED, 1000 + index of the id)."""
    out = []
    for it in items:
        rng = np.random.default_rng([SEED, 1000 + ITEM_IDS.index(it["id"])])
        d = describe(it, rng)
        out.append(({**it, "cause": d["cause"]}, d))
    return out


def render_markdown(described: list[tuple[dict, dict]]) -> str:
    """verification.md from templates/verification.md.j2, for the output of with_causes()."""
    import jinja2

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), keep_trailing_newline=True,
                             undefined=jinja2.StrictUndefined, autoescape=False)
    env.filters["cell"] = _md_cell
    items = [it for it, _ in described]
    counts = {s: sum(1 for i in items if i["status"] == s) for s in STATUSES}
    tables = _torque_tables({i["id"]: i for i in items})
    return env.get_template("verification.md.j2").render(
        described=described, items=items, counts=counts, errata=errata_markdown(items),
        approximations=approximations_markdown(items), tables=tables)


def write_reports(out_root: Path, model_path: str | Path | None = None) -> list[Path]:
    """Write verification.json and verification.md into ``out_root`` (deterministic) for the model file
    ``model_path`` (default: the shipped model data); return the paths."""
    out_root = Path(out_root)
    model = load_model("left", model_path) if model_path is not None else None
    out_root.mkdir(parents=True, exist_ok=True)
    items = clean(verify_all(model=model))
    if model is None:
        described = with_causes(items)
    else:
        with using_model(model):
            described = with_causes(items)
    j, m = out_root / "verification.json", out_root / "verification.md"
    j.write_text(to_json([it for it, _ in described]), encoding="utf-8")
    m.write_text(render_markdown(described), encoding="utf-8")
    return [j, m]


def summary_line(out_root: Path) -> str:
    """One line from ``out_root``/verification.json, e.g. 'verification: 24 items — 12 match, ...'."""
    path = Path(out_root) / "verification.json"
    if not path.exists():
        raise ValueError(f"{path} does not exist: run write_reports first")
    items = json.loads(path.read_text(encoding="utf-8"))
    c = {s: sum(1 for i in items if i["status"] == s) for s in STATUSES}
    return f"verification: {len(items)} items — {c['match']} match, {c['mismatch']} mismatch, {c['approximate']} approximate"
