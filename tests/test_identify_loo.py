"""Leave-one-pose-out of `derive identify` in closed form (derive.calibrate.analysis.loo) against the
brute-force route: one refit per held-out pose (derive.calibrate.fit.fit on the other poses, the
noise level held at the whole campaign's) and its prediction of the held-out pose. Also: the fit
and its report never hold NaN, whatever the campaign (one reading, one pose repeated, noise-free)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from derive.calibrate import analysis
from derive.calibrate.command import EXAMPLE, fit_report
from derive.calibrate.fit import fit, measured_nm, predict_nm
from derive.calibrate.plan import plan_poses
from derive.calibrate.readings import read_readings
from derive.numeric import sensors
from derive.numeric.api import gravity_torque
from derive.symbolic.arms import load_model

CAD = load_model("left")
MODELS = {"left": CAD, "right": load_model("right")}


def _campaign(q: np.ndarray, seed: int, missing: float = 0.0, sigma: float = 0.05) -> np.ndarray:
    """Readings z (N, 4) N*m in the model's torque sign at poses q: CAD torques plus noise and offsets."""
    rng = np.random.default_rng(seed)
    z = gravity_torque(q, CAD) + np.array([0.3, -0.2, 0.1, 0.05]) + rng.normal(0, sigma, (len(q), 4))
    z[rng.random(z.shape) < missing] = np.nan
    return z


def _brute_force(q: np.ndarray, z: np.ndarray, sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """(residual (N, 4), rank of the fit without each pose): refit on the other poses, predict the pose."""
    out, ranks = np.full(z.shape, np.nan), []
    for i in range(len(q)):
        keep = np.arange(len(q)) != i
        f = fit(CAD, q[keep], z[keep], sigma_nm=sigma)
        out[i] = z[i] - predict_nm(CAD, f, q[i:i + 1])[0]
        ranks.append(f.rank)
    return out, np.array(ranks)


def _random_poses(n: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(CAD.q_min, CAD.q_max, (n, 4))


@pytest.mark.parametrize("n, missing, seed", [(12, 0.0, 1), (15, 0.2, 2), (40, 0.1, 3), (9, 0.3, 4)])
def test_closed_form_equals_the_refits(n, missing, seed):
    q = _random_poses(n, seed)
    z = _campaign(q, seed, missing)
    full = fit(CAD, q, z)
    lo = analysis.loo(CAD, q, z)
    assert lo.sigma_nm == full.sigma_nm
    brute, ranks = _brute_force(q, z, full.sigma_nm)
    assert np.array_equal(lo.determined, ranks == full.rank)
    ok = lo.determined
    assert ok.sum() >= n - 2
    np.testing.assert_array_equal(np.isnan(lo.residual[ok]), np.isnan(z[ok]))
    np.testing.assert_allclose(lo.residual[ok], brute[ok], rtol=0, atol=1e-9)
    assert np.all(np.isnan(lo.residual[~ok]))


def test_a_pose_that_alone_excites_a_direction_is_undetermined():
    """Only the first pose reads axis 3: without it nothing predicts axis 3's offset, so that pose has
    no leave-one-pose-out value (NaN, null in the report); the others match their refits."""
    q = plan_poses(CAD, 8)
    z = _campaign(q, 5)
    z[1:, 2] = np.nan
    full = fit(CAD, q, z)
    lo = analysis.loo(CAD, q, z)
    brute, ranks = _brute_force(q, z, full.sigma_nm)
    assert not lo.determined[0] and ranks[0] < full.rank
    assert np.all(np.isnan(lo.residual[0]))
    assert np.all(lo.determined[1:]) and np.all(ranks[1:] == full.rank)
    np.testing.assert_allclose(lo.residual[1:], brute[1:], rtol=0, atol=1e-9)


def test_the_documents_readings():
    """The document's 5 poses (rank 9 of 10): without the pose at q = 0 (line 2) the other four excite
    only 7 directions, so it is undetermined; the four others match their refits."""
    r = read_readings(EXAMPLE, MODELS, check_limits=False)
    z = measured_nm(CAD, r.raw)
    full = fit(CAD, r.q, z)
    lo = analysis.loo(CAD, r.q, z)
    brute, ranks = _brute_force(r.q, z, full.sigma_nm)
    assert r.lines[0] == 2 and lo.determined.tolist() == [False, True, True, True, True]
    assert ranks.tolist() == [7, 9, 9, 9, 9] and full.rank == 9
    ok = lo.determined
    np.testing.assert_allclose(lo.residual[ok], brute[ok], rtol=0, atol=1e-9, equal_nan=True)


def test_repeated_poses_are_determined():
    q = np.repeat(plan_poses(CAD, 6), 3, axis=0)
    z = _campaign(q, 6)
    lo = analysis.loo(CAD, q, z)
    brute, _ = _brute_force(q, z, fit(CAD, q, z).sigma_nm)
    assert lo.determined.all()
    np.testing.assert_allclose(lo.residual, brute, rtol=0, atol=1e-9)


def _no_nan(obj: object) -> None:
    """``obj`` dumped as strict JSON (NaN or an infinity raises)."""
    json.loads(json.dumps(obj, allow_nan=False))


@pytest.mark.parametrize("label, q, mask", [
    ("one pose repeated 20 times", np.repeat(plan_poses(CAD, 8)[:1], 20, axis=0), None),
    ("3 noise-free poses", np.radians([[0, 0, 0, 0], [0, -90, 0, 0], [0, -90, -90, 0]]), None),
    ("3 poses", plan_poses(CAD, 3), None),
    ("one reading per axis at 2 poses", plan_poses(CAD, 3)[:2], np.array([[1, 1, 0, 0], [0, 0, 1, 1]], bool)),
])
def test_fit_and_report_are_finite(label, q, mask):
    """Campaigns that determine only part of the model (and noise-free ones, whose residual is zero):
    every fitted value and uncertainty is finite, the report is strict JSON, undetermined values null."""
    raw = sensors.torque_to_sensor_units(gravity_torque(q, CAD), CAD)
    if label != "3 noise-free poses":
        raw = raw + np.random.default_rng(7).normal(0, 20, raw.shape) * (label != "one pose repeated 20 times")
    if mask is not None:
        raw = np.where(mask, raw, np.nan)
    from derive.calibrate.readings import Readings

    r = Readings("left", q, raw, tuple(range(2, 2 + len(q))), "x.csv")
    f = fit(CAD, q, measured_nm(CAD, raw))
    assert np.all(np.isfinite(f.x)) and np.all(np.isfinite(f.uncertainty)) and np.isfinite(f.sigma_nm)
    assert np.all(f.uncertainty[~f.identifiable] > 0)
    rep = fit_report(CAD, r, f, "0" * 64)
    _no_nan(rep)
    assert all(p["fitted_u"] is not None for p in rep["base_parameters"])


def test_single_reading_fit_is_finite_and_warns():
    """The Python fit of one reading: the prior's guess with a warning (the command refuses it)."""
    q = plan_poses(CAD, 8)[:1]
    z = np.full((1, 4), np.nan)
    z[0, 1] = 2.0
    f = fit(CAD, q, z)
    assert f.dof == 0 and f.rank == 1 and any("no residual degrees of freedom" in w for w in f.warnings)
    assert np.all(np.isfinite(f.x)) and np.all(np.isfinite(f.uncertainty))
    lo = analysis.loo(CAD, q, z)
    assert not lo.determined.any() and np.all(np.isnan(lo.residual))
