"""The ADE arm model data: loading, validation and the immutable objects the rest of the toolkit reads.

Everything here is plain numbers from ``data/model.toml``. The right arm's tool/finger frames and mass
properties are not in the file: ``derive.load_model`` (derive.symbolic.arms) derives them from the
left arm by the sagittal mirror. This layer imports nothing of the derivation.
"""

from __future__ import annotations

import hashlib
import math
import tomllib
from dataclasses import dataclass
from functools import cached_property, lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any, Mapping

import sympy as sp

DATA_FILE = Path(__file__).resolve().parent / "data" / "model.toml"
ARMS = ("left", "right")
LINK_FRAMES = ("1", "2", "3", "4")
FIXED_FRAMES = ("tool", "finger_upper", "finger_lower")
BODY_FRAMES = ("0",) + LINK_FRAMES + FIXED_FRAMES

Vec3 = tuple[float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]


@dataclass(frozen=True)
class DHRow:
    """One modified-DH row: T(i-1 -> i) = RotX(alpha) TransX(a) RotZ(theta_offset + q_i) TransZ(d).

    ``a`` and ``d`` are SymPy expressions over the named distances (d2, d3, a3, d4); angles in rad.
    """

    alpha: float
    a: sp.Expr
    d: sp.Expr
    theta_offset: float


@dataclass(frozen=True)
class FixedFrame:
    """A frame rigidly attached to link 4: origin (m) and rotation R_4X (rows), both in frame 4."""

    origin: Vec3
    rotation: Mat3


@dataclass(frozen=True)
class Body:
    """Rigid-body mass properties: mass (kg), COM (m) and inertia (kg*m^2) in ``frame``, as printed:
    reference point and product sign per ArmModel.inertia_reference / inertia_products."""

    name: str
    frame: str
    mass: float
    com: Vec3
    inertia: Mat3


@dataclass(frozen=True, eq=False)
class ArmModel:
    """Everything known about one arm. Angles in rad, lengths in m, masses in kg.

    Immutable; equal and hashable by content (so derivations can be cached per model, including a
    calibrated one built in memory).
    """

    arm: str
    distances: Mapping[str, float]
    dh: tuple[DHRow, DHRow, DHRow, DHRow]
    q_min: tuple[float, float, float, float]
    q_max: tuple[float, float, float, float]
    gripper_min: tuple[float, float]
    gripper_max: tuple[float, float]
    frames: Mapping[str, FixedFrame]
    bodies: Mapping[str, Body]
    gravity_g: float
    gravity_direction: Vec3
    gravity_links: tuple[str, ...]
    position_sign: tuple[float, float, float, float]
    torque_nm_per_unit: tuple[float, float, float, float]
    data_hash: str
    #: How Body.inertia (as printed) is read: about "com" or "frame_origin"; printed products are the
    #: tensor's entries ("tensor") or +integral(x y dm) ("integral"). derive.symbolic.inertia applies it.
    inertia_reference: str = "com"
    inertia_products: str = "tensor"

    @cached_property
    def key(self) -> tuple:
        """Every field, as nested tuples: the identity of this model's content."""
        def freeze(v: Any) -> Any:
            if isinstance(v, Mapping):
                return tuple(sorted((k, freeze(x)) for k, x in v.items()))
            if isinstance(v, (list, tuple)):
                return tuple(freeze(x) for x in v)
            return v
        return tuple((f, freeze(getattr(self, f))) for f in self.__dataclass_fields__)

    def __hash__(self) -> int:
        return hash(self.key)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, ArmModel) and self.key == other.key


def _fail(field: str, problem: str) -> ValueError:
    return ValueError(f"model data: {field}: {problem}")


def _get(table: Mapping[str, Any], key: str, field: str) -> Any:
    if not isinstance(table, Mapping) or key not in table:
        raise _fail(f"{field}.{key}" if field else key, "missing field")
    return table[key]


def _real(value: Any, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise _fail(field, f"expected a number, got {value!r}")
    if not math.isfinite(value):
        raise _fail(field, f"non-finite value {value!r}")
    return float(value)


def _vector(value: Any, n: int, field: str) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != n:
        raise _fail(field, f"expected a list of {n} numbers, got {value!r}")
    return tuple(_real(v, f"{field}[{i}]") for i, v in enumerate(value))


def _rotation(value: Any, field: str) -> Mat3:
    if not isinstance(value, list) or len(value) != 3:
        raise _fail(field, "expected 3 rows of 3 numbers")
    rows = tuple(_vector(r, 3, f"{field}[{i}]") for i, r in enumerate(value))
    m = sp.Matrix(rows)
    if (m * m.T - sp.eye(3)).norm() > 1e-9 or abs(m.det() - 1) > 1e-9:
        raise _fail(field, "not a proper rotation matrix (R R^T = I, det R = +1)")
    return rows  # type: ignore[return-value]


def _inertia(value: Any, field: str) -> Mat3:
    keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    i = {k: _real(_get(value, k, field), f"{field}.{k}") for k in keys}
    return ((i["ixx"], i["ixy"], i["ixz"]), (i["ixy"], i["iyy"], i["iyz"]), (i["ixz"], i["iyz"], i["izz"]))


def _length_expr(text: Any, names: Mapping[str, float], field: str) -> sp.Expr:
    if not isinstance(text, str):
        raise _fail(field, f"expected an expression string over {sorted(names)}, got {text!r}")
    try:
        expr = sp.sympify(text, locals={n: sp.Symbol(n, real=True) for n in names})
    except (sp.SympifyError, SyntaxError) as exc:
        raise _fail(field, f"cannot parse {text!r}") from exc
    unknown = {s.name for s in expr.free_symbols} - set(names)
    if unknown:
        raise _fail(field, f"unknown distance(s) {sorted(unknown)} (known: {sorted(names)})")
    return expr


def _limits(table: Mapping[str, Any], n: int, field: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    lo = _vector(_get(table, "q_min", field), n, f"{field}.q_min")
    hi = _vector(_get(table, "q_max", field), n, f"{field}.q_max")
    for i, (a, b) in enumerate(zip(lo, hi)):
        if a > b:
            raise _fail(f"{field}.q_min[{i}]", f"lower limit {a} above upper limit {b}")
    return lo, hi


def _dh(rows: Any, names: Mapping[str, float], field: str) -> tuple[DHRow, ...]:
    if not isinstance(rows, list) or len(rows) != 4:
        raise _fail(field, "expected 4 DH rows")
    return tuple(
        DHRow(
            alpha=_real(_get(r, "alpha", f"{field}[{i}]"), f"{field}[{i}].alpha"),
            a=_length_expr(_get(r, "a", f"{field}[{i}]"), names, f"{field}[{i}].a"),
            d=_length_expr(_get(r, "d", f"{field}[{i}]"), names, f"{field}[{i}].d"),
            theta_offset=_real(_get(r, "theta_offset", f"{field}[{i}]"), f"{field}[{i}].theta_offset"),
        )
        for i, r in enumerate(rows)
    )


def _body(name: str, table: Mapping[str, Any]) -> Body:
    field = f"bodies.{name}"
    frame = _get(table, "frame", field)
    if frame not in BODY_FRAMES:
        raise _fail(f"{field}.frame", f"unknown frame {frame!r} (known: {list(BODY_FRAMES)})")
    mass = _real(_get(table, "mass", field), f"{field}.mass")
    if mass <= 0:
        raise _fail(f"{field}.mass", f"mass must be positive, got {mass}")
    return Body(
        name=name,
        frame=frame,
        mass=mass,
        com=_vector(_get(table, "com", field), 3, f"{field}.com"),  # type: ignore[arg-type]
        inertia=_inertia(_get(table, "inertia", field), f"{field}.inertia"),
    )


def _parse_arms(raw: Mapping[str, Any], distances: Mapping[str, float]) -> dict[str, tuple]:
    arms = _get(raw, "arms", "")
    per_arm = {}
    for arm in ARMS:
        table = _get(arms, arm, "arms")
        lo, hi = _limits(table, 4, f"arms.{arm}")
        per_arm[arm] = (_dh(_get(table, "dh", f"arms.{arm}"), distances, f"arms.{arm}.dh"), lo, hi)
    return per_arm


def _parse_frames(raw: Mapping[str, Any]) -> dict[str, FixedFrame]:
    table = _get(raw, "frames", "")
    frames = {}
    for n in FIXED_FRAMES:
        f = _get(table, n, "frames")
        frames[n] = FixedFrame(
            origin=_vector(_get(f, "origin", f"frames.{n}"), 3, f"frames.{n}.origin"),  # type: ignore[arg-type]
            rotation=_rotation(_get(f, "rotation", f"frames.{n}"), f"frames.{n}.rotation"),
        )
    return frames


def _parse_gravity(raw: Mapping[str, Any], bodies: Mapping[str, Body]) -> tuple[float, tuple[float, ...], tuple[str, ...]]:
    grav = _get(raw, "gravity", "")
    links = tuple(_get(grav, "links", "gravity"))
    if len(links) != 4 or any(l not in bodies for l in links):
        raise _fail("gravity.links", f"expected 4 body names among {sorted(bodies)}, got {list(links)}")
    for frame, link in zip(LINK_FRAMES, links):
        if bodies[link].frame != frame:
            raise _fail("gravity.links", f"body {link!r} is in frame {bodies[link].frame}, expected {frame}")
    direction = _vector(_get(grav, "direction", "gravity"), 3, "gravity.direction")
    if abs(math.sqrt(sum(c * c for c in direction)) - 1.0) > 1e-12:
        raise _fail("gravity.direction", "must be a unit vector")
    return _real(_get(grav, "g", "gravity"), "gravity.g"), direction, links


INERTIA_REFERENCES = ("com", "frame_origin")
INERTIA_PRODUCTS = ("tensor", "integral")


def _parse_inertia_convention(raw: Mapping[str, Any]) -> tuple[str, str]:
    """The optional [inertia] table: (reference, products); absent means ("com", "tensor")."""
    table = raw.get("inertia", {})
    ref = table.get("reference", "com")
    prod = table.get("products", "tensor")
    if ref not in INERTIA_REFERENCES:
        raise _fail("inertia.reference", f"expected one of {INERTIA_REFERENCES}, got {ref!r}")
    if prod not in INERTIA_PRODUCTS:
        raise _fail("inertia.products", f"expected one of {INERTIA_PRODUCTS}, got {prod!r}")
    return ref, prod


def parse_model_data(raw: Mapping[str, Any], data_hash: str = "") -> dict[str, Any]:
    """Validate the raw TOML mapping; return the typed pieces shared by both arms and the left arm.

    Raises ValueError naming the offending field for any missing, mis-shaped or non-finite entry.
    """
    distances = {k: _real(v, f"distances.{k}") for k, v in _get(raw, "distances", "").items()}
    bodies = {n: _body(n, t) for n, t in _get(raw, "bodies", "").items()}
    g, direction, links = _parse_gravity(raw, bodies)
    sensors = _get(raw, "sensors", "")
    signs = _get(sensors, "position_sign", "sensors")
    return {
        "distances": distances,
        "per_arm": _parse_arms(raw, distances),
        "gripper": _limits(_get(raw, "gripper", ""), 2, "gripper"),
        "frames": _parse_frames(raw),
        "bodies": bodies,
        "g": g,
        "direction": direction,
        "links": links,
        "position_sign": {a: _vector(_get(signs, a, "sensors.position_sign"), 4, f"sensors.position_sign.{a}") for a in ARMS},
        "torque_nm_per_unit": _vector(_get(sensors, "torque_nm_per_unit", "sensors"), 4, "sensors.torque_nm_per_unit"),
        "hash": data_hash,
        "inertia_convention": _parse_inertia_convention(raw),
    }


@lru_cache(maxsize=None)
def parsed_file(path: Path = DATA_FILE) -> dict[str, Any]:
    """The validated pieces of the model file at ``path`` (cached per path)."""
    blob = path.read_bytes()
    return parse_model_data(tomllib.loads(blob.decode("utf-8")), hashlib.sha256(blob).hexdigest())


def arm_model(arm: str, p: Mapping[str, Any], frames: Mapping[str, FixedFrame], bodies: Mapping[str, Body]) -> ArmModel:
    dh, lo, hi = p["per_arm"][arm]
    return ArmModel(
        arm=arm,
        distances=MappingProxyType(dict(p["distances"])),
        dh=dh,
        q_min=lo,
        q_max=hi,
        gripper_min=p["gripper"][0],
        gripper_max=p["gripper"][1],
        frames=MappingProxyType(dict(frames)),
        bodies=MappingProxyType(dict(bodies)),
        gravity_g=p["g"],
        gravity_direction=p["direction"],
        gravity_links=p["links"],
        position_sign=p["position_sign"][arm],
        torque_nm_per_unit=p["torque_nm_per_unit"],
        data_hash=p["hash"],
        inertia_reference=p["inertia_convention"][0],
        inertia_products=p["inertia_convention"][1],
    )


def check_arm(arm: str) -> str:
    """Return ``arm`` if it names an arm, else raise ValueError."""
    if arm not in ARMS:
        raise ValueError(f"arm must be one of {ARMS}, got {arm!r}")
    return arm
