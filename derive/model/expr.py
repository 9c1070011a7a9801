"""The length expressions of the model file's DH tables (``a``/``d``): a tiny grammar, parsed here,
never evaluated as code.

Grammar (whitespace between tokens is ignored)::

    expr   := term (("+" | "-") term)*
    term   := unary (("*" | "/") unary)*
    unary  := "-" unary | atom
    atom   := NUMBER | NAME | "(" expr ")"
    NUMBER := decimal literal: 12, 0.5, .5, 1e-3, 2.5E+2
    NAME   := a key of the model file's [distances] table

Anything else (calls, attributes, ``**``, strings, unknown names) is refused with
``ValueError("model data: <field>: ...")``. The result is a small immutable tree: it evaluates to a
float for given distances (:meth:`LengthExpr.evaluate`, plain Python, no SymPy) and the symbolic
layer converts it to SymPy (derive.symbolic.dh.length_sympy).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Callable, Collection, Mapping, Union

#: Longest accepted expression (characters) and deepest nesting: a DH length is a short formula,
#: and the bounds keep the recursive parser far from Python's recursion limit.
MAX_LENGTH = 200
MAX_DEPTH = 32

_TOKEN = re.compile(r"\s*(?:(?P<num>(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<op>[-+*/()]))")


@dataclass(frozen=True)
class Num:
    """A decimal literal; ``text`` as written (an integer literal stays exact in SymPy)."""

    text: str

    @property
    def value(self) -> float:
        return float(self.text)

    @property
    def is_integer(self) -> bool:
        return self.text.isdigit()


@dataclass(frozen=True)
class Name:
    """A named distance of the [distances] table (m)."""

    name: str


@dataclass(frozen=True)
class Neg:
    operand: "Node"


@dataclass(frozen=True)
class BinOp:
    """``left op right`` with op one of + - * /."""

    op: str
    left: "Node"
    right: "Node"


Node = Union[Num, Name, Neg, BinOp]


@dataclass(frozen=True)
class LengthExpr:
    """A parsed DH length (m): equal and hashable by its tree, not by its spelling."""

    tree: Node
    text: str = field(default="", compare=False)

    def names(self) -> frozenset[str]:
        """The distance names the expression uses."""
        return _names(self.tree)

    def evaluate(self, distances: Mapping[str, float]) -> float:
        """The value (m) for the given distances; ZeroDivisionError on a zero divisor."""
        return _evaluate(self.tree, distances)

    def __str__(self) -> str:
        return self.text or _render(self.tree)


def _names(node: Node) -> frozenset[str]:
    if isinstance(node, Name):
        return frozenset((node.name,))
    if isinstance(node, Neg):
        return _names(node.operand)
    if isinstance(node, BinOp):
        return _names(node.left) | _names(node.right)
    return frozenset()


def _evaluate(node: Node, distances: Mapping[str, float]) -> float:
    if isinstance(node, Num):
        return node.value
    if isinstance(node, Name):
        return float(distances[node.name])
    if isinstance(node, Neg):
        return -_evaluate(node.operand, distances)
    a, b = _evaluate(node.left, distances), _evaluate(node.right, distances)
    if node.op == "+":
        return a + b
    if node.op == "-":
        return a - b
    if node.op == "*":
        return a * b
    return a / b


def _render(node: Node) -> str:
    if isinstance(node, Num):
        return node.text
    if isinstance(node, Name):
        return node.name
    if isinstance(node, Neg):
        return f"-({_render(node.operand)})"
    return f"({_render(node.left)} {node.op} {_render(node.right)})"


class _Parser:
    """Recursive descent over the token list; every error names ``field``."""

    def __init__(self, text: str, names: Collection[str], field: str) -> None:
        self.field, self.names, self.text = field, names, text
        self.tokens = self._tokenize(text)
        self.pos = 0
        self.depth = 0

    def fail(self, problem: str) -> ValueError:
        return ValueError(f"model data: {self.field}: {problem} in {self.text!r}")

    def _tokenize(self, text: str) -> list[tuple[str, str, int]]:
        out, pos = [], 0
        while pos < len(text):
            if text[pos:].strip() == "":
                break
            m = _TOKEN.match(text, pos)
            if not m:
                bad = text[pos:].lstrip()[0]
                raise self.fail(f"unexpected character {bad!r} (allowed: numbers, distance names, + - * / and parentheses)")
            kind = m.lastgroup or "op"
            out.append((kind, m.group(kind), m.start(kind)))
            pos = m.end()
        return out

    def peek(self) -> tuple[str, str, int] | None:
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def take(self) -> tuple[str, str, int]:
        tok = self.peek()
        if tok is None:
            raise self.fail("unexpected end of expression")
        self.pos += 1
        return tok

    def parse(self) -> Node:
        if not self.tokens:
            raise self.fail("empty expression")
        node = self.expr()
        if self.peek() is not None:
            kind, text, at = self.take()
            raise self.fail(f"unexpected {text!r} at position {at}")
        return node

    def expr(self) -> Node:
        node = self.term()
        while (tok := self.peek()) and tok[0] == "op" and tok[1] in ("+", "-"):
            self.take()
            node = BinOp(tok[1], node, self.term())
        return node

    def term(self) -> Node:
        node = self.unary()
        while (tok := self.peek()) and tok[0] == "op" and tok[1] in ("*", "/"):
            self.take()
            node = BinOp(tok[1], node, self.unary())
        return node

    def unary(self) -> Node:
        tok = self.peek()
        if tok is not None and tok[0] == "op" and tok[1] == "-":
            self.take()
            return Neg(self.nested(self.unary))
        return self.atom()

    def nested(self, rule: Callable[[], Node]) -> Node:
        """``rule()`` one nesting level deeper (parenthesis or unary minus), bounded by MAX_DEPTH."""
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.fail(f"nested deeper than {MAX_DEPTH} levels")
        try:
            return rule()
        finally:
            self.depth -= 1

    def atom(self) -> Node:
        kind, text, at = self.take()
        if kind == "num":
            return Num(text)
        if kind == "name":
            if text not in self.names:
                raise self.fail(f"unknown name {text!r} (known distances: {sorted(self.names)})")
            return Name(text)
        if text == "(":
            node = self.nested(self.expr)
            if self.take()[1] != ")":
                raise self.fail(f"expected ')' to close the '(' at position {at}")
            return node
        raise self.fail(f"unexpected {text!r} at position {at}")


def parse_length(text: object, names: Collection[str], field: str) -> LengthExpr:
    """Parse one DH length expression over the distance ``names``; ValueError naming ``field``.

    Nothing is evaluated here: the string never reaches eval/sympify.
    """
    if not isinstance(text, str):
        raise ValueError(f"model data: {field}: expected an expression string over {sorted(names)}, got {text!r}")
    if len(text) > MAX_LENGTH:
        raise ValueError(f"model data: {field}: expression longer than {MAX_LENGTH} characters")
    return LengthExpr(_Parser(text, names, field).parse(), text.strip())


def evaluate_length(expr: LengthExpr, distances: Mapping[str, float], field: str) -> float:
    """``expr`` evaluated (m); ValueError naming ``field`` for a zero divisor or a non-finite result."""
    try:
        value = expr.evaluate(distances)
    except ZeroDivisionError:
        raise ValueError(f"model data: {field}: division by zero in {str(expr)!r}") from None
    except OverflowError:
        value = math.inf
    if not math.isfinite(value):
        raise ValueError(f"model data: {field}: {str(expr)!r} is not finite")
    return value
