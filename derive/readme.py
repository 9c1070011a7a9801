"""Keeps the README's generated blocks (between `<!-- NAME:begin -->` and `<!-- NAME:end -->`) in sync."""

from __future__ import annotations

import re
from pathlib import Path

README = Path(__file__).resolve().parent.parent / "README.md"


def _pattern(name: str) -> re.Pattern[str]:
    return re.compile(rf"(<!-- {name}:begin -->\n)(.*?)(<!-- {name}:end -->)", re.S)


def block(text: str, name: str) -> str:
    """The current content of block ``name`` in ``text`` (ValueError if the markers are missing)."""
    m = _pattern(name).search(text)
    if not m:
        raise ValueError(f"README has no '{name}' block markers")
    return m.group(2)


def sync_block(name: str, content: str, path: Path = README) -> bool:
    """Replace block ``name`` of ``path`` with ``content``; returns True when the file changed."""
    text = path.read_text(encoding="utf-8")
    block(text, name)
    new = _pattern(name).sub(lambda m: m.group(1) + content.rstrip("\n") + "\n" + m.group(3), text)
    if new != text:
        path.write_text(new, encoding="utf-8")
    return new != text
