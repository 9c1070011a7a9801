# %% [markdown]
# # Rigid-body dynamics: verification and computed-torque control
#
# The document gives every link's mass, COM and inertia tensor but derives only static gravity. This
# notebook checks the derived dynamics τ = M(q) q̈ + C(q, q̇) q̇ + g(q) (derive/symbolic/dynamics.py,
# recursive Newton–Euler in SymPy; generated C in `generated/c/ade_dynamics.c`) against Pinocchio on the
# generated URDF, checks the physics (M symmetric positive definite, energy of the unactuated arm), and
# tracks a trajectory in simulation with a computed-torque controller. Every claim is asserted.
# Units: rad, rad/s, rad/s², N·m, kg. Fixed seeds.

# %%
import ctypes

import matplotlib.pyplot as plt
import numpy as np
import pinocchio as pin

from nbhelpers import below  # reproducible inline Matplotlib, round-off as bounds (notebooks/nbhelpers.py)

import derive
from derive.emit.urdf import render_urdf
from derive.native import cbridge
from derive.numeric import dynamics as nd

ARMS = ("left", "right")
RNG = np.random.default_rng(2012)
D = ctypes.POINTER(ctypes.c_double)
LIB = ctypes.CDLL(str(cbridge.build_shared("double")))
LIB.ade_forward_dynamics.argtypes = [ctypes.c_int, D, D, D, ctypes.c_double, D]
LIB.ade_inverse_dynamics.argtypes = [ctypes.c_int, D, D, D, ctypes.c_double, D]


def c_call(fn, arm, *vectors, payload=0.0):
    """Call a generated C dynamics function on float64 vectors; returns its 4-vector output."""
    out = np.zeros(4)
    args = [np.ascontiguousarray(v, dtype=float).ctypes.data_as(D) for v in vectors]
    status = fn(ARMS.index(arm), *args, payload, out.ctypes.data_as(D))
    assert status == 0, status
    return out


def pinocchio_arm(arm):
    """Pinocchio model of the URDF with the massless finger joints locked, and the arm joints' indices."""
    full = pin.buildModelFromXML(render_urdf(arm))
    lock = [full.getJointId(n) for n in full.names if "finger" in n]
    model = pin.buildReducedModel(full, lock, pin.neutral(full))
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    idx = [model.joints[model.getJointId(f"{arm}_{n}_joint")].idx_q for n in ("pan", "tilt", "roll", "elbow")]
    return model, model.createData(), idx


def random_states(arm, n):
    m = derive.load_model(arm)
    return RNG.uniform(m.q_min, m.q_max, (n, 4)), RNG.uniform(-3, 3, (n, 4)), RNG.uniform(-10, 10, (n, 4))

# %% [markdown]
# ## 1. Three routes agree: SymPy/NumPy, generated C, Pinocchio (rnea, crba, aba)

# %%
for arm in ARMS:
    model, data, idx = pinocchio_arm(arm)
    q, qd, qdd = random_states(arm, 300)
    tau = nd.inverse_dynamics(q, qd, qdd, arm)
    mass = nd.mass_matrix(q, arm)
    err = {"rnea": 0.0, "crba": 0.0, "aba": 0.0, "C": 0.0}
    for k in range(len(q)):
        qq, vv, aa = (np.empty(4) for _ in range(3))
        qq[idx], vv[idx], aa[idx] = q[k], qd[k], qdd[k]
        err["rnea"] = max(err["rnea"], np.abs(pin.rnea(model, data, qq, vv, aa)[idx] - tau[k]).max())
        mp = pin.crba(model, data, qq, pin.Convention.WORLD)
        mp = np.triu(mp) + np.triu(mp, 1).T
        err["crba"] = max(err["crba"], np.abs(mp[np.ix_(idx, idx)] - mass[k]).max())
        tt = np.empty(4)
        tt[idx] = tau[k]
        err["aba"] = max(err["aba"], np.abs(pin.aba(model, data, qq, vv, tt)[idx] - qdd[k]).max())
        err["C"] = max(err["C"], np.abs(c_call(LIB.ade_inverse_dynamics, arm, q[k], qd[k], qdd[k]) - tau[k]).max())
    print(arm, {k: below(v, 1e-10 if k == "aba" else 1e-12) for k, v in err.items()})  # aba: solves with M
    assert max(err.values()) <= 1e-10
    eig = np.linalg.eigvalsh(mass)
    assert np.abs(mass - np.swapaxes(mass, 1, 2)).max() <= 1e-15 and eig.min() > 0
    print(f"  M symmetric positive definite at all {len(q)} states; eigenvalues {eig.min():.4f} .. {eig.max():.4f} kg*m^2")

# %% [markdown]
# ## 2. Energy of the unactuated arm
# RK4 (1 ms) on the C forward dynamics with τ = 0 and a 0.2 kg payload: kinetic ½ q̇ᵀ M q̇ plus
# potential energy stays constant.

# %%
from derive.numeric.api import compile_matrix
from derive.symbolic.gravity import potential_energy
from derive.symbolic.symbols import PAYLOAD, Q
import sympy as sp

PAY = 0.2


def energy_drift(arm, h, seconds=0.3):
    """Largest |E(t) - E(0)| (J) of the unactuated arm under RK4 with step h, and E(0)."""
    v = compile_matrix(sp.Matrix([potential_energy(arm)]), tuple(Q) + (PAYLOAD,), arm)
    energy = lambda x: 0.5 * x[4:] @ nd.mass_matrix(x[:4], arm, PAY) @ x[4:] + float(v(*x[:4], PAY)[0, 0])
    f = lambda x: np.concatenate([x[4:], c_call(LIB.ade_forward_dynamics, arm, x[:4], x[4:], np.zeros(4), payload=PAY)])
    x = np.array([0.2, 0.8, -0.3, 0.6, 0.5, -0.5, 1.0, 0.8])
    e0, drift = energy(x), 0.0
    for _ in range(int(round(seconds / h))):
        k1 = f(x); k2 = f(x + h / 2 * k1); k3 = f(x + h / 2 * k2); k4 = f(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        drift = max(drift, abs(energy(x) - e0))
    return drift, e0


for arm in ARMS:
    (d1, e0), (d2, _) = energy_drift(arm, 1e-3), energy_drift(arm, 5e-4)
    print(f"{arm}: E0 = {e0:.6f} J, largest drift over 0.3 s: {d1:.2e} J (h = 1 ms), {d2:.2e} J (h = 0.5 ms), "
          f"ratio {d1 / d2:.1f} (RK4: 16)")
    assert d2 < 1e-8 * abs(e0) and d1 / d2 > 10  # the drift is the integrator's, shrinking as h^4

# %% [markdown]
# ## 3. Computed-torque control, tracked in simulation
# Desired trajectory q_d(t) = q_c + A sin(ω t) inside the limits. Controller (the NumPy model):
# τ = M(q) (q̈_d + Kp e + Kd ė) + h(q, q̇), e = q_d − q. Plant: the generated C forward dynamics,
# carrying a 0.3 kg payload the controller does not know (a model error), RK4 at 1 kHz for 3 s.
# With the exact model the error obeys ë + Kd ė + Kp e = 0 and decays (up to the torque being held
# constant over each 1 ms step); with the unknown payload it stays bounded.

# %%
Q_C = np.array([0.2, 0.9, -0.2, 0.6])
AMP = np.array([0.5, 0.4, 0.6, 0.4])
OMEGA = np.array([1.0, 1.3, 0.8, 1.6])
KP, KD = 400.0, 40.0  # critically damped, natural frequency 20 rad/s


def desired(t):
    return Q_C + AMP * np.sin(OMEGA * t), AMP * OMEGA * np.cos(OMEGA * t), -AMP * OMEGA**2 * np.sin(OMEGA * t)


def simulate(arm, plant_payload, seconds=3.0, h=1e-3):
    qd0, vd0, _ = desired(0.0)
    x = np.concatenate([qd0 + 0.05, vd0])  # start 0.05 rad off the trajectory
    times, errors = [], []
    for k in range(int(seconds / h)):
        t = k * h
        q_d, v_d, a_d = desired(t)
        q, v = x[:4], x[4:]
        tau = nd.mass_matrix(q, arm) @ (a_d + KP * (q_d - q) + KD * (v_d - v)) + nd.bias(q, v, arm)
        f = lambda y: np.concatenate([y[4:], c_call(LIB.ade_forward_dynamics, arm, y[:4], y[4:], tau, payload=plant_payload)])
        k1 = f(x); k2 = f(x + h / 2 * k1); k3 = f(x + h / 2 * k2); k4 = f(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        times.append(t + h)
        errors.append(desired(t + h)[0] - x[:4])
    return np.array(times), np.array(errors)


fig, axes = plt.subplots(1, 2, figsize=(11, 3.5), sharey=False)
late = {}
for ax, payload in zip(axes, (0.0, 0.3)):
    t, e = simulate("left", payload)
    late[payload] = np.abs(e[t > 1.0]).max()
    print(f"plant payload {payload} kg: largest |e| after 1 s = {late[payload]:.2e} rad")
    ax.semilogy(t, np.abs(e) + 1e-16)
    ax.set_title(f"left arm, plant payload {payload} kg")
    ax.set_xlabel("t (s)"), ax.set_ylabel("|q_d - q| (rad)")
# Exact model: the 0.05 rad start error decays as e^-20t; what remains is the 1 kHz zero-order hold of tau.
assert late[0.0] < 1e-4
# Unknown payload: bounded, and clearly above the exact-model residual.
assert 3 * late[0.0] < late[0.3] < 0.1
fig.tight_layout()
plt.show()
