"""Field-level checks of the model file: shapes, keys, ranges and physical consistency.

Every check raises ``ValueError("model data: <field>: <problem>")``, ``field`` being the dotted TOML
path (``bodies.roll.inertia``, ``arms.left.dh[2].d``). Plain Python (``math``) only: no SymPy, no
NumPy, so loading a model stays cheap.

Bounds (docs/model-file.md): they are generous for a desktop arm and exist to stop typos and unit
slips (mm for m, g for kg) before any derivation runs, with a message that names the field.
"""

from __future__ import annotations

import difflib
import math
from typing import Any, Callable, Collection, Mapping

#: Largest length anywhere in the file (distances, DH a/d, frame origins, COMs), m.
MAX_LENGTH_M = 10.0
#: Largest body mass, kg (masses must also be > 0).
MAX_MASS_KG = 1000.0
#: Largest gravity magnitude, m/s^2 (g must also be > 0).
MAX_G = 100.0
#: Largest |angle| of a DH angle or a joint limit, rad; a joint range may span at most 2 pi (the
#: C IK picks a joint angle among atan2's result and its +-2 pi neighbours).
MAX_ANGLE_RAD = 2.0 * math.pi
MAX_RANGE_RAD = 2.0 * math.pi
#: Range of a torque sensor's scale, N*m per sensor unit: from a nano-N*m unit to a unit of 1 N*m.
MIN_TORQUE_NM_PER_UNIT = 1e-9
MAX_TORQUE_NM_PER_UNIT = 1.0
#: Largest torque (N*m) a sensor offset may stand for (offset units times the scale): some 60 times
#: the arm's largest holding torque (15.7 N*m, tilt); also the bound of a reading in `derive identify`.
MAX_SENSOR_TORQUE_NM = 1000.0
#: Tolerance of R R^T = I and det R = 1 for a fixed frame's rotation.
ROTATION_TOL = 1e-9


def fail(field: str, problem: str) -> ValueError:
    """The error every model-data check raises."""
    return ValueError(f"model data: {field}: {problem}")


def join(field: str, key: str) -> str:
    return f"{field}.{key}" if field else key


def table(value: Any, field: str, required: Collection[str], optional: Collection[str] = ()) -> Mapping[str, Any]:
    """``value`` as a TOML table with exactly the ``required`` keys (plus any of ``optional``).

    An unknown key is refused with the closest known one suggested, so a misspelt key does not pass
    silently as a missing optional one.
    """
    if not isinstance(value, Mapping):
        raise fail(field or "(top level)", f"expected a table, got {type(value).__name__}")
    known = list(required) + list(optional)
    for key in value:
        if key not in known:
            close = difflib.get_close_matches(str(key), known, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f" (known: {', '.join(known)})"
            raise fail(join(field, str(key)), f"unknown key{hint}")
    for key in required:
        if key not in value:
            raise fail(join(field, key), "missing field")
    return value


def real(value: Any, field: str) -> float:
    """A finite number (TOML int or float, not a bool)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise fail(field, f"expected a number, got {_short(value)}")
    try:
        x = float(value)  # a TOML integer beyond the double range (1e309 written out) overflows here
    except OverflowError:
        raise fail(field, f"an integer of about {int(value.bit_length() * 0.30103) + 1} digits, beyond the range of a double") from None
    if not math.isfinite(x):
        raise fail(field, f"non-finite value {value!r}")
    return x


def _short(value: Any, limit: int = 60) -> str:
    """``repr(value)`` cut to ``limit`` characters for a message."""
    text = repr(value)
    return text if len(text) <= limit else text[:limit] + "..."


def bounded(value: Any, field: str, lo: float, hi: float, unit: str, *, open_lo: bool = False) -> float:
    """A finite number in [lo, hi] (or (lo, hi] with ``open_lo``)."""
    x = real(value, field)
    if x > hi or x < lo or (open_lo and x == lo):
        left = "(" if open_lo else "["
        raise fail(field, f"{x!r} {unit} is outside the accepted range {left}{lo:g}, {hi:g}] {unit}")
    return x


def length(value: Any, field: str) -> float:
    """A length within +-MAX_LENGTH_M (m)."""
    return bounded(value, field, -MAX_LENGTH_M, MAX_LENGTH_M, "m")


def angle(value: Any, field: str) -> float:
    """An angle within +-MAX_ANGLE_RAD (rad)."""
    return bounded(value, field, -MAX_ANGLE_RAD, MAX_ANGLE_RAD, "rad")


def mass(value: Any, field: str) -> float:
    """A mass in (0, MAX_MASS_KG] (kg)."""
    return bounded(value, field, 0.0, MAX_MASS_KG, "kg", open_lo=True)


def gravity_g(value: Any, field: str) -> float:
    """The gravity magnitude in (0, MAX_G] (m/s^2)."""
    return bounded(value, field, 0.0, MAX_G, "m/s^2", open_lo=True)


def vector(value: Any, n: int, field: str, item: Callable[[Any, str], float] = real) -> tuple[float, ...]:
    """A list of ``n`` numbers, each checked by ``item(value, field)``."""
    if not isinstance(value, list) or len(value) != n:
        raise fail(field, f"expected a list of {n} numbers, got {_short(value)}")
    return tuple(item(v, f"{field}[{i}]") for i, v in enumerate(value))


def _det3(m: tuple[tuple[float, ...], ...]) -> float:
    return (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))


def rotation(value: Any, field: str) -> tuple[tuple[float, float, float], ...]:
    """A proper rotation matrix (rows): R R^T = I and det R = +1 to ROTATION_TOL."""
    if not isinstance(value, list) or len(value) != 3:
        raise fail(field, "expected 3 rows of 3 numbers")
    rows = tuple(vector(r, 3, f"{field}[{i}]") for i, r in enumerate(value))
    worst = max(abs(sum(rows[i][k] * rows[j][k] for k in range(3)) - (i == j)) for i in range(3) for j in range(3))
    if worst > ROTATION_TOL or abs(_det3(rows) - 1.0) > ROTATION_TOL:
        raise fail(field, "not a proper rotation matrix (R R^T = I, det R = +1)")
    return rows  # type: ignore[return-value]


def limits(lo: tuple[float, ...], hi: tuple[float, ...], field: str) -> None:
    """Joint limits: q_min < q_max, each within +-MAX_ANGLE_RAD, the range at most MAX_RANGE_RAD."""
    for i, (a, b) in enumerate(zip(lo, hi)):
        for key, x in (("q_min", a), ("q_max", b)):
            angle(x, f"{field}.{key}[{i}]")
        if not a < b:
            raise fail(f"{field}.q_min[{i}]", f"lower limit {a!r} must be below the upper limit {b!r} (q_max[{i}])")
        if b - a > MAX_RANGE_RAD:
            raise fail(f"{field}.q_max[{i}]", f"joint range {b - a!r} rad is wider than 2 pi")


def inertia(i: Mapping[str, float], body_mass: float, field: str) -> tuple[tuple[float, float, float], ...]:
    """The inertia tensor about the COM (kg*m^2) from its six components, physically consistent:

    * positive definite (Sylvester: the leading principal minors are > 0);
    * the triangle inequality of a real mass distribution, Ixx + Iyy >= Izz and its permutations
      (Ixx + Iyy - Izz = 2 * integral of z^2 dm), and more strictly the second-moment matrix
      tr(I)/2 * E - I is positive semidefinite (all its principal minors >= 0);
    * trace(I) <= 2 m MAX_LENGTH_M^2 (no point of the body farther than MAX_LENGTH_M from its COM).

    The comparisons allow a relative slack of 1e-9 of the trace, for rounding of printed data.
    """
    m = ((i["ixx"], i["ixy"], i["ixz"]), (i["ixy"], i["iyy"], i["iyz"]), (i["ixz"], i["iyz"], i["izz"]))
    trace = m[0][0] + m[1][1] + m[2][2]
    slack = 1e-9 * abs(trace)
    minors = (m[0][0], m[0][0] * m[1][1] - m[0][1] ** 2, _det3(m))
    if not all(v > 0 for v in minors):
        raise fail(field, "the inertia tensor is not positive definite")
    for a, b, c in (("ixx", "iyy", "izz"), ("iyy", "izz", "ixx"), ("izz", "ixx", "iyy")):
        if i[a] + i[b] < i[c] - slack:
            raise fail(field, f"triangle inequality broken: {a} + {b} = {i[a] + i[b]!r} < {c} = {i[c]!r}")
    s = tuple(tuple((trace / 2.0 if r == c else 0.0) - m[r][c] for c in range(3)) for r in range(3))
    pairs = ((0, 1), (0, 2), (1, 2))
    second = [s[a][a] * s[b][b] - s[a][b] ** 2 for a, b in pairs]
    if min(s[k][k] for k in range(3)) < -slack or min(second) < -slack * abs(trace) or _det3(s) < -slack * trace ** 2:
        raise fail(field, "no mass distribution has this tensor (its principal moments break the triangle inequality)")
    if trace > 2.0 * body_mass * MAX_LENGTH_M ** 2:
        raise fail(field, f"trace {trace!r} kg*m^2 exceeds 2 * mass * ({MAX_LENGTH_M:g} m)^2")
    return m
