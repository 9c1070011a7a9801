"""The ADE arm model data: loading, validation and the immutable objects the rest of the toolkit reads.

Everything here is plain numbers from ``data/model.toml`` (or another file of the same schema,
docs/model-file.md). The right arm's tool/finger frames and mass properties are not in the file:
``derive.load_model`` (derive.symbolic.arms) derives them from the left arm by the sagittal mirror.
This layer imports nothing of the derivation, and no SymPy: the DH length strings are parsed by the
grammar of derive.model.expr, never evaluated as code.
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

from derive.model import checks as ck
from derive.model.expr import LengthExpr, evaluate_length, parse_length

DATA_FILE = Path(__file__).resolve().parent / "data" / "model.toml"
ARMS = ("left", "right")
LINK_FRAMES = ("1", "2", "3", "4")
FIXED_FRAMES = ("tool", "finger_upper", "finger_lower")
BODY_FRAMES = ("0",) + LINK_FRAMES + FIXED_FRAMES
#: The value of the file's top-level ``schema`` key that this code reads.
SCHEMA = "ade-arm-model/1"
#: The named lengths of [distances], the only names a DH expression may use.
DISTANCE_NAMES = ("d2", "d3", "a3", "d4")
#: The bodies of [bodies]: the links (URDF, gravity), the fingers and the document's two checks.
BODY_NAMES = ("shoulder_fixed", "pan", "tilt", "roll", "forearm", "forearm_with_gripper", "finger_lower",
              "finger_upper", "gripper_block")
TOP_LEVEL = ("schema", "distances", "arms", "gripper", "frames", "bodies", "inertia", "gravity", "sensors")
#: Optional top-level tables.
OPTIONAL_TOP_LEVEL = ("actuators",)
_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")

Vec3 = tuple[float, float, float]
Mat3 = tuple[Vec3, Vec3, Vec3]


@dataclass(frozen=True)
class DHRow:
    """One modified-DH row: T(i-1 -> i) = RotX(alpha) TransX(a) RotZ(theta_offset + q_i) TransZ(d).

    ``a`` and ``d`` are length expressions over the named distances (d2, d3, a3, d4), derive.model.expr:
    ``row.a.evaluate(model.distances)`` gives metres; derive.symbolic.dh turns them into SymPy.
    Angles in rad.
    """

    alpha: float
    a: LengthExpr
    d: LengthExpr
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


@dataclass(frozen=True, eq=False, repr=False)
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
    #: q = position_sign * sensor + position_offset (rad); 0 by default (a stated assumption).
    position_offset: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    #: holding torque tau = torque_sign * torque_nm_per_unit * (raw - torque_offset_units) (N*m).
    torque_sign: tuple[float, float, float, float] = (1.0, 1.0, 1.0, 1.0)
    torque_offset_units: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    #: How Body.inertia (as printed) is read: about "com" or "frame_origin"; printed products are the
    #: tensor's entries ("tensor") or +integral(x y dm) ("integral"). derive.symbolic.inertia applies it.
    inertia_reference: str = "frame_origin"
    inertia_products: str = "integral"
    #: Actuator limits per joint (magnitudes, both directions): effort N*m, velocity rad/s,
    #: acceleration rad/s^2, jerk rad/s^3; the fingers' effort and velocity. ``actuator_placeholder``:
    #: the numbers are placeholders (the document gives no motor data), not the motors' ratings.
    effort_max: tuple[float, float, float, float] = (30.0, 30.0, 30.0, 30.0)
    velocity_max: tuple[float, float, float, float] = (2.0, 2.0, 2.0, 2.0)
    acceleration_max: tuple[float, float, float, float] = (10.0, 10.0, 10.0, 10.0)
    jerk_max: tuple[float, float, float, float] = (100.0, 100.0, 100.0, 100.0)
    gripper_effort_max: float = 1.0
    gripper_velocity_max: float = 2.0
    actuator_placeholder: bool = True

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

    @cached_property
    def structure(self) -> tuple:
        """What the symbolic derivation depends on: the arm, the DH rows (angles and length formulas),
        the fixed frames' rotations and the gravity direction. Not the numbers (lengths, masses,
        COMs, g), which stay symbols in the expressions (derive.symbolic.symbols)."""
        rotations = tuple(sorted((n, f.rotation) for n, f in self.frames.items()))
        return (self.arm, self.dh, rotations, self.gravity_direction)

    @cached_property
    def _hash(self) -> int:
        return hash(self.key)

    def __hash__(self) -> int:
        return self._hash

    def __repr__(self) -> str:
        return f"ArmModel(arm={self.arm!r}, data sha256 {self.data_hash[:12] or '(none)'}, content hash {self._hash:#x})"

    def __eq__(self, other: object) -> bool:
        return self is other or (isinstance(other, ArmModel) and self._hash == other._hash and self.key == other.key)


def _length_expr(text: Any, distances: Mapping[str, float], field: str) -> LengthExpr:
    """A DH length: parsed by the grammar, evaluated once for the range check (m)."""
    expr = parse_length(text, distances.keys(), field)
    ck.length(evaluate_length(expr, distances, field), field)
    return expr


def _limits(t: Mapping[str, Any], n: int, field: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """(q_min, q_max) of an already key-checked table ``t`` (rad), checked by derive.model.checks.limits."""
    lo = ck.vector(t["q_min"], n, f"{field}.q_min")
    hi = ck.vector(t["q_max"], n, f"{field}.q_max")
    ck.limits(lo, hi, field)
    return lo, hi


def _dh_row(row: Any, distances: Mapping[str, float], field: str) -> DHRow:
    r = ck.table(row, field, ("alpha", "a", "d", "theta_offset"))
    return DHRow(
        alpha=ck.angle(r["alpha"], f"{field}.alpha"),
        a=_length_expr(r["a"], distances, f"{field}.a"),
        d=_length_expr(r["d"], distances, f"{field}.d"),
        theta_offset=ck.angle(r["theta_offset"], f"{field}.theta_offset"),
    )


def _dh(rows: Any, distances: Mapping[str, float], field: str) -> tuple[DHRow, ...]:
    if not isinstance(rows, list) or len(rows) != 4:
        raise ck.fail(field, "expected 4 DH rows")
    return tuple(_dh_row(r, distances, f"{field}[{i}]") for i, r in enumerate(rows))


def _printed(i: Mapping[str, float]) -> tuple[tuple[float, float, float], ...]:
    """The six printed inertia numbers as a symmetric 3x3 matrix (kg*m^2), as printed."""
    return ((i["ixx"], i["ixy"], i["ixz"]), (i["ixy"], i["iyy"], i["iyz"]), (i["ixz"], i["iyz"], i["izz"]))


def _body(name: str, table: Any) -> Body:
    field = f"bodies.{name}"
    t = ck.table(table, field, ("frame", "mass", "com", "inertia"))
    frame = t["frame"]
    if frame not in BODY_FRAMES:
        raise ck.fail(f"{field}.frame", f"unknown frame {frame!r} (known: {list(BODY_FRAMES)})")
    mass = ck.mass(t["mass"], f"{field}.mass")
    raw_i = ck.table(t["inertia"], f"{field}.inertia", _INERTIA_KEYS)
    components = {k: ck.real(raw_i[k], f"{field}.inertia.{k}") for k in _INERTIA_KEYS}
    return Body(
        name=name,
        frame=frame,
        mass=mass,
        com=ck.vector(t["com"], 3, f"{field}.com", ck.length),  # type: ignore[arg-type]
        inertia=_printed(components),
    )


def _parse_arms(raw: Mapping[str, Any], distances: Mapping[str, float]) -> dict[str, tuple]:
    arms = ck.table(raw["arms"], "arms", ARMS)
    per_arm = {}
    for arm in ARMS:
        field = f"arms.{arm}"
        table = ck.table(arms[arm], field, ("dh", "q_min", "q_max"))
        lo, hi = _limits(table, 4, field)
        per_arm[arm] = (_dh(table["dh"], distances, f"{field}.dh"), lo, hi)
    return per_arm


def _parse_frames(raw: Mapping[str, Any]) -> dict[str, FixedFrame]:
    table = ck.table(raw["frames"], "frames", FIXED_FRAMES)
    frames = {}
    for n in FIXED_FRAMES:
        f = ck.table(table[n], f"frames.{n}", ("origin", "rotation"))
        frames[n] = FixedFrame(
            origin=ck.vector(f["origin"], 3, f"frames.{n}.origin", ck.length),  # type: ignore[arg-type]
            rotation=ck.rotation(f["rotation"], f"frames.{n}.rotation"),
        )
    return frames


def _parse_gravity(raw: Mapping[str, Any], bodies: Mapping[str, Body]) -> tuple[float, tuple[float, ...], tuple[str, ...]]:
    grav = ck.table(raw["gravity"], "gravity", ("g", "direction", "links"))
    links = grav["links"]
    if not isinstance(links, list) or len(links) != 4 or any(not isinstance(l, str) or l not in bodies for l in links):
        raise ck.fail("gravity.links", f"expected 4 body names among {sorted(bodies)}, got {links!r}")
    for frame, link in zip(LINK_FRAMES, links):
        if bodies[link].frame != frame:
            raise ck.fail("gravity.links", f"body {link!r} is in frame {bodies[link].frame}, expected {frame}")
    direction = ck.vector(grav["direction"], 3, "gravity.direction")
    if abs(math.sqrt(sum(c * c for c in direction)) - 1.0) > 1e-12:
        raise ck.fail("gravity.direction", "must be a unit vector")
    return ck.gravity_g(grav["g"], "gravity.g"), direction, tuple(links)


def _sign(value: Any, field: str) -> float:
    x = ck.real(value, field)
    if x not in (1.0, -1.0):
        raise ck.fail(field, f"a sensor sign is 1 or -1, got {value!r}")
    return x


def _torque_scale(value: Any, field: str) -> float:
    x = ck.real(value, field)
    if x <= 0:
        raise ck.fail(field, f"must be positive (the sign is in torque_sign), got {value!r}")
    return ck.bounded(x, field, ck.MIN_TORQUE_NM_PER_UNIT, ck.MAX_TORQUE_NM_PER_UNIT, "N*m/unit")


def _torque_offsets(offsets: Mapping[str, tuple[float, ...]], scale: tuple[float, ...]) -> None:
    """Each offset, as a torque (offset units times the scale), within +-MAX_SENSOR_TORQUE_NM."""
    for arm, values in offsets.items():
        for i, (u, k) in enumerate(zip(values, scale)):
            if abs(u * k) > ck.MAX_SENSOR_TORQUE_NM:
                raise ck.fail(f"sensors.torque_offset_units.{arm}[{i}]",
                              f"{u!r} units are {u * k:.3g} N*m with the scale {k!r} N*m/unit, beyond the "
                              f"accepted +-{ck.MAX_SENSOR_TORQUE_NM:g} N*m")


def _per_arm(sensors: Mapping[str, Any], key: str, item: Any, default: float | None = None) -> dict[str, tuple[float, ...]]:
    """``[sensors.<key>]``: a 4-vector per arm, each entry checked by ``item``; all ``default`` when
    the file omits the table (an optional key)."""
    if key not in sensors and default is not None:
        return {a: (default,) * 4 for a in ARMS}
    per = ck.table(sensors[key], f"sensors.{key}", ARMS)
    return {a: ck.vector(per[a], 4, f"sensors.{key}.{a}", item) for a in ARMS}


def _parse_sensors(raw: Mapping[str, Any]) -> dict[str, Any]:
    """The [sensors] table: position signs (and offsets, rad, default 0) per arm, the torque scale
    (N*m per unit, shared), torque signs (default +1) and offsets (sensor units, default 0) per arm."""
    sensors = ck.table(raw["sensors"], "sensors", ("position_sign", "torque_nm_per_unit"),
                       ("position_offset", "torque_sign", "torque_offset_units"))
    scale = ck.vector(sensors["torque_nm_per_unit"], 4, "sensors.torque_nm_per_unit", _torque_scale)
    offsets = _per_arm(sensors, "torque_offset_units", ck.real, 0.0)
    _torque_offsets(offsets, scale)
    return {
        "position_sign": _per_arm(sensors, "position_sign", _sign),
        "position_offset": _per_arm(sensors, "position_offset", ck.angle, 0.0),
        "torque_nm_per_unit": scale,
        "torque_sign": _per_arm(sensors, "torque_sign", _sign, 1.0),
        "torque_offset_units": offsets,
    }


def _check_schema(raw: Any) -> None:
    if not isinstance(raw, Mapping):
        raise ck.fail("(top level)", "expected a table")
    if "schema" not in raw:
        raise ck.fail("schema", f"missing field: the file must start with schema = \"{SCHEMA}\"")
    if raw["schema"] != SCHEMA:
        raise ck.fail("schema", f"unknown schema {raw['schema']!r}; this toolkit reads {SCHEMA!r}")


INERTIA_REFERENCES = ("com", "frame_origin")
INERTIA_PRODUCTS = ("tensor", "integral")


def _parse_inertia_convention(raw: Mapping[str, Any]) -> tuple[str, str]:
    """The [inertia] table: (reference, products), both required: how the printed tensors are read is
    physics, and a default would read a user's numbers wrongly without a word."""
    table = ck.table(raw["inertia"], "inertia", ("reference", "products"))
    ref, prod = table["reference"], table["products"]
    if ref not in INERTIA_REFERENCES:
        raise ck.fail("inertia.reference", f"expected one of {INERTIA_REFERENCES}, got {ref!r}")
    if prod not in INERTIA_PRODUCTS:
        raise ck.fail("inertia.products", f"expected one of {INERTIA_PRODUCTS}, got {prod!r}")
    return ref, prod


#: [actuators] when the file has none: PLACEHOLDERS (the document gives no motor data), marked as such
#: in every emitted file. Per joint: effort N*m, velocity rad/s, acceleration rad/s^2, jerk rad/s^3.
ACTUATOR_PLACEHOLDERS = {"effort_nm": (30.0,) * 4, "velocity_rad_s": (2.0,) * 4,
                         "acceleration_rad_s2": (10.0,) * 4, "jerk_rad_s3": (100.0,) * 4,
                         "gripper_effort_nm": 1.0, "gripper_velocity_rad_s": 2.0}
_ACTUATOR_VECTORS = ("effort_nm", "velocity_rad_s", "acceleration_rad_s2", "jerk_rad_s3")
#: Largest accepted actuator limit of each kind (a unit slip guard, like MAX_LENGTH_M).
MAX_ACTUATOR = {"effort_nm": 1e4, "velocity_rad_s": 1e3, "acceleration_rad_s2": 1e5, "jerk_rad_s3": 1e7,
                "gripper_effort_nm": 1e4, "gripper_velocity_rad_s": 1e3}


def _actuator_limit(value: Any, field: str, key: str) -> float:
    x = ck.real(value, field)
    if not 0.0 < x <= MAX_ACTUATOR[key]:
        raise ck.fail(field, f"an actuator limit is > 0 and <= {MAX_ACTUATOR[key]:g}, got {value!r}")
    return x


def _parse_actuators(raw: Mapping[str, Any]) -> dict[str, Any]:
    """The optional [actuators] table: per-joint limits (both arms: they are magnitudes, which the
    mirror keeps) and ``placeholder`` (required in the table: does it hold the motors' ratings?).
    Absent: ACTUATOR_PLACEHOLDERS, placeholder = true."""
    if "actuators" not in raw:
        return {**ACTUATOR_PLACEHOLDERS, "placeholder": True}
    t = ck.table(raw["actuators"], "actuators", ("placeholder", *ACTUATOR_PLACEHOLDERS))
    if not isinstance(t["placeholder"], bool):
        raise ck.fail("actuators.placeholder", f"expected true or false, got {t['placeholder']!r}")
    out: dict[str, Any] = {"placeholder": t["placeholder"]}
    for key in ACTUATOR_PLACEHOLDERS:
        field = f"actuators.{key}"
        if key in _ACTUATOR_VECTORS:
            out[key] = ck.vector(t[key], 4, field, lambda v, f, k=key: _actuator_limit(v, f, k))
        else:
            out[key] = _actuator_limit(t[key], field, key)
    return out


def _check_inertias(bodies: Mapping[str, Body], convention: tuple[str, str]) -> None:
    """Each body's tensor about its COM, as the declared [inertia] reading gives it, must be physically
    consistent (derive.model.checks.inertia). The printed numbers themselves are kept as printed:
    the verification weighs every reading of them."""
    ref, prod = convention
    for name, b in bodies.items():
        t = [list(row) for row in b.inertia]
        if prod == "integral":  # a printed product is +integral(xy dm): the tensor entry is its negative
            t = [[v if r == c else -v for c, v in enumerate(row)] for r, row in enumerate(t)]
        if ref == "frame_origin":  # parallel axis: I_com = I_origin - m (|c|^2 E - c c^T)
            c = b.com
            cc = sum(x * x for x in c)
            t = [[t[r][k] - b.mass * ((cc if r == k else 0.0) - c[r] * c[k]) for k in range(3)] for r in range(3)]
        comp = dict(zip(_INERTIA_KEYS, (t[0][0], t[0][1], t[0][2], t[1][1], t[1][2], t[2][2])))
        try:
            ck.inertia(comp, b.mass, f"bodies.{name}.inertia")
        except ValueError as exc:
            raise ValueError(f"{exc} (the tensor about the COM, as the [inertia] table reads the printed numbers)") from None


def parse_model_data(raw: Mapping[str, Any], data_hash: str = "") -> dict[str, Any]:
    """Validate the raw TOML mapping; return the typed pieces shared by both arms and the left arm.

    Raises ``ValueError("model data: <field>: ...")`` for a missing, unknown, mis-shaped, non-finite,
    out-of-range or physically inconsistent entry (docs/model-file.md lists the rules).
    """
    _check_schema(raw)
    ck.table(raw, "", TOP_LEVEL, OPTIONAL_TOP_LEVEL)
    table = ck.table(raw["distances"], "distances", DISTANCE_NAMES)
    distances = {k: ck.length(table[k], f"distances.{k}") for k in DISTANCE_NAMES}
    bodies_table = ck.table(raw["bodies"], "bodies", BODY_NAMES)
    bodies = {n: _body(n, bodies_table[n]) for n in BODY_NAMES}
    convention = _parse_inertia_convention(raw)
    _check_inertias(bodies, convention)
    g, direction, links = _parse_gravity(raw, bodies)
    return {
        "distances": distances,
        "per_arm": _parse_arms(raw, distances),
        "gripper": _limits(ck.table(raw["gripper"], "gripper", ("q_min", "q_max")), 2, "gripper"),
        "frames": _parse_frames(raw),
        "bodies": bodies,
        "g": g,
        "direction": direction,
        "links": links,
        **_parse_sensors(raw),
        "actuators": _parse_actuators(raw),
        "hash": data_hash,
        "inertia_convention": convention,
    }


@lru_cache(maxsize=16)
def parse_blob(blob: bytes) -> dict[str, Any]:
    """The validated pieces of a model file's bytes (cached by content; callers must not mutate)."""
    try:
        raw = tomllib.loads(blob.decode("utf-8-sig"))  # a UTF-8 byte-order mark is accepted
    except UnicodeDecodeError as exc:
        raise ck.fail("(file)", f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except tomllib.TOMLDecodeError as exc:
        raise ck.fail("(file)", f"invalid TOML: {exc}") from None
    except ValueError as exc:  # e.g. an integer of more digits than Python converts (sys.get_int_max_str_digits)
        raise ck.fail("(file)", f"invalid TOML: {str(exc).split(';')[0]}") from None
    return parse_model_data(raw, hashlib.sha256(blob).hexdigest())


def parsed_file(path: Path = DATA_FILE) -> dict[str, Any]:
    """The validated pieces of the model file at ``path``, read now (a changed file is re-parsed).
    A missing or unreadable file raises OSError."""
    return parse_blob(Path(path).read_bytes())


def arm_model(arm: str, p: Mapping[str, Any], frames: Mapping[str, FixedFrame], bodies: Mapping[str, Body]) -> ArmModel:
    """The ArmModel of ``arm`` from the validated pieces ``p`` (parse_model_data), with the given
    link-4 frames and bodies (the file's for the left arm; the mirror supplies the right arm's)."""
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
        position_offset=p["position_offset"][arm],
        torque_sign=p["torque_sign"][arm],
        torque_offset_units=p["torque_offset_units"][arm],
        inertia_reference=p["inertia_convention"][0],
        inertia_products=p["inertia_convention"][1],
        effort_max=p["actuators"]["effort_nm"],
        velocity_max=p["actuators"]["velocity_rad_s"],
        acceleration_max=p["actuators"]["acceleration_rad_s2"],
        jerk_max=p["actuators"]["jerk_rad_s3"],
        gripper_effort_max=p["actuators"]["gripper_effort_nm"],
        gripper_velocity_max=p["actuators"]["gripper_velocity_rad_s"],
        actuator_placeholder=p["actuators"]["placeholder"],
    )


def check_arm(arm: str) -> str:
    """Return ``arm`` if it names an arm, else raise ValueError."""
    if arm not in ARMS:
        raise ValueError(f"arm must be one of {ARMS}, got {arm!r}")
    return arm
