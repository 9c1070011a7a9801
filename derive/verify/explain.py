"""The smallest edits that turn a printed expression into the derived one: the cause of a mismatch,
found by computation (no list of known typos).

An edit acts on one place of the printed expression tree:

- ``substitute``: one occurrence of a letter of the document's notation (C_i, S_i, a distance, dx/dy/dz)
  replaced by another letter of the same family (a trigonometric factor by another one, a length by
  another length);
- ``sign``: one product (term) negated;
- ``drop``: one term of a sum removed;
- ``add``: one term of the derived expression added (a term the print lost).

Candidates are screened numerically (every joint angle and length drawn at random, ``POINTS`` points)
and the winner is confirmed exactly with derive.symbolic.algebra.is_zero. Single edits are tried first,
then pairs; the first size that explains the difference is reported (all its explanations, up to
``MAX_REPORTED``). Angles in rad, lengths in m; the search is purely algebraic.
"""

from __future__ import annotations

import functools
import itertools
import operator
from dataclasses import dataclass
from typing import Iterator

import numpy as np
import sympy as sp

from derive.symbolic.algebra import is_zero
from derive.symbolic.symbols import DISTANCES, FRAME_ORIGIN, Q

POINTS = 6
MAX_REPORTED = 3
_TOL = 1e-9

Path = tuple[int, ...]


@dataclass(frozen=True)
class Edit:
    """One edit of the printed expression: ``before`` -> ``after`` (SymPy, toolkit symbols)."""

    kind: str
    before: sp.Expr
    after: sp.Expr


@dataclass(frozen=True)
class Explanation:
    """Edits that make the printed expression equal the derived one (``edited`` = the printed one edited)."""

    edits: tuple[Edit, ...]
    edited: sp.Expr


def letters() -> tuple[list[sp.Expr], list[sp.Expr]]:
    """(trigonometric letters C_i, S_i as cos/sin(theta_i); length letters d2, d3, a3, d4, dx, dy, dz)."""
    trig = [f(q) for q in Q for f in (sp.cos, sp.sin)]
    lengths = list(DISTANCES.values()) + list(FRAME_ORIGIN["tool"])
    return trig, lengths


# ----------------------------------------------------------------------------- tree walking
def _places(e: sp.Expr, path: Path = ()) -> Iterator[tuple[Path, sp.Expr]]:
    """Every (path, subexpression) of ``e``, the letters included (a letter is not descended into)."""
    yield path, e
    trig, _ = letters()
    if e in trig or not e.args:
        return
    for k, a in enumerate(e.args):
        yield from _places(a, path + (k,))


def _replace(e: sp.Expr, path: Path, new: sp.Expr) -> sp.Expr:
    """``e`` with the subexpression at ``path`` replaced by ``new``."""
    if not path:
        return new
    args = list(e.args)
    args[path[0]] = _replace(args[path[0]], path[1:], new)
    return e.func(*args)


def _candidates(printed: sp.Expr, derived: sp.Expr) -> list[tuple[Edit, Path, sp.Expr]]:
    """Every single edit of ``printed`` as (edit, path, replacement subexpression)."""
    trig, lengths = letters()
    out: list[tuple[Edit, Path, sp.Expr]] = []
    for path, node in _places(printed):
        family = trig if node in trig else lengths if node in lengths else None
        if family is not None:
            out += [(Edit("substitute", node, b), path, b) for b in family if b != node]
        if node.is_Mul or (family is not None):
            out.append((Edit("sign", node, -node), path, -node))
        if node.is_Add:
            for k, term in enumerate(node.args):
                rest = sp.Add(*(a for j, a in enumerate(node.args) if j != k))
                out.append((Edit("drop", term, sp.Integer(0)), path, rest))
    for term in sp.Add.make_args(sp.expand(derived)):
        out.append((Edit("add", sp.Integer(0), term), (), printed + term))
    return out


# ----------------------------------------------------------------------------- numeric screening
def _sample(symbols: set[sp.Symbol], rng: np.random.Generator) -> dict[sp.Symbol, np.ndarray]:
    """Random values: joint angles in (-pi, pi) rad, every other symbol in 0.05..0.5."""
    return {s: rng.uniform(-np.pi, np.pi, POINTS) if s in Q else rng.uniform(0.05, 0.5, POINTS) for s in symbols}


_FUNCS = {sp.cos: np.cos, sp.sin: np.sin, sp.atan: np.arctan, sp.acos: np.arccos, sp.asin: np.arcsin}


def _value(e: sp.Expr, values: dict[sp.Symbol, np.ndarray]) -> np.ndarray:
    """``e`` at the sample points (complex, so that sqrt/acos of negatives stay defined); a tree walk,
    much cheaper than compiling every candidate."""
    with np.errstate(all="ignore"):
        return np.broadcast_to(_walk(e, values), (POINTS,)).astype(complex)


def _walk(e: sp.Expr, values: dict[sp.Symbol, np.ndarray]):
    if e.is_Number or e is sp.pi:
        return complex(e)
    if e.is_Symbol:
        return values[e]
    if e.is_Add:
        return sum(_walk(a, values) for a in e.args)
    if e.is_Mul:
        return functools.reduce(operator.mul, (_walk(a, values) for a in e.args))
    if e.is_Pow:
        return np.power(_walk(e.args[0], values) + 0j, _walk(e.args[1], values))
    if e.func in _FUNCS:
        return _FUNCS[e.func](_walk(e.args[0], values) + 0j)
    if e.func == sp.atan2:
        y, x = (np.real(_walk(a, values)) for a in e.args)
        return np.arctan2(y, x)
    f = sp.lambdify(list(values), e, modules="numpy")
    return np.asarray(f(*values.values()), dtype=complex)


def _close(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.all(np.isfinite(a)) and np.all(np.abs(a - b) <= _TOL * (1 + np.abs(a) + np.abs(b))))


def smallest_edits(printed: sp.Expr, derived: sp.Expr, rng: np.random.Generator,
                   max_edits: int = 2) -> list[Explanation]:
    """The explanations with the fewest edits (1, then 2) that turn ``printed`` into ``derived``,
    each confirmed exactly; [] when none with up to ``max_edits`` edits exists."""
    values = _sample(printed.free_symbols | derived.free_symbols | set(Q) | set(letters()[1]), rng)
    target = _value(derived, values)
    cands = _candidates(printed, derived)
    found = _confirmed(((c,) for c in cands), printed, derived, values, target)
    if found or max_edits < 2:
        return found
    return _confirmed(_pairs(cands, printed, values, target), printed, derived, values, target)


def _apply(printed: sp.Expr, chosen: tuple[tuple[Edit, Path, sp.Expr], ...]) -> sp.Expr | None:
    """``printed`` with the chosen edits applied (deepest path first); None when two edits overlap."""
    paths = [c[1] for c in chosen if c[0].kind != "add"]
    for p, r in itertools.combinations(paths, 2):
        if p[: len(r)] == r or r[: len(p)] == p:
            return None
    e = printed
    for edit, path, new in sorted(chosen, key=lambda c: -len(c[1])):
        e = e + edit.after if edit.kind == "add" else _replace(e, path, new)
    return e


def _pairs(cands, printed, values, target) -> Iterator[tuple]:
    """Pairs of single edits whose numeric effects add up to the missing difference (screen by the sum
    of the two effects, which is exact for edits in different terms)."""
    base = _value(printed, values)
    deltas = [_value(_apply(printed, (c,)), values) - base for c in cands]
    need = target - base
    key = lambda v: tuple(np.round(v.real, 6))  # noqa: E731 - a local hash of a numeric effect
    by_key: dict[tuple, list[int]] = {}
    for k, d in enumerate(deltas):
        if np.all(np.isfinite(d)):
            by_key.setdefault(key(d), []).append(k)
    for i, d in enumerate(deltas):
        if np.all(np.isfinite(d)):
            for j in by_key.get(key(need - d), []):
                if j > i:
                    yield cands[i], cands[j]


def _confirmed(choices, printed, derived, values, target) -> list[Explanation]:
    out: list[Explanation] = []
    for chosen in choices:
        edited = _apply(printed, chosen)
        if edited is None or not _close(_value(edited, values), target):
            continue
        if is_zero(edited - derived):
            out.append(Explanation(tuple(c[0] for c in chosen), edited))
            if len(out) >= MAX_REPORTED:
                break
    return out
