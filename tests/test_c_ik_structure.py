"""The structure the embedded IK relies on (derive.emit.codegen.ik_structure), checked numerically with the
NumPy model: the distance from the frame-2 origin to the tool point depends on theta4 only, and the
closed form parametrised by the pan angle reproduces q."""

from __future__ import annotations

import numpy as np

import derive
from derive.emit import codegen
from derive.symbolic import kinematics as kin
from derive.numeric.api import compile_matrix
from derive.symbolic.symbols import Q, parameter_values


def test_distance_o2_to_tool_depends_on_theta4_only(arm: str) -> None:
    m = derive.load_model(arm)
    rng = np.random.default_rng(31)
    o2 = compile_matrix(kin.base_transforms(arm)[1][:3, 3], tuple(Q), arm)
    for theta4 in rng.uniform(m.q_min[3], m.q_max[3], 5):
        q = rng.uniform(m.q_min, m.q_max, (200, 4))
        q[:, 3] = theta4
        d = np.linalg.norm(derive.where(q, arm)[:, :3, 3] - o2(*q.T)[..., 0], axis=1)
        assert np.ptp(d) < 1e-12
    # ... and it does change with theta4
    q = np.zeros((2, 4))
    q[1, 3] = 1.0
    d = np.linalg.norm(derive.where(q, arm)[:, :3, 3] - o2(*q.T)[..., 0], axis=1)
    assert abs(d[1] - d[0]) > 1e-3


def test_structure_coefficients_match_model(arm: str) -> None:
    """|p_2|^2 = K0 + Kc cos theta4 + Ks sin theta4, with O_2 from the numeric model."""
    s = codegen.ik_structure(arm)
    values = parameter_values(derive.load_model(arm))
    k0, kc, ks = (float(s[k].xreplace(values)) for k in ("K0", "Kc", "Ks"))
    m = derive.load_model(arm)
    q = np.random.default_rng(32).uniform(m.q_min, m.q_max, (300, 4))
    o2 = compile_matrix(kin.base_transforms(arm)[1][:3, 3], tuple(Q), arm)(*q.T)[..., 0]
    d2 = np.sum((derive.where(q, arm)[:, :3, 3] - o2) ** 2, axis=1)
    assert np.abs(d2 - (k0 + kc * np.cos(q[:, 3]) + ks * np.sin(q[:, 3]))).max() < 1e-12
    assert float(s["delta"].xreplace(values)) == m.distances["d2"] * (1 if arm == "left" else -1)
