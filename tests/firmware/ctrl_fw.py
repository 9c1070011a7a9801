"""The controller unit (generated/c/ade_ctrl.c) on the Cortex-M4F: its own size, its stack through the
library's units, and instructions per control cycle under QEMU (tests/firmware/ctrl_cycle.c).

    .venv/bin/python tests/firmware/ctrl_fw.py [BUILD_DIR]     # the table, float and double at -Os and -O2

Built with fwbuild's toolchain, flags and analysis (fwbuild.py): each unit of the library compiled
alone, ``ade_ctrl.o``'s size on its own, the static stack of ade_ctrl_step summed along the call graph
of all four objects (libm counts 0 there), and the stack measured on the emulator by painting (libm
included).
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import fwbuild  # noqa: E402

UNITS = ("ade_arm.c", "ade_sensors.c", "ade_dynamics.c", "ade_ctrl.c")
PUBLIC = ("ade_ctrl_default_config", "ade_ctrl_check_config", "ade_ctrl_init", "ade_ctrl_step")
_CTRL = re.compile(r"^CTRL (\S+) (\d+) (\S+) (\S+)$")


@dataclass
class CtrlBuild:
    precision: str
    opt: str
    objects: dict[str, Path]
    ctrl: fwbuild.LibBuild  # ade_ctrl.o alone: its size, frames
    stack_static: dict[str, int] = field(default_factory=dict)  # through every unit's call graph
    path: dict[str, list[str]] = field(default_factory=dict)
    recursion: list[str] = field(default_factory=list)


def build(out: Path, precision: str, opt: str) -> CtrlBuild:
    """Compile the library's four units for the M4F and analyse them."""
    d = Path(out) / f"ctrl_{precision}{opt.replace('-', '_')}"
    d.mkdir(parents=True, exist_ok=True)
    objs = {}
    for src in UNITS:
        obj = d / src.replace(".c", ".o")
        fwbuild._run([fwbuild.CC, *fwbuild.CPU, *fwbuild.WARN, *fwbuild.precision_flags(precision), opt,
                      *fwbuild.LIB_FLAGS, "-I", str(fwbuild.LIB_DIR), "-c", str(fwbuild.LIB_DIR / src), "-o", str(obj)], cwd=d)
        objs[src] = obj
    ctrl = fwbuild.analyse_object(objs["ade_ctrl.c"], precision, opt, PUBLIC)
    b = CtrlBuild(precision, opt, objs, ctrl)
    merged = fwbuild.LibBuild(precision, opt, objs["ade_ctrl.c"])
    roots = {"ade_arm.c": ("ade_ik",), "ade_sensors.c": ("ade_sensor_to_q",), "ade_dynamics.c": ("ade_inverse_dynamics",)}
    for src, obj in objs.items():
        part = ctrl if src == "ade_ctrl.c" else fwbuild.analyse_object(obj, precision, opt, roots[src])
        merged.frames.update(part.frames)
        for fn, callees in part.edges.items():
            merged.edges.setdefault(fn, []).extend(c for c in callees if c not in merged.edges.get(fn, []))
    fwbuild._stack_paths(merged, PUBLIC)
    b.stack_static, b.path, b.recursion = merged.deepest, merged.path, merged.recursion
    return b


def cycle_counts(b: CtrlBuild) -> tuple[dict[str, tuple[float, float]], int]:
    """({cycle type: (mean, max) instructions}, measured stack bytes of ade_ctrl_step) under QEMU -icount."""
    d = b.ctrl.obj.parent
    main_o, startup = d / "ctrl_cycle.o", d / "startup.o"
    fwbuild._run([fwbuild.CC, *fwbuild.CPU, "-std=c99", "-Wall", "-Wextra", "-Werror", "-O2",
                  *fwbuild.precision_flags(b.precision), "-I", str(fwbuild.LIB_DIR), "-c", str(HERE / "ctrl_cycle.c"),
                  "-o", str(main_o)])
    fwbuild._run([fwbuild.CC, *fwbuild.CPU, "-std=c99", "-Wall", "-Wextra", "-Werror", "-O1", "-c",
                  str(HERE / "startup.c"), "-o", str(startup)])
    elf = d / "ctrl_cycle.elf"
    fwbuild._run([fwbuild.CC, *fwbuild.CPU, "--specs=rdimon.specs", "-nostartfiles", "-T", str(HERE / "mps2_an386.ld"),
                  "-Wl,--gc-sections", str(startup), str(main_o), *map(str, b.objects.values()), "-lm", "-o", str(elf)])
    cmd = [fwbuild.QEMU, "-M", "mps2-an386", "-nographic", "-semihosting", "-monitor", "none", "-serial", "none",
           "-icount", f"shift={fwbuild.ICOUNT_SHIFT}", "-kernel", str(elf)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=fwbuild.QEMU_TIMEOUT_S * 5)
    counts = {m[1]: (float(m[3]), float(m[4])) for m in map(_CTRL.match, p.stdout.splitlines()) if m}
    stack = [int(ln.split()[2]) for ln in p.stdout.splitlines() if ln.startswith("STACK ade_ctrl_step ")]
    if p.returncode != 0 or not counts or not stack or "CTRL_FAILS 0" not in p.stdout:
        raise RuntimeError(f"ctrl_cycle firmware failed ({p.returncode}):\n{p.stdout}{p.stderr}")
    return counts, stack[0]


def table(out: Path) -> str:
    rows = ["| build | ade_ctrl.o .text | stack of ade_ctrl_step: static (own frames) / measured (libm incl.) | "
            "instructions per cycle, mean (max): joint / Cartesian / fault |", "| --- | --- | --- | --- |"]
    for precision in fwbuild.PRECISIONS:
        for opt in fwbuild.OPTS:
            b = build(out, precision, opt)
            counts, stack = cycle_counts(b)
            cells = " / ".join(f"{counts[k][0]:,.0f} ({counts[k][1]:,.0f})" for k in ("joint", "cartesian", "fault"))
            rows.append(f"| {precision} {opt} | {b.ctrl.text} B | {b.stack_static['ade_ctrl_step']} B / {stack} B | {cells} |")
    return "\n".join(rows)


if __name__ == "__main__":
    missing = fwbuild.missing_tools()
    if missing:
        print(fwbuild.toolchain_message(missing))
        raise SystemExit(2)
    where = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="ade-ctrl-fw-"))
    print("The controller on the emulated Cortex-M4F (QEMU mps2-an386, -icount; instruction counts are a lower bound")
    print("on cycles):")
    print(table(where))
