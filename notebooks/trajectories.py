# %% [markdown]
# # Trajectories: jerk-limited joint moves and a time-optimal straight tool line
#
# `derive.trajectory` (docs/trajectories.md) turns a goal into a timed motion within the model's
# per-joint limits: a **joint move** (jerk-limited, the 4 joints time-synchronised; engine Ruckig) and a
# **straight tool line** (sampled through the compiled `ade_ik`'s tracking path, then timed
# time-optimally under the joint velocity, acceleration and torque limits by TOPP-RA, the torques from
# the toolkit's own inverse dynamics). The firmware's generator, the generated C unit `ade_traj.c`
# (float on the MCU), is shown beside Ruckig. The actuator limits are the model file's placeholders
# (the document gives no motor data). Every claim is asserted; units rad, rad/s, rad/s², rad/s³, N·m.

# %%
import matplotlib.pyplot as plt
import numpy as np

from nbhelpers import ROOT, below, md_table  # reproducible inline Matplotlib, round-off as bounds

import derive
from derive.native import cbridge
from derive.native.clib import traj_fields
from derive.trajectory import joint_move, line_move, naive_line_duration

# Matplotlib's path simplification merges nearly collinear segments by a threshold: at the jumps of a
# TOPP-RA acceleration its choices can flip with last-ulp changes of the data; off, the pictures depend
# only on the data
plt.rcParams["path.simplify"] = False
ARM = "left"
MODEL = derive.load_model(ARM)
LIMITS = {"velocity": np.array(MODEL.velocity_max), "acceleration": np.array(MODEL.acceleration_max),
          "jerk": np.array(MODEL.jerk_max), "effort": np.array(MODEL.effort_max)}
UNITS = {"q": "rad", "velocity": "rad/s", "acceleration": "rad/s²", "jerk": "rad/s³", "effort": "N·m"}
print("placeholder actuator limits:", MODEL.actuator_placeholder)
print(md_table(["joint"] + [f"{k} ({UNITS[k]})" for k in LIMITS],
               [[i + 1, *(f"{LIMITS[k][i]:g}" for k in LIMITS)] for i in range(4)]))


def profiles(traj, title, extra=None):
    """q, qd, qdd, jerk and tau of a trajectory over time; dotted: the limits."""
    series = [("q", traj.q, None), ("velocity", traj.qd, LIMITS["velocity"]),
              ("acceleration", traj.qdd, LIMITS["acceleration"])]
    if traj.kind == "joint":
        series.append(("jerk", traj.jerk, LIMITS["jerk"]))
    series.append(("effort", traj.tau, LIMITS["effort"]))
    fig, axes = plt.subplots(len(series), 1, figsize=(8, 1.9 * len(series)), sharex=True)
    for ax, (name, y, lim) in zip(axes, series):
        for i in range(4):
            line, = ax.plot(traj.t, y[:, i], lw=1.2, label=f"joint {i + 1}")
            if lim is not None:
                ax.axhline(lim[i], color=line.get_color(), ls=":", lw=0.8)
                ax.axhline(-lim[i], color=line.get_color(), ls=":", lw=0.8)
        if extra is not None and name in extra:
            for i in range(4):
                ax.plot(extra["t"], extra[name][:, i], "k--", lw=0.7)
        ax.set_ylabel(f"{'tau' if name == 'effort' else name}\n({UNITS[name]})")
    axes[0].legend(ncol=4, fontsize="small")
    axes[0].set_title(title)
    axes[-1].set_xlabel("t (s)")
    plt.show()


def check_within_limits(traj, rel=1e-6):
    """Every sample within the limits, ``rel`` relative (a joint move's jerk from finite differences of
    its sampled acceleration, which is piecewise linear with slopes within the jerk limit)."""
    peaks = traj.peaks()
    for name, p in peaks.items():
        assert np.all(p <= LIMITS[name] * (1 + rel)), (name, p)
    return peaks

# %% [markdown]
# ## 1. A joint move
#
# From rest at q0 to rest at q1: each joint's time-optimal profile is computed, the slowest sets the
# duration, and the other joints are re-planned to take exactly that time (lower cruise velocity): all
# four start and finish together.

# %%
q0 = np.array([0.0, -0.3, 0.2, 0.4])
q1 = np.array([0.9, 0.5, -0.6, 1.1])
move = joint_move(q1, q0=q0, arm=ARM)
peaks = check_within_limits(move)
assert np.allclose(move.q[-1], q1, atol=1e-9) and np.allclose(move.qd[-1], 0, atol=1e-9)
print(f"duration {move.duration:.4f} s")
print(md_table(["joint", "peak |qd| / limit", "peak |qdd| / limit", "peak |jerk| / limit", "peak |tau| / limit"],
               [[i + 1, *(f"{peaks[k][i] / LIMITS[k][i]:.2f}" for k in ("velocity", "acceleration", "jerk", "effort"))]
                for i in range(4)]))
profiles(move, "joint move q0 -> q1 (Ruckig), dotted: limits")

# %% [markdown]
# ## 2. The firmware's generator beside Ruckig
#
# `ade_traj_plan` (generated/c/ade_traj.c) plans the same move in C: rest to rest its profile is
# Ruckig's (same duration, same samples). From a moving start (re-planning in the middle of a move) the
# duration is again Ruckig's; the shapes of the faster joints may differ (several profiles take that
# time; both keep the limits).

# %%
gen = joint_move(q1, q0=q0, arm=ARM, engine="generated")
diff = float(np.abs(gen.q - move.q).max())
assert abs(gen.duration - move.duration) < 1e-9 and diff < 1e-9
print(f"rest to rest: duration difference {below(abs(gen.duration - move.duration), 1e-9, 's')}, "
      f"largest |q_generated - q_ruckig| {below(diff, 1e-9, 'rad')}")

# re-plan from the state 40 % into the move, towards a new goal
k = int(0.4 * len(move.t))
state = (move.q[k], move.qd[k], move.qdd[k])
q2 = np.array([0.2, 0.9, 0.3, 0.1])
r = joint_move(q2, *state, arm=ARM)
g = joint_move(q2, *state, arm=ARM, engine="generated")
check_within_limits(g)
assert abs(g.duration - r.duration) < 1e-6 and np.allclose(g.q[-1], q2, atol=1e-9)
print(f"re-plan from a moving state: Ruckig {r.duration:.4f} s, generated {g.duration:.4f} s "
      f"(difference {below(abs(g.duration - r.duration), 1e-6, 's')})")
profiles(g, "re-plan from a moving state: generated C (solid) and Ruckig (dashed)",
         extra={"t": r.t, "q": r.q, "velocity": r.qd, "acceleration": r.qdd})

# %% [markdown]
# ## 3. Agreement over random cases
#
# 4000 random state-to-state cases (tests/traj_support.py; 10^5 in tests/test_traj_c.py, in double and in
# float): per-joint limits drawn over a decade or more, starts at rest or anywhere inside the limits.

# %%
import sys

sys.path.insert(0, str(ROOT / "tests"))
from traj_support import limits_array, plan_checks, random_cases, ruckig_durations  # noqa: E402

lib = cbridge.CLib("double")
rows = []
for kind in ("rest", "general"):
    case = random_cases(2000, kind, seed=77, limits="random")
    tr, st = lib.traj_plan(limits_array(case), case["q0"], case["qd0"], case["qdd0"], case["q_goal"])
    assert np.all(st == 0)
    f = traj_fields(tr)
    chk = plan_checks(f, case)
    dur = np.abs(f["duration"] - ruckig_durations(case)).max()
    early = (f["duration"][:, None] - f["t"][..., -1]) > 1e-8 * np.maximum(f["duration"][:, None], 1)
    share = early.mean()
    assert dur < 1e-6 and max(chk["vel"].max(), chk["acc"].max(), chk["jerk"].max()) <= 1 + 1e-9
    assert chk["end"].max() < 1e-9 and share < 5e-3
    rows.append([kind, below(dur, 1e-6, "s"), below(max(chk["vel"].max(), chk["acc"].max(), chk["jerk"].max()) - 1, 1e-9),
                 below(chk["end"].max(), 1e-9, "rad"), below(share, 5e-3)])
print(md_table(["start", "largest duration difference to Ruckig", "largest excess over a limit (relative)",
                "largest end position error", "share of joints finishing early"], rows))

# %% [markdown]
# ## 4. A straight tool line, time-optimal under the torque limits
#
# The tool origin moves along the straight line from its position at q0 to a target point. The line is
# sampled every 2 mm, each point solved by `ade_ik` seeded with the previous one; TOPP-RA then finds the
# fastest timing that keeps every joint's velocity, acceleration and torque (inverse dynamics of the
# model, gravity included) within its limits, at rest at both ends. The baseline: a naive trapezoidal
# path speed (one path acceleration and one cruise speed for the whole line), the fastest that keeps
# the same limits.

# %%
start = np.array([0.2, -0.3, 0.1, 0.8])
target = derive.where([-0.3, 0.2, 0.3, 0.5], ARM)[:3, 3]
line = line_move(target, q0=start, arm=ARM)
peaks = check_within_limits(line, rel=1e-3)  # TOPP-RA keeps the limits on its grid; between, up to interpolation
tool = np.array([derive.where(q, ARM)[:3, 3] for q in line.q])
p0 = tool[0]
u = (target - p0) / np.linalg.norm(target - p0)
off_line = np.linalg.norm((tool - p0) - ((tool - p0) @ u)[:, None] * u, axis=1).max()
assert off_line < 1e-4 and np.linalg.norm(tool[-1] - target) < 1e-9
naive = naive_line_duration(line)
assert line.duration < naive
print(f"line of {np.linalg.norm(target - p0) * 1e3:.0f} mm: TOPP-RA {line.duration:.3f} s, naive trapezoid {naive:.3f} s "
      f"({naive / line.duration:.2f} x longer); the tool stays within {below(off_line, 1e-4, 'm')} of the line")
print(md_table(["joint", "peak |qd| / limit", "peak |qdd| / limit", "peak |tau| / limit"],
               [[i + 1, *(f"{peaks[k][i] / LIMITS[k][i]:.2f}" for k in ("velocity", "acceleration", "effort"))]
                for i in range(4)]))
profiles(line, "straight tool line, TOPP-RA (velocity, acceleration and torque limits), dotted: limits")

# %% [markdown]
# The placeholder torque limits (30 N·m) are far from binding: the tilt joint's holding torque along
# this line reaches about 3 N·m and the acceleration limits cap the rest. With torque limits of 3.12 N·m
# (10.4 % of the placeholders: a weaker motor, or the same motor with a payload) the tilt torque binds
# and the line takes longer. TOPP-RA keeps the limits at its 201 grid points; between them the sampled
# torque may pass its limit by the interpolation's share (asserted below 3 %).

# %%
SCALE = 0.104
weak = line_move(target, q0=start, arm=ARM, effort_scale=SCALE)
wp = weak.peaks()
ratio = wp["effort"] / (SCALE * LIMITS["effort"])
assert weak.duration > line.duration and ratio.max() > 0.99 and ratio.max() < 1.03
print(f"torque limits {SCALE * LIMITS['effort'][0]:.2f} N·m: TOPP-RA {weak.duration:.4f} s (with {LIMITS['effort'][0]:.0f} N·m: "
      f"{line.duration:.4f} s); peak |tau| / limit per joint: " + ", ".join(f"{r:.2f}" for r in ratio))

# %% [markdown]
# Where the line leaves the workspace, `line_move` says so before producing any motion:

# %%
from derive.trajectory import PathError  # noqa: E402

try:
    line_move([0.6, 0.0, 0.0], q0=start, arm=ARM)
    raise AssertionError("an unreachable line was timed")
except PathError as e:
    assert 0.0 < e.s < 1.0
    print(f"PathError at s = {e.s:.2f}: {e}")
