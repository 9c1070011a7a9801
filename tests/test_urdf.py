"""URDF: its kinematic chain, walked with plain NumPy, reproduces derive.where and the finger frames."""

import xml.etree.ElementTree as ET

import numpy as np
import sympy as sp

import derive
from derive.symbolic import kinematics
from derive.numeric import api as numeric
from derive.symbolic.symbols import Q, QG
from derive.emit.urdf import render_urdf
from tests.conftest import random_q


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
    """Base -> ``child`` transform by walking the URDF joints upward."""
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
        values = dict(zip(["pan_joint", "tilt_joint", "roll_joint", "elbow_joint"], q))
        values.update(finger_upper_joint=g[0], finger_lower_joint=g[1])
        np.testing.assert_allclose(_chain(robot, "tool", values), derive.where(q, arm), atol=1e-9)
        f = fingers(*q, *g)
        np.testing.assert_allclose(_chain(robot, "finger_upper", values), f[:, :4], atol=1e-9)
        np.testing.assert_allclose(_chain(robot, "finger_lower", values), f[:, 4:], atol=1e-9)


def test_urdf_limits_and_masses(arm):
    robot = ET.fromstring(render_urdf(arm))
    m = derive.load_model(arm)
    limits = {j.get("name"): j.find("limit") for j in robot.findall("joint") if j.get("type") == "revolute"}
    for name, lo, hi in zip(["pan_joint", "tilt_joint", "roll_joint", "elbow_joint"], m.q_min, m.q_max):
        assert abs(float(limits[name].get("lower")) - lo) < 1e-12 and abs(float(limits[name].get("upper")) - hi) < 1e-12
    total = sum(float(l.find("inertial/mass").get("value")) for l in robot.findall("link") if l.find("inertial") is not None)
    b = m.bodies
    expect = sum(b[n].mass for n in ("shoulder_fixed", "pan", "tilt", "roll", "forearm_with_gripper"))
    assert abs(total - expect) < 1e-9  # forearm + both fingers = forearm with gripper
