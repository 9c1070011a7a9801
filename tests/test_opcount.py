"""The kernels' floating-point operation counts (derive.emit.opcount, counted on the SymPy CSE output)
against an independent count: the binary operators of the committed generated C bodies, read from
the C text (the compiler folds constant expressions and a product's leading constants, so neither a
statement of constants nor a `*` between two constants is counted, nor a unary minus). Runs in about 10 s (the codegen spec)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from derive.emit import codegen

GEN = Path(__file__).resolve().parent.parent / "generated" / "c"
#: public kernel -> (file, C function whose body is the kernel's expressions, preprocessor branch)
BODIES = {"ade_fk": ("ade_arm.c", "fk_left"), "ade_where": ("ade_arm.c", "where_left"),
          "ade_jacobian": ("ade_arm.c", "jacobian_left"), "ade_gravity": ("ade_arm.c", "gravity_left"),
          "ade_inverse_dynamics": ("ade_dynamics.c", "inverse_dynamics_left"),
          "ade_mass_matrix": ("ade_dynamics.c", "mass_matrix_left")}
TOKEN = re.compile(r"ADE_R\([^)]*\)|[A-Za-z_][A-Za-z_0-9]*(?:\[\d+\])?|\d+(?:\.\d*)?|[-+*/()=;,]")


def _body(text: str, fn: str) -> str:
    """The first definition of fn with a generated body (the fast build's, ADE_FAST_KERNELS)."""
    for m in re.finditer(rf"^static[^\n]*\b{fn}\([^)]*\)\n\{{\n(.*?)^\}}", text, re.M | re.S):
        if "const ade_real" in m.group(1):
            return m.group(1)
    raise AssertionError(f"no generated body of {fn}")


def _is_const(tok: str) -> bool:
    return tok.startswith("ADE_") or tok[0].isdigit()


def text_flops(body: str) -> int:
    """Binary + - * / of the statements' right-hand sides; a * between two constants is free."""
    total = 0
    for stmt in body.split(";"):
        if "=" not in stmt or "sc[" in stmt:  # the sines' and cosines' loads
            continue
        rhs = stmt.split("=", 1)[1]
        toks = TOKEN.findall(rhs)
        if all(_is_const(t) for t in toks if t not in "+-*/()"):
            continue  # a constant expression: folded by the compiler
        for i, t in enumerate(toks):
            if t not in "+-*/":
                continue
            prev = toks[i - 1] if i else "("
            if t in "+-" and prev in "(=+-*/,":
                continue  # unary
            if t == "*" and _is_const(prev) and i + 1 < len(toks) and _is_const(toks[i + 1]):
                continue  # folded: a product of constants
            total += 1
    return total


@pytest.fixture(scope="module")
def counts():
    return codegen.kernel_ops()


@pytest.mark.parametrize("kernel", sorted(BODIES))
def test_counts_match_the_c_text(counts, kernel: str) -> None:
    file, fn = BODIES[kernel]
    ops, pairs = counts[kernel]
    assert pairs == 4
    assert ops.call == 0 and ops.sqrt == 0
    assert text_flops(_body((GEN / file).read_text(), fn)) == ops.flops


def test_fused_bodies_are_cheaper_than_the_compositions(counts) -> None:
    """WHERE as one body costs fewer operations than the FK body plus the 9 multiply-adds of the tool
    offset; the base Jacobian fewer than its axes plus 4 cross products (36 operations)."""
    spec = codegen.arm_spec(codegen.shipped_models()["left"])
    assert counts["ade_where"][0].flops < counts["ade_fk"][0].flops + spec["tool"].ops.flops
    assert counts["ade_jacobian"][0].flops < spec["jac_axes"].ops.flops + 36
