"""The C library as an installed package: `cmake --install` into a temporary prefix, then a consumer
built with find_package(ade_arm) (target ade_arm::ade_arm) and one built with pkg-config (ade_arm.pc).
Each consumer prints the tool pose of ade_where at a fixed q, compared with the NumPy model
(derive.where), so the test also fails when an install links something other than this library."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import derive

GENERATED_C = Path(__file__).resolve().parents[1] / "generated" / "c"
Q = (0.3, -0.2, 0.5, 0.7)

CONSUMER = r"""
#include <stdio.h>
#include "ade_arm.h"
int main(void) {
    const ade_real q[4] = {%s};
    ade_real t[16];
    int i;
    if (ade_where(ADE_LEFT, q, t) != ADE_OK) { return 1; }
    printf("real_bytes=%%u\n", (unsigned)sizeof(ade_real));
    for (i = 0; i < 16; ++i) { printf("%%.17g\n", (double)t[i]); }
    return 0;
}
""" % ", ".join(f"(ade_real){v!r}" for v in Q)

pytestmark = pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake not installed")


def _run(cmd: list[str], **kw: object) -> subprocess.CompletedProcess:
    proc = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert proc.returncode == 0, f"{' '.join(cmd)}\n{proc.stdout}\n{proc.stderr}"
    return proc


def _install(tmp: Path, *options: str) -> Path:
    """Configure, build and install generated/c out of source into tmp/prefix; return the prefix."""
    build, prefix = tmp / "lib-build", tmp / "prefix"
    _run(["cmake", "-S", str(GENERATED_C), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
          "-DCMAKE_C_FLAGS=-Werror", *options])
    _run(["cmake", "--build", str(build)])
    _run(["cmake", "--install", str(build), "--prefix", str(prefix)])
    return prefix


def _pose(stdout: str) -> tuple[int, np.ndarray]:
    lines = stdout.split()
    assert lines[0].startswith("real_bytes=")
    return int(lines[0].split("=")[1]), np.array([float(v) for v in lines[1:]]).reshape(4, 4)


def _find_package_consumer(tmp: Path, prefix: Path) -> str:
    app = tmp / "app"
    app.mkdir()
    (app / "main.c").write_text(CONSUMER)
    (app / "CMakeLists.txt").write_text(
        "cmake_minimum_required(VERSION 3.11)\nproject(app C)\n"
        "find_package(ade_arm 0.1 REQUIRED)\n"
        "add_executable(app main.c)\ntarget_link_libraries(app PRIVATE ade_arm::ade_arm)\n")
    build = tmp / "app-build"
    _run(["cmake", "-S", str(app), "-B", str(build), f"-DCMAKE_PREFIX_PATH={prefix}", "-DCMAKE_C_FLAGS=-Werror"])
    _run(["cmake", "--build", str(build)])
    return _run([str(build / "app")]).stdout


def _pkg_config(prefix: Path, *args: str) -> list[str]:
    pc_dirs = [str(p.parent) for p in prefix.rglob("ade_arm.pc")]
    assert pc_dirs, f"no ade_arm.pc under {prefix}"
    env = {**os.environ, "PKG_CONFIG_PATH": os.pathsep.join(pc_dirs)}
    return _run(["pkg-config", *args, "ade_arm"], env=env).stdout.split()


@pytest.mark.parametrize("single", [False, True], ids=["double", "float"])
def test_consumers_find_package_and_pkg_config(tmp_path: Path, single: bool) -> None:
    """Install (header, static library, CMake package files, ade_arm.pc), then build and run both consumers."""
    prefix = _install(tmp_path, f"-DADE_SINGLE_PRECISION={'ON' if single else 'OFF'}")
    names = {p.name for p in prefix.rglob("*") if p.is_file()}
    assert {"ade_arm.h", "libade_arm.a", "ade_armConfig.cmake", "ade_armConfigVersion.cmake",
            "ade_armTargets.cmake", "ade_arm.pc"} <= names, names
    expected = derive.where(np.array(Q), arm="left")
    tol = 1e-6 if single else 1e-12
    size, pose = _pose(_find_package_consumer(tmp_path, prefix))
    assert size == (4 if single else 8), "find_package consumer: ADE_SINGLE_PRECISION not carried by the target"
    np.testing.assert_allclose(pose, expected, atol=tol, rtol=0)
    if shutil.which("pkg-config") is None:
        pytest.skip("pkg-config not installed (apt-get install pkgconf): find_package consumer checked only")
    cflags, libs = _pkg_config(prefix, "--cflags"), _pkg_config(prefix, "--libs")
    assert ("-DADE_SINGLE_PRECISION" in cflags) == single, cflags
    src, exe = tmp_path / "pc_main.c", tmp_path / "pc_app"
    src.write_text(CONSUMER)
    cc = shutil.which(os.environ.get("CC", "cc")) or "cc"
    _run([cc, "-std=c99", "-Wall", "-Werror", *cflags, str(src), "-o", str(exe), *libs])
    size, pose = _pose(_run([str(exe)]).stdout)
    assert size == (4 if single else 8), "pkg-config consumer: ADE_SINGLE_PRECISION not in Cflags"
    np.testing.assert_allclose(pose, expected, atol=tol, rtol=0)
