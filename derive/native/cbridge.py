"""Python bridge to the generated C library (generated/c), compiled at run time: the system C compiler
builds the library's units and the batch shim (batch.c) into a shared library, called through ctypes
on NumPy arrays (derive.native.clib), in double or float.

    lib = CLib("double")                       # or CLib("float") (ADE_SINGLE_PRECISION)
    T, status = lib.where(q, "left")           # q (N, 4) rad -> T (N, 4, 4), status (N,) ade_status
    lib = CLib("double", extra=("-DADE_IK_SMALL=1",), opt="-O0")   # other flags, other build

This is the route for tests that vary the compiler, its flags or the sources; the installed package
also holds the library compiled at install time (derive.native.compiled), which needs no compiler.
Builds are cached by the hash of sources and flags. The sources are the checkout's generated/c, or
the installed package's copy of it (derive.native.resources).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path

from derive.native.clib import ARM_ID, BATCH_SOURCE, PRECISIONS, STATUS, Library, check_precision
from derive.native.digest import library_files
from derive.native.resources import generated_dir

__all__ = ["ARM_ID", "STATUS", "GENERATED_C", "WARNINGS", "CLib", "build_shared", "find_cc", "load"]

GENERATED_C = generated_dir() / "c"
WARNINGS = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wdouble-promotion", "-Wshadow", "-Werror"]


def find_cc(cc: str | None = None) -> str:
    """The C compiler: ``cc``, else $CC, else cc/gcc/clang on PATH. Raises ValueError if none."""
    for name in (cc, os.environ.get("CC"), "cc", "gcc", "clang"):
        if name and shutil.which(name):
            return name
    raise ValueError("no C compiler found (set CC)")


def build_shared(precision: str = "double", source_dir: Path = GENERATED_C, cc: str | None = None,
                 opt: str = "-O2", build_root: Path | None = None, extra: tuple[str, ...] = ()) -> Path:
    """Compile the library's units (ade_*.c) + the batch shim into a shared library (cached); returns its path.
    ``extra``: more compiler flags, e.g. ("-DADE_IK_SMALL=1",) for the size-optimised IK."""
    check_precision(precision)
    compiler = find_cc(cc)
    units = sorted(Path(source_dir).glob("ade_*.c"))  # ade_arm.c and any further unit of the library
    source = b"".join(f.read_bytes() for f in library_files(source_dir)) + BATCH_SOURCE.read_bytes()
    flags = [opt, "-fPIC", "-shared", *WARNINGS, *PRECISIONS[precision][2], *extra]
    key = hashlib.sha256(source + " ".join([compiler, *flags]).encode()).hexdigest()[:16]
    root = Path(build_root) if build_root else Path(tempfile.gettempdir()) / f"ade_cbridge_{os.getuid()}"
    out_dir = root / key
    lib = out_dir / "libade_bridge.so"
    if lib.exists():
        return lib
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp = out_dir / f"libade_bridge.{os.getpid()}.so"
    cmd = [compiler, *flags, "-I", str(source_dir), *map(str, units), str(BATCH_SOURCE), "-o", str(tmp), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"C build failed: {' '.join(cmd)}\n{proc.stderr}")
    os.replace(tmp, lib)
    return lib


class CLib(Library):
    """The generated C library in one precision, compiled now from ``source_dir`` (see the module docstring)."""

    def __init__(self, precision: str = "double", source_dir: Path = GENERATED_C, cc: str | None = None,
                 fill: float = float("nan"), extra: tuple[str, ...] = (), opt: str = "-O2") -> None:
        check_precision(precision)
        super().__init__(build_shared(precision, source_dir, cc, opt=opt, extra=tuple(extra)), precision, fill)


@lru_cache(maxsize=None)
def load(precision: str = "double") -> CLib:
    """A cached CLib for the committed generated/c in ``precision``."""
    return CLib(precision)
