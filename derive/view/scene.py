"""One arm in a viser scene, from the generated URDF (derive.emit.urdf: the description, geometry
included, that generated/urdf and the MJCF carry), with its base and tool frames.

Scene layout (viser node names): ``/<arm>`` is the arm's base frame, placed in the scene (the body
frame of ade_arms.urdf) at (0, +-MOUNT_Y_M, 0) when both arms are shown, at the origin otherwise;
``/<arm>/base_axes`` draws it; viser.extras.ViserUrdf puts the links under ``/<arm>/visual/...``, one
frame node per URDF joint, and ``<tool node>/tool_axes`` draws the tool frame. Lengths in m, angles in
rad (the document's theta, as the URDF takes them).
"""

from __future__ import annotations

import io
from typing import Any

import numpy as np

from derive.emit.figure import COLOURS
from derive.emit.urdf import FINGERS, MOUNT_Y_M, render_urdf

#: Axes drawn for the base and tool frames (m).
AXES_LENGTH_M, AXES_RADIUS_M = 0.08, 0.004


def rgb(colour: str) -> tuple[float, float, float]:
    """'#rrggbb' as an RGB tuple in [0, 1]."""
    return tuple(int(colour[k:k + 2], 16) / 255.0 for k in (1, 3, 5))  # type: ignore[return-value]


def mount(arm: str, both: bool) -> np.ndarray:
    """The arm's base origin in the scene (m): ade_arms.urdf's mounting when both arms are shown."""
    return np.array([0.0, (MOUNT_Y_M if arm == "left" else -MOUNT_Y_M) if both else 0.0, 0.0])


class ArmScene:
    """The URDF of ``model`` drawn under ``/<arm>`` in ``server``'s scene; :meth:`set_q` poses it."""

    def __init__(self, server: Any, model: Any, both: bool) -> None:
        import yourdfpy
        from viser.extras import ViserUrdf

        self.server, self.model, self.arm = server, model, model.arm
        self.root = f"/{self.arm}"
        self.urdf = yourdfpy.URDF.load(io.StringIO(render_urdf(model)), build_scene_graph=True, load_meshes=True)
        server.scene.add_frame(self.root, show_axes=False, position=tuple(mount(self.arm, both)))
        server.scene.add_frame(f"{self.root}/base_axes", axes_length=AXES_LENGTH_M, axes_radius=AXES_RADIUS_M)
        self.viser_urdf = ViserUrdf(server, self.urdf, root_node_name=self.root,
                                    mesh_color_override=rgb(COLOURS[self.arm]))
        self.tool_node = self._node_of(f"{self.arm}_tool")
        server.scene.add_frame(f"{self.tool_node}/tool_axes", axes_length=AXES_LENGTH_M, axes_radius=AXES_RADIUS_M)
        self.q = np.zeros(4)
        self.set_q(self.q)

    def _node_of(self, link: str) -> str:
        """The viser node name ViserUrdf gives the frame of URDF link ``link``."""
        graph, names = self.urdf.scene.graph, []
        while link != graph.base_frame:
            names.append(link)
            link = graph.transforms.parents[link]
        return "/".join([f"{self.root}/visual", *names[::-1]])

    def set_q(self, q: object) -> None:
        """Pose the arm at ``q`` (4,) rad, the fingers closed (0)."""
        self.q = np.array(q, dtype=float).reshape(4)
        self.viser_urdf.update_cfg(np.concatenate([self.q, np.zeros(len(FINGERS))]))

    def node_pose(self, name: str) -> np.ndarray:
        """The pose (4x4, m) of scene node ``name`` in the arm's base frame ``/<arm>``, composed from the
        position and orientation the server holds for each node on the path: the scene state the
        browser draws, not a recomputation of the kinematics."""
        from viser import transforms as vtf

        nodes = self.server.scene._handle_from_node_name  # viser 1.1: the server's node registry
        parts = name[len(self.root) + 1:].split("/")
        T = np.eye(4)
        for k in range(1, len(parts) + 1):
            h = nodes[f"{self.root}/" + "/".join(parts[:k])]
            step = np.eye(4)
            step[:3, :3] = vtf.SO3(np.asarray(h.wxyz, dtype=float)).as_matrix()
            step[:3, 3] = np.asarray(h.position, dtype=float)
            T = T @ step
        return T

    def tool_pose(self) -> np.ndarray:
        """The tool frame's pose in the base frame (4x4, m), read from the scene (:meth:`node_pose`)."""
        return self.node_pose(self.tool_node)
