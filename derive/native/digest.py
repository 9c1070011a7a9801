"""The fingerprint of a C library source folder: which generated C a compiled module was built from.

setup.py compiles it into the installed extension modules (``SOURCE_SHA256``) and tests compare it
with the committed generated/c, so an installed package provably runs the committed code. Standard
library only: setup.py loads this module by path before the package's dependencies exist.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

#: The library's files: every translation unit and header of generated/c.
PATTERNS = ("ade_*.c", "ade_*.h")


def library_files(c_dir: Path) -> list[Path]:
    """The library's sources in ``c_dir`` (ade_*.c and ade_*.h), sorted by name."""
    return sorted({p for pattern in PATTERNS for p in Path(c_dir).glob(pattern)}, key=lambda p: p.name)


def source_digest(c_dir: Path) -> str:
    """sha256 (hex) over the library's files in ``c_dir``: for each, in name order, its name, its
    length and its bytes, so that renaming or moving bytes between files changes the digest."""
    files = library_files(c_dir)
    if not files:
        raise FileNotFoundError(f"no ade_*.c / ade_*.h in {c_dir}")
    h = hashlib.sha256()
    for path in files:
        data = path.read_bytes()
        h.update(f"{path.name}\0{len(data)}\0".encode())
        h.update(data)
    return h.hexdigest()
