"""The generated C builds cleanly (gcc and clang, the flags of derive.native.cbridge.WARNINGS as errors, both
precisions), runs clean under AddressSanitizer/UBSan (skipped, naming the package, where the
compiler's sanitizer runtime is not installed; a failure with CI=true), links nothing beyond libm,
and its CMakeLists.txt and Makefile build it."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from derive.native.cbridge import GENERATED_C, WARNINGS

COMPILERS = [c for c in ("gcc", "clang") if shutil.which(c)]
PRECISION_FLAGS = {"double": [], "float": ["-DADE_SINGLE_PRECISION"]}
LIBM = {"sin", "cos", "sincos", "atan2", "acos", "sqrt", "fabs", "sinf", "cosf", "sincosf", "atan2f", "acosf",
        "sqrtf", "fabsf",
        "floor", "floorf", "fmod", "fmodf",  # the angle reduction before sin/cos (wrap_angle)
        "cbrt", "cbrtf"}  # ade_traj: the jerk-limited profile's cube roots

FREESTANDING = {"memcpy", "memset", "memmove", "memcmp"}
#: The public functions ade_arm.h declares: what one unit may take from another.
PUBLIC = set(re.findall(r"^ade_\w+ (ade_\w+)\(", (GENERATED_C / "ade_arm.h").read_text(), re.M))

#: Exercises every function, including the error paths, for the sanitizer run.
PROGRAM = r"""
#include "ade_arm.h"
#include <math.h>
#include <stdio.h>
int main(void) {
    ade_real q[4] = {(ade_real)0.3, (ade_real)-0.4, (ade_real)0.5, (ade_real)0.6}, bad[4] = {0, 0, 0, 0};
    ade_real T[16], J[24], tau[4], pt[2], qo[4], err, tgt[3], far[3] = {3, 0, 0}, aim[3] = {(ade_real)0.4, (ade_real)0.3, (ade_real)-0.2}, seed[4] = {0, 0, 0, 0};
    int arm, fails = 0;
    bad[2] = (ade_real)NAN;
    for (arm = 0; arm < 2; ++arm) {
        ade_arm a = (ade_arm)arm;
        fails += ade_fk(a, q, T) != ADE_OK;
        fails += ade_where(a, q, T) != ADE_OK;
        tgt[0] = T[3]; tgt[1] = T[7]; tgt[2] = T[11];
        fails += ade_jacobian(a, q, J) != ADE_OK;
        fails += ade_jacobian_tool(a, q, J) != ADE_OK;
        fails += ade_gravity(a, q, (ade_real)0.5, tau) != ADE_OK;
        fails += ade_point(a, aim, 1, pt) != ADE_OK;
        fails += ade_point(a, aim, 3, pt) != ADE_E_ARG;
        fails += ade_ik(a, tgt, seed, qo, &err) != ADE_OK;
        fails += ade_ik(a, far, seed, qo, &err) != ADE_E_UNREACHABLE;
        fails += ade_check_limits(a, q) != ADE_OK;
        fails += ade_fk(a, bad, T) != ADE_E_NONFINITE;
        fails += ade_fk(a, NULL, T) != ADE_E_ARG;
    }
    fails += ade_fk((ade_arm)5, q, T) != ADE_E_ARG;
    printf("fails=%d\n", fails);
    return fails != 0;
}
"""


def _cc(cmd: list[str], cwd: Path | None = None) -> subprocess.CompletedProcess:
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=cwd)
    assert proc.returncode == 0, f"{' '.join(cmd)}\n{proc.stdout}\n{proc.stderr}"
    return proc


@pytest.mark.parametrize("opt", ["-O2", "-Os"])
@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("cc", COMPILERS)
def test_compiles_warning_free(cc: str, precision: str, opt: str, tmp_path: Path) -> None:
    """Every unit of the library, each with the shared kernel (ade_sincos.c) whose helpers a unit may not
    call (clang's -Wunused-function covers static inline functions)."""
    for unit in sorted(GENERATED_C.glob("ade_*.c")):
        obj = tmp_path / f"{unit.stem}.o"
        _cc([cc, opt, *WARNINGS, *PRECISION_FLAGS[precision], "-c", str(unit), "-o", str(obj)])
        undefined = set(_cc(["nm", "-u", str(obj)]).stdout.split()) - {"U"}
        # a unit may call the library's other units (ade_ctrl.c does), and the compiler may emit calls to
        # the four functions a freestanding C implementation must provide (GCC's rule) for struct copies
        beyond = undefined - LIBM - PUBLIC - FREESTANDING
        assert not beyond, f"{unit.name}: undefined symbols beyond libm and ade_arm.h: {sorted(beyond)}"
        if precision == "float":
            assert not undefined & {"sin", "cos", "sincos", "atan2", "acos", "sqrt", "fabs", "cbrt"}, f"double math in the float {unit.name}"


SANITIZE = ["-fsanitize=address,undefined"]


def sanitizer_runtime_missing(cc: str, tmp_path: Path) -> str | None:
    """None when ``cc`` links a trivial -fsanitize=address,undefined program; else the apt package
    that provides the missing runtime (clang's ships separately from clang itself)."""
    src = tmp_path / "probe.c"
    src.write_text("int main(void) { return 0; }\n")
    proc = subprocess.run([cc, *SANITIZE, str(src), "-o", str(tmp_path / "probe")], capture_output=True, text=True)
    if proc.returncode == 0:
        return None
    if not re.search(r"libclang_rt|-lasan|-lubsan|cannot find", proc.stderr):
        return None  # another failure: let the test run and report it
    major = subprocess.run([cc, "-dumpversion"], capture_output=True, text=True).stdout.split(".")[0] or "N"
    return f"libclang-rt-{major}-dev" if "clang" in Path(cc).name else f"libgcc-{major}-dev"  # the latter pulls libasan, libubsan


def require_sanitizer_runtime(cc: str, tmp_path: Path) -> None:
    """Skip (or, with CI=true, fail) when ``cc``'s sanitizer runtime is not installed, naming the package."""
    package = sanitizer_runtime_missing(cc, tmp_path)
    if package is None:
        return
    message = f"{cc} cannot link -fsanitize=address,undefined: its runtime is not installed (apt-get install {package})"
    if os.environ.get("CI", "").strip().lower() == "true":
        pytest.fail("CI=true: " + message, pytrace=False)
    pytest.skip(message)


def test_missing_sanitizer_runtime_skips_locally_and_fails_in_ci(monkeypatch, tmp_path: Path) -> None:
    """clang without libclang_rt: a skip naming the Debian package on a laptop, a failure when CI=true."""
    fake = tmp_path / "clang"  # a clang that reports the linker error of a missing runtime
    fake.write_text("#!/bin/sh\nif [ \"$1\" = -dumpversion ]; then echo 14.0.6; exit 0; fi\n"
                    "echo '/usr/bin/ld: cannot find /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/"
                    "libclang_rt.asan_static-x86_64.a: No such file or directory' >&2; exit 1\n")
    fake.chmod(0o755)
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception, match="apt-get install libclang-rt-14-dev"):
        require_sanitizer_runtime(str(fake), tmp_path)
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="CI=true"):
        require_sanitizer_runtime(str(fake), tmp_path)


@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("cc", COMPILERS)
def test_sanitizers(cc: str, precision: str, tmp_path: Path) -> None:
    require_sanitizer_runtime(cc, tmp_path)
    src = tmp_path / "prog.c"
    src.write_text(PROGRAM)
    exe = tmp_path / "prog"
    _cc([cc, "-O1", "-g", "-std=c99", *SANITIZE, "-fno-sanitize-recover=all",
         *PRECISION_FLAGS[precision], "-I", str(GENERATED_C), str(src), str(GENERATED_C / "ade_arm.c"), "-o", str(exe), "-lm"])
    out = _cc([str(exe)])
    assert "fails=0" in out.stdout and "runtime error" not in out.stderr


def test_makefile_builds(tmp_path: Path) -> None:
    work = shutil.copytree(GENERATED_C, tmp_path / "c")
    _cc(["make", "-s", "CFLAGS=-O2 -Werror"], cwd=work)
    assert (work / "libade_arm.a").stat().st_size > 0
    _cc(["make", "-s", "clean"], cwd=work)
    _cc(["make", "-s", "SINGLE=1", "CFLAGS=-O2 -Werror"], cwd=work)
    assert "atan2f" in _cc(["nm", "-u", str(work / "ade_arm.o")]).stdout


@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")
def test_cmake_add_subdirectory(tmp_path: Path) -> None:
    """A consumer project add_subdirectory()s generated/c and links the ade_arm target."""
    app = tmp_path / "app"
    app.mkdir()
    (app / "main.c").write_text(PROGRAM)
    (app / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.10)\nproject(app C)\n"
        f"add_subdirectory({GENERATED_C.as_posix()} ade_arm)\n"
        "add_executable(app main.c)\ntarget_link_libraries(app PRIVATE ade_arm)\n"
    )
    build = tmp_path / "build"
    _cc(["cmake", "-S", str(app), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release", "-DCMAKE_C_FLAGS=-Werror"])
    _cc(["cmake", "--build", str(build)])
    assert "fails=0" in _cc([str(build / "app")]).stdout
