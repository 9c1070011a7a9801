"""URDF for ROS/Gazebo, emitted from the model data through templates/urdf/ade_arm.urdf.j2.

One mass model everywhere: the links carry exactly the bodies the firmware's gravity and the
dynamics use (derive.symbolic.inertia.link_bodies: pan, tilt, roll, forearm WITH gripper), with the
inertia about the COM under the model's declared reading (mass.inertia_reference). The two finger
links are massless frames on their revolute joints: their printed mass properties hang on finger
frame orientations the document only draws (mass.finger_frames), and the measured forearm-with-
gripper block already contains them.

Names carry the arm as a prefix (``left_base``, ``left_pan_joint``, ...), so the two arms combine:
``ade_arms.urdf`` mounts both on a common ``body`` link (MOUNT_Y_M, a documented parameter: the
document does not give the mounting). Joint values are the document's DH theta, so URDF forward
kinematics equals derive.where/derive.fk. Geometry: primitives sized from the frame distances,
collision = visual.
"""

from __future__ import annotations

from pathlib import Path

import jinja2
import numpy as np

from derive.model.parse import ARMS, ArmModel
from derive.native.resources import templates_dir
from derive.symbolic.arms import load_model, resolve
from derive.symbolic.inertia import com_tensor, link_bodies

TEMPLATES = templates_dir()
GENERATOR_VERSION = "derive-urdf 2"
#: Mounting of the two arms on the common body frame (ade_arms.urdf): each base frame has the body's
#: orientation, the left one at +MOUNT_Y_M along the body y axis, the right one at -MOUNT_Y_M (the
#: arms are mirror images through the body's x-z plane, which is their sagittal mirror plane,
#: derive.symbolic.mirror). The document gives no mounting: 0.15 m is a stated default.
MOUNT_Y_M = 0.15
#: Radius of the link primitives (m): not in the document; only for display and coarse collision.
LINK_RADIUS_M = 0.025
#: Joint drums: radius and length (m) of the cylinder drawn on each joint axis.
DRUM_RADIUS_M = 0.035
DRUM_LENGTH_M = 0.05
#: Finger bar cross-section (m).
FINGER_BAR_M = 0.012
JOINTS = ("pan", "tilt", "roll", "elbow")
FINGERS = ("finger_upper", "finger_lower")


def _num(x: float) -> str:
    v = float(x) + 0.0
    return "0" if abs(v) < 1e-15 else f"{v:.15g}"


def _rpy(r: np.ndarray) -> tuple[float, float, float]:
    """URDF fixed-axis roll/pitch/yaw with R = Rz(yaw) Ry(pitch) Rx(roll)."""
    pitch = float(np.arctan2(-r[2, 0], np.hypot(r[0, 0], r[1, 0])))
    if np.hypot(r[0, 0], r[1, 0]) < 1e-12:  # gimbal lock: put everything in roll
        return float(np.arctan2(-r[1, 2], r[1, 1])), pitch, 0.0
    return float(np.arctan2(r[2, 1], r[2, 2])), pitch, float(np.arctan2(r[1, 0], r[0, 0]))


def _origin(t: np.ndarray) -> dict[str, str]:
    t = np.where(np.abs(t) < 1e-15, 0.0, t)
    return {"xyz": " ".join(_num(v) for v in t[:3, 3]), "rpy": " ".join(_num(v) for v in _rpy(t[:3, :3]))}


def dh_origin(model: ArmModel, i: int) -> np.ndarray:
    """Constant part of DH row i: RotX(alpha) TransX(a) RotZ(theta_offset) TransZ(d) (4x4, m)."""
    row = model.dh[i]
    a, d = row.a.evaluate(model.distances), row.d.evaluate(model.distances)
    ca, sa = np.cos(row.alpha), np.sin(row.alpha)
    ct, st = np.cos(row.theta_offset), np.sin(row.theta_offset)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])


def fixed_transform(model: ArmModel, name: str) -> np.ndarray:
    """4_XT of a frame fixed to link 4 (4x4, m)."""
    f = model.frames[name]
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = f.rotation, f.origin
    return t


def _inertial(model: ArmModel, name: str) -> dict[str, str]:
    body = model.bodies[name]
    i = com_tensor(model, name)
    return {
        "body": name, "xyz": " ".join(_num(v) for v in body.com), "mass": _num(body.mass),
        "ixx": _num(i[0, 0]), "ixy": _num(i[0, 1]), "ixz": _num(i[0, 2]),
        "iyy": _num(i[1, 1]), "iyz": _num(i[1, 2]), "izz": _num(i[2, 2]),
    }


def _cylinder(p0: np.ndarray, p1: np.ndarray, radius: float) -> dict[str, str]:
    """A cylinder from p0 to p1 (link frame, m): URDF cylinders lie along their own z axis."""
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    z = axis / length
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = np.column_stack([x, np.cross(z, x), z]), (p0 + p1) / 2
    return {**_origin(t), "shape": f'<cylinder radius="{_num(radius)}" length="{_num(length)}"/>'}


def _drum() -> dict[str, str]:
    """The joint drum: a cylinder on the link's own z axis (its joint axis), centred on the origin."""
    return {"xyz": "0 0 0", "rpy": "0 0 0",
            "shape": f'<cylinder radius="{_num(DRUM_RADIUS_M)}" length="{_num(DRUM_LENGTH_M)}"/>'}


def link_geometry(model: ArmModel) -> dict[str, list[dict[str, str]]]:
    """Primitives per link (name without prefix), sized from the frame distances: a drum on every
    joint axis, a cylinder from each DH origin to the next (to the tool origin for link 4), the base's
    column down to the shoulder's COM depth, a bar along each finger to the tool plane."""
    zero = np.zeros(3)
    nxt = [dh_origin(model, i + 1)[:3, 3] for i in range(3)] + [fixed_transform(model, "tool")[:3, 3]]
    base_depth = np.array([0.0, 0.0, 2.0 * model.bodies["shoulder_fixed"].com[2]])
    geo: dict[str, list[dict[str, str]]] = {"base": [_cylinder(zero, base_depth, DRUM_RADIUS_M)]}
    for i in range(4):
        parts = [_drum()]
        if np.linalg.norm(nxt[i]) > 1e-3:
            parts.append(_cylinder(zero, nxt[i], LINK_RADIUS_M))
        geo[f"link{i + 1}"] = parts
    tool_y = fixed_transform(model, "tool")[1, 3]
    for f in FINGERS:
        length = tool_y - model.frames[f].origin[1]  # finger origin to the tool plane, along y_4 = x_finger
        geo[f] = [{"xyz": f"{_num(length / 2)} 0 0", "rpy": "0 0 0",
                   "shape": f'<box size="{_num(length)} {_num(FINGER_BAR_M)} {_num(FINGER_BAR_M)}"/>'}]
    geo["tool"] = []
    return geo


def arm_elements(model: ArmModel, prefix: str) -> tuple[list[dict], list[dict]]:
    """(links, joints) of one arm, every name prefixed with ``prefix``."""
    geo = link_geometry(model)
    names = ["base"] + [f"link{i + 1}" for i in range(4)]
    bodies = ["shoulder_fixed", *link_bodies(model)]
    links = [{"name": prefix + n, "inertial": _inertial(model, b), "geometry": geo[n]} for n, b in zip(names, bodies)]
    links += [{"name": prefix + n, "inertial": None, "geometry": geo[n]} for n in (*FINGERS, "tool")]
    joints = [
        {"name": f"{prefix}{JOINTS[i]}_joint", "type": "revolute", "parent": prefix + names[i], "child": prefix + names[i + 1],
         **_origin(dh_origin(model, i)), "lower": _num(model.q_min[i]), "upper": _num(model.q_max[i]),
         "effort": _num(model.effort_max[i]), "velocity": _num(model.velocity_max[i])}
        for i in range(4)
    ]
    for k, finger in enumerate(FINGERS):
        joints.append({"name": f"{prefix}{finger}_joint", "type": "revolute", "parent": prefix + "link4",
                       "child": prefix + finger, **_origin(fixed_transform(model, finger)),
                       "lower": _num(model.gripper_min[k]), "upper": _num(model.gripper_max[k]),
                       "effort": _num(model.gripper_effort_max), "velocity": _num(model.gripper_velocity_max)})
    joints.append({"name": f"{prefix}tool_joint", "type": "fixed", "parent": prefix + "link4", "child": prefix + "tool",
                   **_origin(fixed_transform(model, "tool"))})
    return links, joints


def _banner(models: list[ArmModel]) -> str:
    hashes = ", ".join(sorted({m.data_hash for m in models}))
    return f"Generated by {GENERATOR_VERSION} from model data sha256 {hashes}. Do not edit."


def urdf_context(model: ArmModel) -> dict:
    """Links and joints of one arm (prefix ``<arm>_``) for the template."""
    links, joints = arm_elements(model, f"{model.arm}_")
    return {"robot": f"ade_{model.arm}_arm", "arms": model.arm, "links": links, "joints": joints, "banner": _banner([model]),
            "placeholder": model.actuator_placeholder, "mount": None}


def both_context(mount_y_m: float = MOUNT_Y_M, model_path: str | Path | None = None) -> dict:
    """Both arms on a common ``body`` link: fixed joints body -> <arm>_base at (0, +-mount_y_m, 0)."""
    models = [load_model(a, model_path) for a in ARMS]
    links: list[dict] = [{"name": "body", "inertial": None, "geometry": []}]
    joints: list[dict] = []
    for m, sign in zip(models, (1.0, -1.0)):
        l, j = arm_elements(m, f"{m.arm}_")
        t = np.eye(4)
        t[1, 3] = sign * mount_y_m
        joints.append({"name": f"{m.arm}_mount_joint", "type": "fixed", "parent": "body", "child": f"{m.arm}_base", **_origin(t)})
        links += l
        joints += j
    return {"robot": "ade_arms", "arms": "left and right", "links": links, "joints": joints, "banner": _banner(models),
            "placeholder": any(m.actuator_placeholder for m in models), "mount": _num(mount_y_m)}


def _render(context: dict) -> str:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), undefined=jinja2.StrictUndefined, keep_trailing_newline=True)
    return env.get_template("urdf/ade_arm.urdf.j2").render(**context)


def render_urdf(arm: str | ArmModel) -> str:
    """The URDF of one arm (names prefixed ``<arm>_``)."""
    return _render(urdf_context(resolve(arm)))


def render_both(mount_y_m: float = MOUNT_Y_M, model_path: str | Path | None = None) -> str:
    """The URDF of both arms (of the model file ``model_path``, default the shipped data) on the
    common body frame."""
    if not np.isfinite(mount_y_m) or mount_y_m < 0:
        raise ValueError(f"mount_y_m must be finite and >= 0, got {mount_y_m!r}")
    return _render(both_context(mount_y_m, model_path))


URDF_FILES = ("ade_left.urdf", "ade_right.urdf", "ade_arms.urdf")


def urdf_texts(model_path: str | Path | None = None) -> dict[str, str]:
    """File name -> URDF text, for generated/urdf and the ROS package, for the model file
    ``model_path`` (default: the shipped model data)."""
    left, right = (load_model(a, model_path) for a in ARMS)
    return {"ade_left.urdf": render_urdf(left), "ade_right.urdf": render_urdf(right),
            "ade_arms.urdf": render_both(model_path=model_path)}


def write_urdf(root: Path, model_path: str | Path | None = None) -> list[Path]:
    """Write urdf/ade_{left,right,arms}.urdf under ``root`` for the model file ``model_path``."""
    out = Path(root) / "urdf"
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, text in urdf_texts(model_path).items():
        p = out / name
        p.write_text(text, encoding="utf-8")
        paths.append(p)
    return paths
