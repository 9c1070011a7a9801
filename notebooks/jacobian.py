# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # The Jacobian — symbolic against finite differences of WHERE, and where it is singular
#
# Two forms (docs/conventions.md): **base form**, rows $(v_x, v_y, v_z, \omega_x, \omega_y, \omega_z)$, tool-origin
# linear velocity and angular velocity in the base frame; **tool form**, the document's column formula
# $J_i = [{}^TZ_i ;\ S({}^Tp_i)\,{}^TZ_i]$, rows $(\omega; v)$ in the tool frame. Units: m/s and rad/s per rad/s.
# Both are checked against central finite differences of `derive.where` (position part directly,
# angular part from $\dot R R^T$), at random $q$, both arms.

# %%
from nbhelpers import *  # noqa: F403 - the notebooks' shared setup (notebooks/nbhelpers.py)

# %%
display(Markdown("Base form, left arm (column $i$ = $[z_i \\times (p_T - o_i);\\ z_i]$):"), kin.jacobian_base("left"))
display(Markdown("Tool form (the document's formula), left arm:"), kin.jacobian_tool("left"))

# %% [markdown]
# ## Finite differences of WHERE
#
# $v_i \approx (p(q + h e_i) - p(q - h e_i)) / 2h$ and $[\omega_i]_\times \approx \frac{R(q+he_i) - R(q-he_i)}{2h} R(q)^T$
# (antisymmetric part), $h = 10^{-6}$; tool form $= [R^T\omega;\ R^T v]$ with $R = {}^0_TR$.

# %%
H = 1e-6


def fd_jacobians(q, arm):
    """Central finite differences of derive.where: (base form, tool form), each (N, 6, 4)."""
    t0 = derive.where(q, arm)
    r = t0[:, :3, :3]
    base = np.zeros((len(q), 6, 4))
    for i in range(4):
        dq = np.zeros(4)
        dq[i] = H
        tp, tm = derive.where(q + dq, arm), derive.where(q - dq, arm)
        base[:, :3, i] = (tp[:, :3, 3] - tm[:, :3, 3]) / (2 * H)
        w = (tp[:, :3, :3] - tm[:, :3, :3]) / (2 * H) @ np.swapaxes(r, 1, 2)
        base[:, 3:, i] = 0.5 * np.stack([w[:, 2, 1] - w[:, 1, 2], w[:, 0, 2] - w[:, 2, 0], w[:, 1, 0] - w[:, 0, 1]], axis=1)
    rt = np.swapaxes(r, 1, 2)
    tool = np.concatenate([rt @ base[:, 3:], rt @ base[:, :3]], axis=1)
    return base, tool


q_rand = rng.uniform(-np.pi, np.pi, (100, 4))
rows = []
for arm in ARMS:
    fd_base, fd_tool = fd_jacobians(q_rand, arm)
    e_base = np.abs(derive.jacobian(q_rand, arm, frame="base") - fd_base).max()
    e_tool = np.abs(derive.jacobian(q_rand, arm, frame="tool") - fd_tool).max()
    rows.append([arm, below(e_base, 1e-8), below(e_tool, 1e-8)])  # central differences: round-off / H ~ 1e-10
    assert e_base < 1e-7 and e_tool < 1e-7, (arm, e_base, e_tool)
display(Markdown(md_table(["arm", "max abs(J_base − FD)", "max abs(J_tool − FD)"], rows)))

# %% [markdown]
# ## Singular values and manipulability over a sweep of $\theta_4$
#
# At a fixed shoulder pose, $\theta_4$ over a full turn (joint limits shaded). Shown: the singular values
# of the full 6×4 Jacobian and of its position part $J_v$ (3×4, the part an IK for a tool position
# uses), and the manipulability $w = \prod \sigma_i = \sqrt{\det(J_vJ_v^T)}$. Singular values do not
# depend on $\theta_1$ (the pan turns the whole arm about $z_0$); that is asserted first.

# %%
arm, m = "left", MODELS["left"]
q_a = rng.uniform(m.q_min, m.q_max, (50, 4))
q_b = q_a.copy()
q_b[:, 0] = rng.uniform(m.q_min[0], m.q_max[0], 50)
sv = lambda q: np.linalg.svd(derive.jacobian(q, arm), compute_uv=False)
d_pan = np.abs(sv(q_a) - sv(q_b)).max()
print(f"max change of the singular values when theta1 alone changes: {below(d_pan, 1e-13)}")
assert d_pan < 1e-12

shoulder = np.radians([0.0, -45.0, 30.0])
th4 = np.radians(np.linspace(-180, 180, 1441))
q_sweep = np.column_stack([np.tile(shoulder, (len(th4), 1)), th4])
J = derive.jacobian(q_sweep, arm)
s_full = np.linalg.svd(J, compute_uv=False)
s_pos = np.linalg.svd(J[:, :3, :], compute_uv=False)
w_pos = np.prod(s_pos, axis=1)
assert np.allclose(w_pos, np.sqrt(np.linalg.det(J[:, :3] @ np.swapaxes(J[:, :3], 1, 2))), rtol=1e-6, atol=1e-12)
k = np.argmin(s_pos[:, -1])
print(f"sweep at (theta1, theta2, theta3) = {np.degrees(shoulder)} deg: smallest sigma_3(J_v) = {s_pos[k, -1]:.2e} m "
      f"at theta4 = {np.degrees(th4[k]):.2f} deg; smallest sigma_4(J) = {s_full[:, -1].min():.3f}")

# %%
# the near-singularity: the smallest sigma_3(J_v) of the sweep, inside the elbow limits (computed, not typed)
inside = (th4 >= m.q_min[3]) & (th4 <= m.q_max[3])
k_near = np.flatnonzero(inside)[np.argmin(s_pos[inside, -1])]
theta4_near = np.degrees(th4[k_near])
assert s_pos[k_near, -1] < 0.05 * s_pos[inside, -1].max(), "the sweep should pass close to a singularity"
fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
deg = np.degrees(th4)
for a in axes:
    a.axvspan(-180, np.degrees(m.q_min[3]), color="0.9")
    a.axvspan(np.degrees(m.q_max[3]), 180, color="0.9")
    a.axvline(theta4_near, color="C3", ls="--", lw=1)
for i in range(s_full.shape[1]):
    axes[0].plot(deg, s_full[:, i], label=f"σ{i + 1}(J)")
axes[0].set_ylabel("σ(J) 6×4")
for i in range(s_pos.shape[1]):
    axes[1].semilogy(deg, s_pos[:, i], label=f"σ{i + 1}(J_v)")
axes[1].annotate(f"near-singular: θ4 = {theta4_near:.2f}°, σ3(J_v) = {s_pos[k_near, -1]:.1e} m",
                 (theta4_near, s_pos[k_near, -1]), xytext=(15, 10), textcoords="offset points", color="C3", fontsize=8)
axes[1].set_ylabel("σ(J_v) 3×4 (m)")
axes[2].plot(deg, w_pos, label="w (manipulability of J_v)")
axes[2].set_ylabel("w = √det(J_v J_vᵀ)")
axes[2].set_xlabel("θ4 (deg); grey: outside the joint limits; dashed: the smallest σ3(J_v) within them")
for a in axes:
    a.legend(fontsize=7, loc="upper right")
fig.suptitle("left arm, (θ1, θ2, θ3) = (" + ", ".join(f"{v:g}" for v in np.degrees(shoulder)) + ")°")
plt.show()
print(f"marked: theta4 = {theta4_near:.2f} deg, sigma_3(J_v) = {s_pos[k_near, -1]:.2e} m")

# %% [markdown]
# ## Where the position Jacobian is singular
#
# $J_v$ has rank < 3 when the four tool velocities $v_i$ span at most a plane. Joints 2 and 3 turn about
# axes through $O_2$ (the tilt axis $z_2$ also passes through $O_1$), so with $r = p_T - O_2$ their
# velocities span the plane ⊥ $r$; rank 2 then needs both
# (a) the elbow velocity ⊥ $r$: $g(\theta_4) = z_4 \cdot ((p_T - O_4) \times r) = 0$ — the elbow
# stretched or folded (a scalar triple product of vectors fixed in frame 3, so a function of
# $\theta_4$ only), and (b) the pan velocity ⊥ $r$: $z_1\cdot(p_T \times O_2) = 0$, i.e. the tool in
# the plane $x_1 = 0$ through the pan axis and $O_2$. Below: roots $\theta_4^*$ of (a) by bisection,
# then for each $\theta_3$ the $\theta_2$ roots of (b) within the limits at $\theta_4^*$, and the
# assertion that $\sigma_3(J_v)$ vanishes there. This is the generic branch; the special case
# $r \in \mathrm{span}(z_2, z_3)$ (then $v_2 \parallel v_3$) is a separate one, not mapped here.

# %%
T4 = numeric.compile_matrix(kin.base_transforms(arm)[3], Q, arm)
T2 = numeric.compile_matrix(kin.base_transforms(arm)[1], Q, arm)
T1 = numeric.compile_matrix(kin.base_transforms(arm)[0], Q, arm)


def elbow_condition(q):
    q = np.atleast_2d(q)
    t4, p, o2 = T4(*q.T), derive.where(q, arm)[:, :3, 3], T2(*q.T)[:, :3, 3]
    return np.einsum("ij,ij->i", t4[:, :3, 2], np.cross(p - t4[:, :3, 3], p - o2))


def pan_condition(q):
    q = np.atleast_2d(q)
    return np.einsum("ij,ij->i", T1(*q.T)[:, :3, 0], derive.where(q, arm)[:, :3, 3])


def bisect(f, a, b, steps=60):
    """Vectorised bisection: roots of f in each bracket [a_k, b_k] (f(a_k), f(b_k) of opposite signs)."""
    a, b = np.array(a, dtype=float), np.array(b, dtype=float)
    fa = f(a)
    for _ in range(steps):
        c = 0.5 * (a + b)
        fc = f(c)
        same = np.sign(fc) == np.sign(fa)
        a, fa, b = np.where(same, c, a), np.where(same, fc, fa), np.where(same, b, c)
    return 0.5 * (a + b)


def brackets(values):
    """Index pairs (k, k+1) along the last axis where ``values`` changes sign."""
    return np.nonzero(np.sign(values[..., :-1]) != np.sign(values[..., 1:]))


# the tilt axis z_2 passes through O_1 = base origin: |O_2 x z_2| = 0
q_chk = rng.uniform(m.q_min, m.q_max, (50, 4))
t2_chk = T2(*q_chk.T)
assert np.abs(np.cross(t2_chk[:, :3, 3], t2_chk[:, :3, 2])).max() < 1e-14
# (a) depends on theta4 only
q_chk2 = q_chk.copy()
q_chk2[:, :3] = rng.uniform(m.q_min[:3], m.q_max[:3], (50, 3))
assert np.abs(elbow_condition(q_chk) - elbow_condition(q_chk2)).max() < 1e-14

at_theta4 = lambda t: np.column_stack([np.zeros((t.size, 3)), t])
g_of = lambda t: elbow_condition(at_theta4(t))
grid4 = np.radians(np.linspace(-180, 180, 361))
(k4,) = brackets(g_of(grid4))
theta4_star = bisect(g_of, grid4[k4], grid4[k4 + 1])
print("elbow-condition roots theta4* (deg):", np.round(np.degrees(theta4_star), 4))
t4_in = [t for t in theta4_star if m.q_min[3] <= t <= m.q_max[3]]
assert len(t4_in) == 1, "expected one stretched-elbow angle inside the elbow limits"
t4s = t4_in[0]

# (b) for each theta3, the theta2 roots of x1 . p_T = 0 at theta4*
g3 = np.linspace(m.q_min[2], m.q_max[2], 61)
g2 = np.linspace(m.q_min[1], m.q_max[1], 271)
G2, G3 = np.meshgrid(g2, g3)  # rows: theta3, columns: theta2
at = lambda t2, t3: np.column_stack([np.zeros(t2.size), t2, t3, np.full(t2.size, t4s)])
vals = pan_condition(at(G2.ravel(), G3.ravel())).reshape(G2.shape)
r3, k2 = brackets(vals)
t3_roots = g3[r3]
t2_roots = bisect(lambda t2: pan_condition(at(t2, t3_roots)), g2[k2], g2[k2 + 1])
curve = np.column_stack([t2_roots, t3_roots])
q_sing = at(t2_roots, t3_roots)
s_sing = np.linalg.svd(derive.jacobian(q_sing, arm)[:, :3], compute_uv=False)
s_full_sing = np.linalg.svd(derive.jacobian(q_sing, arm), compute_uv=False)
print(f"{len(curve)} singular configurations found within the limits at theta4* = {np.degrees(t4s):.4f} deg; "
      f"max sigma_3(J_v) there {below(s_sing[:, -1].max(), 1e-12, 'm')}; the 6x4 J keeps sigma_4 >= {s_full_sing[:, -1].min():.3f}")
assert len(curve) > 0 and s_sing[:, -1].max() < 1e-9

# %%
g2, g3 = np.meshgrid(np.linspace(m.q_min[1], m.q_max[1], 91), np.linspace(m.q_min[2], m.q_max[2], 61), indexing="ij")
q_map = np.column_stack([np.zeros(g2.size), g2.ravel(), g3.ravel(), np.full(g2.size, t4s)])
smin = np.linalg.svd(derive.jacobian(q_map, arm)[:, :3], compute_uv=False)[:, -1].reshape(g2.shape)
fig, ax = plt.subplots(figsize=(7, 4.5))
pc = ax.pcolormesh(np.degrees(g2), np.degrees(g3), np.log10(smin + 1e-16), shading="auto")
ax.plot(np.degrees(curve[:, 0]), np.degrees(curve[:, 1]), "r.", ms=3, label="singular: tool in plane x1 = 0")
fig.colorbar(pc, label="log10 σ3(J_v) (m)")
ax.set_xlabel("θ2 (deg)"); ax.set_ylabel("θ3 (deg)")
ax.set_title(f"left arm, θ4 = θ4* = {np.degrees(t4s):.2f}° (stretched elbow)")
ax.legend(loc="lower right")
plt.show()

# %% [markdown]
# ## The report's item `jacobian.formula`

# %%
show_verification(("jacobian.",), ["jacobian.formula"]);
