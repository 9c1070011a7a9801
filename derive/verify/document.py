"""The document's printed equations and tables (derive/data/document.toml), loaded and parsed to SymPy.

The TOML file is a literal transcription, errors included. This module only reads it and turns its
expression strings into SymPy with the toolkit's symbols, so the verification compares like with like:

    theta1..theta4      -> derive.symbolic.symbols.Q            (rad, document DH convention)
    C1..C4 / S1..S4     -> cos / sin(theta_i)
    d2, d3, a3, d4      -> derive.symbolic.symbols.DISTANCES
    dx, dy, dz          -> derive.symbolic.symbols.FRAME_ORIGIN["tool"] (x, y, z): the LEFT arm's
                           "repère 4 -> outil" offsets (the document's matrices are for the left arm)
    g                   -> derive.symbolic.symbols.G
    xa, ya, za          -> derive.symbolic.pointing.TARGET (pointing target in the base frame, m)
    cos, sin, atan, atan2, acos, sqrt, pi, Eq -> the SymPy functions and constants
Any other name (px, py, pz, l, theta2p, ...) becomes a plain real Symbol of that name.

The strings are file text, so they never reach ``sympify``/``eval`` unchecked (:func:`safe_parse`).
"""

from __future__ import annotations

import copy
import io
import keyword
import tokenize
import tomllib
from functools import lru_cache
from pathlib import Path
from typing import Any, Mapping

import sympy as sp
from sympy.parsing.sympy_parser import parse_expr, standard_transformations

from derive.symbolic.pointing import TARGET
from derive.symbolic.symbols import DISTANCES, FRAME_ORIGIN, G, Q

DOCUMENT_FILE = Path(__file__).resolve().parents[1] / "model" / "data" / "document.toml"

_FUNCTIONS = {"cos": sp.cos, "sin": sp.sin, "atan": sp.atan, "atan2": sp.atan2, "acos": sp.acos, "sqrt": sp.sqrt,
              "pi": sp.pi, "Eq": sp.Eq}


def _namespace() -> dict[str, Any]:
    ns: dict[str, Any] = dict(_FUNCTIONS)
    for i, q in enumerate(Q, start=1):
        ns[f"theta{i}"] = q
        ns[f"C{i}"] = sp.cos(q)
        ns[f"S{i}"] = sp.sin(q)
    ns.update({name: sym for name, sym in DISTANCES.items()})
    ns.update(zip(("dx", "dy", "dz"), FRAME_ORIGIN["tool"]))
    ns.update(zip(("xa", "ya", "za"), TARGET))
    ns["g"] = G
    return ns


_NS = _namespace()

#: Operators a document expression may contain: arithmetic, powers, grouping and argument commas.
_OPERATORS = frozenset({"+", "-", "*", "/", "**", "(", ")", ","})
#: What SymPy's standard parse transformations emit for numbers and names; the only globals of the eval.
_PARSER_GLOBALS = {"Integer": sp.Integer, "Float": sp.Float, "Rational": sp.Rational, "Symbol": sp.Symbol,
                   "Function": sp.Function}


def _check_tokens(text: str) -> None:
    """Refuse any token but numbers, plain names and the arithmetic of _OPERATORS (ValueError).

    Why a token whitelist, not only a restricted namespace: ``parse_expr`` ends in Python's eval, and
    an empty namespace does not stop ``().__class__.__base__.__subclasses__()``-style escapes. With no
    attribute access ('.'), no subscripts, no string literals, no keywords (lambda, ...) and no
    dunder names, the only things the eval can reach are the SymPy objects of the local/global
    dictionaries, called on numbers and symbols.
    """
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(text).readline))
    except (tokenize.TokenError, SyntaxError) as exc:
        raise ValueError(f"cannot parse document expression {text!r}: {exc}") from None
    for tok in tokens:
        if tok.type in (tokenize.NEWLINE, tokenize.NL, tokenize.ENDMARKER):
            continue
        ok = (tok.type == tokenize.NUMBER and not tok.string.lower().endswith("j")) or (
            tok.type == tokenize.NAME and not keyword.iskeyword(tok.string) and not tok.string.startswith("_")
        ) or (tok.type == tokenize.OP and tok.string in _OPERATORS)
        if not ok:
            raise ValueError(f"document expression {text!r}: {tok.string!r} is not allowed "
                             f"(numbers, names, {' '.join(sorted(_OPERATORS))} only)")


def safe_parse(text: str, local: Mapping[str, Any]) -> sp.Expr:
    """``text`` parsed by SymPy (the same transformations as ``sympify``) after :func:`_check_tokens`,
    with ``local`` as the names and no builtins; ValueError if it is refused or does not parse."""
    _check_tokens(text)
    try:
        return parse_expr(text, local_dict=dict(local), global_dict={"__builtins__": {}, **_PARSER_GLOBALS},
                          transformations=standard_transformations)
    except (sp.SympifyError, SyntaxError, TypeError, NameError) as exc:
        raise ValueError(f"cannot parse document expression {text!r}: {exc}") from exc


@lru_cache(maxsize=None)
def _raw() -> dict[str, Any]:
    with DOCUMENT_FILE.open("rb") as fh:
        data = tomllib.load(fh)
    if "items" not in data or not isinstance(data["items"], dict):
        raise ValueError(f"{DOCUMENT_FILE}: missing [items] tables")
    return data["items"]


def load_document() -> dict[str, dict[str, Any]]:
    """A fresh, mutable deep copy of the transcription: {item id: fields as printed}."""
    return copy.deepcopy(_raw())


def parse(text: str | int | float) -> sp.Expr:
    """One transcribed expression string (or number) as SymPy, with the symbol map of the module doc."""
    if isinstance(text, (int, float)):
        return sp.nsimplify(text, rational=True) if isinstance(text, int) else sp.Float(text)
    if not isinstance(text, str):
        raise ValueError(f"document expression must be a string or a number, got {type(text).__name__}")
    names = {n: sp.Symbol(n, real=True) for n in _bare_names(text) if n not in _NS}
    return safe_parse(text, {**_NS, **names})


def _bare_names(text: str) -> set[str]:
    import re

    return set(re.findall(r"[A-Za-z_][A-Za-z_0-9]*", text))


def matrix(item: Mapping[str, Any], key: str = "rows") -> sp.Matrix:
    """A transcribed matrix field (list of row lists of strings) as a SymPy Matrix."""
    rows = item.get(key)
    if not isinstance(rows, list) or not rows or not all(isinstance(r, list) for r in rows):
        raise ValueError(f"document field {key!r} is not a list of rows")
    if len({len(r) for r in rows}) != 1:
        raise ValueError(f"document field {key!r} has rows of different lengths")
    return sp.Matrix([[parse(v) for v in r] for r in rows])


def item(doc: Mapping[str, Mapping[str, Any]], item_id: str) -> Mapping[str, Any]:
    """The transcribed item ``item_id`` of ``doc`` (ValueError naming it when absent)."""
    if item_id not in doc:
        raise ValueError(f"document transcription has no item {item_id!r}")
    return doc[item_id]
