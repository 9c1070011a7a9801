# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Gravity identification of the ADE arm
#
# The document's measured torques (p. 21) against the model built from its printed mass properties
# (CAD) and against the model calibrated from those readings by `derive identify`, per joint; then the
# poses that `derive identify --plan` proposes for the next campaign. Conventions: docs/identify.md
# (holding torque τ in N·m; readings converted with the model's torque sign, scale and offsets).

# %%
import matplotlib.pyplot as plt
import numpy as np

import nbhelpers  # noqa: F401 - reproducible inline Matplotlib (notebooks/nbhelpers.py)

from derive.calibrate import analysis
from derive.calibrate.calibrated import calibrated_raw, model_from_raw
from derive.calibrate.command import DOCUMENT_POSES_DEG, EXAMPLE
from derive.calibrate.fit import fit, measured_nm
from derive.calibrate.plan import conditioning, plan_poses
from derive.calibrate.readings import read_readings
from derive.numeric.api import gravity_torque
from derive.symbolic.arms import load_model
from derive.symbolic.regressor import base_parameters

cad = load_model("left")
readings = read_readings(EXAMPLE, {"left": cad, "right": load_model("right")}, check_limits=False)
z = measured_nm(cad, readings.raw)  # N*m, model torque sign, sensor offset still inside
f = fit(cad, readings.q, z)
calibrated = model_from_raw(calibrated_raw(cad, f), "left")
print(f"{f.cells} readings at {len(readings.q)} poses; rank {f.rank} of {len(f.names)} unknowns; sigma {f.sigma_nm:.3f} N*m")

# %% [markdown]
# ## The base parameters
# Six identifiable combinations of masses and first moments (kg·m), fitted ± standard uncertainty,
# against the CAD values.

# %%
for name, expr, x, u, x0, ok in zip(f.names, list(base_parameters(cad).expressions) + [None] * 4, f.x,
                                    f.uncertainty, f.x_cad, f.identifiable):
    print(f"{name:<20} {x:+.4f} +- {u:.4f}  (CAD {x0:+.4f}) {'identified' if ok else 'NOT identified alone'}"
          + (f"   = {expr}" if expr is not None else ""))
for w in f.warnings:
    print("warning:", w)
assert f.rank == len(f.names) - 1  # five poses leave one direction unexcited

# %% [markdown]
# ## Measured vs CAD vs calibrated, per joint
# Measured: holding torque from the raw readings with the calibrated offsets removed; CAD: the printed
# mass properties; calibrated: the model written by `derive identify`.

# %%
hold = (z - f.offsets_nm)  # measured holding torque, calibrated offsets removed
tau_cad, tau_cal = gravity_torque(readings.q, cad), gravity_torque(readings.q, calibrated)
labels = [",".join(f"{v:g}" for v in row) for row in np.degrees(readings.q)]
fig, axes = plt.subplots(1, 4, figsize=(16, 3.6))
for j, ax in enumerate(axes):
    x = np.arange(len(labels))
    ax.plot(x, hold[:, j], "ko", label="measured")
    ax.plot(x, tau_cad[:, j], "s", mfc="none", label="CAD model")
    ax.plot(x, tau_cal[:, j], "x", label="calibrated")
    ax.set_xticks(x, labels, rotation=45, fontsize=7)
    ax.set_title(f"joint {j + 1} (N·m)")
axes[0].legend(fontsize=7)
fig.tight_layout()
plt.show()
rms = lambda r: np.sqrt(np.nanmean(r**2, axis=0))  # noqa: E731
before, after = rms(z - tau_cad), rms(hold - tau_cal)
print("rms per joint, CAD (no offsets):  ", np.round(before, 3))
print("rms per joint, calibrated:        ", np.round(after, 3))
assert np.all(after < before)

# %% [markdown]
# ## Leave one pose out, and the torque-sensor signs

# %%
loo = analysis.leave_one_pose_out(cad, readings.q, z)
print("leave-one-pose-out rms per joint:", np.round(rms(loo), 3))
for c in analysis.sign_choices(cad, readings.q, z):
    print(f"axis {c['joint']}: sign {c['model_sign']:+.0f} rms {c['rms_fit_model_sign_nm']:.3f}, flipped "
          f"{c['rms_fit_flipped_nm']:.3f} -> {'decided by the data' if c['decided_by_data'] else 'HYPOTHESIS'}")

# %% [markdown]
# ## The document's "model" table
# Can base parameters reproduce it, and is the least-change physical set behind them plausible?

# %%
src = analysis.model_table_source(cad)
print(f"max residual: printed parameters {src['max_residual_before_nm']:.3f} N*m, fitted base parameters "
      f"{src['max_residual_nm']:.1e} N*m")
for link in src["links"]:
    print(f"  {link['link']:<8} COM moved {link['shift_mm']:5.1f} mm, inside the assumed box: {link['inside_box']}")
assert src["reproduced"]

# %% [markdown]
# ## The next campaign: planned poses
# Greedy D-optimal poses, 10° inside the limits, and their conditioning against the document's five.

# %%
plan = plan_poses(cad, 8)
print("planned poses (deg):")
print(np.degrees(plan).round(1))
mine, doc = conditioning(cad, plan), conditioning(cad, np.radians(DOCUMENT_POSES_DEG))
def rounded(c):
    """The conditioning record with its condition number at 4 digits (the rest is round-off)."""
    return {k: float(f"{v:.4g}") if isinstance(v, float) else v for k, v in c.items()}


print("plan:", rounded(mine))
print("document's poses:", rounded(doc))
assert mine["rank"] == mine["unknowns"] and doc["condition_number"] is None
fig, ax = plt.subplots(figsize=(5, 4))
ax.scatter(np.degrees(plan[:, 1]), np.degrees(plan[:, 2]), c=np.degrees(plan[:, 3]), cmap="viridis", label="plan")
ax.scatter(np.array(DOCUMENT_POSES_DEG)[:, 1], np.array(DOCUMENT_POSES_DEG)[:, 2], marker="x", c="r", label="document")
ax.set_xlabel("q2 (deg)"); ax.set_ylabel("q3 (deg)"); ax.legend(); ax.set_title("colour: q4 (deg)")
plt.show()
