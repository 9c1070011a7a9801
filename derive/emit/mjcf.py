"""MuJoCo models (MJCF) of the arms, emitted from the model data through templates/mujoco/ade_arm.xml.j2.

Why not MuJoCo's URDF import: it forces ``fusestatic`` and ``discardvisual`` and creates no actuators,
and a link without an inertial gets one computed from its geoms (the massless finger links of the
URDF come out at 7.2 g each). The MJCF is written directly instead, with the same numbers as the URDF
(derive.emit.urdf: DH origins, frames fixed to link 4, geometry):

* **One mass model**, the C dynamics' one (derive.symbolic.inertia.link_bodies): the links carry pan,
  tilt, roll and forearm WITH gripper, inertias about the COM under the model's declared reading. Every
  body has an explicit ``<inertial>``; ``inertiafromgeom="false"`` and no ``balanceinertia``, so nothing
  is computed from the geoms and an inertia error shows instead of being patched.
* **Fingers**: bodies welded to link 4 at the closed gripper (opening 0), massless and without joints.
  The measured forearm-with-gripper block already contains their mass, as in the C model, which has
  no finger joints (4 degrees of freedom; the gripper is not part of the arm's dynamics).
* **Payload**: a body ``<arm>_payload`` at the tool origin, 0 kg in the file: a point mass, the C
  model's ``payload_kg``; a simulation sets ``model.body_mass`` of it at run time (derive.sim).
* **Tool**: a body at the tool frame (origin and rotation of the model's ``frames.tool``) with a site
  ``<arm>_tool``: its pose is ade_where's.
* **Actuators**: one ``motor`` per joint (gear 1: the control is the joint torque, N*m, the toolkit's
  holding-torque sign), ``ctrlrange`` = +-the model's effort limit (placeholders while the model file
  says so). **Sensors**: jointpos and jointvel per joint, framepos of the tool site (no actuator-force
  sensor: it is an acceleration-stage sensor, which would make every step compute the constraint forces'
  RNE; the applied torque is MjData.actuator_force).
* **Joints**: hinges about the DH z axis, q = the document's theta; limits from the model; no damping,
  armature or friction (the document gives none). Gravity: the model's. Time step 1 ms, ``implicitfast``.
* Geoms are for display only: ``contype = conaffinity = 0``, the contact flag off (MuJoCo skips collision
  detection altogether: no collision is modelled, not even between the two arms) and no mass.

Right arm: the model of ``load_model("right")``, i.e. the mirror of the left one's measured data, as
everywhere else. ``ade_arms.xml`` mounts both on a ``body`` as ade_arms.urdf does (derive.emit.urdf.MOUNT_Y_M).
"""

from __future__ import annotations

from pathlib import Path

import jinja2
import numpy as np

from derive.emit.urdf import (DRUM_LENGTH_M, DRUM_RADIUS_M, FINGER_BAR_M, FINGERS, JOINTS, LINK_RADIUS_M, MOUNT_Y_M,
                              _num, dh_origin, fixed_transform)
from derive.model.parse import ARMS, ArmModel
from derive.native.resources import templates_dir
from derive.symbolic.arms import load_model, resolve
from derive.symbolic.inertia import com_tensor, link_bodies

GENERATOR_VERSION = "derive-mjcf 1"
MJCF_FILES = ("ade_left.xml", "ade_right.xml", "ade_arms.xml")
#: Control and simulation period (s): the controller's 1 kHz.
TIMESTEP_S = 0.001
RGBA = {"left": "0.25 0.45 0.8 1", "right": "0.8 0.4 0.25 1", "finger": "0.3 0.3 0.3 1"}


def _vec(v) -> str:
    return " ".join(_num(x) for x in v)


def _exact(v) -> str:
    """Numbers read from the model file unchanged (limits): every digit, so the file holds the same double."""
    return " ".join(repr(float(x) + 0.0) for x in v)


def _frame(t: np.ndarray) -> dict[str, str | None]:
    """pos and xyaxes (None for the identity) of a 4x4 transform: the child's axes in the parent."""
    r = np.where(np.abs(t[:3, :3]) < 1e-15, 0.0, t[:3, :3])
    axes = None if np.array_equal(r, np.eye(3)) else _vec([*r[:, 0], *r[:, 1]])
    return {"pos": _vec(t[:3, 3]), "xyaxes": axes}


def _inertial(model: ArmModel, name: str) -> dict[str, str]:
    body = model.bodies[name]
    i = com_tensor(model, name)
    return {"body": name, "pos": _vec(body.com), "mass": _num(body.mass),
            "fullinertia": _vec([i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]])}


def _cylinder(p0: np.ndarray, p1: np.ndarray, radius: float) -> str:
    return f'type="cylinder" fromto="{_vec([*p0, *p1])}" size="{_num(radius)}"'


def _geoms(model: ArmModel) -> dict[str, list[str]]:
    """The URDF's primitives (derive.emit.urdf.link_geometry) as MJCF geom attributes, per body."""
    zero = np.zeros(3)
    nxt = [dh_origin(model, i + 1)[:3, 3] for i in range(3)] + [fixed_transform(model, "tool")[:3, 3]]
    drum = f'type="cylinder" size="{_num(DRUM_RADIUS_M)} {_num(DRUM_LENGTH_M / 2)}"'
    geo = {"base": [_cylinder(zero, np.array([0.0, 0.0, 2.0 * model.bodies["shoulder_fixed"].com[2]]), DRUM_RADIUS_M)]}
    for i in range(4):
        geo[f"link{i + 1}"] = [drum] + ([_cylinder(zero, nxt[i], LINK_RADIUS_M)] if np.linalg.norm(nxt[i]) > 1e-3 else [])
    tool_y = fixed_transform(model, "tool")[1, 3]
    for f in FINGERS:
        length = tool_y - model.frames[f].origin[1]
        geo[f] = [f'type="box" pos="{_num(length / 2)} 0 0" size="{_num(length / 2)} {_num(FINGER_BAR_M / 2)} '
                  f'{_num(FINGER_BAR_M / 2)}" rgba="{RGBA["finger"]}"']
    return geo


MASSLESS = {"pos": "0 0 0", "mass": "0", "fullinertia": None, "body": None}


def arm_tree(model: ArmModel, base: np.ndarray | None = None) -> dict:
    """The body tree of one arm (names prefixed ``<arm>_``), its base at ``base`` (4x4, default identity)."""
    p = f"{model.arm}_"
    geo = _geoms(model)
    bodies = link_bodies(model)
    tool = {"name": p + "tool", **_frame(fixed_transform(model, "tool")), "joint": None, "inertial": MASSLESS,
            "geoms": [], "site": p + "tool",
            "children": [{"name": p + "payload", "pos": "0 0 0", "xyaxes": None, "joint": None, "inertial": MASSLESS,
                          "geoms": [], "site": None, "children": []}]}
    fingers = [{"name": p + f, **_frame(fixed_transform(model, f)), "joint": None, "inertial": MASSLESS,
                "geoms": geo[f], "site": None, "children": []} for f in FINGERS]
    child: list[dict] = [tool, *fingers]
    for i in reversed(range(4)):
        node = {"name": f"{p}link{i + 1}", **_frame(dh_origin(model, i)),
                "joint": {"name": f"{p}{JOINTS[i]}_joint", "range": _exact([model.q_min[i], model.q_max[i]])},
                "inertial": _inertial(model, bodies[i]), "geoms": geo[f"link{i + 1}"], "site": None, "children": child}
        child = [node]
    return {"name": p + "base", "childclass": model.arm, **_frame(np.eye(4) if base is None else base), "joint": None,
            "inertial": _inertial(model, "shoulder_fixed"), "geoms": geo["base"], "site": None, "children": child}


def _arm_parts(model: ArmModel) -> dict:
    p = f"{model.arm}_"
    joints = [f"{p}{j}_joint" for j in JOINTS]
    return {"arm": model.arm, "rgba": RGBA[model.arm],
            "actuators": [{"name": f"{p}{j}", "joint": jn, "range": _exact([-model.effort_max[i], model.effort_max[i]])}
                          for i, (j, jn) in enumerate(zip(JOINTS, joints))],
            "sensors": [{"name": f"{p}{j}", "joint": jn} for j, jn in zip(JOINTS, joints)], "site": p + "tool"}


def _banner(models: list[ArmModel]) -> str:
    hashes = ", ".join(sorted({m.data_hash for m in models}))
    return f"Generated by {GENERATOR_VERSION} from model data sha256 {hashes}. Do not edit."


def _gravity(model: ArmModel) -> str:
    return _vec(model.gravity_g * np.asarray(model.gravity_direction, dtype=float))


def context(models: list[ArmModel], name: str, mount_y_m: float | None = None) -> dict:
    """Template context: one arm at the world origin, or (``mount_y_m``) both on a massless ``body``."""
    if mount_y_m is None:
        roots = [{"tree": arm_tree(models[0]), "rgba": RGBA[models[0].arm]}]
        world = roots
    else:
        kids = []
        for m, sign in zip(models, (1.0, -1.0)):
            t = np.eye(4)
            t[1, 3] = sign * mount_y_m
            kids.append(arm_tree(m, t))
        world = [{"tree": {"name": "body", "pos": "0 0 0", "xyaxes": None, "joint": None, "inertial": MASSLESS,
                           "geoms": [], "site": None, "children": kids}, "rgba": None}]
    return {"model": name, "banner": _banner(models), "arms": " and ".join(m.arm for m in models),
            "placeholder": any(m.actuator_placeholder for m in models), "mount": None if mount_y_m is None else _num(mount_y_m),
            "timestep": _num(TIMESTEP_S), "gravity": _gravity(models[0]), "world": world,
            "parts": [_arm_parts(m) for m in models], "rgba": {m.arm: RGBA[m.arm] for m in models}}


def _render(ctx: dict) -> str:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(templates_dir()), undefined=jinja2.StrictUndefined,
                             keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True)
    return env.get_template("mujoco/ade_arm.xml.j2").render(**ctx)


def render_mjcf(arm: str | ArmModel) -> str:
    """The MJCF of one arm (names prefixed ``<arm>_``), its base frame at the world origin."""
    model = resolve(arm)
    return _render(context([model], f"ade_{model.arm}_arm"))


def render_both(mount_y_m: float = MOUNT_Y_M, model_path: str | Path | None = None) -> str:
    """The MJCF of both arms on a common ``body`` frame (left at +mount_y_m along y, right at -mount_y_m)."""
    if not np.isfinite(mount_y_m) or mount_y_m < 0:
        raise ValueError(f"mount_y_m must be finite and >= 0, got {mount_y_m!r}")
    return _render(context([load_model(a, model_path) for a in ARMS], "ade_arms", mount_y_m))


def mjcf_texts(model_path: str | Path | None = None) -> dict[str, str]:
    """File name -> MJCF text for the model file ``model_path`` (default: the shipped model data)."""
    left, right = (load_model(a, model_path) for a in ARMS)
    return {"ade_left.xml": render_mjcf(left), "ade_right.xml": render_mjcf(right),
            "ade_arms.xml": render_both(model_path=model_path)}


def write_mjcf(root: Path, model_path: str | Path | None = None) -> list[Path]:
    """Write mujoco/ade_{left,right,arms}.xml under ``root`` for the model file ``model_path``."""
    out = Path(root) / "mujoco"
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, text in mjcf_texts(model_path).items():
        p = out / name
        p.write_text(text, encoding="utf-8", newline="\n")
        paths.append(p)
    return paths
