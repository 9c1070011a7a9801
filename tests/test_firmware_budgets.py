"""Size, stack and symbol budgets of the generated C library cross-compiled for a Cortex-M4F.

The library object alone (generated/c/ade_arm.c -> ade_arm.o) in float (hardware single precision)
and double (software double), at -Os and -O2, compiled with the C contract's warning flags (docs/c-library.md) and -Werror.
Budgets (issue 5): float library <= 8 KiB .text at -Os (Berkeley .text: code + constants), zero
.data/.bss in every build, <= 512 bytes of stack for the deepest public call (static: own frames
summed along the call graph from -fstack-usage/-fcallgraph-info; libm's share is measured on the
emulator in test_firmware.py), and undefined symbols limited to libm and the compiler runtime
(no heap, no stdio; in the float build no double math and no __aeabi_d* soft-double helper).
Table: `.venv/bin/python tests/firmware/fwbuild.py report`.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "firmware"))
from fwtest import fwbuild, require_library, require_toolchain  # noqa: E402

BUILDS = [(p, o) for p in fwbuild.PRECISIONS for o in fwbuild.OPTS]


@pytest.fixture(scope="module")
def libs(tmp_path_factory: pytest.TempPathFactory) -> dict[tuple[str, str], fwbuild.LibBuild]:
    require_toolchain()
    require_library()
    out = tmp_path_factory.mktemp("fw_budgets")
    return {(p, o): fwbuild.compile_library(out, p, o) for p, o in BUILDS}


@pytest.mark.parametrize("build", BUILDS, ids=lambda b: f"{b[0]}{b[1]}")
def test_no_static_data(libs, build) -> None:
    b = libs[build]
    assert (b.data, b.bss) == (0, 0), f"{build}: .data={b.data} .bss={b.bss} (no global mutable state allowed)"


def test_float_text_budget_at_Os(libs) -> None:
    b = libs[("float", "-Os")]
    largest = sorted(b.symbol_sizes.items(), key=lambda kv: -kv[1])[:8]
    assert 0 < b.text <= fwbuild.TEXT_BUDGET_FLOAT_OS, (
        f"float -Os .text is {b.text} B > {fwbuild.TEXT_BUDGET_FLOAT_OS} B; largest symbols {largest}")


@pytest.mark.parametrize("build", BUILDS, ids=lambda b: f"{b[0]}{b[1]}")
def test_stack_is_static_and_bounded(libs, build) -> None:
    b = libs[build]
    assert not b.recursion, f"recursion in the call graph: {b.recursion}"
    assert not b.indirect, f"calls through function pointers (unbounded for the analysis): {b.indirect}"
    dynamic = {f: k for f, k in b.stack_kinds.items() if k != "static"}
    assert not dynamic, f"frames that are not static (VLA/alloca): {dynamic}"


@pytest.mark.parametrize("opt", fwbuild.OPTS)
def test_stack_budget_static_float(libs, opt) -> None:
    """The 512-byte target is the float library's (the M4F configuration); the double build's figures
    are reported by fwbuild.py, not budgeted."""
    build = ("float", opt)
    b = libs[build]
    worst = max(b.deepest, key=b.deepest.get)
    assert b.deepest[worst] <= fwbuild.STACK_BUDGET, (
        f"{build}: deepest public call {worst} needs {b.deepest[worst]} B > {fwbuild.STACK_BUDGET} B "
        f"along {' -> '.join(f'{f} ({b.frames[f]} B)' for f in b.path[worst])}")


def test_stack_analysis_sees_the_call_graph(libs) -> None:
    """Guard against a parser that silently finds nothing: every public function has a frame and the
    float library's calls to float libm functions appear as call-graph edges."""
    b = libs[("float", "-O2")]
    assert set(fwbuild.PUBLIC) <= set(b.frames)
    callees = {c for cs in b.edges.values() for c in cs}
    assert {"sinf", "cosf"} <= callees, sorted(callees)
    # every call to a function of the object must be followed (GCC names clones differently in .su and .ci)
    defined = {fwbuild._canon(n) for n in b.symbol_sizes}
    unmatched = sorted(c for c in callees if fwbuild._canon(c) in defined and c not in b.frames)
    assert not unmatched, f"calls to {unmatched} have no frame: the stack sum would skip them"


@pytest.mark.parametrize("build", BUILDS, ids=lambda b: f"{b[0]}{b[1]}")
def test_symbols_only_libm_and_runtime(libs, build) -> None:
    b = libs[build]
    assert not fwbuild.forbidden_symbols(b), f"{build} pulls in {fwbuild.forbidden_symbols(b)}"


@pytest.mark.parametrize("opt", fwbuild.OPTS)
def test_float_build_has_no_double_precision(libs, opt) -> None:
    """`sin` instead of `sinf`, or any soft-double helper, in the float build is a defect."""
    b = libs[("float", opt)]
    double_math = sorted(set(b.undefined) & set(fwbuild.MATH))
    soft_double = sorted(s for s in b.undefined if s.startswith("__aeabi_d") or s in ("__aeabi_f2d", "__aeabi_i2d"))
    assert not double_math and not soft_double, f"double math {double_math}, soft double {soft_double}"
    assert "sinf" in b.undefined  # the float build does call the float libm


def test_symbol_check_catches_planted_defects(tmp_path) -> None:
    """The checker itself: a float build calling sin(), malloc() and printf() is rejected on all three."""
    require_toolchain()
    src = tmp_path / "bad.c"
    src.write_text("#include <math.h>\n#include <stdio.h>\n#include <stdlib.h>\n"
                   "float f(float x) { float *p = malloc(4); printf(\"%p\", (void *)p);"
                   " return (float)sin((double)x); }\n")
    obj = tmp_path / "bad.o"
    fwbuild._run([fwbuild.CC, *fwbuild.CPU, "-O2", "-c", str(src), "-o", str(obj)])
    b = fwbuild.LibBuild("float", "-O2", obj, undefined=fwbuild._undefined(obj))
    assert {"sin", "malloc", "printf"} <= set(fwbuild.forbidden_symbols(b)), b.undefined


def test_missing_toolchain_skips_locally_and_fails_in_ci(monkeypatch) -> None:
    """No toolchain: a skip naming the apt packages on a laptop, a failure when CI=true."""
    import fwtest

    monkeypatch.setattr(fwbuild, "missing_tools", lambda: ["qemu-system-arm"])
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception, match="gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm"):
        fwtest.require_toolchain()
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="CI=true"):
        fwtest.require_toolchain()


def test_stack_analysis_catches_planted_defects(tmp_path) -> None:
    """The analysis itself: recursion, a VLA frame, a call through a pointer, and a path sum."""
    require_toolchain()
    src = tmp_path / "bad.c"
    src.write_text("int rec(int n);\nint vla(int n);\nint (*volatile fp)(int);\n"
                   "int rec(int n) { volatile int pad[8]; pad[0] = n; return n ? rec(n - 1) + pad[0] : 0; }\n"
                   "int vla(int n) { volatile int a[n]; a[0] = n; return a[0] + fp(n); }\n"
                   "static int leaf(int n) { volatile int big[32]; big[3] = n; return big[3]; }\n"
                   "int top(int n);\nint top(int n) { volatile int mid[16]; mid[1] = leaf(n); return mid[1]; }\n")
    obj = tmp_path / "bad.o"
    fwbuild._run([fwbuild.CC, *fwbuild.CPU, "-O0", *fwbuild.LIB_FLAGS, "-c", str(src), "-o", str(obj)], cwd=tmp_path)
    b = fwbuild.analyse_object(obj, "float", "-O0", roots=("rec", "top"))
    assert any("rec -> rec" in r for r in b.recursion), b.recursion
    assert b.stack_kinds["vla"] != "static" and b.indirect == ["vla"]
    assert b.path["top"] == ["top", "leaf"] and b.deepest["top"] == b.frames["top"] + b.frames["leaf"] > 192
