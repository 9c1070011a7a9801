"""The MuJoCo models (generated/mujoco): they load without a warning, every body has an explicit inertial,
the mass model is the C dynamics' one (fingers massless, welded), the limits, actuators and sensors are
the model file's; MuJoCo agrees with the C library on 10^4 random in-limit states per arm, with and without
payload (tool site vs ade_where, mj_fullM vs ade_mass_matrix, qfrc_bias vs ade_bias, mj_inverse vs
ade_inverse_dynamics, mj_forward's qacc vs ade_forward_dynamics); the tool frame's rotation carries an
inertia correctly, fused (fusestatic) or not; both arms mounted as in ade_arms.urdf."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from tests.mujoco_support import ARM_ID, C, comparison_model, full_mass, mujoco, warnings_captured

import derive
from derive.emit.mjcf import MJCF_FILES, mjcf_texts, render_both, render_mjcf
from derive.emit.urdf import JOINTS, MOUNT_Y_M
from derive.symbolic.arms import mirror_map
from derive.symbolic.inertia import com_tensor, link_bodies

ROOT = Path(__file__).resolve().parents[1]
N_STATES = 10_000
PAYLOADS = (0.0, 0.35)
BOUNDS = {"site_m": 1e-12, "mass": 1e-10, "bias": 1e-10, "inverse": 1e-10, "forward": 1e-9}


@pytest.fixture(scope="module")
def c() -> C:
    return C()


@pytest.mark.parametrize("name", MJCF_FILES)
def test_loads_without_warning(name: str, capfd: pytest.CaptureFixture[str]) -> None:
    with warnings_captured() as messages:
        m = mujoco.MjModel.from_xml_path(str(ROOT / "generated" / "mujoco" / name))
        d = mujoco.MjData(m)
        for _ in range(100):
            mujoco.mj_step(m, d)
    out = capfd.readouterr()
    assert messages == [] and out.out == "" and out.err == "", (messages, out)
    assert all(w.number == 0 for w in d.warning)


def test_committed_files_are_the_emitter_output() -> None:
    """(tests/test_generated.py checks all of generated/; this names the MJCF files when they are stale.)"""
    for name, text in mjcf_texts().items():
        assert (ROOT / "generated" / "mujoco" / name).read_text(encoding="utf-8") == text, f"{name}: run `derive all`"


@pytest.mark.parametrize("name", MJCF_FILES)
def test_every_body_has_an_explicit_inertial(name: str) -> None:
    root = ET.fromstring((ROOT / "generated" / "mujoco" / name).read_text(encoding="utf-8"))
    compiler = root.find("compiler")
    assert compiler.get("inertiafromgeom") == "false" and compiler.get("balanceinertia") == "false"
    assert compiler.get("fusestatic") == "false"
    bodies = root.iter("body")
    missing = [b.get("name") for b in bodies if len(b.findall("inertial")) != 1]
    assert not missing, f"bodies without exactly one <inertial>: {missing}"


def test_mass_model_is_the_c_dynamics_one(arm: str) -> None:
    """Link i carries body link_bodies[i] (forearm WITH gripper on link 4), inertia about the COM under the
    declared reading; base = shoulder_fixed; fingers, tool and payload massless; no finger joints."""
    model = derive.load_model(arm)
    m = mujoco.MjModel.from_xml_string(render_mjcf(arm))
    assert m.nq == m.nv == 4 and m.nu == 4
    for i, body in enumerate(("shoulder_fixed", *link_bodies(model))):
        b = m.body(f"{arm}_base" if i == 0 else f"{arm}_link{i}")
        assert b.mass[0] == model.bodies[body].mass
        np.testing.assert_allclose(b.ipos, model.bodies[body].com, atol=1e-15)
        # MuJoCo stores the principal moments and axes: rebuild the COM tensor in the body frame
        r = np.zeros(9)
        mujoco.mju_quat2Mat(r, b.iquat)
        r = r.reshape(3, 3)
        np.testing.assert_allclose(r @ np.diag(b.inertia) @ r.T, com_tensor(model, body), atol=1e-15)
    for name in ("finger_upper", "finger_lower", "tool", "payload"):
        assert m.body(f"{arm}_{name}").mass[0] == 0.0 and not m.body(f"{arm}_{name}").inertia.any()
    assert m.body_mass.sum() == pytest.approx(sum(model.bodies[b].mass for b in ("shoulder_fixed", *link_bodies(model))),
                                              rel=1e-15)


def test_limits_actuators_and_sensors(arm: str) -> None:
    model = derive.load_model(arm)
    m = mujoco.MjModel.from_xml_string(render_mjcf(arm))
    for i, j in enumerate(JOINTS):
        jnt = m.joint(f"{arm}_{j}_joint")
        assert jnt.limited[0] == 1 and tuple(jnt.range) == (model.q_min[i], model.q_max[i])
        act = m.actuator(f"{arm}_{j}")
        assert act.trnid[0] == jnt.id and act.gear[0] == 1.0 and act.ctrllimited[0] == 1
        assert tuple(act.ctrlrange) == (-model.effort_max[i], model.effort_max[i])
        assert m.dof_damping[jnt.dofadr[0]] == 0.0 and m.dof_armature[jnt.dofadr[0]] == 0.0
    kinds = [mujoco.mjtSensor(t).name for t in m.sensor_type]
    assert kinds == ["mjSENS_JOINTPOS"] * 4 + ["mjSENS_JOINTVEL"] * 4 + ["mjSENS_FRAMEPOS"]
    assert np.all(m.geom_contype == 0) and np.all(m.geom_conaffinity == 0)
    assert m.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    np.testing.assert_array_equal(m.opt.gravity, model.gravity_g * np.asarray(model.gravity_direction))
    assert m.opt.timestep == 0.001
    if model.actuator_placeholder:
        assert "PLACEHOLDERS" in render_mjcf(arm)


def _state(rng: np.random.Generator, model) -> tuple[np.ndarray, ...]:  # type: ignore[no-untyped-def]
    return (rng.uniform(model.q_min, model.q_max), rng.uniform(-3, 3, 4), rng.uniform(-10, 10, 4),
            rng.uniform(-30, 30, 4))


@pytest.mark.parametrize("payload", PAYLOADS)
def test_mujoco_agrees_with_the_c_library(arm: str, payload: float, c: C) -> None:
    """10^4 random in-limit states (q within the limits, qd in +-3 rad/s, qdd in +-10 rad/s^2, tau in +-30 N*m)."""
    model = derive.load_model(arm)
    m = comparison_model(render_mjcf(arm))
    m.body_mass[m.body(f"{arm}_payload").id] = payload
    d = mujoco.MjData(m)
    site = m.site(f"{arm}_tool").id
    rng = np.random.default_rng(2020 + ARM_ID[arm] + int(100 * payload))
    worst = dict.fromkeys(BOUNDS, 0.0) | {"site_rotation": 0.0}
    for _ in range(N_STATES):
        q, qd, qdd, tau = _state(rng, model)
        d.qpos[:], d.qvel[:], d.qfrc_applied[:] = q, qd, 0.0
        mujoco.mj_forward(m, d)
        t = c.where(arm, q)
        worst["site_m"] = max(worst["site_m"], np.abs(d.site_xpos[site] - t[:3, 3]).max())
        worst["site_rotation"] = max(worst["site_rotation"], np.abs(d.site_xmat[site].reshape(3, 3) - t[:3, :3]).max())
        worst["mass"] = max(worst["mass"], np.abs(full_mass(m, d) - c.mass(arm, q, payload)).max())
        worst["bias"] = max(worst["bias"], np.abs(d.qfrc_bias - c.bias(arm, q, qd, payload)).max())
        d.qacc[:] = qdd
        mujoco.mj_inverse(m, d)
        worst["inverse"] = max(worst["inverse"], np.abs(d.qfrc_inverse - c.inverse(arm, q, qd, qdd, payload)).max())
        d.qfrc_applied[:] = tau
        mujoco.mj_forward(m, d)
        worst["forward"] = max(worst["forward"], np.abs(d.qacc - c.forward(arm, q, qd, tau, payload)).max())
    print(f"{arm} payload {payload} kg, {N_STATES} states:", {k: f"{v:.1e}" for k, v in worst.items()})
    assert worst["site_rotation"] <= 1e-12
    for key, bound in BOUNDS.items():
        assert worst[key] <= bound, (key, worst[key])


def test_both_arms_mounted_as_in_the_urdf(c: C) -> None:
    """ade_arms.xml: each arm's tool site = its base offset (0, +-MOUNT_Y_M, 0) + ade_where; the mass
    matrix is block diagonal, each block its arm's; the right arm is the left one's mirror image."""
    m = comparison_model(render_both())
    d = mujoco.MjData(m)
    rng = np.random.default_rng(7)
    for _ in range(200):
        q = {arm: rng.uniform(derive.load_model(arm).q_min, derive.load_model(arm).q_max) for arm in ARM_ID}
        for arm in ARM_ID:
            d.qpos[[m.joint(f"{arm}_{j}_joint").qposadr[0] for j in JOINTS]] = q[arm]
        mujoco.mj_forward(m, d)
        full = full_mass(m, d)
        for arm, sign in zip(ARM_ID, (1.0, -1.0)):
            idx = [m.joint(f"{arm}_{j}_joint").dofadr[0] for j in JOINTS]
            want = c.where(arm, q[arm])[:3, 3] + [0.0, sign * MOUNT_Y_M, 0.0]
            assert np.abs(d.site_xpos[m.site(f"{arm}_tool").id] - want).max() <= 1e-12
            assert np.abs(full[np.ix_(idx, idx)] - c.mass(arm, q[arm])).max() <= 1e-10
        assert np.abs(full[:4, 4:]).max() == 0.0
    # the mirror: right at S q is the left at q reflected through the body's x-z plane
    s = np.array(mirror_map().joint_signs, dtype=float)
    ql = rng.uniform(derive.load_model("left").q_min, derive.load_model("left").q_max)
    d.qpos[:4], d.qpos[4:] = ql, s * ql
    mujoco.mj_forward(m, d)
    left, right = d.site_xpos[m.site("left_tool").id], d.site_xpos[m.site("right_tool").id]
    np.testing.assert_allclose(right, left * [1.0, -1.0, 1.0], atol=1e-12)


# ---- the tool frame's fixed rotation carries an inertia correctly --------------------------------------

def _with_tool_block(xml: str, arm: str, block: dict[str, str], fuse: bool, into: str = "tool") -> str:
    """``xml`` with a rigid body attached to ``<arm>_<into>`` (inertial given in that body's frame), and
    MuJoCo's fusestatic on or off."""
    root = ET.fromstring(xml)
    root.find("compiler").set("fusestatic", "true" if fuse else "false")
    parent = next(b for b in root.iter("body") if b.get("name") == f"{arm}_{into}")
    child = ET.SubElement(parent, "body", {"name": f"{arm}_block", "pos": "0 0 0"})
    ET.SubElement(child, "inertial", block)
    return ET.tostring(root, encoding="unicode")


def _block(model) -> tuple[float, np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """The document's gripper block, printed in the tool frame: mass, COM and inertia about the COM (tool
    axes, the declared reading): an anisotropic body whose frame is rotated from frame 4."""
    b = model.bodies["gripper_block"]
    return b.mass, np.array(b.com), com_tensor(model, "gripper_block")


def _attrs(mass: float, com: np.ndarray, inertia: np.ndarray) -> dict[str, str]:
    f = [inertia[0, 0], inertia[1, 1], inertia[2, 2], inertia[0, 1], inertia[0, 2], inertia[1, 2]]
    return {"pos": " ".join(repr(float(v)) for v in com), "mass": repr(float(mass)),
            "fullinertia": " ".join(repr(float(v)) for v in f)}


def _expected(c: C, arm: str, q: np.ndarray, mass: float, com_t: np.ndarray, i_t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """M and gravity torque of the arm (C) plus a rigid body fixed in the tool frame (COM com_t, inertia
    i_t about it, tool axes), composed from ade_where and ade_jacobian: v_c = v_T + w x (R com_t)."""
    t, j = c.where(arm, q), c.jacobian(arm, q)
    r = t[:3, :3]
    arm_vec = r @ com_t
    skew = np.array([[0, -arm_vec[2], arm_vec[1]], [arm_vec[2], 0, -arm_vec[0]], [-arm_vec[1], arm_vec[0], 0]])
    jc = j[:3] - skew @ j[3:]
    m_b = mass * jc.T @ jc + j[3:].T @ (r @ i_t @ r.T) @ j[3:]
    g_b = mass * 9.81 * jc[2]
    return c.mass(arm, q) + m_b, c.bias(arm, q, np.zeros(4)) + g_b


@pytest.mark.parametrize("fuse", [False, True], ids=["separate_bodies", "fusestatic"])
def test_tool_frame_rotation_carries_an_inertia(arm: str, fuse: bool, c: C) -> None:
    """A body fixed in the tool frame (4_TT: a rotation, x_T = y_4, y_T = z_4, z_T = x_4) gets its inertia
    and COM rotated into link 4 correctly, also when MuJoCo fuses the fixed frame into link 4 (fusestatic,
    what its URDF import forces): M and gravity equal the composition from the C library within 1e-12."""
    model = derive.load_model(arm)
    mass, com_t, i_t = _block(model)
    xml = _with_tool_block(render_mjcf(arm), arm, _attrs(mass, com_t, i_t), fuse)
    m = comparison_model(xml)
    if fuse:
        assert f"{arm}_tool" not in [m.body(i).name for i in range(m.nbody)], "fusestatic did not fuse the tool body"
    d = mujoco.MjData(m)
    rng = np.random.default_rng(11 + ARM_ID[arm])
    worst_m = worst_g = 0.0
    for _ in range(500):
        q = rng.uniform(model.q_min, model.q_max)
        d.qpos[:], d.qvel[:] = q, 0.0
        mujoco.mj_forward(m, d)
        want_m, want_g = _expected(c, arm, q, mass, com_t, i_t)
        worst_m = max(worst_m, np.abs(full_mass(m, d) - want_m).max())
        worst_g = max(worst_g, np.abs(d.qfrc_bias - want_g).max())
    assert worst_m <= 1e-12 and worst_g <= 1e-12, (worst_m, worst_g)


def test_a_mis_rotated_inertia_is_seen(arm: str, c: C) -> None:
    """The check above is not vacuous: the same block with its tool-frame inertia and COM taken as frame-4
    numbers (the rotation dropped) misses the composition by far more than its bound."""
    model = derive.load_model(arm)
    mass, com_t, i_t = _block(model)
    origin = np.array(model.frames["tool"].origin)
    xml = _with_tool_block(render_mjcf(arm), arm, _attrs(mass, origin + com_t, i_t), False, into="link4")
    m = comparison_model(xml)
    d = mujoco.MjData(m)
    q = np.array([0.3, 0.8, -0.4, 0.6])
    d.qpos[:] = q
    mujoco.mj_forward(m, d)
    want_m, want_g = _expected(c, arm, q, mass, com_t, i_t)
    assert np.abs(full_mass(m, d) - want_m).max() > 1e-5 and np.abs(d.qfrc_bias - want_g).max() > 1e-3


def assert_mjcf_limits_are_the_models(text: str, name: str, model_path=None) -> None:
    """Every joint of an MJCF file is an arm joint carrying its model's position limits (rad), and every
    motor its effort limit (N*m); each arm's four joints and motors are there, nothing else."""
    root = ET.fromstring(text)
    arms = ["left", "right"] if name == "ade_arms.xml" else [name[len("ade_"):-len(".xml")]]
    want_range, want_ctrl = {}, {}
    for arm in arms:
        m = derive.load_model(arm, model_path)
        for i, j in enumerate(JOINTS):
            want_range[f"{arm}_{j}_joint"] = (m.q_min[i], m.q_max[i])
            want_ctrl[f"{arm}_{j}"] = (-m.effort_max[i], m.effort_max[i])
    joints = {j.get("name"): j for j in root.iter("joint") if j.get("name") is not None}
    assert set(joints) == set(want_range), name
    for jname, (lo, hi) in want_range.items():
        have = tuple(float(x) for x in joints[jname].get("range").split())
        assert have == pytest.approx((lo, hi), rel=1e-15, abs=0.0), (name, jname)
    motors = {a.get("name"): a for a in root.find("actuator")}
    assert set(motors) == set(want_ctrl), name
    for aname, (lo, hi) in want_ctrl.items():
        have = tuple(float(x) for x in motors[aname].get("ctrlrange").split())
        assert have == pytest.approx((lo, hi), rel=1e-15, abs=0.0), (name, aname)


@pytest.mark.parametrize("name", MJCF_FILES)
def test_every_joint_limit_of_the_committed_files_is_the_models(name: str) -> None:
    """generated/mujoco/<name> as committed (the URDF twin: tests/test_urdf.py's assert_limits_are_the_models)."""
    assert_mjcf_limits_are_the_models((ROOT / "generated" / "mujoco" / name).read_text(encoding="utf-8"), name)


def test_mjcf_limits_follow_a_model_file(tmp_path: Path) -> None:
    """Another model file's limits and ratings reach every MJCF file: they come from the model, not the template."""
    text = (Path(derive.__file__).parent / "model" / "data" / "model.toml").read_text(encoding="utf-8")
    rated = text.replace("effort_nm = [30.0, 30.0, 30.0, 30.0]", "effort_nm = [11.0, 22.0, 8.5, 6.25]")
    assert rated != text
    path = tmp_path / "rated.toml"
    path.write_text(rated, encoding="utf-8")
    for name, mjcf in mjcf_texts(path).items():
        assert_mjcf_limits_are_the_models(mjcf, name, path)
    assert derive.load_model("left", path).effort_max == (11.0, 22.0, 8.5, 6.25)
