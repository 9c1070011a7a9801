"""The plain generated/c/Makefile as a user runs it (issue: a cross-compile after a host build said
"Nothing to be done" and left the host object in place): a change of CC, CFLAGS or SINGLE rebuilds,
an unchanged one does not, and the build outputs are ignored by git."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
GENERATED_C = REPO / "generated" / "c"
#: ELF e_machine values (ELF header bytes 18-19, little-endian)
EM_ARM, EM_X86_64, EM_AARCH64 = 40, 62, 183
CROSS = "arm-none-eabi-gcc"

pytestmark = pytest.mark.skipif(shutil.which("make") is None, reason="make not installed")


def _make(work: Path, *args: str) -> str:
    proc = subprocess.run(["make", *args], cwd=work, capture_output=True, text=True)
    assert proc.returncode == 0, f"make {' '.join(args)}\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


def _machine(obj: Path) -> int:
    head = obj.read_bytes()[:20]
    assert head[:4] == b"\x7fELF", f"{obj} is not an ELF object"
    return int.from_bytes(head[18:20], "little")


@pytest.fixture
def work(tmp_path: Path) -> Path:
    return shutil.copytree(GENERATED_C, tmp_path / "c")


def test_flag_change_rebuilds(work: Path) -> None:
    assert "ade_arm.c" in _make(work, "CFLAGS=-O2")
    assert "ade_arm.c" not in _make(work, "CFLAGS=-O2"), "an unchanged build recompiled"
    assert "ade_arm.c" in _make(work, "CFLAGS=-O1"), "a CFLAGS change did not recompile"
    out = _make(work, "CFLAGS=-O1", "SINGLE=1")
    assert "-DADE_SINGLE_PRECISION" in out, "SINGLE=1 after a double build did not recompile"
    nm = subprocess.run(["nm", "-u", str(work / "ade_arm.o")], capture_output=True, text=True)
    if nm.returncode == 0:
        assert "atan2f" in nm.stdout


@pytest.mark.skipif(shutil.which(CROSS) is None, reason=f"{CROSS} not installed (apt-get install gcc-arm-none-eabi)")
def test_cross_compile_after_host_build(work: Path) -> None:
    """The README's cross-compile command after a host build gives ARM objects and an ARM archive."""
    _make(work)
    assert _machine(work / "ade_arm.o") in (EM_X86_64, EM_AARCH64)
    out = _make(work, f"CC={CROSS}", "AR=arm-none-eabi-ar", "SINGLE=1", "CFLAGS=-O2 -mcpu=cortex-m4 -mthumb")
    assert CROSS in out, "the cross-compile after a host build did not recompile"
    objects = sorted(p.with_suffix(".o").name for p in work.glob("ade_*.c"))  # every unit of the library
    assert {name: _machine(work / name) for name in objects} == {name: EM_ARM for name in objects}
    members = subprocess.run(["arm-none-eabi-ar", "t", str(work / "libade_arm.a")], capture_output=True, text=True)
    assert sorted(members.stdout.split()) == objects, members.stdout


def _git(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True)


def _in_git_checkout() -> bool:
    return shutil.which("git") is not None and _git("rev-parse").returncode == 0


@pytest.mark.skipif(not _in_git_checkout(), reason="not a git checkout")
def test_build_outputs_ignored() -> None:
    """What `make -C generated/c` and an editable install leave in the tree is ignored; sources are not."""
    outputs = ["generated/c/libade_arm.a", "generated/c/ade_arm.o", "generated/c/.ade_build_flags",
               "derive/native/_ade_double.abi3.so", "notebooks/gravity.html"]  # the last: the README's nbconvert line
    ignored = _git("check-ignore", "--no-index", *outputs).stdout.split()
    assert sorted(ignored) == sorted(outputs)
    sources = ["generated/c/ade_arm.c", "generated/c/Makefile", "derive/native/batch.c"]
    assert _git("check-ignore", "--no-index", *sources).stdout.split() == []
