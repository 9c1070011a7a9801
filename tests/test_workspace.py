"""Workspace bounds: IPOPT optimum vs dense sampling, and the invariance claims (theta1, theta2)."""

from __future__ import annotations

import numpy as np
import pytest

import derive
from derive.ik import workspace as ws
from derive.symbolic.arms import load_model


@pytest.fixture(scope="module")
def bounds():
    return ws.optimize_bounds("left"), ws.grid_bounds("left")


def _distance_via_api(q: np.ndarray) -> np.ndarray:
    """Independent route: the public WHERE, not workspace.distance_function."""
    return np.linalg.norm(derive.where(np.atleast_2d(q), "left")[:, :3, 3], axis=1)


def test_optimum_agrees_with_dense_sampling(bounds):
    opt, grid = bounds
    tol = ws.grid_tolerance("left")
    assert opt["min"].distance <= grid["min"].distance + 1e-12
    assert opt["max"].distance >= grid["max"].distance - 1e-12
    assert grid["min"].distance - opt["min"].distance <= tol
    assert opt["max"].distance - grid["max"].distance <= tol


def test_optimum_is_within_limits_and_reproduced_by_where(bounds):
    m = load_model("left")
    for e in bounds[0].values():
        q = np.array(e.q)
        assert np.all(q >= np.array(m.q_min) - 1e-12) and np.all(q <= np.array(m.q_max) + 1e-12)
        assert _distance_via_api(q)[0] == pytest.approx(e.distance, abs=1e-12)


def test_optimum_beats_a_fine_local_grid(bounds):
    """A 0.05-degree grid around each optimum over (theta3, theta4), clipped to the limits, cannot beat it."""
    m = load_model("left")
    opt = bounds[0]
    h = np.radians(np.linspace(-2, 2, 81))
    for name, e in opt.items():
        t3 = np.clip(e.q[2] + h, m.q_min[2], m.q_max[2])
        t4 = np.clip(e.q[3] + h, m.q_min[3], m.q_max[3])
        a, b = np.meshgrid(t3, t4, indexing="ij")
        q = np.column_stack([np.zeros(a.size), np.zeros(a.size), a.ravel(), b.ravel()])
        r = _distance_via_api(q)
        if name == "min":
            assert r.min() >= e.distance - 1e-9
        else:
            assert r.max() <= e.distance + 1e-9


def test_theta1_and_theta2_do_not_change_the_distance():
    m = load_model("left")
    rng = np.random.default_rng(7)
    q = rng.uniform(m.q_min, m.q_max, size=(100, 4))
    base = _distance_via_api(q)
    for k in (0, 1):
        q2 = q.copy()
        q2[:, k] = rng.uniform(m.q_min[k], m.q_max[k], size=100)
        assert np.max(np.abs(_distance_via_api(q2) - base)) < 1e-12
    inv = ws.invariance("left")
    assert inv["theta1"] < 1e-12 and inv["theta2"] < 1e-12


def test_other_joints_do_change_the_distance():
    """The invariance test is not vacuous: theta3 and theta4 do move the distance."""
    m = load_model("left")
    rng = np.random.default_rng(8)
    q = rng.uniform(m.q_min, m.q_max, size=(50, 4))
    base = _distance_via_api(q)
    for k in (2, 3):
        q2 = q.copy()
        q2[:, k] = rng.uniform(m.q_min[k], m.q_max[k], size=50)
        assert np.max(np.abs(_distance_via_api(q2) - base)) > 1e-3


def test_distance_function_matches_where():
    m = load_model("left")
    q = np.random.default_rng(9).uniform(m.q_min, m.q_max, size=(20, 4))
    assert np.allclose(ws.distance_function("left")(*q.T), _distance_via_api(q), atol=1e-12)


def test_grid_axes_include_the_limits():
    m = load_model("left")
    for k, axis in zip((1, 2, 3), ws.grid_axes("left")):
        assert axis[0] == m.q_min[k] and axis[-1] == m.q_max[k]
        assert np.max(np.diff(axis)) <= ws.GRID_STEPS[k - 1] + 1e-12


def test_bad_arm_raises():
    with pytest.raises(ValueError, match="arm"):
        ws.optimize_bounds("middle")


@pytest.mark.parametrize("arm", ["left", "right"])
def test_committed_reach_shell_is_the_computed_one(arm):
    """derive.ik.reach commits the shipped model's bounds (an unreachable IK answer states them at no
    cost): they are optimize_bounds of the current shipped model file."""
    from derive.ik import reach

    assert reach.SHIPPED_SHA256 == derive.load_model(arm).data_hash, \
        "the shipped model changed: update SHIPPED_SHA256/MIN_M/MAX_M in derive/ik/reach.py from optimize_bounds"
    b = ws.optimize_bounds(arm)
    assert reach.SHIPPED_MIN_M == pytest.approx(b["min"].distance, abs=1e-12)
    assert reach.SHIPPED_MAX_M == pytest.approx(b["max"].distance, abs=1e-12)
    shell = reach.reach_shell(arm)
    assert (shell.min_m, shell.max_m) == (reach.SHIPPED_MIN_M, reach.SHIPPED_MAX_M)


def test_save_plot_names_the_arm_and_the_bounds(tmp_path, monkeypatch):
    """derive.ik.workspace.save_plot (derive workspace --plot): a PNG whose views are titled with the arm
    asked for and whose histogram marks the exact bounds; the figure is read back before it is closed."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from derive.ik.workspace import optimize_bounds, save_plot

    seen = {}
    real_savefig = Figure.savefig

    def capture(fig, *args, **kwargs):
        seen["titles"] = [a.get_title() for a in fig.axes]
        seen["lines"] = [line.get_xdata()[0] for line in fig.axes[2].get_lines()]
        return real_savefig(fig, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", capture)
    out = save_plot(tmp_path / "ws.png", "right", n=200)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert seen["titles"][:2] == ["right arm, top view (x0, y0)", "right arm, side view (x0, z0)"]
    want = sorted(e.distance for e in optimize_bounds("right").values())
    assert sorted(seen["lines"]) == pytest.approx(want, rel=1e-12)
