"""The smallest edits that turn a printed expression into the derived one: the cause of a mismatch,
found by computation (no list of known typos).

An edit acts on one place of the printed expression tree:

- ``substitute``: one occurrence of a letter of the document's notation (C_i, S_i, a distance, dx/dy/dz)
  replaced by another letter of the same family (a trigonometric factor by another one, a length by
  another length);
- ``extra``: one occurrence of a trigonometric letter that does not belong (replaced by 1);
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
        if family is trig and path:
            out.append((Edit("extra", node, sp.Integer(1)), path, sp.Integer(1)))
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


class _Evaluator:
    """Values at the sample points of ``printed`` with some subexpressions replaced (by path), without
    building the edited SymPy expression: unchanged subtrees are memoised, so a candidate costs one
    walk down its path. Complex arithmetic, so that sqrt/acos of negative arguments stay defined."""

    def __init__(self, printed: sp.Expr, values: dict[sp.Symbol, np.ndarray]):
        self.printed, self.values, self.memo = printed, values, {}

    def plain(self, e: sp.Expr) -> np.ndarray:
        """``e`` at the sample points."""
        if e not in self.memo:
            with np.errstate(all="ignore"):
                self.memo[e] = np.broadcast_to(self._node(e, self.plain), (POINTS,)).astype(complex)
        return self.memo[e]

    def edited(self, chosen: tuple[tuple[Edit, Path, sp.Expr], ...]) -> np.ndarray:
        """The printed expression with the chosen edits applied, at the sample points."""
        over = {path: new for edit, path, new in chosen if edit.kind != "add"}
        added = [edit.after for edit, _, _ in chosen if edit.kind == "add"]
        with np.errstate(all="ignore"):
            v = self._over(self.printed, (), over) if over else self.plain(self.printed)
            return v + sum((self.plain(t) for t in added), np.zeros(POINTS, complex))

    def _over(self, e: sp.Expr, path: Path, over: dict[Path, sp.Expr]) -> np.ndarray:
        if path in over:
            return self.plain(over[path])
        if not any(p[: len(path)] == path for p in over):
            return self.plain(e)
        child = iter(range(len(e.args)))
        return np.broadcast_to(self._node(e, lambda a: self._over(a, path + (next(child),), over)), (POINTS,))

    def _node(self, e: sp.Expr, sub):
        """One node from its children's values ``sub(arg)`` (args visited in order)."""
        if e.is_Number or e is sp.pi:
            return np.full(POINTS, complex(e))
        if e.is_Symbol:
            return self.values[e]
        if e.is_Add:
            return functools.reduce(operator.add, [sub(a) for a in e.args])
        if e.is_Mul:
            return functools.reduce(operator.mul, [sub(a) for a in e.args])
        if e.is_Pow:
            base, exp = (sub(a) for a in e.args)
            return np.power(base + 0j, exp)
        if e.func in _FUNCS:
            return _FUNCS[e.func](sub(e.args[0]) + 0j)
        if e.func == sp.atan2:
            y, x = (np.real(sub(a)) for a in e.args)
            return np.arctan2(y, x)
        f = sp.lambdify(list(self.values), e, modules="numpy")
        return np.asarray(f(*self.values.values()), dtype=complex)


def _close(a: np.ndarray, b: np.ndarray) -> bool:
    return bool(np.all(np.isfinite(a)) and np.all(np.abs(a - b) <= _TOL * (1 + np.abs(a) + np.abs(b))))


def smallest_edits(printed: sp.Expr, derived: sp.Expr, rng: np.random.Generator,
                   max_edits: int = 2) -> list[Explanation]:
    """The explanations with the fewest edits (1, then 2) that turn ``printed`` into ``derived``,
    each confirmed exactly; [] when none with up to ``max_edits`` edits exists."""
    values = _sample(printed.free_symbols | derived.free_symbols | set(Q) | set(letters()[1]), rng)
    ev = _Evaluator(printed, values)
    target = ev.plain(derived)
    cands = _candidates(printed, derived)
    found = _confirmed(((c,) for c in cands), ev, derived, target)
    if found or max_edits < 2:
        return found
    return _confirmed(_pairs(cands, ev, target), ev, derived, target)


def _overlap(chosen: tuple[tuple[Edit, Path, sp.Expr], ...]) -> bool:
    """True when two of the edits act on nested places of the tree (they cannot both apply)."""
    paths = [c[1] for c in chosen if c[0].kind != "add"]
    return any(p[: len(r)] == r or r[: len(p)] == p for p, r in itertools.combinations(paths, 2))


def _apply(printed: sp.Expr, chosen: tuple[tuple[Edit, Path, sp.Expr], ...]) -> sp.Expr:
    """``printed`` with the chosen (non-overlapping) edits applied, deepest path first."""
    e = printed
    for edit, path, new in sorted(chosen, key=lambda c: -len(c[1])):
        e = e + edit.after if edit.kind == "add" else _replace(e, path, new)
    return e


def _pairs(cands, ev: _Evaluator, target: np.ndarray) -> Iterator[tuple]:
    """Pairs of single edits whose numeric effects add up to the missing difference (screen by the sum
    of the two effects, which is exact for edits in different terms)."""
    base = ev.plain(ev.printed)
    deltas = [ev.edited((c,)) - base for c in cands]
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


def _confirmed(choices, ev: _Evaluator, derived: sp.Expr, target: np.ndarray) -> list[Explanation]:
    """The choices that equal ``derived`` numerically and then exactly (at most MAX_REPORTED)."""
    out: list[Explanation] = []
    for chosen in choices:
        if _overlap(chosen) or not _close(ev.edited(chosen), target):
            continue
        edited = _apply(ev.printed, chosen)
        if is_zero(edited - derived):
            out.append(Explanation(tuple(c[0] for c in chosen), edited))
            if len(out) >= MAX_REPORTED:
                break
    return out
