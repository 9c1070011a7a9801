# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Inverse kinematics, SOLVE and tool pointing
#
# The document leaves "CINÉMATIQUE INVERSE" and "FONCTION SOLVE" as *to do* and stops the pointing at the
# upper-arm axis. This notebook exercises `derive.solve_ik` (the compiled closed-form search `ade_ik` as the
# seed of one CasADi SQP solve, an IPOPT multistart when that fails; docs/ik.md), `derive.solve` and
# `derive.point_tool` (CasADi + IPOPT on the model's expressions) and **asserts** every claim it shows.
# Judging is always done with the NumPy model `derive.where` (an evaluation route independent of the
# CasADi functions the solvers use). Units: m, rad (degrees only in labels).

# %%
from nbhelpers import below  # inline figures, reproducible PNGs, round-off as bounds (notebooks/nbhelpers.py)
import matplotlib.pyplot as plt
import numpy as np

import derive
from derive.ik import position as ik
from derive.symbolic import kinematics as kin
from derive.numeric import api as numeric
from derive.ik import tool_pointing
from derive.symbolic.symbols import Q

ARMS = ("left", "right")
LIMITS = {a: (np.array(derive.load_model(a).q_min), np.array(derive.load_model(a).q_max)) for a in ARMS}


def position(q, arm):
    return derive.where(q, arm)[..., :3, 3]


def in_limits(q, arm):
    lb, ub = LIMITS[arm]
    return bool(np.all(q >= lb) and np.all(q <= ub))

# %% [markdown]
# ## 1. Success over the workspace
#
# Reachable targets: the tool origin at joint vectors drawn uniformly inside the limits (fixed seed).
# Success means a position error ≤ 1e-8 m with every joint inside its limits.

# %%
rows = []
for arm in ARMS:
    lb, ub = LIMITS[arm]
    q_true = np.random.default_rng(4).uniform(lb, ub, (40, 4))
    targets = position(q_true, arm)
    res = ik.solve_ik_batch(targets, arm)
    q = np.array([r.q for r in res])
    err = np.linalg.norm(position(q, arm) - targets, axis=1)
    assert all(r.success for r in res) and err.max() <= 1e-8
    assert all(in_limits(qi, arm) for qi in q)
    starts = {s: sum(r.start == s for r in res) for s in sorted({r.start for r in res})}
    rows.append((arm, len(res), err.max(), starts))
for arm, n, e, s in rows:
    print(f"{arm:>5}: {n} reachable targets, 100 % success, max error {below(e, 1e-12, 'm')}; winning starts {s}")

# %% [markdown]
# A vertical slice of the left arm's workspace (the plane y = 0.07 m, through the shoulder): a grid of targets,
# each solved; reachable ones are marked by success, unreachable ones are coloured by the distance of the
# closest reachable configuration. Dense sampling of the joint space (100,000 in-limit q) is an independent
# check: no sampled configuration may come closer to an unreachable target than IK's closest one, and every
# reached target must lie near sampled tool positions.

# %%
arm = "left"
xs = np.linspace(-0.64, 0.64, 9)
zs = np.linspace(-0.64, 0.64, 9)
grid = np.array([[x, 0.07, z] for z in zs for x in xs])
res = ik.solve_ik_batch(grid, arm)
ok = np.array([r.success for r in res])
dist = np.array([r.position_error_m for r in res])
sample = position(np.random.default_rng(5).uniform(*LIMITS[arm], (100000, 4)), arm)
nearest = np.array([np.linalg.norm(sample - g, axis=1).min() for g in grid])
assert np.all(dist[ok] <= 1e-8) and np.all(dist[~ok] > 1e-8)
assert np.all(dist[~ok] <= nearest[~ok] + 1e-9), "IK's closest configuration is farther than a sampled one"
assert np.all(nearest[ok] < 0.05), "a reached target lies far from every sampled tool position"
assert 0 < ok.sum() < len(grid)
fig, ax = plt.subplots(figsize=(5.5, 5))
in_slice = np.abs(sample[:, 1] - 0.07) < 0.01
ax.scatter(sample[in_slice, 0], sample[in_slice, 2], s=0.3, c="0.7", label="sampled tool positions, |y - 0.07| < 1 cm")
sc = ax.scatter(grid[~ok, 0], grid[~ok, 2], c=dist[~ok], cmap="viridis", marker="s", s=60, label="unreachable (colour: distance)")
ax.scatter(grid[ok, 0], grid[ok, 2], c="tab:red", marker="o", s=30, label="reached (error <= 1e-8 m)")
plt.colorbar(sc, ax=ax, label="distance of the closest configuration (m)")
ax.set(xlabel="x0 (m)", ylabel="z0 (m)", title="left arm, plane y = 0.07 m", aspect="equal")
ax.legend(loc="lower left", fontsize=7)
plt.show()
print(f"{ok.sum()} of {len(grid)} grid targets reached; for each unreachable one IK's distance is <= the best of "
      f"{len(sample)} samples (largest excess of the samples: {np.max(nearest[~ok] - dist[~ok]) * 1e3:.1f} mm)")

# %% [markdown]
# ## 2. The solution manifold of one target (the redundant DOF) and both elbow branches
#
# Four joints for three coordinates: the solutions of a reachable target form a one-parameter family.
# We sweep the roll θ3 over its range and, for each value, solve the same equality-constrained problem with
# θ3 pinned (its bounds set equal), warm-starting from the previous member (continuation), starting from the
# solution reached from each elbow branch of the document's simplified IK. `solve_ik` resolves the redundancy by minimising ½‖q − q_rest‖²
# (q_rest = 0): its answer must be at least as close to q_rest as every member of the swept families.

# %%
arm = "left"
q_star = np.array([0.4, 0.9, 0.3, 0.9])
target = position(q_star, arm)
pb = ik._problems(arm)
params = np.concatenate([target, ik.REST_POSTURE])
theta3 = np.linspace(LIMITS[arm][0][2], LIMITS[arm][1][2], 61)


def pinned(x, t3):
    lb, ub = pb.lb.copy(), pb.ub.copy()
    lb[2] = ub[2] = t3
    sol = pb.exact(x0=np.r_[x[:2], t3, x[3]], p=params, lbx=lb, ubx=ub, lbg=0, ubg=0)
    return np.clip(np.array(sol["x"]).ravel(), lb, ub)


def family(q_branch):
    """Continuation in theta3 from one exact solution, both directions (warm start = previous member)."""
    out = []
    for direction in (theta3[theta3 >= q_branch[2]], theta3[theta3 < q_branch[2]][::-1]):
        x = q_branch
        for t3 in direction:
            q = pinned(x, t3)
            if np.linalg.norm(position(q, arm) - target) > 1e-9:
                break
            out.append(q)
            x = q
    out = np.array(out)
    return out[np.argsort(out[:, 2])]


# the two elbow branches of the simplified IK on the shoulder solution whose pan is within its limits
raw = np.array(ik._analytic(arm)(target))
lb, ub = LIMITS[arm]
usable = {f"analytic{k + 1}": q for k, q in enumerate(raw) if lb[0] <= q[0] <= ub[0]}
assert len(usable) == 2
branches = {name: family(derive.solve_ik(target, arm, q0=np.clip(q, lb, ub)).q) for name, q in usable.items()}
best = derive.solve_ik(target, arm)
assert best.success
for name, fam in branches.items():
    assert len(fam) >= 10, f"branch {name}: too few members"
    assert np.all(np.linalg.norm(position(fam, arm) - target, axis=1) <= 1e-9)
    assert all(in_limits(q, arm) for q in fam)
    assert best.objective <= 0.5 * np.min(np.sum(fam**2, axis=1)) + 1e-9
elbow = {name: np.sign(np.median(fam[:, 3])) for name, fam in branches.items()}
assert set(elbow.values()) == {-1.0, 1.0}, "the two branches should bend the elbow in opposite directions"

fig, axes = plt.subplots(1, 2, figsize=(11, 4))
for name, fam in branches.items():
    for j, style in zip((0, 1, 3), ("-", "--", ":")):
        axes[0].plot(np.degrees(fam[:, 2]), np.degrees(fam[:, j]), style, label=f"{name}: θ{j + 1}")
axes[0].axvline(np.degrees(best.q[2]), color="k", lw=0.8)
axes[0].set(xlabel="θ3 (deg), the free parameter", ylabel="joint angle (deg)", title="solution family of one target")
axes[0].legend(fontsize=7, ncol=2)
chain = [numeric.compile_matrix(t, Q, arm) for t in kin.base_transforms(arm)]


def skeleton(q):
    pts = [np.zeros(3)] + [c(*q)[:3, 3] for c in chain] + [position(q, arm)]
    return np.array(pts)


for name, fam in branches.items():
    for q in fam[:: 6]:
        s = skeleton(q)
        axes[1].plot(s[:, 0], s[:, 2], "-", lw=0.7, color="tab:blue" if q[3] > 0 else "tab:orange")
s = skeleton(best.q)
axes[1].plot(s[:, 0], s[:, 2], "k-o", lw=2, ms=3, label="solve_ik (closest to rest)")
axes[1].plot(*target[[0, 2]], "r*", ms=12, label="target")
axes[1].set(xlabel="x0 (m)", ylabel="z0 (m)", aspect="equal", title="arm postures (x-z projection); blue/orange = elbow branches")
axes[1].legend(fontsize=7)
plt.show()
for name, fam in branches.items():
    print(f"{name}: {len(fam)} members, θ3 in [{np.degrees(fam[:, 2].min()):.0f}, {np.degrees(fam[:, 2].max()):.0f}] deg, "
          f"θ4 in [{np.degrees(fam[:, 3].min()):.1f}, {np.degrees(fam[:, 3].max()):.1f}] deg")
print(f"solve_ik: q = {np.round(np.degrees(best.q), 2)} deg, 1/2|q|^2 = {best.objective:.4f}, start {best.start}")

# %% [markdown]
# Both elbow branches directly. The document's simplified IK (a3 = d4 = 0, θ3 = 0) gives, for each of the two
# pointing (shoulder) solutions, two elbow branches (θ4 > 0 and θ4 < 0); here only the shoulder solution with the
# pan inside its limits is usable. On the full model (offsets a3, d4 and the tool offsets) it misses the target
# by centimetres; `solve_ik` warm-started from each branch reaches it exactly and keeps the elbow's sign (the
# θ4 < 0 branch needs θ3 ≠ 0 to stay within θ4 ≥ −43°).

# %%
for name, q_raw in usable.items():
    q0 = np.clip(q_raw, lb, ub)
    r = derive.solve_ik(target, arm, q0=q0)
    miss = np.linalg.norm(position(q_raw, arm) - target)
    assert r.success and in_limits(r.q, arm) and np.sign(r.q[3]) == np.sign(q_raw[3])
    note = "inside the limits" if in_limits(q_raw, arm) else "OUTSIDE the limits (clipped for the warm start)"
    print(f"{name}: simplified IK q = {np.round(np.degrees(q_raw), 2)} deg, {note}; misses the target by "
          f"{miss * 1e3:.1f} mm on the full model\n    solve_ik from it: q = {np.round(np.degrees(r.q), 2)} deg, "
          f"error {below(r.position_error_m, 1e-12, 'm')}")
    if in_limits(q_raw, arm):
        assert 1e-3 < miss < 0.1  # the neglected offsets a3, d4, tool x/z are centimetres

# %% [markdown]
# ## 3. SOLVE: a desired tool frame
#
# cost = w_p‖p − p*‖² + w_R (3 − tr(R*ᵀR)) with w_p = 1 m⁻², w_R = 0.01. A pose made by WHERE of some q is
# attainable (zero residual); the identity orientation at a reachable point is not.

# %%
for arm in ARMS:
    q_true = np.random.default_rng(6).uniform(*LIMITS[arm], 4)
    r = derive.solve(derive.where(q_true, arm), arm)
    assert r.attainable and r.position_error_m <= 1e-8 and r.orientation_error_rad <= 1e-8
    print(f"{arm}: attainable pose recovered, residuals {below(r.position_error_m, 1e-12, 'm')}, "
          f"{below(r.orientation_error_rad, 1e-12, 'rad')}")
goal = np.eye(4)
goal[:3, 3] = position(np.array([0.3, 0.6, 0.2, 0.8]), "left")
r = derive.solve(goal, "left")
assert not r.attainable
print(f"identity orientation: NOT attainable, best compromise residuals {r.position_error_m * 1e3:.1f} mm and "
      f"{np.degrees(r.orientation_error_rad):.1f} deg")

# %% [markdown]
# ## 4. Tool pointing
#
# The approach axis is x_T = y_4: it runs along the forearm toward the fingertips. With the arm straight
# (θ3 = θ4 = 0) it is parallel to the document's pointing axis y_2 but offset by a3, d4 and the tool offsets,
# so the document's pan/tilt misses; `point_tool` solves pan/tilt on the full model from it. Targets: points
# 0.3 to 2 m along the x_T ray of random straight-arm postures (so an exact pointing exists).

# %%
rng = np.random.default_rng(8)
rows = []
for arm in ARMS:
    lb, ub = LIMITS[arm]
    pt = rng.uniform(lb[:2] + 0.05, ub[:2] - 0.05, (25, 2))
    t = derive.where(np.c_[pt, np.zeros((25, 2))], arm)
    dist = rng.uniform(0.3, 2.0, 25)
    targets = t[:, :3, 3] + dist[:, None] * t[:, :3, 0]
    for d, tg in zip(dist, targets):
        r = tool_pointing.point_tool(tg, arm)
        assert r.success and r.angular_error_rad <= 1e-6 and tool_pointing.pointing_error(r.q, tg, arm) <= 1e-6
        rows.append((d, r.document_error_rad, r.angular_error_rad))
rows = np.array(rows)
has_doc = np.isfinite(rows[:, 1])  # NaN: target within |d2| of the pan axis, no document solution
assert has_doc.sum() >= 40 and np.all(rows[has_doc, 1] > 1e-3)
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.semilogy(rows[:, 0], np.degrees(rows[:, 1]), "o", ms=3, label="document pan/tilt on the full model")
FLOOR_RAD = 1e-9  # point_tool's residuals are far below it (round-off of IPOPT's optimum): drawn at the floor
ax.semilogy(rows[:, 0], np.degrees(np.maximum(rows[:, 2], FLOOR_RAD)), "x", ms=3,
            label=f"point_tool (IPOPT), at the floor when < {FLOOR_RAD:g} rad")
ax.set(xlabel="target distance from the tool origin (m)", ylabel="pointing error of x_T (deg)")
ax.legend(fontsize=8)
plt.show()
print(f"{len(rows)} targets: the document's pan/tilt misses by {np.degrees(np.median(rows[has_doc, 1])):.2f} deg (median; "
      f"max {np.degrees(rows[has_doc, 1].max()):.2f} deg, {int((~has_doc).sum())} target(s) without a document solution); "
      f"point_tool: max {below(rows[:, 2].max(), FLOOR_RAD, 'rad')}")

# %% [markdown]
# ## 5. Workspace bounds
#
# The exact min / max distance of the tool origin from the base origin within the joint limits
# (`derive.ik.workspace.optimize_bounds`: IPOPT from several starts), against the document's 0.406 / 0.603 m
# and against dense random sampling: no sample may beat the optimum, and the densest samples come close.

# %%
from derive.ik import workspace

for arm in ARMS:
    b = workspace.optimize_bounds(arm)
    lb, ub = LIMITS[arm]
    samples = np.linalg.norm(position(np.random.default_rng(9).uniform(lb, ub, (50000, 4)), arm), axis=1)
    assert samples.min() >= b["min"].distance - 1e-12 and samples.max() <= b["max"].distance + 1e-12
    assert samples.min() - b["min"].distance < 5e-3 and b["max"].distance - samples.max() < 5e-3
    thickness = b["max"].distance - b["min"].distance
    print(f"{arm}: exact [{b['min'].distance:.6f}, {b['max'].distance:.6f}] m (document 0.406 / 0.603), "
          f"sampled [{samples.min():.6f}, {samples.max():.6f}] m, thickness {thickness:.4f} m "
          f"('une vingtaine de centimètres')")
    for name, e in b.items():
        # theta1, theta2 do not change the distance, so the optimiser's values for them are arbitrary
        print(f"   {name} at theta3, theta4 = {np.round(np.degrees(e.q[2:]), 3)} deg (any theta1, theta2)")
