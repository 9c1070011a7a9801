"""Helpers every verification notebook shares (imported by their first cell; not part of `derive`).

What it sets up: the document's transcription (DOCUMENT, as printed, errors included), both arms'
models (MODELS), Markdown tables, the report's items from generated/verification.json, and a
Matplotlib configuration whose PNGs are byte-reproducible (fixed DPI, no "Software" metadata, fixed SVG
hash salt), so the committed notebooks' outputs do not change from one `derive all` to the next.
Seeds: every notebook draws from ``rng`` (seeded with SEED in each kernel), never from NumPy's global state.
Figures that are round-off (differences between two routes, residuals at machine precision) are printed
as bounds with ``below`` and computed values with ``value``, never as their last digits: those differ
from one machine to another (libm, SIMD kernels, BLAS), and the committed outputs must not.
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path
from typing import Iterable, Mapping

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import Markdown, display

import derive
from derive.numeric import api as numeric
from derive.verify.common import ROUND_OFF, below
from derive.symbolic import kinematics as kin
from derive.symbolic.arms import load_model
from derive.symbolic.symbols import DISTANCES, FRAME_ORIGIN, Q, parameter_values

__all__ = ["ROUND_OFF", "below", "value", "DISTANCES", "DOCUMENT", "FRAME_ORIGIN", "MODELS", "Markdown", "ARMS", "Q", "ROOT", "SEED", "STATUSES",
           "VERIFICATION_FILE", "derive", "display", "kin", "md_table", "np", "numeric", "parameter_values", "plt",
           "rng", "show_verification", "sp", "verification_items"]

PACKAGE = Path(derive.__file__).resolve().parent
ROOT = PACKAGE.parent
#: the document's printed equations and tables, as transcribed (errors included)
DOCUMENT = tomllib.loads((PACKAGE / "model" / "data" / "document.toml").read_text(encoding="utf-8"))["items"]
VERIFICATION_FILE = ROOT / "generated" / "verification.json"
STATUSES = {"match", "mismatch", "approximate"}
ARMS = ("left", "right")
MODELS = {arm: load_model(arm) for arm in ARMS}
SEED = 20120122


#: the notebook's random generator (each notebook runs in its own kernel, so each starts from SEED)
rng = np.random.default_rng(SEED)


def _reproducible_matplotlib() -> None:
    """Inline PNGs without timestamps or version strings, at a fixed resolution."""
    matplotlib.rcParams.update({"figure.dpi": 80, "savefig.dpi": 80, "svg.hashsalt": "ade-notebooks",
                                "figure.max_open_warning": 0})
    try:
        from IPython import get_ipython
    except ImportError:  # plain Python (e.g. a linter importing this file)
        return
    ip = get_ipython()
    if ip is not None:
        ip.run_line_magic("matplotlib", "inline")
        ip.run_line_magic("config", "InlineBackend.print_figure_kwargs = "
                          "{'bbox_inches': 'tight', 'metadata': {'Software': None}}")


_reproducible_matplotlib()
sp.init_printing(use_latex="mathjax")


def value(x: float, digits: int = 6) -> str:
    """A computed figure as text: ``digits`` significant digits, and 0 when |x| < ROUND_OFF (its sign and
    digits there would be round-off, which differs between machines)."""
    return "0" if abs(x) < ROUND_OFF else f"{x:.{digits}g}"


def md_table(header: Iterable, rows: Iterable[Iterable]) -> str:
    """A Markdown table (list of rows of printable cells)."""
    header = list(header)
    lines = ["| " + " | ".join(map(str, header)) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(map(str, r)) + " |" for r in rows]
    return "\n".join(lines)


def verification_items(prefixes: Iterable[str]) -> dict[str, Mapping]:
    """The items of generated/verification.json whose id starts with one of ``prefixes``."""
    if not VERIFICATION_FILE.exists():
        raise FileNotFoundError("generated/verification.json is missing: run `derive all` (make all) first")
    items = json.loads(VERIFICATION_FILE.read_text(encoding="utf-8"))
    return {it["id"]: it for it in items if it["id"].startswith(tuple(prefixes))}


def show_verification(prefixes: Iterable[str], expected_ids: Iterable[str]) -> dict[str, Mapping]:
    """Display the report's items for ``prefixes`` (status and cause); assert every expected id has a valid status."""
    items = verification_items(prefixes)
    missing = sorted(set(expected_ids) - set(items))
    assert not missing, f"verification.json lacks {missing}"
    bad = {i: it["status"] for i, it in items.items() if it["status"] not in STATUSES}
    assert not bad, f"invalid statuses: {bad}"
    rows = [[i, f"**{it['status']}**", str(it.get("cause", it.get("detail", ""))).replace("|", "\\|").replace("\n", " ")[:400]]
            for i, it in sorted(items.items())]
    display(Markdown(md_table(["id", "status", "cause"], rows)))
    return items
