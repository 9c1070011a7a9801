# ---
# jupyter:
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Forward kinematics and WHERE — the document beside the derivation
#
# Checks, all computed below: the DH tables of both arms (from `derive.load_model`), the four
# link transforms and $^0_4T$ (SymPy), the document's special case $^0_4T(0)$ beside ours, WHERE
# ($^0_TT = {}^0_4T\,{}^4_TT$); then numerically: `derive.fk` / `derive.where` against a plain
# NumPy product of elementary DH matrices written here from the DH table, the right arm against
# the mirrored left arm, and the statuses of the `fk.*` / `where.*` items of the verification
# report. Conventions: modified (Craig) DH, metres, radians; frame 0 = base = station.

# %%
from nbhelpers import *  # noqa: F403 - the notebooks' shared setup (notebooks/nbhelpers.py)


# %% [markdown]
# ## DH tables (document tables 1 and 2, as loaded from the model data)
#
# $^{i-1}_iT = R_X(\alpha_{i-1})\,D_X(a_{i-1})\,R_Z(\theta_i)\,D_Z(d_i)$; the 180° offsets of joints 3
# and 4 belong to the model, not to $q$.

# %%
def dh_table(m):
    return [[i + 1, f"{np.degrees(r.alpha):g}", r.a, f"{np.degrees(r.theta_offset):g}° + θ{i + 1}", r.d,
             f"[{np.degrees(lo):.4g}°, {np.degrees(hi):.4g}°]"]
            for i, (r, lo, hi) in enumerate(zip(m.dh, m.q_min, m.q_max))]

for arm in ARMS:
    display(Markdown(f"**{arm} arm**\n\n" + md_table(["i", "α(i-1) °", "a(i-1)", "θ(i)", "d(i)", "limits"], dh_table(MODELS[arm]))))
display(Markdown(md_table(["distance", "m"], sorted(MODELS["left"].distances.items()))))
display(Markdown(md_table(["frame (left arm)", "origin in frame 4 (m)", "rotation rows R_4X"],
                          [[n, f.origin, f.rotation] for n, f in MODELS["left"].frames.items()])))
assert len(MODELS["left"].dh) == len(MODELS["right"].dh) == 4

# %% [markdown]
# ## Link transforms and $^0_4T$ (left arm; SymPy, model numbers kept as symbols)

# %%
for i, t in enumerate(kin.link_transforms("left")):
    display(Markdown(f"$^{i}_{i + 1}T$"), t)
display(Markdown("$^0_4T$ (left arm)"), kin.fk("left"))
display(Markdown("$^0_4T$ (right arm)"), kin.fk("right"))

# %% [markdown]
# ## The document's printed matrices beside ours
#
# Each printed item (transcribed in `derive/model/data/document.toml`, errors included) is parsed to SymPy
# and compared with ours entry by entry, two ways: exactly (canonical trigonometric-polynomial form,
# `derive.symbolic.algebra.is_zero`) and numerically at random $q$ with the model's numbers. The document's
# matrices are for the left arm; the document's $d_x$ is 0 for this arm (so its WHERE omits it).

# %%
from derive.symbolic.algebra import is_zero

NAMES = {**{f"theta{i + 1}": q for i, q in enumerate(Q)},
         **{f"C{i + 1}": sp.cos(q) for i, q in enumerate(Q)},
         **{f"S{i + 1}": sp.sin(q) for i, q in enumerate(Q)},
         **DISTANCES, **dict(zip(("dx", "dy", "dz"), FRAME_ORIGIN["tool"]))}
DX0 = {FRAME_ORIGIN["tool"][0]: 0}
VALUES = parameter_values(MODELS["left"])


def doc_matrix(rows):
    return sp.Matrix([[sp.sympify(e, locals=NAMES) for e in row] for row in rows])


def differing_entries(doc, ours, n=4):
    """(exact, numeric) lists of the 1-based (row, col) entries where doc != ours."""
    doc, ours = sp.Matrix(doc), sp.Matrix(ours)
    exact = [(i + 1, j + 1) for i in range(doc.rows) for j in range(doc.cols)
             if not is_zero((doc[i, j] - ours[i, j]).xreplace(DX0))]
    f = sp.lambdify(Q, (doc - ours).xreplace(VALUES), "numpy")
    worst = np.max([np.abs(np.array(f(*rng.uniform(-np.pi, np.pi, 4)), dtype=float)) for _ in range(n)], axis=0)
    numeric_ = [(i + 1, j + 1) for i in range(doc.rows) for j in range(doc.cols) if worst[i, j] > 1e-9]
    return exact, numeric_


T = kin.link_transforms("left")
W = kin.where("left")
OURS = {
    "fk.T01": T[0], "fk.T12": T[1], "fk.T23": T[2], "fk.T34": T[3],
    "fk.T24": T[2] * T[3], "fk.T14": T[1] * T[2] * T[3],
    "fk.T04.expanded": kin.fk("left"), "fk.T04.compact": kin.fk("left"),
    "fk.T04.zero": kin.fk("left").subs({q: 0 for q in Q}),
    "where.T04": kin.fk("left"), "where.rotation": W[:3, :3],
    "where.px": W[0:1, 3], "where.py": W[1:2, 3], "where.pz": W[2:3, 3],
}


def printed(item_id):
    item = DOCUMENT[item_id]
    return doc_matrix(item["rows"]) if "rows" in item else doc_matrix([[item["expr"]]])


COMPARISON = {}
for item_id, ours in OURS.items():
    exact, numeric_ = differing_entries(printed(item_id), ours)
    assert exact == numeric_, f"{item_id}: exact and numeric opinions differ: {exact} vs {numeric_}"
    COMPARISON[item_id] = exact
display(Markdown(md_table(["id", "entries where the document differs from the derivation (row, col)"],
                          [[i, d if d else "none: agrees"] for i, d in COMPARISON.items()])))

# %% [markdown]
# ### The special case $^0_4T(0)$ — document (printed) beside ours

# %%
doc_zero, ours_zero = printed("fk.T04.zero"), OURS["fk.T04.zero"]
display(Markdown("document:"), doc_zero, Markdown("ours:"), ours_zero, Markdown("document − ours:"),
        (doc_zero - ours_zero).applyfunc(sp.simplify))
num_zero = derive.fk(np.zeros(4), "left")
print("ours at q = 0, numeric (derive.fk):\n", np.round(num_zero, 9) + 0.0)  # + 0.0: no -0 from round-off
print("document at q = 0 with the model numbers:\n", np.array(doc_zero.xreplace(VALUES), dtype=float))
assert np.allclose(np.array(ours_zero.xreplace(VALUES), dtype=float), num_zero, atol=1e-12)

# %% [markdown]
# ### WHERE: $^0_TT(q) = {}^0_4T(q)\,{}^4_TT$ (station = base)

# %%
display(Markdown("$^4_TT$ (tool frame in frame 4, left arm):"), kin.fixed_frame("left", "tool"))
display(Markdown("$^0_TT$ position column (left arm):"), W[:3, 3])
for c in ("px", "py", "pz"):
    display(Markdown(f"document's printed {c}:"), printed(f"where.{c}")[0])


# %% [markdown]
# ## Independent numeric route: a plain NumPy product of elementary DH matrices
#
# Written here from the DH table alone ($R_X\,D_X\,R_Z\,D_Z$ as four 4×4 matrices), compared with
# `derive.fk` (compiled from the SymPy expressions) and with `derive.where` (times the model's tool
# transform) at random joint vectors, both arms.

# %%
def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x=0.0, z=0.0):
    m = np.eye(4)
    m[0, 3], m[2, 3] = x, z
    return m


def length(expr, m):
    return expr.evaluate(m.distances)  # the model file's length expression, evaluated with plain arithmetic


def chain(q, m):
    """[0_1T, 0_2T, 0_3T, 0_4T] by the plain product of the DH table's elementary matrices."""
    out, acc = [], np.eye(4)
    for row, qi in zip(m.dh, q):
        acc = acc @ rot_x(row.alpha) @ trans(x=length(row.a, m)) @ rot_z(row.theta_offset + qi) @ trans(z=length(row.d, m))
        out.append(acc)
    return out


def fixed(m, name):
    f = m.frames[name]
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = np.array(f.rotation), f.origin
    return t


qs = rng.uniform(-np.pi, np.pi, (200, 4))
for arm in ARMS:
    m = MODELS[arm]
    plain = np.array([chain(q, m)[3] for q in qs])
    err_fk = np.abs(derive.fk(qs, arm) - plain).max()
    err_where = np.abs(derive.where(qs, arm) - plain @ fixed(m, "tool")).max()
    print(f"{arm}: max |derive.fk - plain product| {below(err_fk, 1e-13)}, max |derive.where - plain product * 4_TT| {below(err_where, 1e-13)}")
    assert err_fk < 1e-12 and err_where < 1e-12

# %% [markdown]
# ## Right arm = mirrored left arm
#
# `derive.symbolic.arms.mirror_map()` finds, from the two DH tables, the reflection $M$ of the base frame
# and the joint sign map $s$. Claim checked here with the plain NumPy chain above: at random $q$,
# every frame origin of the right arm at $s\,q$ (frames 1–4, tool, both fingers; the right arm's
# fixed frames come from the model's mirror derivation) equals $M$ times the left arm's, and every
# frame's axes map by the constant flips $D_i$: $R'_i = M R_i D_i$.

# %%
from derive.symbolic.arms import mirror_map

mm = mirror_map()
M_ = np.diag([-1.0 if ax == mm.plane_normal else 1.0 for ax in "xyz"])
s = np.array(mm.joint_signs, dtype=float)
print(f"mirror plane normal: {mm.plane_normal}, joint signs s = {mm.joint_signs}, frame flips D_0..D_4 = {mm.frame_flips}")

worst_origin = worst_axes = 0.0
for q in rng.uniform(-np.pi, np.pi, (100, 4)):
    left, right = chain(q, MODELS["left"]), chain(s * q, MODELS["right"])
    for i, (tl, tr) in enumerate(zip(left, right), start=1):
        worst_origin = max(worst_origin, np.abs(tr[:3, 3] - M_ @ tl[:3, 3]).max())
        worst_axes = max(worst_axes, np.abs(tr[:3, :3] - M_ @ tl[:3, :3] @ np.diag(mm.frame_flips[i])).max())
    for name in MODELS["left"].frames:
        pl = (left[3] @ fixed(MODELS["left"], name))[:3, 3]
        pr = (right[3] @ fixed(MODELS["right"], name))[:3, 3]
        worst_origin = max(worst_origin, np.abs(pr - M_ @ pl).max())
    pw = derive.where(s * q, "right")[:3, 3] - M_ @ derive.where(q, "left")[:3, 3]
    worst_origin = max(worst_origin, np.abs(pw).max())
print(f"max |right origin - M left origin| {below(worst_origin, 1e-13, 'm')}; max |R'_i - M R_i D_i| {below(worst_axes, 1e-13)}")
assert worst_origin < 1e-12 and worst_axes < 1e-12

# %%
q_show = np.radians([30.0, 40.0, 20.0, 50.0])
fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
for arm, q, style in (("left", q_show, "o-"), ("right", s * q_show, "s--")):
    m = MODELS[arm]
    frames = chain(q, m)
    pts = np.array([[0, 0, 0]] + [t[:3, 3] for t in frames] + [(frames[3] @ fixed(m, "tool"))[:3, 3]])
    label = f"{arm} arm at {'q' if arm == 'left' else 's·q'}"
    axes[0].plot(pts[:, 0], pts[:, 1], style, label=label)
    axes[1].plot(pts[:, 1], pts[:, 2], style, label=label)
for ax, (h, v) in zip(axes, (("x0", "y0"), ("y0", "z0"))):
    ax.set_xlabel(f"{h} (m)"); ax.set_ylabel(f"{v} (m)"); ax.set_aspect("equal"); ax.grid(True, lw=0.3)
axes[0].axhline(0, color="k", lw=0.8); axes[1].axvline(0, color="k", lw=0.8)
axes[0].set_title("top view"); axes[1].set_title("front view")
axes[0].legend()
fig.suptitle(f"frame origins 0..4 and the tool origin; mirror plane {mm.plane_normal}0 = 0 (black line)")
plt.show()

# %% [markdown]
# ## Statuses in the verification report (`generated/verification.json`)
#
# The report is written by `derive all` (derive/verify/). Every `fk.*` / `where.*` id of the
# specification must carry a computed status; where it says `match` / `mismatch`, the comparison above
# must agree with it (an entry list that is empty exactly for `match`).

# %%
FK_IDS = ["fk.T01", "fk.T12", "fk.T23", "fk.T34", "fk.T24", "fk.T14", "fk.T04.expanded", "fk.T04.compact",
          "fk.T04.zero", "where.T04", "where.rotation", "where.px", "where.py", "where.pz"]
report = show_verification(("fk.", "where."), FK_IDS)
rows = []
for item_id in FK_IDS:
    status = report[item_id]["status"]
    ours_says = "match" if not COMPARISON[item_id] else "mismatch"
    rows.append([item_id, status, ours_says, COMPARISON[item_id] or ""])
    if status != "approximate":
        assert status == ours_says, f"{item_id}: report says {status}, this notebook finds {ours_says}"
display(Markdown(md_table(["id", "report", "this notebook", "differing entries"], rows)))
