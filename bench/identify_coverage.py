"""Coverage of the identification uncertainty over many seeds (longer than tests/test_identify.py):
8 planned poses measured twice, noise sigma 0.05 N*m, two perturbed-CAD true models, 200 seeds each.
Run: .venv/bin/python bench/identify_coverage.py"""
import numpy as np, sys
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[1]))
from tests.test_identify import _true_model, SIGMA_NM
from derive.calibrate.fit import fit, measured_nm
from derive.calibrate.plan import plan_poses
from derive.numeric import sensors
from derive.numeric.api import gravity_torque
from derive.symbolic.arms import load_model
from derive.symbolic.regressor import base_values
cad = load_model("left")
for seed_model in (7, 8):
    true = _true_model(seed_model)
    q = np.repeat(plan_poses(cad, 8), 2, axis=0)
    tau = gravity_torque(q, true)
    truth = np.concatenate([base_values(true), np.array(true.torque_nm_per_unit)*np.array(true.torque_sign)*np.array(true.torque_offset_units)])
    zs = []
    for s in range(200):
        raw = sensors.torque_to_sensor_units(tau + np.random.default_rng(1000+s).normal(0, SIGMA_NM, tau.shape), true)
        f = fit(cad, q, measured_nm(cad, raw))
        zs.append((f.x - truth)/f.uncertainty)
    zs = np.array(zs)
    print(seed_model, "coverage 1.96u:", np.mean(np.abs(zs) <= 1.96), "per param:", np.round(np.mean(np.abs(zs) <= 1.96, axis=0), 3), "mean z", np.round(zs.mean(0), 2))
