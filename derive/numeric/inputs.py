"""Validation of every user-facing numeric input, shared by the numeric API, the IK layer and the CLI.

Each checker returns the value as a float NumPy array (or Python float/int) or raises ``ValueError``
naming the argument. Refused everywhere: complex numbers (never truncated to their real part), text
(``"1"`` is not a number), mappings, ``None``, booleans where a number is meant, and NaN/inf.
Units are those of the caller (rad, m, kg); the limits below are documented in docs/cli.md.
"""

from __future__ import annotations

import math

import numbers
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


def finite_number(text: str, where: str) -> float:
    """A finite number written as ``text`` in a file; ValueError("<where>: not a (finite) number: ...")
    where ``where`` names the place (file:line, column)."""
    try:
        v = float(text)
    except ValueError:
        raise ValueError(f"{where}: not a number: {text!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{where}: not a finite number: {text!r}")
    return v
