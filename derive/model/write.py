"""Writing a complete model file (TOML) from the raw mapping that ``parse_model_data`` reads.

Used to save a calibrated model: read the source file's mapping with :func:`read_raw`, change the
identified entries, then :func:`dump_model` with a header that states what changed. Floats are written
with ``repr`` so that they read back bit for bit. The output parses with ``tomllib`` and
``parse_model_data``; the source file's comments are not carried over (the header names the file).
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any, Mapping

_BARE = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-")


def read_raw(path: str | Path) -> dict[str, Any]:
    """The raw mapping of the model file at ``path``."""
    return tomllib.loads(Path(path).read_text(encoding="utf-8"))


def _key(k: str) -> str:
    return k if k and set(k) <= _BARE else '"' + k.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"model file: cannot write the non-finite number {v!r}")
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + " }"
    raise ValueError(f"model file: cannot write a value of type {type(v).__name__}")


def _is_table(v: Any) -> bool:
    """A mapping written as its own [section]; mappings of plain numbers (an inertia) stay inline."""
    return isinstance(v, Mapping) and not all(isinstance(x, (int, float)) for x in v.values())


def _table(lines: list[str], path: tuple[str, ...], table: Mapping[str, Any]) -> None:
    scalars = [(k, v) for k, v in table.items() if not _is_table(v)]
    subs = [(k, v) for k, v in table.items() if _is_table(v)]
    if path and (scalars or not subs):
        lines.append("")
        lines.append("[" + ".".join(_key(p) for p in path) + "]")
    for k, v in scalars:
        if isinstance(v, list) and v and all(_is_table(x) for x in v):
            lines.append(f"{_key(k)} = [")
            lines.extend(f"  {_value(x)}," for x in v)
            lines.append("]")
        else:
            lines.append(f"{_key(k)} = {_value(v)}")
    for k, v in subs:
        _table(lines, path + (k,), v)


def dump_model(raw: Mapping[str, Any], header: str) -> str:
    """TOML text for the model mapping ``raw``, preceded by ``header`` as comment lines."""
    lines = ["# " + h if h else "#" for h in header.splitlines()]
    _table(lines, (), raw)
    return "\n".join(lines) + "\n"


def write_model(path: str | Path, raw: Mapping[str, Any], header: str) -> Path:
    """Write :func:`dump_model` to ``path``; returns the path."""
    p = Path(path)
    p.write_text(dump_model(raw, header), encoding="utf-8", newline="\n")
    return p
