"""The page of `derive view`: per arm, one slider per joint (degrees, within the joint limits), the tool
position in the base frame (read back from the scene), a draggable IK target; playback of a sim record
with a time slider; the workspace shell. docs/view.md describes it.

Threads: viser runs GUI callbacks synchronously on assignment and gizmo callbacks in a thread pool; one
lock serialises every change of a pose, so the sliders, the target and the playback never interleave.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from derive.emit.urdf import JOINTS
from derive.view import track
from derive.view.scene import ArmScene, mount

#: Slider resolution (deg): a slider sets q in steps of it; the IK target sets q exactly.
SLIDER_STEP_DEG = 0.1
#: Camera of a new page: looking at the body frame from the front left, z up (m).
CAMERA_POSITION, CAMERA_LOOK_AT = (0.95, -0.55, 0.05), (0.0, 0.0, -0.28)
#: Size of the IK target's gizmo and marker (m).
GIZMO_SCALE, MARKER_RADIUS_M = 0.2, 0.012
REACHED_RGB, UNREACHABLE_RGB = (40, 170, 60), (230, 120, 0)
#: Playback frame rate (Hz) of the Play button.
PLAYBACK_HZ = 30.0
#: Target updates whose latency is kept (bench/bench_view.py reads them).
LATENCY_KEPT = 20000


@dataclass
class Latency:
    """Per target update: seconds from the gizmo's callback entry to the scene's new pose (IK + pose)."""

    samples: list[float] = field(default_factory=list)
    done: list[float] = field(default_factory=list)  # perf_counter() when each update was in the scene


class ArmPanel:
    """One arm: its scene, joint sliders, tool readout and IK target."""

    def __init__(self, server: Any, model: Any, both: bool, q0: np.ndarray, lock: threading.RLock) -> None:
        self.server, self.model, self.arm, self.lock = server, model, model.arm, lock
        self.scene = ArmScene(server, model, both)
        self._quiet = False  # set while the sliders echo a pose set elsewhere
        self.latency = Latency()
        self.last: track.Follow | None = None
        with server.gui.add_folder(f"{self.arm} arm"):
            self.sliders = [
                server.gui.add_slider(f"{self.arm} {name} (deg)", min=round(float(np.degrees(lo)), 4),
                                      max=round(float(np.degrees(hi)), 4), step=SLIDER_STEP_DEG,
                                      initial_value=round(float(np.degrees(q)), 4))
                for name, lo, hi, q in zip(JOINTS, model.q_min, model.q_max, q0)]
            self.tool_text = server.gui.add_text(f"{self.arm} tool (m)", initial_value="", disabled=True)
            self.ik_status = server.gui.add_text(f"{self.arm} IK", initial_value="drag the target", disabled=True)
        for s in self.sliders:
            s.on_update(self._on_slider)
        self.ik = track.knows(model)
        self.target = self.marker = None
        if self.ik:
            self.target = server.scene.add_transform_controls(f"/{self.arm}/target", scale=GIZMO_SCALE,
                                                              disable_rotations=True)
            self.marker = server.scene.add_icosphere(f"/{self.arm}/target/marker", radius=MARKER_RADIUS_M,
                                                     color=REACHED_RGB)
            self.target.on_update(self._on_target)
        else:
            self.ik_status.value = "no IK target: the compiled ade_ik knows only the shipped model"
        self.set_q(q0, move_target=True)

    # -- poses --------------------------------------------------------------------------------------

    def set_q(self, q: object, move_target: bool = False) -> None:
        """Pose the arm at ``q`` (4,) rad: scene, sliders (without re-triggering them), tool readout."""
        with self.lock:
            self.scene.set_q(q)
            self._quiet = True
            try:
                for s, v in zip(self.sliders, self.scene.q):
                    s.value = float(np.degrees(v))
            finally:
                self._quiet = False
            p = self.scene.tool_pose()[:3, 3]
            self.tool_text.value = " ".join(f"{v:+.4f}" for v in p)
            if move_target and self.target is not None:
                self.target.position = tuple(p)

    def _on_slider(self, _event: Any) -> None:
        if self._quiet:
            return
        # the slider ends are the limits rounded to its resolution: clip so a joint never passes its stop
        q = np.radians([s.value for s in self.sliders])
        self.set_q(np.clip(q, self.model.q_min, self.model.q_max))

    def _on_target(self, event: Any) -> None:
        start = time.perf_counter()
        self.follow(np.asarray(event.target.position, dtype=float))
        now = time.perf_counter()
        self.latency.samples.append(now - start)
        self.latency.done.append(now)
        if len(self.latency.done) > LATENCY_KEPT:  # a long session keeps only the recent ones
            del self.latency.samples[:LATENCY_KEPT // 2], self.latency.done[:LATENCY_KEPT // 2]

    def follow(self, target_m: np.ndarray) -> track.Follow:
        """Move the arm to the IK answer for ``target_m`` (base frame, m), seeded at its current pose; an
        unreachable target leaves the arm at ade_ik's closest in-limit pose, shown as such."""
        with self.lock:
            res = track.follow(self.arm, target_m, self.scene.q)
            self.set_q(res.q)
            self.last = res
            if res.reached:
                self.ik_status.value = f"reached ({res.error_m:.1e} m)"
            else:
                self.ik_status.value = f"UNREACHABLE: closest in-limit pose, {1e3 * res.error_m:.1f} mm away"
            if self.marker is not None:
                self.marker.color = REACHED_RGB if res.reached else UNREACHABLE_RGB
        return res


class View:
    """The whole page: one ArmPanel per arm, playback and the workspace shell."""

    def __init__(self, server: Any, models: list[Any], q0: np.ndarray, record: Any = None,
                 workspace: dict[str, tuple[float, float]] | None = None) -> None:
        self.server, self.lock = server, threading.RLock()
        server.scene.set_up_direction("+z")
        server.initial_camera.position, server.initial_camera.look_at = CAMERA_POSITION, CAMERA_LOOK_AT
        server.scene.add_frame("/body", axes_length=0.05, axes_radius=0.002)
        both = len(models) == 2
        self.arms = {m.arm: ArmPanel(server, m, both, q0, self.lock) for m in models}
        self.record = record
        self._playing = threading.Event()
        if record is not None:
            self._add_playback(record)
        if workspace:
            self._add_workspace(workspace, both)

    def _add_playback(self, record: Any) -> None:
        with self.server.gui.add_folder("playback"):
            self.time = self.server.gui.add_slider("t (s)", min=float(record.t_s[0]), max=float(record.t_s[-1]),
                                                   step=0.001, initial_value=float(record.t_s[0]))
            self.play_button = self.server.gui.add_button("play")
        self.time.on_update(lambda _e: self.show_time(self.time.value))
        self.play_button.on_click(lambda _e: self.play())

    def show_time(self, t: float) -> None:
        """Pose every shown arm at the record's sample for time ``t`` (s)."""
        for arm, q in self.record.at(t).items():
            if arm in self.arms:
                self.arms[arm].set_q(q, move_target=True)

    def play(self) -> None:
        """Play the record from the time slider's position to its end, in real time, in a thread."""
        if self._playing.is_set():
            return
        self._playing.set()

        def run() -> None:
            t0, start = time.perf_counter(), float(self.time.value)
            try:
                while (t := start + time.perf_counter() - t0) < self.record.t_s[-1]:
                    self.time.value = round(t, 3)
                    time.sleep(1.0 / PLAYBACK_HZ)
                self.time.value = float(self.record.t_s[-1])
            finally:
                self._playing.clear()

        threading.Thread(target=run, daemon=True).start()

    def _add_workspace(self, bounds: dict[str, tuple[float, float]], both: bool) -> None:
        """Translucent spheres at the exact min and max distance of the tool origin from each base origin."""
        show = self.server.gui.add_checkbox("workspace shell", initial_value=True)
        shells = []
        for arm, (r_min, r_max) in bounds.items():
            if arm not in self.arms:
                continue
            for name, r, opacity in (("outer", r_max, 0.12), ("inner", r_min, 0.2)):
                shells.append(self.server.scene.add_icosphere(
                    f"/workspace/{arm}_{name}", radius=r, color=(120, 120, 120), opacity=opacity,
                    position=tuple(mount(arm, both)), subdivisions=4, side="double", cast_shadow=False))

        def toggle(_e: Any) -> None:
            for s in shells:
                s.visible = show.value

        show.on_update(toggle)
