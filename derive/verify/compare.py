"""Comparison of the document's matrices with ours: exact symbolic test plus a numeric second opinion.

An entry differs when derive.symbolic.algebra.is_zero rejects the difference (exact, in the toolkit's symbols)
and, independently, when the two differ at random points (random q in (-pi, pi) rad, random positive
0.05..0.5 for every other symbol, relative tolerance 1e-9). Entries are reported 1-based (row, col).
If the two opinions disagree the item is a mismatch and the detail says so.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import sympy as sp

from derive.symbolic.algebra import is_zero
from derive.symbolic.symbols import Q
from derive.verify.common import matrix_rows, notation

Part = tuple[str, sp.Matrix, sp.Matrix]  # (field label, document matrix, derived matrix)


def random_values(symbols: list[sp.Symbol], rng: np.random.Generator, n: int) -> list[np.ndarray]:
    """Random q in (-pi, pi) for joint angles, random positive values (0.05..0.5) for the others."""
    return [rng.uniform(-np.pi, np.pi, n) if s in Q else rng.uniform(0.05, 0.5, n) for s in symbols]


def _evaluate(m: sp.Matrix, syms: list[sp.Symbol], vals: list[np.ndarray], n: int) -> list[np.ndarray]:
    f = sp.lambdify(syms, list(m), modules="numpy")
    return [np.broadcast_to(np.asarray(v, dtype=float), (n,)) for v in f(*vals)]


def numeric_differ(a: sp.Matrix, b: sp.Matrix, rng: np.random.Generator, n: int = 12) -> list[tuple[int, int]]:
    """Entries (1-based) where a and b differ at random points (relative tolerance 1e-9)."""
    syms = sorted(a.free_symbols | b.free_symbols, key=str)
    vals = random_values(syms, rng, n)
    va, vb = _evaluate(a, syms, vals, n), _evaluate(b, syms, vals, n)
    out = []
    for k, (x, y) in enumerate(zip(va, vb)):
        if np.any(np.abs(x - y) > 1e-9 * (1 + np.abs(x) + np.abs(y))):
            out.append((k // a.cols + 1, k % a.cols + 1))
    return out


def compare_matrices(doc_m: sp.Matrix, derived: sp.Matrix, rng: np.random.Generator) -> dict[str, Any]:
    """{"symbolic": [(row, col)...], "numeric": [...], "agree": bool}: entries (1-based) that differ."""
    if doc_m.shape != derived.shape:
        raise ValueError(f"shape {doc_m.shape} of the document's matrix != derived {derived.shape}")
    sym = [(r + 1, c + 1) for r in range(doc_m.rows) for c in range(doc_m.cols)
           if not is_zero(doc_m[r, c] - derived[r, c])]
    numeric = numeric_differ(doc_m, derived, rng)
    return {"symbolic": sym, "numeric": numeric, "agree": sym == numeric}


def _problem(label: str, cmp: dict[str, Any], bad: list[tuple[int, int]], scalar: bool) -> str | None:
    """One clause of the detail for a differing part (None when it agrees)."""
    if not cmp["agree"]:
        return (f"{label}: symbolic and numeric checks DISAGREE (symbolic {cmp['symbolic']}, "
                f"numeric {cmp['numeric']})")
    if not bad:
        return None
    if scalar:
        return f"{label}: the expression differs"
    return f"{label}: entries (row,col) " + ", ".join(f"({r},{c})" for r, c in bad) + " differ"


def _correct_entries(label: str, ours: sp.Matrix, bad: list[tuple[int, int]], scalar: bool) -> list[tuple[str, str]]:
    return [(label if scalar else f"{label}({r},{c})", notation(ours[r - 1, c - 1])) for r, c in bad]


def verdict(parts: list[Part], rng: np.random.Generator) -> tuple[str, dict, str]:
    """Status, derived dict and detail for a list of (field label, document matrix, derived matrix):
    derived[label] holds our matrix (rows of strings, or one string for 1x1), derived["differing_entries"]
    [label] the differing (row, col), derived["correct"] the correct differing entries."""
    problems, correct, derived = [], [], {}
    for label, d, ours in parts:
        scalar = ours.shape == (1, 1)
        cmp = compare_matrices(d, ours, rng)
        derived[label] = notation(ours[0, 0]) if scalar else matrix_rows(ours)
        bad = sorted(set(cmp["symbolic"]) | set(cmp["numeric"]))
        problem = _problem(label, cmp, bad, scalar)
        problems += [problem] if problem else []
        correct += _correct_entries(label, ours, bad, scalar)
        derived.setdefault("differing_entries", {})[label] = [list(x) for x in bad]
    status = "mismatch" if problems else "match"
    derived["correct"] = "; ".join(f"{k} = {v}" for k, v in correct) if correct else "as printed"
    detail = "; ".join(problems) if problems else "equal symbolically and at random points"
    return status, derived, detail
