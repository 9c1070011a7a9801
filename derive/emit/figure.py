"""The README's picture: both arms' simplified geometry (the URDF's primitives: joint drums, link
cylinders, finger bars) on the common body frame, drawn offscreen with Matplotlib's 3-D axes.

`derive all` writes it as generated/figures/arms.png (:func:`write_figures`); the staleness and
other-machine tests compare its bytes like every generated file. Byte-stable by construction: the
Agg backend, a fixed size and dpi, no PNG metadata (no Matplotlib version, no date), and vertex
coordinates rounded to ``ROUND_DECIMALS`` (1 nm) so that a last-ulp difference of libm or NumPy's SIMD kernels never
moves a drawn edge. The links are placed by the URDF's own chain (derive.emit.urdf: each joint's DH
origin, then RotZ(q)), so the picture shows what the URDF and MJCF carry; the right arm is the
model's mirror image (derive.symbolic.mirror), at the mirrored posture.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from derive.emit.urdf import FINGERS, MOUNT_Y_M, dh_origin, fixed_transform, link_geometry
from derive.model.parse import ArmModel
from derive.symbolic.arms import load_model

#: (panel title, left arm q in rad); the right arm takes the mirrored posture (the mirror's joint signs).
POSTURES = (
    ("hanging, q = 0", (0.0, 0.0, 0.0, 0.0)),
    ("reaching forward", (0.4, 1.4, -0.5, 0.8)),
)
#: Colours of the arms (the viewer, derive view, uses the same).
COLOURS = {"left": "#1f77b4", "right": "#d62728"}
#: Decimals (m) of the vertices drawn: 1 nm, far below a pixel (~2 mm here), far above round-off.
ROUND_DECIMALS = 9
#: Facets around a cylinder.
SIDES = 20
FIGSIZE_IN, DPI = (9.0, 4.2), 80
LIGHT = np.array([0.4, -0.6, 0.7]) / np.linalg.norm([0.4, -0.6, 0.7])


def _rot_z(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    out = np.eye(4)
    out[:2, :2] = [[c, -s], [s, c]]
    return out


def _pose(xyz: str, rpy: str) -> np.ndarray:
    """A URDF origin (xyz, fixed-axis rpy: R = Rz(y) Ry(p) Rx(r)) as a 4x4 transform."""
    (r, p, y), t = (float(v) for v in rpy.split()), np.eye(4)
    cr, sr, cp, sp_, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    t[:3, :3] = [[cy * cp, cy * sp_ * sr - sy * cr, cy * sp_ * cr + sy * sr],
                 [sy * cp, sy * sp_ * sr + cy * cr, sy * sp_ * cr - cy * sr],
                 [-sp_, cp * sr, cp * cr]]
    t[:3, 3] = [float(v) for v in xyz.split()]
    return t


def link_frames(model: ArmModel, q: np.ndarray) -> dict[str, np.ndarray]:
    """Each link's frame in the arm's base frame (4x4, m) at joint angles ``q`` (rad), the fingers closed:
    the URDF's chain, joint origin then RotZ(q_i)."""
    frames = {"base": np.eye(4)}
    acc = np.eye(4)
    for i in range(4):
        acc = acc @ dh_origin(model, i) @ _rot_z(float(q[i]))
        frames[f"link{i + 1}"] = acc
    for f in FINGERS:
        frames[f] = acc @ fixed_transform(model, f)
    return frames


def _primitive(shape: str) -> list[np.ndarray]:
    """The facets (each (k, 3), m) of a URDF <cylinder> (along z, centred) or <box> (centred)."""
    nums = [float(v) for attr in re.findall(r'"([^"]+)"', shape) for v in attr.split()]
    if shape.startswith("<cylinder"):
        r, h = nums
        a = np.linspace(0.0, 2 * np.pi, SIDES + 1)
        ring = np.column_stack([r * np.cos(a), r * np.sin(a)])
        sides = [np.array([[*ring[k], -h / 2], [*ring[k + 1], -h / 2], [*ring[k + 1], h / 2], [*ring[k], h / 2]])
                 for k in range(SIDES)]
        caps = [np.column_stack([ring[:-1], np.full(SIDES, z)]) for z in (-h / 2, h / 2)]
        return sides + caps
    sx, sy, sz = (v / 2 for v in nums)
    corners = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
    faces = ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5))
    return [corners[list(f)] for f in faces]


def arm_facets(model: ArmModel, q: np.ndarray, mount: np.ndarray) -> list[np.ndarray]:
    """Every facet of one arm's URDF geometry at ``q`` (rad), in the body frame (m): base at ``mount``."""
    frames, geo = link_frames(model, q), link_geometry(model)
    out = []
    for link, parts in geo.items():
        if link not in frames:
            continue
        for g in parts:
            t = frames[link] @ _pose(g["xyz"], g["rpy"])
            for f in _primitive(g["shape"]):
                out.append(np.round(f @ t[:3, :3].T + t[:3, 3] + mount, ROUND_DECIMALS))
    return out


def _shade(facets: list[np.ndarray], colour: str) -> np.ndarray:
    """RGBA per facet: the arm's colour times a Lambert term of the facet's normal (two-sided)."""
    from matplotlib.colors import to_rgb

    base = np.array(to_rgb(colour))
    out = []
    for f in facets:
        n = np.cross(f[1] - f[0], f[2] - f[0])
        n = n / (np.linalg.norm(n) or 1.0)
        k = 0.45 + 0.55 * abs(float(n @ LIGHT))
        out.append([*np.round(base * k, 6), 1.0])
    return np.array(out)


def render(path: Path, model_path: str | Path | None = None) -> Path:
    """Write the PNG: one panel per posture, both arms (left blue at +y, right red at -y)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from derive.symbolic.arms import mirror_map

    signs = np.array(mirror_map().joint_signs, dtype=float)
    models = {a: load_model(a, model_path) for a in ("left", "right")}
    fig = plt.figure(figsize=FIGSIZE_IN, dpi=DPI)
    for k, (title, q) in enumerate(POSTURES):
        ax = fig.add_subplot(1, len(POSTURES), k + 1, projection="3d")
        for arm, sign in (("left", 1.0), ("right", -1.0)):
            qa = np.array(q) if arm == "left" else signs * np.array(q)
            facets = arm_facets(models[arm], qa, np.array([0.0, sign * MOUNT_Y_M, 0.0]))
            ax.add_collection3d(Poly3DCollection(facets, facecolors=_shade(facets, COLOURS[arm]),
                                                 edgecolors="none", label=f"{arm} arm"))
        ax.plot([0, 0], [-MOUNT_Y_M, MOUNT_Y_M], [0, 0], "k-", lw=4)
        ax.set_title(title)
        ax.set_xlim(-0.45, 0.45), ax.set_ylim(-0.45, 0.45), ax.set_zlim(-0.6, 0.3)
        ax.set_box_aspect((1, 1, 1))
        ax.set_xlabel("x (m)"), ax.set_ylabel("y (m)"), ax.set_zlabel("z (m)")
        ax.view_init(elev=20, azim=-50)
        if k == 0:
            ax.legend(loc="upper left")
    fig.suptitle("ADE arms (URDF geometry) on the body frame: left blue, right (its mirror image) red", y=0.98)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.02, top=0.88, wspace=0.0)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI, format="png", metadata={"Software": None})
    plt.close(fig)
    return path


def write_figures(root: Path, model_path: str | Path | None = None) -> list[Path]:
    """Write figures/arms.png under ``root`` for the model file ``model_path`` (None: shipped data)."""
    return [render(Path(root) / "figures" / "arms.png", model_path)]
