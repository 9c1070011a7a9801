# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Gravity torques — the document's tables beside ours
#
# Toolkit convention (docs/conventions.md): $\tau = \partial V/\partial q$ is the **holding** torque the motors apply;
# the document's $M_i = \sum r \times m g$ (z component in frame $i$) is the torque gravity applies,
# $M = -\tau$. The tables below are in the document's convention ($M$, N·m), left arm (where the masses
# were measured), links pan, tilt, roll and forearm-with-gripper, no payload. The document's numbers
# are read from `derive/model/data/document.toml` (not re-typed here).

# %%
from nbhelpers import *  # noqa: F403 - the notebooks' shared setup (notebooks/nbhelpers.py)

# %%
model_tab = DOCUMENT["gravity.table.model"]
meas_tab = DOCUMENT["gravity.table.measured"]
assert model_tab["angle_unit"] == meas_tab["angle_unit"] == "deg"
poses = np.radians(np.array([r[:4] for r in model_tab["rows"]], dtype=float))
assert np.array_equal(poses, np.radians(np.array([r[:4] for r in meas_tab["rows"]], dtype=float)))
cell = lambda v: np.nan if v == "???" else float(v)
doc_M = np.array([[cell(v) for v in r[4:]] for r in model_tab["rows"]])
raw = np.array([[cell(v) for v in r[4:]] for r in meas_tab["rows"]])
doc_nm = np.array([[cell(v) for v in r[4:]] for r in meas_tab["rows_nm"]])
factor = np.array(meas_tab["conversion"], dtype=float)
m = MODELS["left"]
print("conversion N*m/unit, document:", factor, " model data:", m.torque_nm_per_unit)
assert np.allclose(factor, m.torque_nm_per_unit, rtol=0, atol=0)

ours_tau = derive.gravity_torque(poses, "left")
ours_M = -ours_tau
measured = raw * np.array(m.torque_nm_per_unit)
labels = [f"({', '.join(f'{v:g}' for v in np.degrees(p))})°" for p in poses]

rows = []
for k, lab in enumerate(labels):
    for axis in range(4):
        rows.append([lab if axis == 0 else "", f"M{axis + 1}z", f"{doc_M[k, axis]:.6g}", value(ours_M[k, axis]),
                     value(measured[k, axis]), f"{doc_nm[k, axis]:.6g}"])
display(Markdown(md_table(["pose (θ1..θ4)", "axis", "document model", "ours (−τ)", "measured × factor", "document's converted"], rows)))

# %% [markdown]
# ### Checks on these numbers
#
# * The pan axis $z_1$ is vertical (parallel to $g$), so gravity never loads joint 1: our $M_1$ is 0 at
#   every pose (asserted), as in the document's model column.
# * The document's own unit conversion (raw sensor units × its factors) against its printed N·m table.
# * Residuals per axis: document model − ours, measured − document model, measured − ours; and the sign
#   $s$ per axis that best fits measured ≈ $s$ × model (a computed statement of the sensor sign convention).

# %%
assert np.abs(ours_M[:, 0]).max() < 1e-12
conv = np.nanmax(np.abs(measured - doc_nm), axis=0)
print("max |raw x factor - document's converted| per axis (N*m):", np.round(conv, 6))

def rms(a):
    return np.sqrt(np.nanmean(a**2, axis=0))

def best_sign(meas, model):
    """Per axis, the sign s minimising the residual of meas ≈ s * model (0 where the model is 0)."""
    return np.sign(np.nansum(meas * model, axis=0))

rows = [["document model − ours", *np.round(rms(doc_M - ours_M), 4)],
        ["measured − document model", *np.round(rms(measured - doc_M), 4)],
        ["measured − ours", *np.round(rms(measured - ours_M), 4)],
        ["best sign s (measured ≈ s·ours)", *[{1.0: "+1", -1.0: "−1"}.get(v, "n/a (ours is 0)") for v in best_sign(measured, ours_M)]],
        ["measured − s·ours", *np.round(rms(measured - best_sign(measured, ours_M) * ours_M), 4)]]
display(Markdown(md_table(["RMS over the poses (N·m)", "axis 1", "axis 2", "axis 3", "axis 4"], rows)))
worst = np.abs(doc_M - ours_M).max(axis=0)
print("max |document model - ours| per axis (N*m):", np.round(worst, 6))

# %%
fig, axes = plt.subplots(1, 4, figsize=(14, 3.8))
x = np.arange(len(labels))
for axis, ax in enumerate(axes):
    ax.bar(x - 0.27, doc_M[:, axis], 0.27, label="document model")
    ax.bar(x, ours_M[:, axis], 0.27, label="ours (−τ), printed mass properties")
    ax.bar(x + 0.27, measured[:, axis], 0.27, label="measured × factor")
    ax.set_title(f"M{axis + 1}z (N·m)")
    ax.set_xticks(x, [f"pose {i + 1}" for i in x], rotation=45)
    ax.axhline(0, color="k", lw=0.5)
axes[0].legend(fontsize=7)
fig.suptitle("document model vs ours vs measured; poses: " + "; ".join(f"{i + 1}: {l}" for i, l in enumerate(labels)), fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## Two independent routes: potential-energy gradient vs the document's recursive formula
#
# `derive.symbolic.gravity.torque_from_potential` ($\tau = \partial V/\partial q$, symbolic gradient of
# $V = -\sum m_j\,{}^0g\cdot{}^0p_j$) against `derive.symbolic.gravity.document_moments` (the document's
# $M_i = [\sum_{j\ge i} {}^iG_j \times m_j\,{}^ig]_z$), which must satisfy $\tau = -M$; both compiled with
# `numeric.compile_matrix`, at random $q$ and payload, both arms. A third opinion: central finite
# differences of the compiled $V$.

# %%
from derive.symbolic import gravity as grav
from derive.symbolic.symbols import PAYLOAD

ARGS = tuple(Q) + (PAYLOAD,)
q_rand = rng.uniform(-np.pi, np.pi, (200, 4))
payload = rng.uniform(0.0, 1.0, 200)
rows = []
for arm in ARMS:
    tau = numeric.compile_matrix(grav.torque_from_potential(arm), ARGS, arm)(*q_rand.T, payload)[..., 0]
    mom = numeric.compile_matrix(grav.document_moments(arm), ARGS, arm)(*q_rand.T, payload)[..., 0]
    V = numeric.compile_matrix(sp.Matrix([grav.potential_energy(arm)]), ARGS, arm)
    h = 1e-6
    fd = np.stack([(V(*(q_rand + h * e).T, payload) - V(*(q_rand - h * e).T, payload))[..., 0, 0] / (2 * h)
                   for e in np.eye(4)], axis=1)
    api = np.stack([derive.gravity_torque(q, arm, p) for q, p in zip(q_rand[:20], payload[:20])])
    e1, e2, e3 = np.abs(tau + mom).max(), np.abs(fd - tau).max(), np.abs(api - tau[:20]).max()
    rows.append([arm, below(e1, 1e-12), below(e2, 1e-7), below(e3, 1e-12)])  # FD of V: round-off / h ~ 1e-9
    assert e1 < 1e-10 and e2 < 1e-7 and e3 < 1e-10
display(Markdown(md_table(["arm", "max abs(τ_potential + M_document)", "max abs(FD of V − τ)", "max abs(derive.gravity_torque − τ)"], rows)))

# %% [markdown]
# ## Conclusion of the verification report (`gravity.*` items)

# %%
report = show_verification(("gravity.",), ["gravity.formula", "gravity.table.model", "gravity.table.measured"])
for item_id, it in sorted(report.items()):
    print(f"{item_id}: {it['status']}\n  {it.get('detail', '')}\n")
