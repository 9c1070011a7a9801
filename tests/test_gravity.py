"""Gravity: potential-energy gradient vs the document's recursive formula vs finite differences."""

import numpy as np
import sympy as sp

import derive
from derive.symbolic import gravity
from derive.numeric import api as numeric
from derive.symbolic.symbols import PAYLOAD, Q
from tests.conftest import random_q


def test_potential_gradient_equals_recursive_formula(arm):
    q = random_q(arm, 2000, seed=7)
    args = Q + (PAYLOAD,)
    pot = numeric.compile_matrix(gravity.torque_from_potential(arm), args, arm)(*q.T, 0.25)
    rec = numeric.compile_matrix(gravity.document_moments(arm), args, arm)(*q.T, 0.25)
    np.testing.assert_allclose(pot, -rec, atol=1e-10)


def test_holding_torque_is_gradient_of_potential_numerically(arm):
    v = numeric.compile_matrix(sp.Matrix([gravity.potential_energy(arm)]), Q + (PAYLOAD,), arm)
    h = 1e-6
    for q in random_q(arm, 50, seed=8):
        fd = []
        for i in range(4):
            dq = np.zeros(4)
            dq[i] = h
            fd.append((v(*(q + dq), 0.5) - v(*(q - dq), 0.5)).item() / (2 * h))
        np.testing.assert_allclose(derive.gravity_torque(q, arm, payload_kg=0.5), fd, atol=1e-7)


def test_payload_adds_the_weight_at_the_tool(arm):
    """tau(m) - tau(0) = J_v^T (m g e_z): the payload's holding torque through the Jacobian."""
    m = derive.load_model(arm)
    for q in random_q(arm, 20, seed=9):
        extra = derive.gravity_torque(q, arm, 1.5) - derive.gravity_torque(q, arm, 0.0)
        force = -1.5 * m.gravity_g * np.array(m.gravity_direction)  # support force = -m g
        np.testing.assert_allclose(extra, derive.jacobian(q, arm)[:3].T @ force, atol=1e-10)


def test_pan_axis_carries_no_gravity_torque(arm):
    """z0 is vertical (gravity along -z0): no torque about the pan axis, at any q."""
    np.testing.assert_allclose(derive.gravity_torque(random_q(arm, 100, seed=10), arm)[:, 0], 0, atol=1e-12)
