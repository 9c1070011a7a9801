"""The trajectory unit (ade_traj.c) on the emulated Cortex-M4F, float: its own -Os/-O2 size, stack
(static analysis, -fstack-usage), no heap and only libm (sqrtf) and memcpy undefined, and its
instructions per call under QEMU -icount (tests/firmware/traj_icount.c: rest-to-rest plans and
re-plans from the middle of a move; 64 samples per plan). README's firmware table shows today's
figures. The firmware budgets: planning <= 30k instructions, sampling <= 500."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "firmware"))
from fwtest import fwbuild, require_library, require_toolchain  # noqa: E402

HERE = Path(__file__).resolve().parent / "firmware"
ROOTS = ("ade_traj_plan", "ade_traj_sample", "ade_traj_limits_of")
SAMPLE_BUDGET = 500  # instructions, the budget for the largest call (406 measured, -Os)
PLAN_BUDGET = 30_000  # instructions, the budget for the largest plan, rest to rest or re-plan (29.1k, -Os)
#: regression bounds: the evaluations without building profiles and the Newton searches take ~1.7 kB
#: more than the searches they replaced (9370 B -Os / 11112 B -O2 measured)
TEXT_BOUND = {"-Os": 9_600, "-O2": 11_400}
STACK_BOUND = 1_400  # bytes, regression bound: 1376 B (-Os) / 1352 B (-O2) measured


def build(out: Path, opt: str) -> tuple[fwbuild.LibBuild, dict[str, tuple[float, float]]]:
    d = out / opt.strip("-")
    d.mkdir(parents=True, exist_ok=True)
    obj = d / "ade_traj.o"
    src = fwbuild.LIB_DIR / "ade_traj.c"
    fwbuild._run([fwbuild.CC, *fwbuild.CPU, *fwbuild.WARN, *fwbuild.precision_flags("float"), opt, *fwbuild.LIB_FLAGS,
                  "-I", str(fwbuild.LIB_DIR), "-c", str(src), "-o", str(obj)], cwd=d)
    lib = fwbuild.analyse_object(obj, "float", opt, roots=ROOTS)
    main_o, startup, elf = d / "traj_icount.o", d / "startup.o", d / "traj_icount.elf"
    fwbuild._run([fwbuild.CC, *fwbuild.CPU, "-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", *fwbuild.precision_flags("float"),
                  "-I", str(fwbuild.LIB_DIR), "-c", str(HERE / "traj_icount.c"), "-o", str(main_o)])
    fwbuild._run([fwbuild.CC, *fwbuild.CPU, "-std=c99", "-Wall", "-Wextra", "-Werror", "-O1", "-c", str(HERE / "startup.c"),
                  "-o", str(startup)])
    fwbuild._run([fwbuild.CC, *fwbuild.CPU, "--specs=rdimon.specs", "-nostartfiles", "-T", str(HERE / "mps2_an386.ld"),
                  "-Wl,--gc-sections", str(startup), str(main_o), str(obj), "-lm", "-o", str(elf)])
    p = subprocess.run([fwbuild.QEMU, "-M", "mps2-an386", "-nographic", "-semihosting", "-monitor", "none", "-serial", "none",
                        "-icount", f"shift={fwbuild.ICOUNT_SHIFT}", "-kernel", str(elf)],
                       capture_output=True, text=True, timeout=fwbuild.QEMU_TIMEOUT_S * 5)
    counts = {m[1]: (float(m[3]), float(m[4])) for m in map(fwbuild._ICOUNT.match, p.stdout.splitlines()) if m}
    assert p.returncode == 0 and "ICOUNT_FAILS 0" in p.stdout, p.stdout + p.stderr
    return lib, counts


@pytest.fixture(scope="module", params=fwbuild.OPTS)
def fw(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    require_toolchain()
    require_library()
    return request.param, *build(tmp_path_factory.mktemp("traj"), request.param)


def test_no_heap_only_libm(fw) -> None:
    opt, lib, _ = fw
    assert fwbuild.forbidden_symbols(lib) == [], lib.undefined
    assert not {"malloc", "calloc", "realloc", "free"} & set(lib.undefined)
    assert lib.data == 0 and lib.bss == 0  # no mutable global state
    assert lib.recursion == [] and lib.indirect == []  # the stack analysis bounds every path


def test_size_and_stack(fw) -> None:
    opt, lib, _ = fw
    assert lib.text <= TEXT_BOUND[opt], f"{opt}: .text {lib.text} B"
    assert max(lib.deepest[r] for r in ROOTS) <= STACK_BOUND, lib.deepest
    assert lib.deepest["ade_traj_sample"] <= 128, lib.deepest


def test_instructions(fw) -> None:
    opt, _, counts = fw
    assert counts["ade_traj_sample"][1] <= SAMPLE_BUDGET, counts
    assert max(counts["ade_traj_plan_rest"][1], counts["ade_traj_plan_moving"][1]) <= PLAN_BUDGET, counts
