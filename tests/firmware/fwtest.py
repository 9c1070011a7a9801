"""Shared by the firmware tests: import the build helper and skip/fail when the toolchain is missing."""

from __future__ import annotations

import os
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

import pytest

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import fwbuild  # noqa: E402


def require_toolchain() -> None:
    """Skip (or, with CI=true, fail) when arm-none-eabi-gcc, newlib or qemu-system-arm is missing."""
    missing = fwbuild.missing_tools()
    if not missing:
        return
    message = fwbuild.toolchain_message(missing)
    if os.environ.get("CI", "").strip().lower() == "true":
        pytest.fail("CI=true: " + message, pytrace=False)
    pytest.skip(message)


def require_library() -> None:
    """generated/c is committed: its absence is a failure, not a skip."""
    for name in ("ade_arm.h", *fwbuild.LIB_SOURCES):
        if not (fwbuild.LIB_DIR / name).is_file():
            pytest.fail(f"{fwbuild.LIB_DIR / name} is missing: run `derive all`", pytrace=False)


@contextmanager
def shared_dir(tmp_path_factory: pytest.TempPathFactory, name: str) -> Iterator[Path]:
    """A build directory shared by the pytest-xdist workers of one session, held under a lock, so that
    an expensive module fixture is built once even when the module's tests land on several workers."""
    base = tmp_path_factory.getbasetemp()
    root = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    d = root / name
    d.mkdir(exist_ok=True)
    try:
        import fcntl
    except ImportError:  # not POSIX: no sharing needed to be correct, only to be fast
        yield d
        return
    with open(root / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield d
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)
