# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Pointing and the simplified inverse kinematics
#
# **Pointing** (document p. 12): pan/tilt $(\theta_1, \theta_2)$ such that the $y_2$ axis of frame 2, a
# ray from the frame-2 origin, passes through a target $A$ given in the base frame (m). Checked with
# `derive.point` (both solutions) in all four quadrants of the $x_0y_0$ plane, both arms, using the
# frame-2 transform $^0_2T$ compiled from `derive.symbolic.kinematics.base_transforms`; then the document's
# printed formula (with `atan(xa/ya)`) evaluated from its transcription.
# **Simplified IK**: `derive.symbolic.pointing.simplified_ik` (document's law-of-cosines solution, $a_3 = d_4 = d_z = 0$,
# $\theta_3 = 0$, two elbow branches) against the full model over random reachable targets.

# %%
from nbhelpers import *  # noqa: F403 - the notebooks' shared setup (notebooks/nbhelpers.py)

# %%
from derive.symbolic import pointing as pnt

T02 = {arm: numeric.compile_matrix(kin.base_transforms(arm)[1], Q, arm) for arm in ARMS}


def pointing_error(pan_tilt, targets, arm):
    """Angle (rad) between the y_2 axis and the ray from O_2 to each target."""
    z = np.zeros(len(targets))
    t = T02[arm](pan_tilt[:, 0], pan_tilt[:, 1], z, z)
    y2, r = t[:, :3, 1], targets - t[:, :3, 3]
    return np.arctan2(np.linalg.norm(np.cross(y2, r), axis=1), np.einsum("ij,ij->i", y2, r))


QUADRANTS = [(1, 1), (-1, 1), (-1, -1), (1, -1)]


def quadrant_targets(sx, sy, n=200):
    return np.column_stack([sx * rng.uniform(0.1, 0.5, n), sy * rng.uniform(0.1, 0.5, n), rng.uniform(-0.5, 0.5, n)])


TARGETS = {q: quadrant_targets(*q) for q in QUADRANTS}
rows = []
for arm in ARMS:
    for (sx, sy), tg in TARGETS.items():
        errs = [pointing_error(derive.point(tg, arm, sol), tg, arm).max() for sol in (1, 2)]
        rows.append([arm, f"x {'+' if sx > 0 else '−'}, y {'+' if sy > 0 else '−'}", below(errs[0], 1e-13), below(errs[1], 1e-13)])
        assert max(errs) < 1e-9, (arm, sx, sy, errs)
display(Markdown(md_table(["arm", "quadrant", "max angle y2 ↔ target, solution 1 (rad)", "solution 2 (rad)"], rows)))

# %% [markdown]
# ## The document's printed formula
#
# Solution 1: $\text{pan} = \arccos(d_2/\sqrt{x_a^2+y_a^2}) - \arctan(x_a/y_a)$,
# $\text{tilt} = -\arctan(z_a/\sqrt{x_a^2+y_a^2-d_2^2}) - 90°$; solution 2 as printed (`pointing.solution2`).
# $\arctan(x_a/y_a)$ loses the quadrant when $y_a < 0$ (it returns the angle of $-A$). Evaluated from
# the transcribed strings with SymPy, left arm (the document's), same targets.

# %%
xa, ya, za, d2 = sp.symbols("xa ya za d2")
DOC_POINT = {sol: sp.lambdify((xa, ya, za, d2), [sp.sympify(DOCUMENT[f"pointing.solution{sol}"][k]) for k in ("pan", "tilt")], "numpy")
             for sol in (1, 2)}
d2_left = MODELS["left"].distances["d2"]
rows, DOC_ERR = [], {}
for (sx, sy), tg in TARGETS.items():
    for sol in (1, 2):
        pan, tilt = DOC_POINT[sol](tg[:, 0], tg[:, 1], tg[:, 2], d2_left)
        DOC_ERR[(sx, sy, sol)] = pointing_error(np.column_stack([pan, tilt]), tg, "left")
    e1, e2 = DOC_ERR[(sx, sy, 1)], DOC_ERR[(sx, sy, 2)]
    span = lambda e: " … ".join(below(v, 1e-9) if v < 1e-9 else f"{v:.3g}" for v in np.degrees([e.min(), e.max()]))
    rows.append([f"x {'+' if sx > 0 else '−'}, y {'+' if sy > 0 else '−'}", span(e1), span(e2)])
display(Markdown(md_table(["quadrant", "document solution 1: angle y2 ↔ target (deg, min … max)", "document solution 2 (deg)"], rows)))
for (sx, sy) in QUADRANTS:
    if sy < 0:
        for sol in (1, 2):
            assert DOC_ERR[(sx, sy, sol)].min() > 1e-3, f"document's solution {sol} should fail for y_a < 0"
fails = [f"solution {sol}, quadrant ({sx:+d}, {sy:+d})" for (sx, sy, sol), e in DOC_ERR.items() if e.max() > 1e-9]
holds = [f"solution {sol}, quadrant ({sx:+d}, {sy:+d})" for (sx, sy, sol), e in DOC_ERR.items() if e.max() <= 1e-9]
print("the printed formula misses the target in:", "; ".join(fails))
print("the printed formula hits every target (to 1e-9 rad) in:", "; ".join(holds) or "none")

# %%
# one panel per quadrant, so that every ray is drawn where its target is; a ray is a failure when the angle
# between y2 and the direction to the target exceeds 1e-6 rad (the verification's tolerance), computed here
fig, axes = plt.subplots(2, 2, figsize=(9, 9))
examples = {(sx, sy): np.array([0.25 * sx, 0.3 * sy, 0.1]) for sx, sy in QUADRANTS}
FAILED = {}
for ax, ((sx, sy), tgt) in zip(axes.ravel(), examples.items()):
    for sol, style in ((1, "-"), (2, ":")):
        ours = derive.point(tgt, "left", sol)
        doc = np.array(DOC_POINT[sol](*tgt, d2_left), dtype=float)
        for pt, color, who in ((ours, "C0", "ours"), (doc, "C3", "document")):
            miss = float(pointing_error(pt[None, :], tgt[None, :], "left")[0])
            t = T02["left"](pt[0], pt[1], 0.0, 0.0)
            o, y = t[:3, 3], t[:3, 1]
            reach = np.linalg.norm(tgt - o)
            end = o + reach * y
            ax.plot([o[0], end[0]], [o[1], end[1]], style, color=color, lw=1.5 if who == "ours" else 1)
            if miss > 1e-6:
                FAILED[(sx, sy, sol, who)] = miss
                ax.plot(*end[:2], "x", color=color, ms=9, mew=2)
                ax.annotate(f"sol. {sol}: misses by {np.degrees(miss):.0f}°", end[:2], xytext=(4, -10 * sol),
                            textcoords="offset points", color=color, fontsize=7)
    ax.plot(*tgt[:2], "k*", ms=12)
    ax.plot(0, 0, "ko", ms=3)
    ax.set_aspect("equal"); ax.set_xlim(-0.6, 0.6); ax.set_ylim(-0.6, 0.6); ax.grid(lw=0.3)
    ax.set_title(f"target in quadrant x {'>' if sx > 0 else '<'} 0, y {'>' if sy > 0 else '<'} 0", fontsize=9)
    ax.set_xlabel("x0 (m)"); ax.set_ylabel("y0 (m)")
axes[0, 0].plot([], [], "C0-", label="ours (derive.point): solution 1 (—), 2 (⋯)")
axes[0, 0].plot([], [], "C3-", label="document's printed formula")
axes[0, 0].plot([], [], "C3x", label="fails: y2 does not pass through the target")
axes[0, 0].legend(fontsize=7, loc="lower left")
fig.suptitle("top view: y2 rays from O2, drawn as long as the distance to the target (★)")
plt.show()
assert not any(who == "ours" for (_, _, _, who) in FAILED), "our pointing must hit every target"
print("document rays that miss their target:", "; ".join(f"quadrant ({sx:+d}, {sy:+d}) solution {sol}: {np.degrees(v):.1f} deg"
                                                      for (sx, sy, sol, _), v in sorted(FAILED.items())))

# %% [markdown]
# ## Simplified IK against the full model
#
# Reachable targets: tool origins `derive.where(q)` at $q$ drawn uniformly within the joint limits. For
# each elbow branch (1 "natural", 2 "elbow reversed"), the simplified IK (compiled with
# `numeric.compile_matrix`) gives $q_s$; its error is $|p_T(q_s) - A|$ with the full model. Where the
# simplified triangle has no solution (an `acos` argument beyond ±1 — the simplified arm's reach differs)
# the result is NaN and counted. Three assertions explain the error: (1) with the neglected offsets
# ($a_3$, $d_4$, the tool's $d_x$, $d_z$) set to 0 in both the IK and the model, the simplified IK is
# exact; (2) the tool position is linear in those offsets with unit-vector coefficients, so the error is
# at most $|a_3| + |d_4| + |d_x| + |d_z|$; (3) the offsets lie along axes fixed in link 3 ($x_3$ and the
# elbow axis $z_4$; $d_x$, along $x_4$, is 0 for this arm), so they add up to one vector of constant
# length, and — the IK formula not containing them — the error at every solved target is exactly that
# length.

# %%
N = 4000
IK, RESULTS = {}, {}
for arm in ARMS:
    m = MODELS[arm]
    q = rng.uniform(m.q_min, m.q_max, (N, 4))
    targets = derive.where(q, arm)[:, :3, 3]
    for sol in (1, 2):
        f = numeric.compile_matrix(sp.Matrix(pnt.simplified_ik(arm)[sol]), pnt.TARGET, arm)
        with np.errstate(invalid="ignore"):
            qs = f(*targets.T)[..., 0]
        ok = np.all(np.isfinite(qs), axis=1)
        err = np.linalg.norm(derive.where(qs[ok], arm)[:, :3, 3] - targets[ok], axis=1)
        in_limits = np.all((qs[ok] >= np.array(m.q_min) - 1e-12) & (qs[ok] <= np.array(m.q_max) + 1e-12), axis=1)
        RESULTS[(arm, sol)] = dict(ok=ok, err=err, in_limits=in_limits)

rows = []
for (arm, sol), r in RESULTS.items():
    rows.append([arm, sol, f"{r['ok'].mean():.1%}", f"{np.median(r['err']) * 1e3:.2f}", f"{r['err'].max() * 1e3:.2f}",
                 f"{r['in_limits'].mean():.1%}"])
display(Markdown(md_table(["arm", "branch", "targets solved", "median error (mm)", "max error (mm)", "solutions within joint limits"], rows)))

# %%
OFFSET = {}
for arm in ARMS:
    m = MODELS[arm]
    values = parameter_values(m)
    neglected = [DISTANCES["a3"], DISTANCES["d4"], FRAME_ORIGIN["tool"][0], FRAME_ORIGIN["tool"][2]]
    bound = sum(abs(values[s]) for s in neglected)
    zero = {**values, **{s: 0.0 for s in neglected}}
    p_zero = sp.lambdify(Q, [e.xreplace(zero) for e in kin.where(arm)[:3, 3]], "numpy")
    evaluate = lambda f, *a: np.column_stack([np.broadcast_to(np.asarray(v, dtype=float), a[0].shape) for v in f(*a)])
    q = rng.uniform(-np.pi, np.pi, (1000, 4))
    gap = np.linalg.norm(derive.where(q, arm)[:, :3, 3] - evaluate(p_zero, *q.T), axis=1)
    assert gap.max() - gap.min() < 1e-12, "the neglected offsets should add up to a vector of constant length"
    OFFSET[arm] = gap.mean()
    assert not any(pnt.simplified_ik(arm)[1][k].has(*neglected) for k in range(4))
    tz = evaluate(p_zero, *rng.uniform(m.q_min, m.q_max, (1000, 4)).T)
    for sol in (1, 2):
        err = RESULTS[(arm, sol)]["err"]
        print(f"{arm}, branch {sol}: error {err.min() * 1e3:.4f} … {err.max() * 1e3:.4f} mm; length of the neglected-offset "
              f"vector {OFFSET[arm] * 1e3:.4f} mm; bound |a3| + |d4| + |dx| + |dz| = {bound * 1e3:.3f} mm")
        assert err.max() <= bound + 1e-12 and np.abs(err - OFFSET[arm]).max() < 1e-9
        ik_zero = sp.lambdify(pnt.TARGET, [sp.sympify(e).xreplace(zero) for e in pnt.simplified_ik(arm)[sol]], "numpy")
        with np.errstate(invalid="ignore"):
            qz = evaluate(ik_zero, *tz.T)
        ok = np.all(np.isfinite(qz), axis=1)
        exact = np.abs(evaluate(p_zero, *qz[ok].T) - tz[ok]).max()
        print(f"   offsets set to 0: {ok.mean():.1%} of that model's targets solved, max error {below(exact, 1e-12, 'm')}")
        assert ok.mean() > 0.5 and exact < 1e-9

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
for ax, arm in zip(axes, ARMS):
    for sol in (1, 2):
        e = RESULTS[(arm, sol)]["err"] * 1e3
        ax.hist(e, bins=np.linspace(0, 55, 111), alpha=0.6, label=f"branch {sol} ({'natural' if sol == 1 else 'elbow reversed'}), n = {len(e)}")
    ax.axvline(OFFSET[arm] * 1e3, color="k", ls=":", label=f"neglected-offset length {OFFSET[arm] * 1e3:.2f} mm")
    ax.set_xlabel("|p_T(q_simplified) − target| (mm)")
    ax.set_title(f"{arm} arm")
    ax.legend(fontsize=8)
axes[0].set_ylabel("targets")
plt.show()

# %% [markdown]
# ## The report's items `pointing.*` and `ik.simplified`

# %%
show_verification(("pointing.", "ik."), ["pointing.solution1", "pointing.solution2", "ik.simplified"]);
