"""`derive view` in a real headless browser (tests/browser_support.py: Debian's chromium, SwiftShader
WebGL, driven over the DevTools protocol), and its server side.

The page is opened on a server of both arms; the browser's input events do what a user does:
- the arm is drawn: arm-coloured pixels in the screenshot, where the kinematics puts the arm, and gone
  when the arm's geometry is hidden (so they are the arm's, not the gizmos' or the page's);
- a joint typed into the page's number box beside its slider moves the scene's tool frame (composed
  from the frames the server holds for the browser) to the compiled ade_where of the new q, 1e-9 m;
- the IK gizmo dragged with the mouse along its x arrow moves the target, and the arm's scene tool
  frame ends on it within ADE_IK_TOL_M (read from the generated header).

Screenshots: written under the session's temporary folder; the run's summary lists their paths
("view screenshots", tests/conftest.py). Adds about 25 s to a test run (chromium start-up and SwiftShader rendering).
"""

from __future__ import annotations

import json
import socket
import time
from pathlib import Path

import numpy as np
import pytest

from tests import browser_support as bs

pytest.importorskip("viser", reason="the view extra (pip install -e '.[view]'), which the test extra includes")

from derive.symbolic.arms import load_model  # noqa: E402
from derive.view import track  # noqa: E402
from derive.view.app import GIZMO_SCALE, REACHED_RGB, UNREACHABLE_RGB  # noqa: E402
from derive.view.command import serve, stop  # noqa: E402
from derive.view.scene import mount  # noqa: E402

#: Pixel classes of the arms' colours (derive.emit.figure.COLOURS, lit by the viewer): RGB inequalities
#: that the page's white, greys and the notification's orange never meet.
ARM_PIXELS = {"left": lambda p: (p[..., 2] > p[..., 0] + 60) & (p[..., 2] > p[..., 1] + 25),
              "right": lambda p: (p[..., 0] > p[..., 1] + 70) & (p[..., 0] > p[..., 2] + 70)}
#: At least this many pixels of an arm's colour in a screenshot (the arms cover ~5000 px each here).
MIN_ARM_PIXELS = 1500
#: Hidden geometry leaves at most this fraction of them (the gizmos' arrows and frames' axes).
HIDDEN_FRACTION = 0.15
#: Margin (px) around the projected frame origins of an arm within which its pixels' centroid lies.
REGION_MARGIN_PX = 60


def _require_chromium() -> None:
    if bs.chromium_path() is None:
        pytest.fail("chromium is not installed: apt-get install chromium (.ci/run does)")


@pytest.fixture(scope="module")
def page(tmp_path_factory):  # type: ignore[no-untyped-def]
    """(server, view, browser, screenshot folder): both arms at q = 0, the page open and connected."""
    _require_chromium()
    server, view = serve([load_model("left"), load_model("right")], np.zeros(4), port=0)
    shots = tmp_path_factory.mktemp("view_screenshots")
    try:
        with bs.Browser() as b:
            b.open(f"http://127.0.0.1:{server.get_port()}")
            deadline = time.monotonic() + 60
            while not server.get_clients():
                assert time.monotonic() < deadline, "the page never connected to the viser server"
                time.sleep(0.1)
            b.wait_for("document.querySelectorAll('.mantine-NumberInput-input').length >= 8")
            b.eval("[...document.querySelectorAll('.mantine-Notification-closeButton')].forEach(e => e.click()), true")
            time.sleep(3.0)  # the scene's meshes reach the page and SwiftShader draws them
            yield server, view, b, shots
    finally:
        stop(server)


def _shot(b: bs.Browser, shots: Path, name: str, record) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The page's pixels, the GUI panel (its blue sliders) blanked: only the 3-D view is counted. The
    screenshot's path goes to the test report (the session's summary lists it, tests/conftest.py)."""
    path = shots / f"{name}.png"
    b.screenshot(path)
    record("screenshot", str(path))
    img = bs.pixels(path.read_bytes())
    panel_x = b.eval("Math.min(...[...document.querySelectorAll('.mantine-Slider-root')]"
                     ".map(e => e.getBoundingClientRect().left))")
    img[:, max(0, int(panel_x) - 40):] = 255
    return img


def _camera(server):  # type: ignore[no-untyped-def]
    return next(iter(server.get_clients().values())).camera


def project(cam, p_world: np.ndarray, w: float, h: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Pixel (x, y) of a world point through the page's camera (pinhole, vertical fov, the browser's
    own camera state as the client reports it to the server)."""
    pos, look, up = (np.asarray(v, dtype=float) for v in (cam.position, cam.look_at, cam.up_direction))
    f = (look - pos) / np.linalg.norm(look - pos)
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    d, t = np.asarray(p_world, dtype=float) - pos, np.tan(cam.fov / 2)
    return np.array([((d @ r) / (d @ f * t * w / h) + 1) / 2 * w, (1 - (d @ u) / (d @ f * t)) / 2 * h])


def _world(view, arm: str, T_base: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    return T_base[:3, 3] + mount(arm, len(view.arms) == 2)


def test_the_arms_are_drawn(page, record_property) -> None:  # type: ignore[no-untyped-def]
    server, view, b, shots = page
    w, h = b.eval("[innerWidth, innerHeight]")
    img = _shot(b, shots, "both_arms_q0", record_property)
    cam = _camera(server)
    for arm, panel in view.arms.items():
        mask = ARM_PIXELS[arm](img.astype(int))
        n = int(mask.sum())
        assert n >= MIN_ARM_PIXELS, f"{arm} arm: {n} pixels of its colour, expected >= {MIN_ARM_PIXELS}"
        # where the kinematics puts it: the centroid inside the projected box of its link frames
        frames = [panel.scene.node_pose(f"{panel.scene.root}/visual/" + "/".join(
            f"{arm}_link{i}" for i in range(1, k + 1))) for k in range(1, 5)] + [panel.scene.tool_pose(), np.eye(4)]
        px = np.array([project(cam, _world(view, arm, T), w, h) for T in frames])
        ys, xs = np.nonzero(mask)
        c = np.array([xs.mean(), ys.mean()])
        lo, hi = px.min(axis=0) - REGION_MARGIN_PX, px.max(axis=0) + REGION_MARGIN_PX
        assert np.all(c >= lo) and np.all(c <= hi), f"{arm} arm: colour centroid {c} outside {lo}..{hi}"
        visual = server.scene._handle_from_node_name[f"{panel.scene.root}/visual"]
        visual.visible = False
        try:
            time.sleep(1.5)
            hidden = int(ARM_PIXELS[arm](_shot(b, shots, f"{arm}_hidden", record_property).astype(int)).sum())
        finally:
            visual.visible = True
        assert hidden <= HIDDEN_FRACTION * n, f"{arm} arm hidden: still {hidden} of its {n} pixels"
    time.sleep(1.5)


def _number_box(label: str) -> str:
    """JavaScript: the NumberInput of the slider row labelled ``label``."""
    return ("(() => { const l = [...document.querySelectorAll('label, div, p, span')].find("
            f"e => e.childElementCount === 0 && e.textContent.trim() === {json.dumps(label)}); "
            "let e = l; while (e && !e.querySelector('.mantine-NumberInput-input')) e = e.parentElement; "
            "return e && e.querySelector('.mantine-NumberInput-input'); })()")


def test_a_joint_set_in_the_page_moves_the_tool_frame_to_ade_where(page, record_property) -> None:  # type: ignore[no-untyped-def]
    server, view, b, shots = page
    panel, other = view.arms["left"], view.arms["right"]
    right_before = other.scene.tool_pose()
    box = _number_box("left elbow (deg)")
    b.eval(f"{box}.focus(), {box}.select(), true")
    b.type_text("35")
    b.key("Enter", "Enter", 13)
    deadline = time.monotonic() + 20
    while panel.sliders[3].value != 35.0:
        assert time.monotonic() < deadline, f"the page's entry never reached the server: {panel.sliders[3].value}"
        time.sleep(0.05)
    time.sleep(0.2)
    q = np.radians([0.0, 0.0, 0.0, 35.0])
    np.testing.assert_array_equal(panel.scene.q, np.radians([s.value for s in panel.sliders]))
    assert np.abs(panel.scene.q - q).max() < 1e-15
    scene_T, c_T = panel.scene.tool_pose(), track.where("left", q)
    assert np.abs(scene_T[:3, 3] - c_T[:3, 3]).max() <= 1e-9, (scene_T, c_T)
    assert np.abs(scene_T[:3, :3] - c_T[:3, :3]).max() <= 1e-9
    assert np.abs(scene_T[:3, 3] - track.where("left", np.zeros(4))[:3, 3]).max() > 0.05  # it did move
    np.testing.assert_array_equal(other.scene.tool_pose(), right_before)  # the other arm did not
    _shot(b, shots, "left_elbow_35deg", record_property)


def drag(b: bs.Browser, start: np.ndarray, end: np.ndarray, steps: int = 20, pause_s: float = 0.05) -> None:
    """A left-button mouse drag from pixel ``start`` to ``end`` in ``steps`` moves."""
    b.mouse("mouseMoved", *start, buttons=0)
    time.sleep(0.3)
    b.mouse("mousePressed", *start)
    for k in range(1, steps + 1):
        b.mouse("mouseMoved", *(start + (end - start) * k / steps))
        time.sleep(pause_s)
    b.mouse("mouseReleased", *end, buttons=0)


def test_a_dragged_target_is_reached(page, record_property) -> None:  # type: ignore[no-untyped-def]
    server, view, b, shots = page
    panel = view.arms["right"]
    w, h = b.eval("[innerWidth, innerHeight]")
    cam = _camera(server)
    p0 = np.array(panel.target.position, dtype=float)
    grab = _world(view, "right", np.eye(4)) + p0 + np.array([0.7 * GIZMO_SCALE, 0.0, 0.0])  # on the x arrow
    start, end = project(cam, grab, w, h), project(cam, grab + np.array([0.08, 0.0, 0.0]), w, h)
    n0 = len(panel.latency.samples)
    drag(b, start, end)
    deadline = time.monotonic() + 20
    while len(panel.latency.samples) == n0 or time.monotonic() - panel.latency.done[-1] < 1.0:
        assert time.monotonic() < deadline, "the drag never reached the server"
        time.sleep(0.1)
    p1 = np.array(panel.target.position, dtype=float)
    assert p1[0] - p0[0] > 0.03, f"the target moved {p1 - p0} m, expected about +0.08 m along x"
    assert np.abs(p1[1:] - p0[1:]).max() < 1e-6, "an x-arrow drag moved the target off its axis"
    assert panel.last is not None and panel.last.reached, panel.last
    tol = track.tolerance_m()
    err = float(np.linalg.norm(panel.scene.tool_pose()[:3, 3] - p1))
    assert err <= tol, f"scene tool frame {err:.3g} m from the dragged target (ADE_IK_TOL_M {tol:g})"
    assert panel.ik_status.value.startswith("reached")
    _shot(b, shots, "right_target_dragged", record_property)


# ---- server side: no browser needed ------------------------------------------------------------------

@pytest.fixture(scope="module")
def left_only():  # type: ignore[no-untyped-def]
    server, view = serve([load_model("left")], np.zeros(4), port=0)
    yield view
    stop(server)


def test_an_unreachable_target_holds_the_closest_in_limit_pose(left_only) -> None:  # type: ignore[no-untyped-def]
    panel = left_only.arms["left"]
    m = load_model("left")
    far = np.array([1.5, 0.2, -0.3])  # beyond the 0.60 m reach
    res = panel.follow(far)
    assert res.status == "ADE_E_UNREACHABLE" and not res.reached
    assert np.all(panel.scene.q >= np.array(m.q_min)) and np.all(panel.scene.q <= np.array(m.q_max))
    p = panel.scene.tool_pose()[:3, 3]
    assert abs(np.linalg.norm(p - far) - res.error_m) < 1e-9  # the error shown is the pose's, as drawn
    assert panel.ik_status.value.startswith("UNREACHABLE") and f"{1e3 * res.error_m:.1f} mm" in panel.ik_status.value
    assert tuple(panel.marker.color) == UNREACHABLE_RGB
    # closest: no in-limit pose among ade_where of a joint grid comes nearer than ADE_IK_TOL_M-level slack
    g = np.stack(np.meshgrid(*[np.linspace(lo, hi, 9) for lo, hi in zip(m.q_min, m.q_max)]), -1).reshape(-1, 4)
    d = np.linalg.norm(np.array([track.where("left", q)[:3, 3] for q in g]) - far, axis=1)
    assert res.error_m <= d.min() + 1e-6, f"{res.error_m} m, a grid pose reaches {d.min()} m"
    target = track.where("left", np.array([0.2, 0.5, 0.1, 0.6]))[:3, 3]
    back = panel.follow(target)  # a reachable target again: reached, shown so
    assert back.reached and np.linalg.norm(panel.scene.tool_pose()[:3, 3] - target) <= track.tolerance_m()
    assert tuple(panel.marker.color) == REACHED_RGB and panel.ik_status.value.startswith("reached")


def test_playback_poses_the_arm_at_the_record(left_only, tmp_path) -> None:  # type: ignore[no-untyped-def]
    from derive.view.record import load

    t = np.arange(5) * 0.01
    q = np.column_stack([0.1 * t * 100, -0.05 * t * 100, 0.02 * t * 100, 0.3 + 0 * t])
    f = tmp_path / "run.json"
    f.write_text(json.dumps({"format": "ade-sim-record/1", "t_s": t.tolist(), "arms": {"left": {"q_rad": q.tolist()}}}))
    left_only.record = load(f)
    for k, tk in enumerate(t):
        left_only.show_time(tk + 0.004)  # held until the next sample
        T = left_only.arms["left"].scene.tool_pose()
        assert np.abs(T - track.where("left", q[k])).max() <= 1e-9


def test_a_port_in_use_is_refused(capsys) -> None:  # type: ignore[no-untyped-def]
    from derive.cli import main

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        status = main(["view", "--check", "--arm", "left", "--port", str(port)])
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and err.startswith("derive: error: --port") and "in use" in err


def test_a_missing_viser_names_the_extra(monkeypatch, capsys) -> None:  # type: ignore[no-untyped-def]
    import importlib.util

    from derive.cli import main

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda n, *a: None if n == "viser" else real(n, *a))
    assert main(["view", "--check", "--port", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'derive-ade[view]'" in err


def test_both_arms_scene_tool_frames_are_ade_where() -> None:
    """The scene (URDF geometry posed by yourdfpy, composed from the server's frames) against the
    compiled ade_where, both arms (the right one the model's mirror image), at random in-limit q."""
    from tests.conftest import random_q

    server, view = serve([load_model("left"), load_model("right")], np.zeros(4), port=0)
    try:
        for arm, panel in view.arms.items():
            for q in random_q(arm, 20, seed=7):
                panel.set_q(q)
                assert np.abs(panel.scene.tool_pose() - track.where(arm, q)).max() <= 1e-9, (arm, q)
                tool = [float(v) for v in panel.tool_text.value.split()]
                assert np.abs(np.array(tool) - track.where(arm, q)[:3, 3]).max() <= 5e-5  # shown to 0.1 mm
    finally:
        stop(server)


def test_a_model_file_is_shown_without_ik_target(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """--model FILE: the scene is that file's arm (its tool frame is derive.where of that model, the NumPy
    route), and there is no IK target (the compiled ade_ik is of the shipped model)."""
    import derive
    from derive.symbolic.arms import load_model_file

    text = (Path(derive.__file__).parent / "model" / "data" / "model.toml").read_text(encoding="utf-8")
    assert "d2 = 0.09471141" in text
    f = tmp_path / "longer.toml"
    f.write_text(text.replace("d2 = 0.09471141", "d2 = 0.1", 1), encoding="utf-8")
    model = load_model_file("right", f)
    q = np.array([0.2, -0.4, 0.3, 0.9])
    server, view = serve([model], q, port=0)
    try:
        panel = view.arms["right"]
        assert panel.target is None and not panel.ik and "no IK target" in panel.ik_status.value
        assert np.abs(panel.scene.tool_pose() - derive.where(q, arm=model)).max() <= 1e-9
        assert np.abs(panel.scene.tool_pose() - track.where("right", q)).max() > 1e-3  # not the shipped arm
    finally:
        stop(server)
