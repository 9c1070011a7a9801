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
    """The items as indented JSON with sorted keys and a final newline (strict JSON: no NaN or Infinity).
    The items' figures are already rounded (make_item); this pass only converts types."""
    return json.dumps(clean(items), indent=2, sort_keys=True, ensure_ascii=False,
                      allow_nan=False) + "\n"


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


def mismatches_markdown(items: list[dict]) -> str:
    """For another model than the shipped one: the mismatches with each item's status in the shipped
    model's report ("shipped_status"), since a mismatch there is of that model, not an erratum."""
    lines = ["| id | status with the shipped model | cause |", "| --- | --- | --- |"]
    lines += [f"| `{it['id']}` | {it.get('shipped_status') or 'unknown'} | {_md_cell(it['cause'])} |"
              for it in items if it["status"] == "mismatch"]
    return "\n".join(lines) + "\n"


def render_markdown(described: list[tuple[dict, dict]], model: Mapping[str, Any] | None = None) -> str:
    """verification.md from templates/verification.md.j2, for the output of with_causes(); ``model``:
    the model file checked (:func:`model_record`), None for the shipped model data."""
    import jinja2

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)), keep_trailing_newline=True,
                             undefined=jinja2.StrictUndefined, autoescape=False)
    env.filters["cell"] = _md_cell
    items = [it for it, _ in described]
    counts = {s: sum(1 for i in items if i["status"] == s) for s in STATUSES}
    tables = _torque_tables({i["id"]: i for i in items})
    model = model_record(None) if model is None else model
    return env.get_template("verification.md.j2").render(
        described=described, items=items, counts=counts, errata=errata_markdown(items),
        mismatches=mismatches_markdown(items), approximations=approximations_markdown(items), tables=tables,
        model=model, differing=[it for it in items if it.get("shipped_status") not in (None, it["status"])])


def model_record(model_path: str | Path | None) -> dict[str, Any]:
    """What the report says of the model it checks: {"file" (name), "sha256" (of the file),
    "shipped" (its data are the shipped model's), "default" (no model file given: the shipped one),
    "changed" (the model-data keys whose values differ from the shipped model file's, dotted, sorted)}."""
    import hashlib

    from derive.model.parse import DATA_FILE
    from derive.numeric.generated import is_shipped

    path = DATA_FILE if model_path is None else Path(model_path)
    shipped = model_path is None or is_shipped(load_model("left", path))
    return {"file": path.name, "sha256": hashlib.sha256(path.read_bytes()).hexdigest(), "shipped": shipped,
            "default": model_path is None, "changed": [] if model_path is None else _changed_keys(path, DATA_FILE)}


def _changed_keys(path: Path, reference: Path) -> list[str]:
    """Dotted keys of the TOML file ``path`` whose values differ from (or are absent in) ``reference``."""
    from derive.model.write import read_raw

    def flat(d: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
        out: dict[str, Any] = {}
        for k, v in d.items():
            out.update(flat(v, f"{prefix}{k}.") if isinstance(v, Mapping) else {f"{prefix}{k}": v})
        return out

    a, b = flat(read_raw(path)), flat(read_raw(reference))
    # at most three levels: bodies.tilt.inertia stands for its six entries
    return sorted({".".join(k.split(".")[:3]) for k in a.keys() | b.keys() if a.get(k) != b.get(k)})


def _shipped_statuses() -> dict[str, str]:
    """id -> status in the shipped model's committed report (empty when this installation has none)."""
    from derive.native.resources import generated_dir

    try:
        items = json.loads((generated_dir() / "verification.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return {it["id"]: it["status"] for it in items}


def write_reports(out_root: Path, model_path: str | Path | None = None) -> list[Path]:
    """Write verification.json and verification.md into ``out_root`` (deterministic) for the model file
    ``model_path`` (default: the shipped model data); return the paths.

    For a model file, every JSON item also names it ("model": file name and sha256); when its data
    are not the shipped model's, each item also has "shipped_status", its status in the shipped
    model's report, and the Markdown calls the mismatches mismatches of that model with the
    document's printed values, not errata of the document."""
    out_root = Path(out_root)
    model = load_model("left", model_path) if model_path is not None else None
    out_root.mkdir(parents=True, exist_ok=True)
    items = clean(verify_all(model=model))
    if model is None:
        described = with_causes(items)
    else:
        with using_model(model):
            described = with_causes(items)
    record = model_record(model_path)
    if model_path is not None:
        shipped = {} if record["shipped"] else _shipped_statuses()
        for it, _ in described:
            it["model"] = {"file": record["file"], "sha256": record["sha256"]}
            if not record["shipped"]:
                it["shipped_status"] = shipped.get(it["id"])
    j, m = out_root / "verification.json", out_root / "verification.md"
    j.write_text(to_json([it for it, _ in described]), encoding="utf-8")
    m.write_text(render_markdown(described, record), encoding="utf-8")
    return [j, m]


def summary_line(out_root: Path) -> str:
    """One line from ``out_root``/verification.json, e.g. 'verification: 24 items — 12 match, ...'; for
    another model than the shipped one, the model file and how many statuses differ from the shipped
    model's report."""
    path = Path(out_root) / "verification.json"
    if not path.exists():
        raise ValueError(f"{path} does not exist: run write_reports first")
    items = json.loads(path.read_text(encoding="utf-8"))
    c = {s: sum(1 for i in items if i["status"] == s) for s in STATUSES}
    line = f"verification: {len(items)} items — {c['match']} match, {c['mismatch']} mismatch, {c['approximate']} approximate"
    if items and "shipped_status" in items[0]:
        differ = [i["id"] for i in items if i["shipped_status"] not in (None, i["status"])]
        line += (f" (model {items[0]['model']['file']}, not the shipped model: {len(differ)} status(es) differ from the "
                 f"shipped model's report{': ' + ', '.join(differ) if differ else ''})")
    return line
