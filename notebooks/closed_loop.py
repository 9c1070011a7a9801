# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Closed loop in simulation: MuJoCo and the generated controller
#
# The arms in MuJoCo (`generated/mujoco/*.xml`, emitted from the model data) held and moved at 1 kHz by the
# generated C controller (`generated/c/ade_ctrl.c`, `ade_ctrl_step`), the compiled-in library the firmware's
# source is: what `derive sim` runs (docs/sim.md). First MuJoCo is checked against the C library as a third
# engine, then the four scenarios, then the feed-forward's effect. Every claim is asserted. Figures at
# round-off are printed as bounds, physical ones at 3 significant digits; no wall-clock figure here
# (`bench/bench_sim.py` measures the speed).

# %%
from nbhelpers import *  # noqa: F403 - the notebooks' shared setup (notebooks/nbhelpers.py)

import ctypes

import mujoco

from derive.emit.mjcf import render_mjcf
from derive.native import compiled
from derive.numeric import dynamics as nd
from derive.sim import scenarios as sc
from derive.sim.run import Settings, simulate

C = compiled.library("double")._lib
P = ctypes.c_void_p
for name, args in {"ade_where": [ctypes.c_int, P, P], "ade_jacobian": [ctypes.c_int, P, P],
                   "ade_mass_matrix": [ctypes.c_int, P, P], "ade_bias": [ctypes.c_int, P, P, ctypes.c_double, P],
                   "ade_inverse_dynamics": [ctypes.c_int, P, P, P, ctypes.c_double, P],
                   "ade_forward_dynamics": [ctypes.c_int, P, P, P, ctypes.c_double, P]}.items():
    getattr(C, name).argtypes = args


def c_call(name, arm, shape, *args):
    """One call of the C library on float64 vectors; asserts ADE_OK."""
    out = np.zeros(shape)
    conv = [a.ctypes.data if isinstance(a, np.ndarray) else a for a in args]
    assert getattr(C, name)(ARMS.index(arm), *conv, out.ctypes.data) == 0
    return out

# %% [markdown]
# ## 1. A third engine agrees: MuJoCo against the C library
#
# Random in-limit states (q within the limits, q̇ in ±3 rad/s, q̈ in ±10 rad/s², τ in ±30 N·m), both arms,
# without and with a 0.35 kg payload (a point mass at the tool origin: the MJCF's payload body, the C's
# `payload_kg`). Damping and limit forces off, since `mj_inverse` would include them. The mass matrix with
# payload on the C side: `ade_mass_matrix` (no payload argument) plus m Jᵥᵀ Jᵥ from `ade_jacobian`.
# tests/test_mjcf.py runs the same comparison on 10⁴ states per arm and payload.

# %%
N_AGREE = 2000
BOUNDS = {"tool site vs ade_where (m)": (1e-14, 1e-12), "mj_fullM vs ade_mass_matrix": (1e-13, 1e-10),
          "qfrc_bias vs ade_bias (N·m)": (1e-12, 1e-10), "mj_inverse vs ade_inverse_dynamics (N·m)": (1e-12, 1e-10),
          "mj_forward qacc vs ade_forward_dynamics (rad/s²)": (1e-9, 1e-9)}
worst = {}
for arm in ARMS:
    model = MODELS[arm]
    for payload in (0.0, 0.35):
        m = mujoco.MjModel.from_xml_string(render_mjcf(arm))
        m.dof_damping[:] = 0.0
        m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
        m.body_mass[m.body(f"{arm}_payload").id] = payload
        d, site, full = mujoco.MjData(m), m.site(f"{arm}_tool").id, np.zeros((4, 4))
        w = dict.fromkeys(BOUNDS, 0.0)
        for _ in range(N_AGREE):
            q, qd = rng.uniform(model.q_min, model.q_max), rng.uniform(-3, 3, 4)
            qdd, tau = rng.uniform(-10, 10, 4), rng.uniform(-30, 30, 4)
            d.qpos[:], d.qvel[:], d.qfrc_applied[:] = q, qd, 0.0
            mujoco.mj_forward(m, d)
            keys = list(BOUNDS)
            w[keys[0]] = max(w[keys[0]], np.abs(d.site_xpos[site] - c_call("ade_where", arm, (4, 4), q)[:3, 3]).max())
            mujoco.mj_fullM(m, d, full)
            jv = c_call("ade_jacobian", arm, (6, 4), q)[:3]
            w[keys[1]] = max(w[keys[1]], np.abs(full - c_call("ade_mass_matrix", arm, (4, 4), q) - payload * jv.T @ jv).max())
            w[keys[2]] = max(w[keys[2]], np.abs(d.qfrc_bias - c_call("ade_bias", arm, (4,), q, qd, payload)).max())
            d.qacc[:] = qdd
            mujoco.mj_inverse(m, d)
            w[keys[3]] = max(w[keys[3]], np.abs(d.qfrc_inverse - c_call("ade_inverse_dynamics", arm, (4,), q, qd, qdd, payload)).max())
            d.qfrc_applied[:] = tau
            mujoco.mj_forward(m, d)
            w[keys[4]] = max(w[keys[4]], np.abs(d.qacc - c_call("ade_forward_dynamics", arm, (4,), q, qd, tau, payload)).max())
        for k, v in w.items():
            worst[k] = max(worst.get(k, 0.0), v)
rows = [[k, below(worst[k], shown), f"{required:g}"] for k, (shown, required) in BOUNDS.items()]
display(Markdown(md_table(["quantity, both arms, 0 and 0.35 kg", f"MuJoCo vs C, max over {4 * N_AGREE} states", "required"], rows)))
assert all(worst[k] < shown <= required for k, (shown, required) in BOUNDS.items())

# %% [markdown]
# With Pinocchio (docs/dynamics.md), three independent engines compute the same numbers from the same
# model data, to round-off.

# %% [markdown]
# ## 2. The four scenarios
#
# `derive sim` runs each at 1 kHz: MuJoCo integrates the arm, the controller (computed torque, the header's
# defaults: error poles at −20 rad/s) reads the raw sensor frame each millisecond. The right arm runs the
# mirror image of the left arm's scenario.
#
# * **hold**: at rest at q = (0.2, 1.3, −0.3, 0.8) rad with a 0.35 kg payload the feed-forward knows, 2 s,
#   without integral action (so that the steady state shows the feed-forward's work);
# * **line**: the tool origin 20 cm along (0, 1, 1)/√2 (outwards and up) in 2 s, minimum-jerk, through the
#   Cartesian reference (`ade_ik`'s tracking path), then 0.5 s at the end point;
# * **payload-step**: holding, the plant's payload goes from 0 to 0.35 kg at t = 1 s, unannounced;
# * **both**: the line on both arms at once, the right arm on the mirrored line.

# %%
RUNS = {name: simulate(name, "both" if name == "both" else "left") for name in sc.SCENARIOS}


def mm(x):
    return f"{1e3 * x:.3g}"


def shown(x, floor):
    """A figure at 3 significant digits, or a bound when it is below ``floor`` (round-off there)."""
    return below(x, floor) if x < floor else f"{x:.3g}"


rows = []
for name, r in RUNS.items():
    for arm, f in r.figures.items():
        rows.append([name, arm, shown(f["max_tool_error_m"], 1e-9), shown(f["max_joint_error_rad"], 1e-9),
                     shown(f["steady_state_joint_error_rad"], 1e-9), ", ".join(shown(v, 1e-6) for v in f["max_torque_nm"]),
                     f["limit_violations"], f["faults"], f["saturated_cycles"]])
display(Markdown(md_table(["scenario", "arm", "max tool error (m)", "max joint error (rad)", "steady state, last 0.2 s (rad)",
                           "max |τ| per joint (N·m)", "limit violations", "faults", "saturated cycles"], rows)))

hold, line, step, both = (RUNS[n] for n in sc.SCENARIOS)
fh, fl, fs = hold.figures["left"], line.figures["left"], step.figures["left"]
assert fh["steady_state_joint_error_rad"] <= 1e-3
assert fl["max_tool_error_m"] <= 2e-3 and fl["limit_violations"] == 0 and fl["faults"] == 0
assert fs["recovery_s"] is not None and fs["recovery_s"] <= 0.5 and fs["saturated_cycles"] == 0
assert all(m_ < b for m_, b in zip(fs["max_integral"], fs["integral_bound"]))
assert both.extra["mirror_error_rad"] <= 1e-9
print(f"line: 20 cm in 2 s, max tool error {mm(fl['max_tool_error_m'])} mm (required <= 2 mm)")
print(f"payload-step: max joint error {mm(fs['max_joint_error_after_step_rad'])} mrad after the step, back within 1 mrad "
      f"{fs['recovery_s']:.3g} s after it (required <= 0.5 s); integral term at most "
      f"{max(fs['max_integral']):.3g} rad/s² of its bound {max(fs['integral_bound']):.3g}, no torque saturated")
print(f"both: right arm vs the mirrored left, joint trajectories: {below(both.extra['mirror_error_rad'], 1e-12, 'rad')} "
      "(required <= 1e-9 rad)")

# %%
fig, axes = plt.subplots(1, 3, figsize=(15, 3.8))
t = line.trace.t
tr, pl = line.trace.arms["left"], line.plans["left"]
axes[0].plot(t, 1e3 * np.linalg.norm(tr.tool - pl.p, axis=1))
axes[0].set_title("line: tool error |p - p_ref|")
axes[0].set_xlabel("t (s)"), axes[0].set_ylabel("mm")
axes[1].plot(1e3 * pl.p[:, 1], 1e3 * pl.p[:, 2], "k--", label="reference")
axes[1].plot(1e3 * tr.tool[:, 1], 1e3 * tr.tool[:, 2], alpha=0.7, label="tool (MuJoCo site)")
axes[1].set_title("line: tool path, base frame y-z")
axes[1].set_xlabel("y (mm)"), axes[1].set_ylabel("z (mm)"), axes[1].legend()
ts, trs = step.trace.t, step.trace.arms["left"]
for i, j in enumerate(("pan", "tilt", "roll", "elbow")):
    axes[2].plot(ts, 1e3 * (trs.out["q_ref"][:, i] - trs.q[:, i]), label=j)
axes[2].axvline(sc.STEP_AT_S, color="k", lw=0.5)
axes[2].axhspan(-1, 1, color="g", alpha=0.1, label="±1 mrad")
axes[2].set_title("payload-step: joint error, 0.35 kg at t = 1 s")
axes[2].set_xlabel("t (s)"), axes[2].set_ylabel("mrad"), axes[2].legend(fontsize=8)
fig.tight_layout()
plt.show()

# %% [markdown]
# ## 3. What the feed-forward removes
#
# The hold again with the feed-forward off (no gravity, Coriolis or payload term: τ = M(q) v). At rest the
# controller then holds M(q) k_p e = g(q): the arm sags by e = k_p⁻¹ M(q)⁻¹ g(q), computed here
# independently from the NumPy dynamics at the final pose, beside what the simulation shows.

# %%
off = hold.without_feedforward
tr_off = off.trace.arms["left"]
q_end = tr_off.q[-1]
kp = np.array(list(off.configs["left"].kp))
predicted = np.linalg.solve(nd.mass_matrix(q_end, "left"), derive.gravity_torque(q_end, "left", hold.payload_kg)) / kp
simulated = tr_off.out["q_ref"][-1] - q_end
rows = [[j, mm(simulated[i]), mm(predicted[i])] for i, j in enumerate(("pan", "tilt", "roll", "elbow"))]
display(Markdown(md_table(["joint", "steady-state error, feed-forward off (mrad)", "k_p⁻¹ M⁻¹ g (mrad)"], rows)))
fo = off.figures["left"]
print(f"steady-state joint error: {below(fh['steady_state_joint_error_rad'], 1e-9, 'rad')} with the feed-forward, "
      f"{mm(fo['steady_state_joint_error_rad'])} mrad without; tool {mm(fo['steady_state_tool_error_m'])} mm off without")
assert np.abs(simulated - predicted).max() <= 0.1 * np.abs(predicted).max()
assert fo["steady_state_joint_error_rad"] > 10e-3 > 1e-3 >= fh["steady_state_joint_error_rad"]

fig, ax = plt.subplots(figsize=(7, 3.5))
th = hold.trace.t
ax.plot(th, 1e3 * np.abs(tr_off.out["q_ref"] - tr_off.q).max(axis=1), label="feed-forward off")
ax.plot(th, 1e3 * np.abs(hold.trace.arms["left"].out["q_ref"] - hold.trace.arms["left"].q).max(axis=1),
        label="feed-forward on")
ax.set_xlabel("t (s)"), ax.set_ylabel("max |q_ref - q| (mrad)"), ax.set_title("hold, 0.35 kg, no integral action")
ax.legend()
fig.tight_layout()
plt.show()
