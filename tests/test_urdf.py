"""URDF: its kinematic chain, walked with plain NumPy, reproduces derive.where and the finger frames;
one mass model (the gravity links); prefixed unique names; geometry with collision = visual;
placeholders marked. Second parsers (urdfdom's check_urdf, yourdfpy) and Orocos KDL (through
kdl_parser, as MoveIt loads it) on every generated URDF."""

import shutil
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import derive
from derive.emit.urdf import MOUNT_Y_M, URDF_FILES, render_both, render_urdf, urdf_texts
from derive.numeric import api as numeric
from derive.symbolic import kinematics
from derive.symbolic.inertia import com_tensor
from derive.symbolic.symbols import Q, QG
from tests.conftest import random_q

ROOT = Path(__file__).resolve().parents[1]
NAMES = ["pan_joint", "tilt_joint", "roll_joint", "elbow_joint"]


def _origin(el):
    o = el.find("origin")
    xyz = np.array([float(v) for v in o.get("xyz").split()])
    r, p, y = (float(v) for v in o.get("rpy").split())
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = rz @ ry @ rx, xyz
    return t


def _rot_z(a):
    t = np.eye(4)
    t[:2, :2] = [[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]]
    return t


def _chain(robot, child, values):
    """Root -> ``child`` transform by walking the URDF joints upward."""
    joints = {j.find("child").get("link"): j for j in robot.findall("joint")}
    t = np.eye(4)
    while child in joints:
        j = joints[child]
        local = _origin(j)
        if j.get("type") == "revolute":
            local = local @ _rot_z(values[j.get("name")])
        t = local @ t
        child = j.find("parent").get("link")
    return t


def test_urdf_chain_equals_model(arm):
    robot = ET.fromstring(render_urdf(arm))
    fingers = numeric.compile_matrix(sp.Matrix.hstack(*kinematics.finger_frames(arm).values()), Q + QG, arm)
    for i, q in enumerate(random_q(arm, 30, seed=12)):
        g = np.array([-0.3 * i / 30, 0.1])
        values = {f"{arm}_{n}": v for n, v in zip(NAMES, q)}
        values.update({f"{arm}_finger_upper_joint": g[0], f"{arm}_finger_lower_joint": g[1]})
        np.testing.assert_allclose(_chain(robot, f"{arm}_tool", values), derive.where(q, arm), atol=1e-12)
        f = fingers(*q, *g)
        np.testing.assert_allclose(_chain(robot, f"{arm}_finger_upper", values), f[:, :4], atol=1e-12)
        np.testing.assert_allclose(_chain(robot, f"{arm}_finger_lower", values), f[:, 4:], atol=1e-12)


def test_urdf_limits_and_one_mass_model(arm):
    robot = ET.fromstring(render_urdf(arm))
    m = derive.load_model(arm)
    limits = {j.get("name"): j.find("limit") for j in robot.findall("joint") if j.get("type") == "revolute"}
    for name, lo, hi in zip(NAMES, m.q_min, m.q_max):
        lim = limits[f"{arm}_{name}"]
        assert abs(float(lim.get("lower")) - lo) < 1e-12 and abs(float(lim.get("upper")) - hi) < 1e-12
    links = {l.get("name"): l for l in robot.findall("link")}
    for link, body in zip(["base", "link1", "link2", "link3", "link4"], ["shoulder_fixed", *m.gravity_links]):
        el = links[f"{arm}_{link}"].find("inertial")
        assert abs(float(el.find("mass").get("value")) - m.bodies[body].mass) < 1e-12
        i = el.find("inertia")
        got = np.array([[float(i.get("i" + a + b if a <= b else "i" + b + a)) for b in "xyz"] for a in "xyz"])
        np.testing.assert_allclose(got, com_tensor(m, body), atol=1e-15)
        assert np.all(np.linalg.eigvalsh(got) > 0)
    for finger in ("finger_upper", "finger_lower", "tool"):
        assert links[f"{arm}_{finger}"].find("inertial") is None  # in link 4's forearm-with-gripper block


def test_geometry_names_and_placeholders():
    texts = urdf_texts()
    assert sorted(texts) == sorted(URDF_FILES)
    for name, text in texts.items():
        robot = ET.fromstring(text)
        for link in robot.findall("link"):
            vis, col = link.findall("visual"), link.findall("collision")
            assert len(vis) == len(col)
            for v, c in zip(vis, col):
                assert ET.tostring(v.find("geometry")) == ET.tostring(c.find("geometry"))
                assert v.find("origin").attrib == c.find("origin").attrib
        shaped = [l for l in robot.findall("link") if l.find("visual") is not None]
        assert len(shaped) >= 7 * (2 if name == "ade_arms.urdf" else 1)
        names = [e.get("name") for e in robot.findall("link") + robot.findall("joint")]
        assert len(names) == len(set(names))
        assert "PLACEHOLDERS" in text  # the shipped actuator limits are placeholders, and say so
        assert_limits_are_the_models(robot, name)
    left = {e.get("name") for e in ET.fromstring(texts["ade_left.urdf"]).iter() if e.tag in ("link", "joint")}
    right = {e.get("name") for e in ET.fromstring(texts["ade_right.urdf"]).iter() if e.tag in ("link", "joint")}
    assert not left & right
    both = {e.get("name") for e in ET.fromstring(texts["ade_arms.urdf"]).iter() if e.tag in ("link", "joint")}
    assert left | right <= both


def test_two_arm_mounting_by_walking_the_chain():
    robot = ET.fromstring(render_both())
    for a, sign in (("left", 1.0), ("right", -1.0)):
        q = random_q(a, 1, seed=3)[0]
        values = {f"{x}_{n}": 0.0 for x in ("left", "right") for n in NAMES + ["finger_upper_joint", "finger_lower_joint"]}
        values.update({f"{a}_{n}": v for n, v in zip(NAMES, q)})
        mount = np.eye(4)
        mount[1, 3] = sign * MOUNT_Y_M
        np.testing.assert_allclose(_chain(robot, f"{a}_tool", values), mount @ derive.where(q, a), atol=1e-12)
    with pytest.raises(ValueError, match="mount_y_m"):
        render_both(float("nan"))


@pytest.mark.parametrize("name", URDF_FILES)
def test_check_urdf_parses(name, tmp_path):
    if shutil.which("check_urdf") is None:
        pytest.skip("check_urdf (Debian liburdfdom-tools) not installed")
    path = tmp_path / name
    path.write_text(urdf_texts()[name])
    out = subprocess.run(["check_urdf", str(path)], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "Successfully Parsed XML" in out.stdout


@pytest.mark.parametrize("name", URDF_FILES)
def test_yourdfpy_parses_and_agrees(name, tmp_path):
    yourdfpy = pytest.importorskip("yourdfpy")
    path = tmp_path / name
    path.write_text(urdf_texts()[name])
    robot = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)
    assert robot.validate()
    arms = ("left", "right") if name == "ade_arms.urdf" else (name[4:-5],)
    for a in arms:
        q = random_q(a, 1, seed=7)[0]
        cfg = {f"{a}_{n}": v for n, v in zip(NAMES, q)}
        robot.update_cfg(cfg)
        got = robot.get_transform(f"{a}_tool", robot.base_link)
        mount = np.eye(4)
        if name == "ade_arms.urdf":
            mount[1, 3] = MOUNT_Y_M if a == "left" else -MOUNT_Y_M
        np.testing.assert_allclose(got, mount @ derive.where(q, a), atol=1e-12)


@pytest.fixture(scope="module")
def kdl_check(tmp_path_factory):
    """The C++ KDL check (tests/kdl/kdl_check.cpp) built against kdl_parser and orocos-kdl."""
    if shutil.which("g++") is None or not Path("/usr/include/kdl_parser/kdl_parser.hpp").exists():
        pytest.skip("g++ or libkdl-parser-dev / liborocos-kdl-dev not installed")
    exe = tmp_path_factory.mktemp("kdl") / "kdl_check"
    cmd = ["g++", "-std=c++17", "-O1", "-I/usr/include/eigen3", str(ROOT / "tests/kdl/kdl_check.cpp"), "-o", str(exe),
           "-lkdl_parser", "-lorocos-kdl", "-lurdf", "-lurdfdom_model"]
    subprocess.run(cmd, check=True, capture_output=True, timeout=300)
    return exe


def test_kdl_fk_and_jacobian(arm, kdl_check, tmp_path):
    path = tmp_path / f"ade_{arm}.urdf"
    path.write_text(render_urdf(arm))
    qs = random_q(arm, 200, seed=9)
    text = "\n".join(" ".join(f"{v:.17g}" for v in q) for q in qs) + "\n"
    out = subprocess.run([str(kdl_check), str(path), f"{arm}_base", f"{arm}_tool"], input=text,
                         capture_output=True, text=True, timeout=60, check=True)
    rows = np.array([[float(v) for v in line.split()] for line in out.stdout.splitlines()])
    assert rows.shape == (200, 12 + 24)
    np.testing.assert_allclose(rows[:, :12].reshape(-1, 3, 4), derive.where(qs, arm)[:, :3, :], atol=1e-12, rtol=0)
    np.testing.assert_allclose(rows[:, 12:].reshape(-1, 6, 4), derive.jacobian(qs, arm), atol=1e-12, rtol=0)


def assert_limits_are_the_models(robot: ET.Element, name: str, model_path=None) -> None:
    """Every revolute joint of a URDF carries its model's limits: position (rad) and the actuators'
    effort (N*m) and velocity (rad/s), arm joints and finger joints."""
    arms = ["left", "right"] if name == "ade_arms.urdf" else [name[len("ade_"):-len(".urdf")]]
    seen = 0
    for arm in arms:
        m = derive.load_model(arm, model_path)
        want = {f"{arm}_{j}_joint": (m.q_min[i], m.q_max[i], m.effort_max[i], m.velocity_max[i])
                for i, j in enumerate(("pan", "tilt", "roll", "elbow"))}
        want |= {f"{arm}_{f}_joint": (m.gripper_min[k], m.gripper_max[k], m.gripper_effort_max, m.gripper_velocity_max)
                 for k, f in enumerate(("finger_upper", "finger_lower"))}
        for joint in robot.iter("joint"):
            if joint.get("name") in want:
                lim = joint.find("limit")
                have = tuple(float(lim.get(k)) for k in ("lower", "upper", "effort", "velocity"))
                assert have == pytest.approx(want[joint.get("name")], rel=1e-14, abs=1e-15), joint.get("name")
                seen += 1
    assert seen == 6 * len(arms)


def test_actuator_limits_come_from_the_model_file(tmp_path):
    """A model file with the motors' ratings: the URDF carries them, and no placeholder warning."""
    text = (Path(derive.__file__).parent / "model" / "data" / "model.toml").read_text(encoding="utf-8")
    text = text.replace("placeholder = true", "placeholder = false").replace(
        "effort_nm = [30.0, 30.0, 30.0, 30.0]", "effort_nm = [11.0, 22.0, 8.5, 6.25]").replace(
        "velocity_rad_s = [2.0, 2.0, 2.0, 2.0]", "velocity_rad_s = [1.5, 1.25, 3.0, 3.5]").replace(
        "gripper_effort_nm = 1.0", "gripper_effort_nm = 0.75")
    path = tmp_path / "rated.toml"
    path.write_text(text, encoding="utf-8")
    for name, urdf in urdf_texts(path).items():
        assert "placeholder" not in urdf.lower()
        assert_limits_are_the_models(ET.fromstring(urdf), name, path)
    assert derive.load_model("right", path).effort_max == (11.0, 22.0, 8.5, 6.25)


def test_the_ros_package_urdfs_carry_the_models_limits():
    """The URDFs inside the ROS package (derive.emit.ros) carry the model's limits too, as written."""
    from derive.emit import ros

    urdfs = {Path(name).name: text for name, text in ros.package_files().items() if name.endswith(".urdf")}
    assert set(urdfs) == set(URDF_FILES)
    for name, text in urdfs.items():
        assert_limits_are_the_models(ET.fromstring(text), name)


def test_rpy_recovers_any_rotation():
    """derive.emit.urdf._rpy on random rotations (the shipped joint frames all have pitch 0, so they
    cannot show a pitch error): Rz(yaw) Ry(pitch) Rx(roll) of its angles, built here with NumPy, is
    the rotation it was given, gimbal lock included."""
    from derive.emit.urdf import _rpy

    def rot(axis: int, t: float) -> np.ndarray:
        c, s = np.cos(t), np.sin(t)
        i, j = [(1, 2), (2, 0), (0, 1)][axis]
        r = np.eye(3)
        r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
        return r

    rng = np.random.default_rng(12)
    cases = [np.linalg.qr(rng.normal(size=(3, 3)))[0] for _ in range(200)]
    cases = [r if np.linalg.det(r) > 0 else -r for r in cases]
    cases += [rot(2, 0.3) @ rot(1, np.pi / 2) @ rot(0, 0.2), rot(1, -np.pi / 2) @ rot(0, 1.1)]
    for r in cases:
        roll, pitch, yaw = _rpy(r)
        np.testing.assert_allclose(rot(2, yaw) @ rot(1, pitch) @ rot(0, roll), r, atol=1e-9)


def test_write_urdf_creates_a_nested_output_folder(tmp_path):
    """derive all --out may name a folder that does not exist yet, several levels deep."""
    from derive.emit.urdf import write_urdf

    paths = write_urdf(tmp_path / "a" / "b")
    assert sorted(p.name for p in paths) == sorted(URDF_FILES)
    assert all(p.read_text(encoding="utf-8") == urdf_texts()[p.name] for p in paths)
