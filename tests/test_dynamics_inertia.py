"""The inertia reading (mass.inertia_reference), recomputed here by hand from the printed numbers:
under "frame origin, +integral(xy dm)" forearm + gripper block = forearm with gripper (0.15 %), under
the COM reading they miss by > 10 %; the URDF/dynamics tensors follow the declared reading."""

import numpy as np
import pytest

import derive
from derive.symbolic.inertia import com_tensor, origin_tensor
from derive.verify import driver


def _printed(body):
    return np.array(body.inertia, dtype=float)


def _steiner(m, c):
    c = np.asarray(c)
    return m * (c @ c * np.eye(3) - np.outer(c, c))


def _residual(about_origin: bool, negate_products: bool) -> float:
    m = derive.load_model("left")
    b, tool = m.bodies, m.frames["tool"]
    flip = np.where(np.eye(3) > 0, 1.0, -1.0) if negate_products else np.ones((3, 3))
    t = {n: _printed(b[n]) * flip for n in ("forearm", "forearm_with_gripper", "gripper_block")}
    r, p = np.array(tool.rotation), np.array(tool.origin)
    block_com4 = r @ np.array(b["gripper_block"].com) + p
    if about_origin:
        block_c = t["gripper_block"] - _steiner(b["gripper_block"].mass, b["gripper_block"].com)
        lhs = t["forearm"] + r @ block_c @ r.T + _steiner(b["gripper_block"].mass, block_com4)
        rhs = t["forearm_with_gripper"]
    else:
        lhs = (t["forearm"] + _steiner(b["forearm"].mass, b["forearm"].com) + r @ t["gripper_block"] @ r.T
               + _steiner(b["gripper_block"].mass, block_com4))
        rhs = t["forearm_with_gripper"] + _steiner(b["forearm_with_gripper"].mass, b["forearm_with_gripper"].com)
    return float(np.abs(lhs - rhs).max() / np.abs(rhs).max())


def test_redundancy_decides_the_reading():
    assert _residual(True, True) < 2e-3
    assert min(_residual(False, False), _residual(False, True), _residual(True, False)) > 20 * _residual(True, True)


def test_item_and_model_agree_with_the_hand_computation():
    it = driver.check("mass.inertia_reference")
    assert it["status"] in ("match", "approximate")
    assert it["derived"]["declared"] == ["frame_origin", "integral"]
    m = derive.load_model("left")
    assert (m.inertia_reference, m.inertia_products) == ("frame_origin", "integral")


def test_tensors_follow_the_declared_reading(arm):
    m = derive.load_model(arm)
    for name, body in m.bodies.items():
        tensor = _printed(body) * np.where(np.eye(3) > 0, 1.0, -1.0)
        np.testing.assert_allclose(origin_tensor(m, name), tensor, atol=1e-15)
        np.testing.assert_allclose(com_tensor(m, name), tensor - _steiner(body.mass, body.com), atol=1e-15)
        assert np.linalg.eigvalsh(com_tensor(m, name)).min() > 0


def test_physical_reports_the_principal_moments_and_the_triangle_margin():
    """derive.symbolic.inertia.physical on tensors built from known principal moments (a rotation R
    applied: R diag(I) R^T): the smallest moment and min(Ia + Ib - Ic), which is negative exactly when
    no rigid body has those moments."""
    from derive.symbolic.inertia import physical

    rng = np.random.default_rng(4)
    for moments in ((1.0, 2.0, 2.5), (1.0, 1.0, 3.0), (0.5, 2.0, 2.0), (2.0, 3.0, 4.0)):
        a, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        tensor = a @ np.diag(moments) @ a.T
        i1, i2, i3 = sorted(moments)
        smallest, margin = physical(tensor)
        assert smallest == pytest.approx(i1, abs=1e-12)
        assert margin == pytest.approx(i1 + i2 - i3, abs=1e-12)
    # a real body: point masses' tensor about their COM meets the triangle inequality
    pts, m = rng.normal(size=(6, 3)), rng.uniform(0.1, 1.0, 6)
    pts -= (m[:, None] * pts).sum(0) / m.sum()
    tensor = sum(mi * (p @ p * np.eye(3) - np.outer(p, p)) for mi, p in zip(m, pts))
    assert physical(tensor)[0] > 0 and physical(tensor)[1] >= -1e-12
