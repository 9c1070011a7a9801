"""Validation of every user-facing numeric input, shared by the numeric API, the IK layer and the CLI.

Each checker returns the value as a float NumPy array (or Python float/int) or raises ``ValueError``
naming the argument. Refused everywhere: complex numbers (never truncated to their real part), text
(``"1"`` is not a number), mappings, ``None``, booleans where a number is meant, and NaN/inf.
Units are those of the caller (rad, m, kg); the limits below are documented in docs/cli.md.
"""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Mapping

import numpy as np

#: Largest payload accepted (kg): far above what the arm can lift, small enough that the holding
#: torque stays finite in double and in the C library's float build.
MAX_PAYLOAD_KG = 1000.0
#: Largest coordinate magnitude (m) of an IK/pointing target: 1000x the arm's reach (< 1 m). Beyond
#: it the squared-distance objectives lose all precision (and overflow to inf near 1e154 m).
MAX_TARGET_M = 1e3


def real_array(x: object, name: str) -> np.ndarray:
    """``x`` as a float array of real numbers (any shape). Raises ValueError naming ``name`` for
    complex values, strings, mappings, None, booleans or ragged nesting."""
    if x is None or isinstance(x, (str, bytes, Mapping)):
        raise ValueError(f"{name} must be an array of real numbers, got {type(x).__name__} {x!r:.60}")
    try:
        a = np.asarray(x)
    except (ValueError, TypeError) as exc:  # ragged nesting
        raise ValueError(f"{name} must be an array of real numbers ({exc})") from None
    if a.dtype.kind == "O":
        if not all(_is_real(v) for v in a.ravel()):
            raise ValueError(f"{name} must contain real numbers only, got {x!r:.80}")
    elif a.dtype.kind == "c":
        raise ValueError(f"{name} must be real: complex values are not accepted (got {a.dtype})")
    elif a.dtype.kind not in "iuf":
        raise ValueError(f"{name} must contain real numbers, got {_kind_name(a.dtype)}")
    return a.astype(float)


def _is_real(v: object) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_))


def _kind_name(dtype: np.dtype) -> str:
    return {"U": "text", "S": "bytes", "b": "booleans"}.get(dtype.kind, f"dtype {dtype}")


def batch(x: object, width: int, name: str) -> tuple[np.ndarray, bool]:
    """``x`` as shape (width,) or (N, width) of finite reals: returns ((N, width) float, single).
    A non-finite entry is reported with its 0-based row: "row 3 of q contains NaN or inf"."""
    a = real_array(x, name)
    if a.ndim == 1 and a.shape[0] == width:
        single, a = True, a[None, :]
    elif a.ndim == 2 and a.shape[1] == width:
        single = False
    else:
        raise ValueError(f"{name} must have shape ({width},) or (N, {width}), got {a.shape}")
    bad = np.flatnonzero(~np.all(np.isfinite(a), axis=1))
    if bad.size:
        where = name if single else f"row {bad[0]} of {name}"
        more = f" (and {bad.size - 1} more row(s))" if bad.size > 1 else ""
        raise ValueError(f"{where} contains non-finite values (NaN or inf){more}")
    return a, single


def real_scalar(x: object, name: str, lo: float = -np.inf, hi: float = np.inf) -> float:
    """``x`` as a finite real float within [lo, hi]. Refuses bool, complex, text, None and sequences."""
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = x[()]
    if not _is_real(x):
        raise ValueError(f"{name} must be a real number, got {type(x).__name__} {x!r:.60}")
    v = float(x)  # type: ignore[arg-type]
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v!r}")
    if not lo <= v <= hi:
        raise ValueError(f"{name} must be within [{lo:g}, {hi:g}], got {v!r}")
    return v


def positive_scalar(x: object, name: str, hi: float = np.inf) -> float:
    """``x`` as a finite real float with 0 < x <= hi."""
    v = real_scalar(x, name, 0.0, hi)
    if v <= 0.0:
        raise ValueError(f"{name} must be > 0, got {v!r}")
    return v


def choice(x: object, name: str, allowed: tuple[int, ...]) -> int:
    """``x`` as one of the integers ``allowed``: an exact int (numpy ints too), never a bool or a float."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, np.integer)) or int(x) not in allowed:
        raise ValueError(f"{name} must be one of the integers {allowed}, got {type(x).__name__} {x!r}")
    return int(x)


def payload(x: object) -> float:
    """A point payload (kg): finite, 0 <= payload_kg <= MAX_PAYLOAD_KG."""
    return real_scalar(x, "payload_kg", 0.0, MAX_PAYLOAD_KG)


def rigid_transform(t: object, name: str) -> np.ndarray:
    """``t`` as a float (4, 4) rigid transform: orthonormal rotation with det +1 (to 1e-6) and last
    row (0, 0, 0, 1); 16 numbers are read row-major. ValueError naming ``name`` otherwise."""
    a = real_array(t, name)
    if a.shape == (16,):
        a = a.reshape(4, 4)
    if a.shape != (4, 4):
        raise ValueError(f"{name} must be a (4, 4) homogeneous transform (or 16 numbers), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains non-finite values (NaN or inf)")
    r = a[:3, :3]
    if not np.allclose(r.T @ r, np.eye(3), atol=1e-6) or np.linalg.det(r) < 0:
        raise ValueError(f"{name} rotation part is not a rotation matrix (R^T R != I or det(R) < 0)")
    if not np.allclose(a[3], [0, 0, 0, 1]):
        raise ValueError(f"{name} last row must be (0, 0, 0, 1)")
    return a


def bounded_targets(a: np.ndarray, name: str) -> np.ndarray:
    """Refuse target points (N, 3) (m) with a coordinate beyond MAX_TARGET_M, before any solver runs."""
    far = np.flatnonzero(np.max(np.abs(a), axis=1) > MAX_TARGET_M)
    if far.size:
        where = name if len(a) == 1 else f"row {far[0]} of {name}"
        raise ValueError(f"{where} has a coordinate beyond {MAX_TARGET_M:g} m ({a[far[0]].tolist()}): "
                         "far outside any reach, refused before solving")
    return a


#: A number as written on the command line and in input files: plain ASCII decimal or scientific
#: notation, optional sign (``-0.3``, ``+1``, ``.5``, ``1.``, ``-2.17e-1``, ``1E3``). Not accepted,
#: although Python's float() reads them: digit separators (``1_000``), non-ASCII digits (full-width,
#: Arabic-Indic), hexadecimal, and the words nan/inf/infinity (refused as non-finite).
NUMBER = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
INTEGER = re.compile(r"[+-]?[0-9]+")
_NONFINITE_WORD = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)
#: Longest number text read (characters): far more digits than a double holds.
MAX_NUMBER_CHARS = 400


def parse_number(text: str) -> float:
    """The finite float written as ``text`` (surrounding spaces and tabs ignored), in the syntax of
    NUMBER. Raises ValueError "not a number: '...'" or "not a finite number: '...'" (NaN, inf, or a
    value beyond the double range such as 1e999)."""
    s = text.strip(" \t")
    if _NONFINITE_WORD.fullmatch(s):
        raise ValueError(f"not a finite number: {_quote(text)}")
    if len(s) > MAX_NUMBER_CHARS or not NUMBER.fullmatch(s):
        raise ValueError(f"not a number: {_quote(text)} (expected a decimal number such as -0.25 or 1.5e-3)")
    v = float(s)
    if not math.isfinite(v):
        raise ValueError(f"not a finite number: {_quote(text)} (beyond the range of a double)")
    return v


def parse_integer(text: str) -> int:
    """The integer written as ``text`` in plain ASCII digits with an optional sign (no 1e3, 1.0, 1_000)."""
    s = text.strip(" \t")
    if len(s) > 30 or not INTEGER.fullmatch(s):
        raise ValueError(f"not an integer: {_quote(text)}")
    return int(s)


def _quote(text: str, limit: int = 40) -> str:
    """``text`` quoted for a message, cut to ``limit`` characters."""
    return repr(text) if len(text) <= limit else repr(text[:limit]) + f"... ({len(text)} characters)"


def finite_number(text: str, where: str) -> float:
    """A finite number written as ``text`` in a file (syntax of :func:`parse_number`);
    ValueError("<where>: not a (finite) number: ...") where ``where`` names the place (file:line, column)."""
    try:
        return parse_number(text)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None


# ---- files named on the command line ----------------------------------------------------------------

def read_text_file(name: str) -> str:
    """The text of the input file ``name`` (UTF-8; a leading byte-order mark is dropped). Every
    problem is a ValueError naming the file: missing, a folder, unreadable, not UTF-8."""
    from pathlib import Path

    path = Path(name)
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise ValueError(f"{name}: no such file") from None
    except IsADirectoryError:
        raise ValueError(f"{name}: is a directory, expected a text file") from None
    except NotADirectoryError:
        raise ValueError(f"{name}: no such file (a part of the path is not a folder)") from None
    except OSError as exc:
        raise ValueError(f"{name}: cannot read it ({exc.strerror or exc})") from None
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ValueError(f"{name}:{line}: not UTF-8 text (byte {data[exc.start]:#04x} at offset {exc.start}); "
                         "save the file as UTF-8") from None
    return text.replace("\r\n", "\n").replace("\r", "\n")


def same_file(a: str, b: str) -> bool:
    """Whether the paths ``a`` and ``b`` name one file (the same path, a link to it, or an existing
    file reached two ways)."""
    import os
    from pathlib import Path

    try:
        if os.path.exists(a) and os.path.exists(b):
            return os.path.samefile(a, b)
    except OSError:
        pass
    return Path(os.path.abspath(a)) == Path(os.path.abspath(b))


def output_file(name: str, inputs: tuple[str | None, ...] = (), option: str = "") -> "Path":
    """An output file path whose folder exists and is writable, that is no folder and none of the
    ``inputs`` files (checked before any computing). ``option`` names the option in messages."""
    import os
    from pathlib import Path

    label = f"{option} {name}" if option else name
    path = Path(name)
    folder = path.parent if str(path.parent) else Path(".")
    if name == "" or path.is_dir() or name.endswith(("/", os.sep)):
        raise ValueError(f"{label}: is a directory, expected a file name")
    if not folder.is_dir():
        raise ValueError(f"{label}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{label}: folder {folder} is not writable")
    for other in inputs:
        if other is not None and same_file(name, other):
            raise ValueError(f"{label}: is the input file {other}; writing it would destroy the input")
    return path
