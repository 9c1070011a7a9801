"""The right arm is the sagittal mirror of the left: every frame and every COM, at random q."""

import numpy as np
import sympy as sp

from derive.symbolic import kinematics
from derive.numeric import api as numeric
from derive.symbolic.arms import mirror_map
from derive.symbolic.arms import load_model
from derive.symbolic.symbols import Q, QG
from tests.conftest import random_q


def _origins(arm):
    """Base-frame origins of frames 1..4, tool and both fingers, and every body COM."""
    mats = list(kinematics.base_transforms(arm)) + [kinematics.where(arm)]
    mats += list(kinematics.finger_frames(arm).values())
    pts = [m[:3, 3] for m in mats]
    model = load_model(arm)
    frame_of = {str(i + 1): kinematics.base_transforms(arm)[i] for i in range(4)}
    frame_of["0"] = sp.eye(4)
    for name in ("tool", "finger_upper", "finger_lower"):
        frame_of[name] = kinematics.fk(arm) * kinematics.fixed_frame(arm, name)
    for body in sorted(model.bodies.values(), key=lambda b: b.name):
        t = frame_of[body.frame]
        pts.append(t[:3, :3] * sp.Matrix(body.com) + t[:3, 3])
    return numeric.compile_matrix(sp.Matrix.hstack(*pts), Q + QG, arm)


def test_right_frames_are_mirrored_left():
    mm = mirror_map()
    reflect = np.eye(3)
    reflect["xyz".index(mm.plane_normal)] *= -1
    signs = np.array(mm.joint_signs, dtype=float)
    left, right = _origins("left"), _origins("right")
    rng = np.random.default_rng(11)
    q = random_q("left", 500, seed=11)
    g = rng.uniform(-1.5, 0.3, (500, 2))
    pl = left(*q.T, *g.T)
    pr = right(*(q * signs).T, *g.T)
    np.testing.assert_allclose(pr, np.einsum("ij,njk->nik", reflect, pl), atol=1e-12)


def test_mirror_preserves_limits_as_a_set():
    """The mirrored joint ranges s*[q_min, q_max] are the right arm's limits (symmetric joints)."""
    s = np.array(mirror_map().joint_signs)
    left, right = load_model("left"), load_model("right")
    lo = np.minimum(s * left.q_min, s * left.q_max)
    hi = np.maximum(s * left.q_min, s * left.q_max)
    np.testing.assert_allclose(lo, right.q_min)
    np.testing.assert_allclose(hi, right.q_max)


def test_mirror_maps_inertia_consistently():
    """Inertia eigenvalues are mirror-invariant; the COM distance to its frame origin too."""
    left, right = load_model("left"), load_model("right")
    for name, b in left.bodies.items():
        r = right.bodies[name]
        np.testing.assert_allclose(np.linalg.eigvalsh(r.inertia), np.linalg.eigvalsh(b.inertia), atol=1e-15)
        assert np.linalg.norm(r.com) == np.linalg.norm(b.com)
