"""Build, measure and run the Cortex-M4F firmware proof of the generated C library (generated/c).

Used by tests/test_firmware.py and tests/test_firmware_budgets.py, and by hand:

    .venv/bin/python tests/firmware/fwbuild.py report [BUILD_DIR]   # size/stack table, symbols
    .venv/bin/python tests/firmware/fwbuild.py run [BUILD_DIR]      # vectors + firmware under QEMU

Target: QEMU ``mps2-an386`` (Cortex-M4 + FPv4-SP FPU), arm-none-eabi-gcc + newlib (rdimon semihosting).
The library is compiled alone (``ade_arm.o``) in float (``-DADE_SINGLE_PRECISION``: hardware single
precision) and double (software double on the M4), at -Os and -O2, with the C contract's warning flags (docs/c-library.md) and
-Werror, ``-fstack-usage`` and ``-fcallgraph-info=su`` for the stack analysis.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
LIB_DIR = Path(os.environ.get("ADE_C_DIR", ROOT / "generated" / "c"))  # override to test another copy
LIB_SOURCES = ("ade_arm.c",)
PUBLIC = ("ade_fk", "ade_where", "ade_jacobian", "ade_jacobian_tool", "ade_gravity", "ade_point", "ade_ik",
          "ade_check_limits")

CC, SIZE, NM = "arm-none-eabi-gcc", "arm-none-eabi-size", "arm-none-eabi-nm"
QEMU = "qemu-system-arm"
APT_PACKAGES = "gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm"
CPU = ["-mcpu=cortex-m4", "-mthumb", "-mfloat-abi=hard", "-mfpu=fpv4-sp-d16"]
WARN = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wdouble-promotion", "-Wshadow", "-Werror"]
LIB_FLAGS = ["-ffunction-sections", "-fdata-sections", "-fstack-usage", "-fcallgraph-info=su"]
PRECISIONS = ("float", "double")
OPTS = ("-Os", "-O2")
QEMU_TIMEOUT_S = 60

# Budgets (issue 5): whole float library at -Os, deepest public call, static data.
TEXT_BUDGET_FLOAT_OS = 8192
STACK_BUDGET = 512

# Symbols the library object may leave undefined: C99 <math.h> (float names in the float build,
# double names in the double build) and the compiler runtime (ARM EABI helpers). GCC may also emit
# memcpy/memset/memmove for aggregate copies: freestanding C requires them (GCC manual, "C language
# dialect options", -ffreestanding), so they are allowed too but listed in the report.
MATH = ("sin cos tan asin acos atan atan2 sinh cosh tanh exp exp2 expm1 log log2 log10 log1p pow sqrt cbrt "
        "hypot fabs fmod remainder floor ceil round trunc lround rint nearbyint fmin fmax fma copysign "
        "frexp ldexp scalbn modf sincos").split()
FREESTANDING = ("memcpy", "memset", "memmove", "memcmp")
# ARM RTABI helpers not involving double: integer division, 64-bit shifts/compare, float<->int64.
RUNTIME_SINGLE = re.compile(r"^__aeabi_(idiv|uidiv|idivmod|uidivmod|ldivmod|uldivmod|llsl|llsr|lasr|lcmp|ulcmp"
                            r"|lmul|f2lz|f2ulz|l2f|ul2f|memcpy\d?|memset\d?|memmove\d?|memclr\d?)$")
RUNTIME_DOUBLE = re.compile(r"^__aeabi_(d\w+|f2d|i2d|ui2d|l2d|ul2d)$|^__(aeabi|gnu)_\w+$")


class ToolchainMissing(RuntimeError):
    """The cross toolchain, newlib or QEMU is not installed."""


def missing_tools() -> list[str]:
    """Names of the tools (or newlib) that are not available; empty when everything is."""
    missing = [t for t in (CC, SIZE, NM, QEMU) if shutil.which(t) is None]
    if shutil.which(CC) is not None:
        spec = subprocess.run([CC, *CPU, "-print-file-name=rdimon.specs"], capture_output=True, text=True)
        if not Path(spec.stdout.strip()).is_file():
            missing.append("newlib (rdimon.specs)")
    return missing


def toolchain_message(missing: list[str]) -> str:
    return (f"firmware tests need the ARM cross toolchain, newlib and QEMU (missing: {', '.join(missing)}); "
            f"install with: sudo apt-get install {APT_PACKAGES}")


def _run(cmd: list[str], cwd: Path | None = None) -> str:
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"command failed ({p.returncode}): {' '.join(cmd)}\n{p.stdout}{p.stderr}")
    return p.stdout


def precision_flags(precision: str) -> list[str]:
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {PRECISIONS}, got {precision!r}")
    return ["-DADE_SINGLE_PRECISION"] if precision == "float" else []


# ---- the library object: size, symbols, stack ----------------------------------------------------

@dataclass
class LibBuild:
    precision: str
    opt: str
    obj: Path
    text: int = 0  # Berkeley .text: code + read-only data (constants, tables)
    data: int = 0
    bss: int = 0
    undefined: list[str] = field(default_factory=list)
    frames: dict[str, int] = field(default_factory=dict)  # own frame (bytes) per function, from .su
    stack_kinds: dict[str, str] = field(default_factory=dict)  # static / dynamic / bounded
    edges: dict[str, list[str]] = field(default_factory=dict)  # call graph (callee names)
    deepest: dict[str, int] = field(default_factory=dict)  # worst-case path sum per public function
    path: dict[str, list[str]] = field(default_factory=dict)
    recursion: list[str] = field(default_factory=list)
    indirect: list[str] = field(default_factory=list)  # functions making calls through pointers
    symbol_sizes: dict[str, int] = field(default_factory=dict)  # code/const bytes per defined symbol


def analyse_object(obj: Path, precision: str, opt: str, roots: tuple[str, ...] = PUBLIC) -> LibBuild:
    """Sizes, undefined symbols and stack analysis of one object compiled with LIB_FLAGS."""
    b = LibBuild(precision, opt, obj)
    _sizes(b)
    b.undefined = sorted(set(_undefined(obj)))
    for ln in _run([NM, "-S", "--size-sort", "-t", "d", str(obj)]).splitlines():
        f = ln.split()
        if len(f) == 4:
            b.symbol_sizes[f[3]] = int(f[1])
    _parse_su(obj.with_suffix(".su"), b)
    _parse_ci(obj.with_suffix(".ci"), b)
    _stack_paths(b, roots)
    return b


def compile_library(out: Path, precision: str, opt: str) -> LibBuild:
    """Compile generated/c alone for the M4F and analyse the object."""
    tag = f"{precision}{opt.replace('-', '_')}"
    d = out / f"lib_{tag}"
    d.mkdir(parents=True, exist_ok=True)
    if len(LIB_SOURCES) != 1:
        raise RuntimeError("the size/stack analysis expects the library in one translation unit")
    src = LIB_DIR / LIB_SOURCES[0]
    obj = d / src.with_suffix(".o").name
    _run([CC, *CPU, *WARN, *precision_flags(precision), opt, *LIB_FLAGS, "-I", str(LIB_DIR), "-c", str(src),
          "-o", str(obj)], cwd=d)
    return analyse_object(obj, precision, opt)


def _sizes(b: LibBuild) -> None:
    line = _run([SIZE, "-B", str(b.obj)]).splitlines()[1].split()
    b.text, b.data, b.bss = int(line[0]), int(line[1]), int(line[2])


def _undefined(obj: Path) -> list[str]:
    return [ln.split()[-1] for ln in _run([NM, "-u", str(obj)]).splitlines() if ln.strip()]


def _parse_su(path: Path, b: LibBuild) -> None:
    """GCC .su lines: 'file:line:col:function<TAB>bytes<TAB>static|dynamic|dynamic,bounded'."""
    for ln in path.read_text().splitlines():
        where, size, kind = ln.rsplit("\t", 2)
        name = _canon(where.rsplit(":", 1)[-1].split("(")[0].strip())
        b.frames[name] = max(b.frames.get(name, 0), int(size))
        b.stack_kinds[name] = kind


def _canon(name: str) -> str:
    """GCC clones: the .su file says 'ik_finish.constprop', the .ci file 'ik_finish.constprop.0'."""
    return re.sub(r"(\.\d+)+$", "", name)


_NODE = re.compile(r'node:\s*\{\s*title:\s*"([^"]+)"')
_EDGE = re.compile(r'edge:\s*\{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"')


def _parse_ci(path: Path, b: LibBuild) -> None:
    """GCC -fcallgraph-info VCG: node titles are (file:)function names, edges are calls."""
    def short(title: str) -> str:
        return _canon(title.rsplit(":", 1)[-1])

    text = path.read_text()
    for title in _NODE.findall(text):
        b.edges.setdefault(short(title), [])
    for src, dst in _EDGE.findall(text):
        callees = b.edges.setdefault(short(src), [])
        if short(dst) not in callees:
            callees.append(short(dst))


def _stack_paths(b: LibBuild, roots: tuple[str, ...] = PUBLIC) -> None:
    """Deepest call path from each public function through the object's own functions (callees outside
    the object, i.e. libm and the runtime, count 0 here: the firmware measures them by painting)."""
    memo: dict[str, tuple[int, list[str]]] = {}

    def walk(fn: str, stack: tuple[str, ...]) -> tuple[int, list[str]]:
        if fn in stack:
            b.recursion.append(" -> ".join(stack + (fn,)))
            return 0, [fn]
        if fn in memo:
            return memo[fn]
        best = (0, [])
        for callee in b.edges.get(fn, []):
            if callee in b.frames:
                best = max(best, walk(callee, stack + (fn,)), key=lambda t: t[0])
        memo[fn] = (b.frames.get(fn, 0) + best[0], [fn] + best[1])
        return memo[fn]

    b.indirect = sorted(fn for fn, callees in b.edges.items() if "__indirect_call" in callees)
    for fn in roots:
        if fn not in b.frames:
            raise RuntimeError(f"{fn} missing from {b.obj.with_suffix('.su')}")
        b.deepest[fn], b.path[fn] = walk(fn, ())


def forbidden_symbols(b: LibBuild) -> list[str]:
    """Undefined symbols beyond libm and the compiler runtime allowed for this precision."""
    float_math = {m + "f" for m in MATH}
    bad = []
    for s in b.undefined:
        if s in FREESTANDING:
            continue
        if b.precision == "float":
            ok = s in float_math or bool(RUNTIME_SINGLE.match(s))
        else:
            ok = s in MATH or s in float_math or bool(RUNTIME_SINGLE.match(s)) or bool(RUNTIME_DOUBLE.match(s))
        if not ok:
            bad.append(s)
    return bad


# ---- firmware -----------------------------------------------------------------------------------

@dataclass
class FirmwareRun:
    precision: str
    opt: str
    elf: Path
    returncode: int
    output: str
    seconds: float
    checks: dict[str, dict[str, float]] = field(default_factory=dict)
    stack: dict[str, int] = field(default_factory=dict)  # worst measured (incl. |q| >> 2 pi probes)
    stack_range: dict[str, int] = field(default_factory=dict)  # in-range vectors only
    stack_harness: int = 0
    ikq: dict[int, tuple[int, list[float], float]] = field(default_factory=dict)
    summary: dict[str, str] = field(default_factory=dict)


def harness_objects(out: Path, vectors_c: Path) -> list[Path]:
    """startup.o and vectors_data.o: the same for both precisions (tables are double)."""
    d = out / "harness"
    d.mkdir(parents=True, exist_ok=True)
    objs = []
    for src in (HERE / "startup.c", vectors_c):
        obj = d / (src.stem + ".o")
        if not obj.exists() or obj.stat().st_mtime < src.stat().st_mtime:
            _run([CC, *CPU, "-std=c99", "-Wall", "-Wextra", "-Werror", "-O1", "-I", str(HERE), "-I", str(LIB_DIR),
                  "-c", str(src), "-o", str(obj)])
        objs.append(obj)
    return objs


def link_firmware(out: Path, lib: LibBuild, harness: list[Path]) -> Path:
    d = lib.obj.parent
    main_o = d / "main.o"
    _run([CC, *CPU, "-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", *precision_flags(lib.precision),
          "-I", str(HERE), "-I", str(LIB_DIR), "-c", str(HERE / "main.c"), "-o", str(main_o)])
    elf = d / "app.elf"
    _run([CC, *CPU, "--specs=rdimon.specs", "-nostartfiles", "-T", str(HERE / "mps2_an386.ld"),
          "-Wl,--gc-sections", "-Wl,-Map," + str(d / "app.map"), *map(str, harness), str(main_o), str(lib.obj),
          "-lm", "-o", str(elf)])
    return elf


def run_qemu(elf: Path, timeout: float = QEMU_TIMEOUT_S) -> tuple[int, str, float]:
    """Run the firmware under QEMU with semihosting: (exit status, console output, wall seconds)."""
    cmd = [QEMU, "-M", "mps2-an386", "-nographic", "-semihosting", "-monitor", "none", "-serial", "none",
           "-kernel", str(elf)]
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired as e:
        out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        return -1, out + f"\nTIMEOUT after {timeout} s", time.perf_counter() - t0
    return p.returncode, p.stdout + p.stderr, time.perf_counter() - t0


_CHECK = re.compile(r"^CHECK (\S+) n=(\d+) fail=(\d+) maxerr=(\S+) tol=(\S+)$")


def parse_output(r: FirmwareRun) -> None:
    for ln in r.output.splitlines():
        m = _CHECK.match(ln)
        if m:
            r.checks[m[1]] = dict(n=int(m[2]), fail=int(m[3]), maxerr=float(m[4]), tol=float(m[5]))
        elif ln.startswith("STACK "):
            _, fn, n_range, n_worst = ln.split()
            r.stack_range[fn], r.stack[fn] = int(n_range), int(n_worst)
        elif ln.startswith("STACK_HARNESS "):
            r.stack_harness = int(ln.split()[1])
        elif ln.startswith("IKQ "):
            f = ln.split()
            r.ikq[int(f[1])] = (int(f[2]), [float(x) for x in f[3:7]], float(f[7]))
        elif ln.startswith("SUMMARY "):
            r.summary = dict(kv.split("=", 1) for kv in ln.split()[1:])


def run_firmware(out: Path, lib: LibBuild, harness: list[Path]) -> FirmwareRun:
    elf = link_firmware(out, lib, harness)
    rc, text, secs = run_qemu(elf)
    r = FirmwareRun(lib.precision, lib.opt, elf, rc, text, secs)
    parse_output(r)
    return r


# ---- report -------------------------------------------------------------------------------------

def budget_table(libs: list[LibBuild], runs: dict[str, FirmwareRun] | None = None) -> str:
    """Markdown table: size and deepest stack per (precision, optimisation)."""
    runs = runs or {}
    head = ("| build | .text (code+const) | .data | .bss | deepest public call: static, own frames | "
            "measured on QEMU incl. libm: in-range q / any finite q |\n| --- | --- | --- | --- | --- | --- |")
    rows = []
    for b in libs:
        fn = max(b.deepest, key=b.deepest.get)
        run = runs.get(f"{b.precision}{b.opt}")
        measured = "-"
        if run and run.stack:
            fr, fw = max(run.stack_range, key=run.stack_range.get), max(run.stack, key=run.stack.get)
            measured = f"{run.stack_range[fr]} B ({fr}) / {run.stack[fw]} B ({fw})"
        rows.append(f"| {b.precision} {b.opt} | {b.text} B | {b.data} B | {b.bss} B | "
                    f"{b.deepest[fn]} B ({fn}) | {measured} |")
    return "\n".join([head] + rows)


def stack_table(libs: list[LibBuild], runs: dict[str, FirmwareRun] | None = None) -> str:
    """Per public function: static sum, and (with runs) measured in-range / worst, bytes."""
    runs = runs or {}
    cols = [f"{b.precision} {b.opt}" for b in libs]
    lines = ["| function | " + " | ".join(cols) + " |", "| --- |" + " --- |" * len(cols)]
    for fn in PUBLIC:
        cells = []
        for b in libs:
            run = runs.get(f"{b.precision}{b.opt}")
            dyn = f" / {run.stack_range[fn]} / {run.stack[fn]}" if run and fn in run.stack else ""
            cells.append(f"{b.deepest[fn]}{dyn}")
        lines.append(f"| {fn} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def error_table(runs: dict[str, FirmwareRun]) -> str:
    """Max abs error against the host model per check, float vs double builds (same -O level)."""
    keys = sorted(runs)
    names = [n for n in runs[keys[0]].checks if runs[keys[0]].checks[n]["tol"] > 0]
    lines = ["| check | " + " | ".join(f"{runs[k].precision} {runs[k].opt} (tol)" for k in keys) + " |",
             "| --- |" + " --- |" * len(keys)]
    for n in names:
        cells = [f"{runs[k].checks[n]['maxerr']:.1e} ({runs[k].checks[n]['tol']:.0e})" for k in keys]
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def build_all(out: Path) -> list[LibBuild]:
    return [compile_library(out, p, o) for p in PRECISIONS for o in OPTS]


def _main(argv: list[str]) -> int:
    if len(argv) < 2 or argv[1] not in ("report", "run"):
        print(__doc__)
        return 2
    missing = missing_tools()
    if missing:
        print(toolchain_message(missing))
        return 2
    out = Path(argv[2]) if len(argv) > 2 else Path(tempfile.mkdtemp(prefix="ade-fw-"))
    libs = build_all(out)
    runs: dict[str, FirmwareRun] = {}
    if argv[1] == "run":
        sys.path.insert(0, str(HERE))
        import gen_vectors

        vectors_c, _ = gen_vectors.write(out / "vectors")
        harness = harness_objects(out, vectors_c)
        for b in libs:
            r = run_firmware(out, b, harness)
            runs[f"{b.precision}{b.opt}"] = r
            print(f"== {b.precision} {b.opt}: exit {r.returncode}, {r.seconds:.2f} s under QEMU")
            print("\n".join(ln for ln in r.output.splitlines() if not ln.startswith(("IKQ ", "CHECK ", "STACK"))))
    print(budget_table(libs, runs))
    print()
    print("Stack per public function, bytes (static call-graph sum"
          + (" / measured on QEMU, in-range q / any finite q" if runs else "") + "):")
    print(stack_table(libs, runs))
    if runs:
        print()
        print("Max abs error against the NumPy/SymPy model on the emulated M4F (m, rad, N*m):")
        print(error_table(runs))
        print("QEMU wall time: " + ", ".join(f"{r.precision} {r.opt} {r.seconds:.2f} s" for r in runs.values()))
    for b in libs:
        print(f"{b.precision} {b.opt}: undefined symbols {b.undefined}; forbidden {forbidden_symbols(b)}")
    (out / "budgets.json").write_text(json.dumps([{k: v for k, v in asdict(b).items() if k != "obj"}
                                                  for b in libs], indent=1, sort_keys=True))
    print(f"build directory: {out}")
    return 0 if all(r.returncode == 0 for r in runs.values()) else 1


if __name__ == "__main__":
    raise SystemExit(_main(sys.argv))
