# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Workspace — tool positions over the joint limits (document figure 4) and the exact bounds
#
# Point cloud of tool origins $p_T(q)$ (base frame, m) for $q$ drawn uniformly within the joint limits,
# left arm (as figure 4; no collisions with the body are taken into account, as in the document), the
# distribution of the distance $|p_T|$ from the base origin with the document's approximate
# $x_{min} \cong 0.406$ m and $x_{max} \cong 0.603$ m, and the exact bounds from `derive.ik.workspace`
# (IPOPT within the limits), cross-checked here by an independent dense grid.

# %%
from nbhelpers import *  # noqa: F403 - the notebooks' shared setup (notebooks/nbhelpers.py)

# %%
arm, m = "left", MODELS["left"]
N = 30000
q = rng.uniform(m.q_min, m.q_max, (N, 4))
p = derive.where(q, arm)[:, :3, 3]
r = np.linalg.norm(p, axis=1)
DOC_MIN, DOC_MAX = DOCUMENT["workspace.xmin"]["value"], DOCUMENT["workspace.xmax"]["value"]
print(f"{N} samples: distance from the base origin {r.min():.4f} … {r.max():.4f} m "
      f"(document: {DOC_MIN} … {DOC_MAX} m)")

# %%
sub = slice(0, 6000)
fig = plt.figure(figsize=(14, 4.6))
ax = fig.add_subplot(1, 3, 1, projection="3d")
ax.scatter(*p[sub].T, c=r[sub], s=1, cmap="viridis")
ax.set_xlabel("x0 (m)"); ax.set_ylabel("y0 (m)"); ax.set_zlabel("z0 (m)")
ax.set_title("tool origins, left arm")
for k, (i, j, name) in enumerate(((0, 1, "top view (x0, y0)"), (0, 2, "front view (x0, z0)")), start=2):
    a = fig.add_subplot(1, 3, k)
    sc = a.scatter(p[sub, i], p[sub, j], c=r[sub], s=1, cmap="viridis")
    a.plot(0, 0, "r+", ms=12)
    a.set_aspect("equal")
    a.set_xlabel("xyz"[i] + "0 (m)"); a.set_ylabel("xyz"[j] + "0 (m)"); a.set_title(name)
fig.colorbar(sc, label="|p_T| (m)")
plt.show()

# %% [markdown]
# ## The distance depends on $\theta_3$ and $\theta_4$ only
#
# The pan axis $z_1$ and the tilt axis $z_2$ both pass through the base origin, so turning joint 1 or 2
# cannot change $|p_T|$ (asserted numerically below). The right arm, the mirror image through a plane
# containing the base origin, has the same distances at $s\,q$ (asserted). So a dense 2-D grid over
# $(\theta_3, \theta_4)$, refined around its best nodes, bounds $|p_T|$ independently of `derive.ik.workspace`.

# %%
from derive.symbolic.arms import mirror_map

for k in (0, 1):
    q2 = q[:2000].copy()
    q2[:, k] = rng.uniform(m.q_min[k], m.q_max[k], 2000)
    change = np.abs(np.linalg.norm(derive.where(q2, arm)[:, :3, 3], axis=1) - r[:2000]).max()
    print(f"max change of |p_T| when theta{k + 1} alone is redrawn: {below(change, 1e-13, 'm')}")
    assert change < 1e-12
s = np.array(mirror_map().joint_signs, dtype=float)
mirror_gap = np.abs(np.linalg.norm(derive.where(q[:2000] * s, "right")[:, :3, 3], axis=1) - r[:2000]).max()
print(f"max | |p_T right(s q)| - |p_T left(q)| | {below(mirror_gap, 1e-13, 'm')}")
assert mirror_gap < 1e-12


def distance(t3, t4):
    t3, t4 = np.broadcast_arrays(np.asarray(t3, float), np.asarray(t4, float))
    qq = np.column_stack([np.zeros(t3.size), np.zeros(t3.size), t3.ravel(), t4.ravel()])
    return np.linalg.norm(derive.where(qq, arm)[:, :3, 3], axis=1).reshape(t3.shape)


def grid_extremum(sign, n=241, zooms=6):
    """sign=+1: min, -1: max of |p_T| over the (theta3, theta4) box by a grid zoomed around its best node."""
    lo, hi = np.array(m.q_min[2:]), np.array(m.q_max[2:])
    a, b = lo.copy(), hi.copy()
    for _ in range(zooms):
        g3, g4 = np.meshgrid(np.linspace(a[0], b[0], n), np.linspace(a[1], b[1], n), indexing="ij")
        d = distance(g3, g4)
        i = np.unravel_index(np.argmin(sign * d), d.shape)
        best = np.array([g3[i], g4[i]])
        half = (b - a) / (n - 1) * 4
        a, b = np.maximum(lo, best - half), np.minimum(hi, best + half)
    return float(d[i]), best


grid_min, q_gmin = grid_extremum(+1)
grid_max, q_gmax = grid_extremum(-1)
print(f"dense grid: min {grid_min:.6f} m at (theta3, theta4) = {np.degrees(q_gmin).round(3)} deg; "
      f"max {grid_max:.6f} m at {np.degrees(q_gmax).round(3)} deg")

# %% [markdown]
# ## Exact bounds (`derive.ik.workspace`) against the grid and the samples

# %%
from derive.ik import workspace as ws

exact = ws.optimize_bounds(arm)
lo_x, hi_x = exact["min"], exact["max"]
# theta1, theta2 do not change the distance (asserted above): IPOPT's values for them are arbitrary, not shown
rows = [["min", f"{DOC_MIN}", f"{lo_x.distance:.6f}", f"{grid_min:.6f}", f"{r.min():.6f}", np.degrees(lo_x.q[2:]).round(3)],
        ["max", f"{DOC_MAX}", f"{hi_x.distance:.6f}", f"{grid_max:.6f}", f"{r.max():.6f}", np.degrees(hi_x.q[2:]).round(3)]]
display(Markdown(md_table(["bound", "document (m)", "derive.ik.workspace, IPOPT (m)", "dense grid here (m)", "random samples (m)",
                           "at (θ3, θ4) (deg), any θ1, θ2"], rows)))
assert abs(lo_x.distance - grid_min) < 1e-7 and abs(hi_x.distance - grid_max) < 1e-7
for ext in (lo_x, hi_x):
    assert np.all(np.array(ext.q) >= np.array(m.q_min) - 1e-9) and np.all(np.array(ext.q) <= np.array(m.q_max) + 1e-9)
    assert abs(np.linalg.norm(derive.where(np.array(ext.q), arm)[:3, 3]) - ext.distance) < 1e-12
assert lo_x.distance - 1e-12 <= r.min() and r.max() <= hi_x.distance + 1e-12
assert r.min() - lo_x.distance < 5e-3 and hi_x.distance - r.max() < 5e-3
print(f"document - exact: min {DOC_MIN - lo_x.distance:+.4f} m, max {DOC_MAX - hi_x.distance:+.4f} m")

# %%
fig, ax = plt.subplots(figsize=(8, 3.8))
ax.hist(r, bins=120, color="0.6")
for x, style, label in ((DOC_MIN, "r--", "document 0.406 / 0.603 m"), (DOC_MAX, "r--", None),
                        (lo_x.distance, "b-", "exact (derive.ik.workspace)"), (hi_x.distance, "b-", None)):
    ax.axvline(x, color=style[0], ls=style[1:], label=label)
ax.set_xlabel("|p_T| distance of the tool origin from the base origin (m)")
ax.set_ylabel("samples")
ax.legend()
plt.show()

# %% [markdown]
# ## The report's items `workspace.*`

# %%
show_verification(("workspace.",), ["workspace.xmin", "workspace.xmax"]);
