"""Generator of the verification notebooks (review this file: the .ipynb files are its output).

    .venv/bin/python notebooks/_build.py           # (re)write notebooks/<name>.ipynb, no outputs
    .venv/bin/python notebooks/_build.py --check   # exit 1 if a committed notebook differs

Each notebook is a list of markdown / code cells; the code cells compute every claim and assert it,
printing our numbers beside the document's. tests/test_notebooks.py executes them in memory with
nbclient (nothing is written back) and checks that the committed files equal this generator's output.
Cell ids are deterministic (``<name>-NN``) so regeneration is byte-identical.
"""

from __future__ import annotations

import re
import sys
import textwrap
from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

HERE = Path(__file__).resolve().parent

KERNELSPEC = {"name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}


def M(text: str) -> nbformat.NotebookNode:
    return new_markdown_cell(textwrap.dedent(text).strip("\n"))


def C(text: str) -> nbformat.NotebookNode:
    return new_code_cell(textwrap.dedent(text).strip("\n"))


# --------------------------------------------------------------------------------------------------
# shared first cell: imports, paths, the document's transcription, the verification report
# --------------------------------------------------------------------------------------------------
SETUP = r'''
%matplotlib inline
import json
import tomllib
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import Markdown, display

import derive
from derive.symbolic import kinematics as kin
from derive.numeric import api as numeric
from derive.symbolic.arms import load_model
from derive.symbolic.symbols import DISTANCES, FRAME_ORIGIN, Q, parameter_values

PACKAGE = Path(derive.__file__).resolve().parent
ROOT = PACKAGE.parent
#: the document's printed equations and tables, as transcribed (errors included)
DOCUMENT = tomllib.loads((PACKAGE / "model" / "data" / "document.toml").read_text(encoding="utf-8"))["items"]
VERIFICATION_FILE = ROOT / "generated" / "verification.json"
STATUSES = {"match", "mismatch", "approximate"}
ARMS = ("left", "right")
MODELS = {arm: load_model(arm) for arm in ARMS}
rng = np.random.default_rng(20120122)
sp.init_printing(use_latex="mathjax")


def md_table(header, rows):
    """A Markdown table (list of rows of printable cells)."""
    lines = ["| " + " | ".join(map(str, header)) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(map(str, r)) + " |" for r in rows]
    return "\n".join(lines)


def verification_items(prefixes):
    """The items of generated/verification.json whose id starts with one of ``prefixes``."""
    if not VERIFICATION_FILE.exists():
        raise FileNotFoundError(f"{VERIFICATION_FILE} is missing: run `derive all` (make all) first")
    items = json.loads(VERIFICATION_FILE.read_text(encoding="utf-8"))
    return {it["id"]: it for it in items if it["id"].startswith(tuple(prefixes))}


def show_verification(prefixes, expected_ids):
    """Display the report's items for ``prefixes``; assert every expected id has a valid status."""
    items = verification_items(prefixes)
    missing = sorted(set(expected_ids) - set(items))
    assert not missing, f"verification.json lacks {missing}"
    bad = {i: it["status"] for i, it in items.items() if it["status"] not in STATUSES}
    assert not bad, f"invalid statuses: {bad}"
    rows = [[i, f"**{it['status']}**", str(it.get("detail", "")).replace("|", "\\|").replace("\n", " ")[:400]]
            for i, it in sorted(items.items())]
    display(Markdown(md_table(["id", "status", "detail"], rows)))
    return items
'''


# --------------------------------------------------------------------------------------------------
# 1. FK and WHERE
# --------------------------------------------------------------------------------------------------
def fk_where() -> list[nbformat.NotebookNode]:
    return [
        M(r"""
        # Forward kinematics and WHERE — the document beside the derivation

        Checks, all computed below: the DH tables of both arms (from `derive.load_model`), the four
        link transforms and $^0_4T$ (SymPy), the document's special case $^0_4T(0)$ beside ours, WHERE
        ($^0_TT = {}^0_4T\,{}^4_TT$); then numerically: `derive.fk` / `derive.where` against a plain
        NumPy product of elementary DH matrices written here from the DH table, the right arm against
        the mirrored left arm, and the statuses of the `fk.*` / `where.*` items of the verification
        report. Conventions: modified (Craig) DH, metres, radians; frame 0 = base = station.
        """),
        C(SETUP),
        M(r"""
        ## DH tables (document tables 1 and 2, as loaded from the model data)

        $^{i-1}_iT = R_X(\alpha_{i-1})\,D_X(a_{i-1})\,R_Z(\theta_i)\,D_Z(d_i)$; the 180° offsets of joints 3
        and 4 belong to the model, not to $q$.
        """),
        C(r'''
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
        '''),
        M(r"""
        ## Link transforms and $^0_4T$ (left arm; SymPy, model numbers kept as symbols)
        """),
        C(r'''
        for i, t in enumerate(kin.link_transforms("left")):
            display(Markdown(f"$^{i}_{i + 1}T$"), t)
        display(Markdown("$^0_4T$ (left arm)"), kin.fk("left"))
        display(Markdown("$^0_4T$ (right arm)"), kin.fk("right"))
        '''),
        M(r"""
        ## The document's printed matrices beside ours

        Each printed item (transcribed in `derive/data/document.toml`, errors included) is parsed to SymPy
        and compared with ours entry by entry, two ways: exactly (canonical trigonometric-polynomial form,
        `derive.symbolic.algebra.is_zero`) and numerically at random $q$ with the model's numbers. The document's
        matrices are for the left arm; the document's $d_x$ is 0 for this arm (so its WHERE omits it).
        """),
        C(r'''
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
        '''),
        M(r"""
        ### The special case $^0_4T(0)$ — document (printed) beside ours
        """),
        C(r'''
        doc_zero, ours_zero = printed("fk.T04.zero"), OURS["fk.T04.zero"]
        display(Markdown("document:"), doc_zero, Markdown("ours:"), ours_zero, Markdown("document − ours:"),
                (doc_zero - ours_zero).applyfunc(sp.simplify))
        num_zero = derive.fk(np.zeros(4), "left")
        print("ours at q = 0, numeric (derive.fk):\n", np.round(num_zero, 9))
        print("document at q = 0 with the model numbers:\n", np.array(doc_zero.xreplace(VALUES), dtype=float))
        assert np.allclose(np.array(ours_zero.xreplace(VALUES), dtype=float), num_zero, atol=1e-12)
        '''),
        M(r"""
        ### WHERE: $^0_TT(q) = {}^0_4T(q)\,{}^4_TT$ (station = base)
        """),
        C(r'''
        display(Markdown("$^4_TT$ (tool frame in frame 4, left arm):"), kin.fixed_frame("left", "tool"))
        display(Markdown("$^0_TT$ position column (left arm):"), W[:3, 3])
        for c in ("px", "py", "pz"):
            display(Markdown(f"document's printed {c}:"), printed(f"where.{c}")[0])
        '''),
        M(r"""
        ## Independent numeric route: a plain NumPy product of elementary DH matrices

        Written here from the DH table alone ($R_X\,D_X\,R_Z\,D_Z$ as four 4×4 matrices), compared with
        `derive.fk` (compiled from the SymPy expressions) and with `derive.where` (times the model's tool
        transform) at random joint vectors, both arms.
        """),
        C(r'''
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
            return expr.evaluate(m.distances)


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
            print(f"{arm}: max |derive.fk - plain product| = {err_fk:.2e}, max |derive.where - plain product * 4_TT| = {err_where:.2e}")
            assert err_fk < 1e-12 and err_where < 1e-12
        '''),
        M(r"""
        ## Right arm = mirrored left arm

        `derive.symbolic.arms.mirror_map()` finds, from the two DH tables, the reflection $M$ of the base frame
        and the joint sign map $s$. Claim checked here with the plain NumPy chain above: at random $q$,
        every frame origin of the right arm at $s\,q$ (frames 1–4, tool, both fingers; the right arm's
        fixed frames come from the model's mirror derivation) equals $M$ times the left arm's, and every
        frame's axes map by the constant flips $D_i$: $R'_i = M R_i D_i$.
        """),
        C(r'''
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
        print(f"max |right origin - M left origin| = {worst_origin:.2e} m; max |R'_i - M R_i D_i| = {worst_axes:.2e}")
        assert worst_origin < 1e-12 and worst_axes < 1e-12
        '''),
        C(r'''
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
        '''),
        M(r"""
        ## Statuses in the verification report (`generated/verification.json`)

        The report is written by `derive all` (derive/verify/). Every `fk.*` / `where.*` id of the
        specification must carry a computed status; where it says `match` / `mismatch`, the comparison above
        must agree with it (an entry list that is empty exactly for `match`).
        """),
        C(r'''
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
        '''),
    ]


# --------------------------------------------------------------------------------------------------
# 2. Jacobian
# --------------------------------------------------------------------------------------------------
def jacobian() -> list[nbformat.NotebookNode]:
    return [
        M(r"""
        # The Jacobian — symbolic against finite differences of WHERE, and where it is singular

        Two forms (docs/conventions.md): **base form**, rows $(v_x, v_y, v_z, \omega_x, \omega_y, \omega_z)$, tool-origin
        linear velocity and angular velocity in the base frame; **tool form**, the document's column formula
        $J_i = [{}^TZ_i ;\ S({}^Tp_i)\,{}^TZ_i]$, rows $(\omega; v)$ in the tool frame. Units: m/s and rad/s per rad/s.
        Both are checked against central finite differences of `derive.where` (position part directly,
        angular part from $\dot R R^T$), at random $q$, both arms.
        """),
        C(SETUP),
        C(r'''
        display(Markdown("Base form, left arm (column $i$ = $[z_i \\times (p_T - o_i);\\ z_i]$):"), kin.jacobian_base("left"))
        display(Markdown("Tool form (the document's formula), left arm:"), kin.jacobian_tool("left"))
        '''),
        M(r"""
        ## Finite differences of WHERE

        $v_i \approx (p(q + h e_i) - p(q - h e_i)) / 2h$ and $[\omega_i]_\times \approx \frac{R(q+he_i) - R(q-he_i)}{2h} R(q)^T$
        (antisymmetric part), $h = 10^{-6}$; tool form $= [R^T\omega;\ R^T v]$ with $R = {}^0_TR$.
        """),
        C(r'''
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
            rows.append([arm, f"{e_base:.2e}", f"{e_tool:.2e}"])
            assert e_base < 1e-7 and e_tool < 1e-7, (arm, e_base, e_tool)
        display(Markdown(md_table(["arm", "max abs(J_base − FD)", "max abs(J_tool − FD)"], rows)))
        '''),
        M(r"""
        ## Singular values and manipulability over a sweep of $\theta_4$

        At a fixed shoulder pose, $\theta_4$ over a full turn (joint limits shaded). Shown: the singular values
        of the full 6×4 Jacobian and of its position part $J_v$ (3×4, the part an IK for a tool position
        uses), and the manipulability $w = \prod \sigma_i = \sqrt{\det(J_vJ_v^T)}$. Singular values do not
        depend on $\theta_1$ (the pan turns the whole arm about $z_0$); that is asserted first.
        """),
        C(r'''
        arm, m = "left", MODELS["left"]
        q_a = rng.uniform(m.q_min, m.q_max, (50, 4))
        q_b = q_a.copy()
        q_b[:, 0] = rng.uniform(m.q_min[0], m.q_max[0], 50)
        sv = lambda q: np.linalg.svd(derive.jacobian(q, arm), compute_uv=False)
        d_pan = np.abs(sv(q_a) - sv(q_b)).max()
        print(f"max change of the singular values when theta1 alone changes: {d_pan:.1e}")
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
        '''),
        C(r'''
        fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
        deg = np.degrees(th4)
        for a in axes:
            a.axvspan(-180, np.degrees(m.q_min[3]), color="0.9")
            a.axvspan(np.degrees(m.q_max[3]), 180, color="0.9")
        axes[0].plot(deg, s_full)
        axes[0].set_ylabel("σ(J) 6×4")
        axes[1].semilogy(deg, s_pos)
        axes[1].set_ylabel("σ(J_v) 3×4 (m)")
        axes[2].plot(deg, w_pos)
        axes[2].set_ylabel("w = √det(J_v J_vᵀ)")
        axes[2].set_xlabel("θ4 (deg); grey: outside the joint limits")
        fig.suptitle("left arm, (θ1, θ2, θ3) = (" + ", ".join(f"{v:g}" for v in np.degrees(shoulder)) + ")°")
        plt.show()
        '''),
        M(r"""
        ## Where the position Jacobian is singular

        $J_v$ has rank < 3 when the four tool velocities $v_i$ span at most a plane. Joints 2 and 3 turn about
        axes through $O_2$ (the tilt axis $z_2$ also passes through $O_1$), so with $r = p_T - O_2$ their
        velocities span the plane ⊥ $r$; rank 2 then needs both
        (a) the elbow velocity ⊥ $r$: $g(\theta_4) = z_4 \cdot ((p_T - O_4) \times r) = 0$ — the elbow
        stretched or folded (a scalar triple product of vectors fixed in frame 3, so a function of
        $\theta_4$ only), and (b) the pan velocity ⊥ $r$: $z_1\cdot(p_T \times O_2) = 0$, i.e. the tool in
        the plane $x_1 = 0$ through the pan axis and $O_2$. Below: roots $\theta_4^*$ of (a) by bisection,
        then for each $\theta_3$ the $\theta_2$ roots of (b) within the limits at $\theta_4^*$, and the
        assertion that $\sigma_3(J_v)$ vanishes there. This is the generic branch; the special case
        $r \in \mathrm{span}(z_2, z_3)$ (then $v_2 \parallel v_3$) is a separate one, not mapped here.
        """),
        C(r'''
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
              f"max sigma_3(J_v) there = {s_sing[:, -1].max():.1e} m; the 6x4 J keeps sigma_4 >= {s_full_sing[:, -1].min():.3f}")
        assert len(curve) > 0 and s_sing[:, -1].max() < 1e-9
        '''),
        C(r'''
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
        '''),
        M(r"""
        ## The report's item `jacobian.formula`
        """),
        C(r'''
        show_verification(("jacobian.",), ["jacobian.formula"]);
        '''),
    ]


# --------------------------------------------------------------------------------------------------
# 3. Gravity
# --------------------------------------------------------------------------------------------------
def gravity() -> list[nbformat.NotebookNode]:
    return [
        M(r"""
        # Gravity torques — the document's tables beside ours

        Toolkit convention (docs/conventions.md): $\tau = \partial V/\partial q$ is the **holding** torque the motors apply;
        the document's $M_i = \sum r \times m g$ (z component in frame $i$) is the torque gravity applies,
        $M = -\tau$. The tables below are in the document's convention ($M$, N·m), left arm (where the masses
        were measured), links pan, tilt, roll and forearm-with-gripper, no payload. The document's numbers
        are read from `derive/data/document.toml` (not re-typed here).
        """),
        C(SETUP),
        C(r'''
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
                rows.append([lab if axis == 0 else "", f"M{axis + 1}z", f"{doc_M[k, axis]:.6g}", f"{ours_M[k, axis]:.6g}",
                             f"{measured[k, axis]:.6g}", f"{doc_nm[k, axis]:.6g}"])
        display(Markdown(md_table(["pose (θ1..θ4)", "axis", "document model", "ours (−τ)", "measured × factor", "document's converted"], rows)))
        '''),
        M(r"""
        ### Checks on these numbers

        * The pan axis $z_1$ is vertical (parallel to $g$), so gravity never loads joint 1: our $M_1$ is 0 at
          every pose (asserted), as in the document's model column.
        * The document's own unit conversion (raw sensor units × its factors) against its printed N·m table.
        * Residuals per axis: document model − ours, measured − document model, measured − ours; and the sign
          $s$ per axis that best fits measured ≈ $s$ × model (a computed statement of the sensor sign convention).
        """),
        C(r'''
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
        '''),
        C(r'''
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
        '''),
        M(r"""
        ## Two independent routes: potential-energy gradient vs the document's recursive formula

        `derive.symbolic.gravity.torque_from_potential` ($\tau = \partial V/\partial q$, symbolic gradient of
        $V = -\sum m_j\,{}^0g\cdot{}^0p_j$) against `derive.symbolic.gravity.document_moments` (the document's
        $M_i = [\sum_{j\ge i} {}^iG_j \times m_j\,{}^ig]_z$), which must satisfy $\tau = -M$; both compiled with
        `numeric.compile_matrix`, at random $q$ and payload, both arms. A third opinion: central finite
        differences of the compiled $V$.
        """),
        C(r'''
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
            rows.append([arm, f"{e1:.1e}", f"{e2:.1e}", f"{e3:.1e}"])
            assert e1 < 1e-10 and e2 < 1e-7 and e3 < 1e-10
        display(Markdown(md_table(["arm", "max abs(τ_potential + M_document)", "max abs(FD of V − τ)", "max abs(derive.gravity_torque − τ)"], rows)))
        '''),
        M(r"""
        ## Conclusion of the verification report (`gravity.*` items)
        """),
        C(r'''
        report = show_verification(("gravity.",), ["gravity.formula", "gravity.table.model", "gravity.table.measured"])
        for item_id, it in sorted(report.items()):
            print(f"{item_id}: {it['status']}\n  {it.get('detail', '')}\n")
        '''),
    ]


# --------------------------------------------------------------------------------------------------
# 4. Pointing and the simplified IK
# --------------------------------------------------------------------------------------------------
def pointing_ik() -> list[nbformat.NotebookNode]:
    return [
        M(r"""
        # Pointing and the simplified inverse kinematics

        **Pointing** (document p. 12): pan/tilt $(\theta_1, \theta_2)$ such that the $y_2$ axis of frame 2, a
        ray from the frame-2 origin, passes through a target $A$ given in the base frame (m). Checked with
        `derive.point` (both solutions) in all four quadrants of the $x_0y_0$ plane, both arms, using the
        frame-2 transform $^0_2T$ compiled from `derive.symbolic.kinematics.base_transforms`; then the document's
        printed formula (with `atan(xa/ya)`) evaluated from its transcription.
        **Simplified IK**: `derive.symbolic.pointing.simplified_ik` (document's law-of-cosines solution, $a_3 = d_4 = d_z = 0$,
        $\theta_3 = 0$, two elbow branches) against the full model over random reachable targets.
        """),
        C(SETUP),
        C(r'''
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
                rows.append([arm, f"x {'+' if sx > 0 else '−'}, y {'+' if sy > 0 else '−'}", f"{errs[0]:.1e}", f"{errs[1]:.1e}"])
                assert max(errs) < 1e-9, (arm, sx, sy, errs)
        display(Markdown(md_table(["arm", "quadrant", "max angle y2 ↔ target, solution 1 (rad)", "solution 2 (rad)"], rows)))
        '''),
        M(r"""
        ## The document's printed formula

        Solution 1: $\text{pan} = \arccos(d_2/\sqrt{x_a^2+y_a^2}) - \arctan(x_a/y_a)$,
        $\text{tilt} = -\arctan(z_a/\sqrt{x_a^2+y_a^2-d_2^2}) - 90°$; solution 2 as printed (`pointing.solution2`).
        $\arctan(x_a/y_a)$ loses the quadrant when $y_a < 0$ (it returns the angle of $-A$). Evaluated from
        the transcribed strings with SymPy, left arm (the document's), same targets.
        """),
        C(r'''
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
            rows.append([f"x {'+' if sx > 0 else '−'}, y {'+' if sy > 0 else '−'}",
                         f"{np.degrees(e1.min()):.3g} … {np.degrees(e1.max()):.3g}", f"{np.degrees(e2.min()):.3g} … {np.degrees(e2.max()):.3g}"])
        display(Markdown(md_table(["quadrant", "document solution 1: angle y2 ↔ target (deg, min … max)", "document solution 2 (deg)"], rows)))
        for (sx, sy) in QUADRANTS:
            if sy < 0:
                for sol in (1, 2):
                    assert DOC_ERR[(sx, sy, sol)].min() > 1e-3, f"document's solution {sol} should fail for y_a < 0"
        fails = [f"solution {sol}, quadrant ({sx:+d}, {sy:+d})" for (sx, sy, sol), e in DOC_ERR.items() if e.max() > 1e-9]
        holds = [f"solution {sol}, quadrant ({sx:+d}, {sy:+d})" for (sx, sy, sol), e in DOC_ERR.items() if e.max() <= 1e-9]
        print("the printed formula misses the target in:", "; ".join(fails))
        print("the printed formula hits every target (to 1e-9 rad) in:", "; ".join(holds) or "none")
        '''),
        C(r'''
        fig, ax = plt.subplots(figsize=(6, 6))
        examples = [np.array([0.25 * sx, 0.3 * sy, 0.1]) for sx, sy in QUADRANTS]
        for tgt in examples:
            for sol, style in ((1, "-"), (2, ":")):
                ours = derive.point(tgt, "left", sol)
                pan_d, tilt_d = DOC_POINT[sol](*tgt, d2_left)
                for pt, color in ((ours, "C0"), (np.array([pan_d, tilt_d]), "C3")):
                    t = T02["left"](pt[0], pt[1], 0.0, 0.0)
                    o, y = t[:3, 3], t[:3, 1]
                    ax.plot([o[0], o[0] + 0.6 * y[0]], [o[1], o[1] + 0.6 * y[1]], style, color=color, lw=1)
            ax.plot(*tgt[:2], "k*", ms=10)
        ax.plot([], [], "C0-", label="ours (derive.point), solution 1 (—) / 2 (⋯)")
        ax.plot([], [], "C3-", label="document's printed formula")
        ax.set_aspect("equal"); ax.set_xlim(-0.6, 0.6); ax.set_ylim(-0.6, 0.6)
        ax.set_xlabel("x0 (m)"); ax.set_ylabel("y0 (m)"); ax.legend(fontsize=8, loc="lower left")
        ax.set_title("top view: y2 rays towards one target (★) per quadrant")
        plt.show()
        '''),
        M(r"""
        ## Simplified IK against the full model

        Reachable targets: tool origins `derive.where(q)` at $q$ drawn uniformly within the joint limits. For
        each elbow branch (1 "natural", 2 "elbow reversed"), the simplified IK (compiled with
        `numeric.compile_matrix`) gives $q_s$; its error is $|p_T(q_s) - A|$ with the full model. Where the
        simplified triangle has no solution (an `acos` argument beyond ±1 — the simplified arm's reach differs)
        the result is NaN and counted. Three assertions explain the error: (1) with the neglected offsets
        ($a_3$, $d_4$, the tool's $d_x$, $d_z$) set to 0 in both the IK and the model, the simplified IK is
        exact; (2) the tool position is linear in those offsets with unit-vector coefficients, so the error is
        at most $|a_3| + |d_4| + |d_x| + |d_z|$; (3) the offsets lie along axes fixed in link 3 ($x_3$ and the
        elbow axis $z_4$; $d_x$, along $x_4$, is 0 for this arm), so they add up to one vector of constant
        length, and — the IK formula not containing them — the error at every solved target is exactly that
        length.
        """),
        C(r'''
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
        '''),
        C(r'''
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
                print(f"   offsets set to 0: {ok.mean():.1%} of that model's targets solved, max error {exact:.1e} m")
                assert ok.mean() > 0.5 and exact < 1e-9
        '''),
        C(r'''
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
        '''),
        M(r"""
        ## The report's items `pointing.*` and `ik.simplified`
        """),
        C(r'''
        show_verification(("pointing.", "ik."), ["pointing.solution1", "pointing.solution2", "ik.simplified"]);
        '''),
    ]


# --------------------------------------------------------------------------------------------------
# 5. Workspace
# --------------------------------------------------------------------------------------------------
def workspace() -> list[nbformat.NotebookNode]:
    return [
        M(r"""
        # Workspace — tool positions over the joint limits (document figure 4) and the exact bounds

        Point cloud of tool origins $p_T(q)$ (base frame, m) for $q$ drawn uniformly within the joint limits,
        left arm (as figure 4; no collisions with the body are taken into account, as in the document), the
        distribution of the distance $|p_T|$ from the base origin with the document's approximate
        $x_{min} \cong 0.406$ m and $x_{max} \cong 0.603$ m, and the exact bounds from `derive.ik.workspace`
        (IPOPT within the limits), cross-checked here by an independent dense grid.
        """),
        C(SETUP),
        C(r'''
        arm, m = "left", MODELS["left"]
        N = 30000
        q = rng.uniform(m.q_min, m.q_max, (N, 4))
        p = derive.where(q, arm)[:, :3, 3]
        r = np.linalg.norm(p, axis=1)
        DOC_MIN, DOC_MAX = DOCUMENT["workspace.xmin"]["value"], DOCUMENT["workspace.xmax"]["value"]
        print(f"{N} samples: distance from the base origin {r.min():.4f} … {r.max():.4f} m "
              f"(document: {DOC_MIN} … {DOC_MAX} m)")
        '''),
        C(r'''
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
        '''),
        M(r"""
        ## The distance depends on $\theta_3$ and $\theta_4$ only

        The pan axis $z_1$ and the tilt axis $z_2$ both pass through the base origin, so turning joint 1 or 2
        cannot change $|p_T|$ (asserted numerically below). The right arm, the mirror image through a plane
        containing the base origin, has the same distances at $s\,q$ (asserted). So a dense 2-D grid over
        $(\theta_3, \theta_4)$, refined around its best nodes, bounds $|p_T|$ independently of `derive.ik.workspace`.
        """),
        C(r'''
        from derive.symbolic.arms import mirror_map

        for k in (0, 1):
            q2 = q[:2000].copy()
            q2[:, k] = rng.uniform(m.q_min[k], m.q_max[k], 2000)
            change = np.abs(np.linalg.norm(derive.where(q2, arm)[:, :3, 3], axis=1) - r[:2000]).max()
            print(f"max change of |p_T| when theta{k + 1} alone is redrawn: {change:.1e} m")
            assert change < 1e-12
        s = np.array(mirror_map().joint_signs, dtype=float)
        mirror_gap = np.abs(np.linalg.norm(derive.where(q[:2000] * s, "right")[:, :3, 3], axis=1) - r[:2000]).max()
        print(f"max | |p_T right(s q)| - |p_T left(q)| | = {mirror_gap:.1e} m")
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
        '''),
        M(r"""
        ## Exact bounds (`derive.ik.workspace`) against the grid and the samples
        """),
        C(r'''
        from derive.ik import workspace as ws

        exact = ws.optimize_bounds(arm)
        lo_x, hi_x = exact["min"], exact["max"]
        rows = [["min", f"{DOC_MIN}", f"{lo_x.distance:.6f}", f"{grid_min:.6f}", f"{r.min():.6f}", np.degrees(lo_x.q).round(3)],
                ["max", f"{DOC_MAX}", f"{hi_x.distance:.6f}", f"{grid_max:.6f}", f"{r.max():.6f}", np.degrees(hi_x.q).round(3)]]
        display(Markdown(md_table(["bound", "document (m)", "derive.ik.workspace, IPOPT (m)", "dense grid here (m)", "random samples (m)", "at q (deg)"], rows)))
        assert abs(lo_x.distance - grid_min) < 1e-7 and abs(hi_x.distance - grid_max) < 1e-7
        for ext in (lo_x, hi_x):
            assert np.all(np.array(ext.q) >= np.array(m.q_min) - 1e-9) and np.all(np.array(ext.q) <= np.array(m.q_max) + 1e-9)
            assert abs(np.linalg.norm(derive.where(np.array(ext.q), arm)[:3, 3]) - ext.distance) < 1e-12
        assert lo_x.distance - 1e-12 <= r.min() and r.max() <= hi_x.distance + 1e-12
        assert r.min() - lo_x.distance < 5e-3 and hi_x.distance - r.max() < 5e-3
        print(f"document - exact: min {DOC_MIN - lo_x.distance:+.4f} m, max {DOC_MAX - hi_x.distance:+.4f} m")
        '''),
        C(r'''
        fig, ax = plt.subplots(figsize=(8, 3.8))
        ax.hist(r, bins=120, color="0.6")
        for x, style, label in ((DOC_MIN, "r--", "document 0.406 / 0.603 m"), (DOC_MAX, "r--", None),
                                (lo_x.distance, "b-", "exact (derive.ik.workspace)"), (hi_x.distance, "b-", None)):
            ax.axvline(x, color=style[0], ls=style[1:], label=label)
        ax.set_xlabel("|p_T| distance of the tool origin from the base origin (m)")
        ax.set_ylabel("samples")
        ax.legend()
        plt.show()
        '''),
        M(r"""
        ## The report's items `workspace.*`
        """),
        C(r'''
        show_verification(("workspace.",), ["workspace.xmin", "workspace.xmax"]);
        '''),
    ]


def from_percent_script(path: Path) -> list[nbformat.NotebookNode]:
    """Cells of a percent-format script: `# %%` starts a code cell, `# %% [markdown]` a markdown one."""
    chunks = re.split(r"^# %%(.*)$", path.read_text(encoding="utf-8"), flags=re.M)
    cells = []
    for header, body in zip(chunks[1::2], chunks[2::2]):
        body = body.strip("\n")
        if "[markdown]" in header:
            text = "\n".join(l[2:] if l.startswith("# ") else l.lstrip("#") for l in body.splitlines())
            cells.append(new_markdown_cell(text))
        else:
            cells.append(new_code_cell(body))
    return cells


def ik() -> list[nbformat.NotebookNode]:
    """The IK notebook (issue 4), kept as the percent-format script notebooks/ik_cells.py."""
    return from_percent_script(HERE / "ik_cells.py")


NOTEBOOKS = {
    "fk_where": fk_where,
    "jacobian": jacobian,
    "gravity": gravity,
    "pointing_ik": pointing_ik,
    "workspace": workspace,
    "ik": ik,
}


def build() -> dict[str, nbformat.NotebookNode]:
    """{name: notebook} with deterministic cell ids and no outputs."""
    out = {}
    for name, cells_fn in NOTEBOOKS.items():
        cells = cells_fn()
        for i, cell in enumerate(cells):
            cell["id"] = f"{name.replace('_', '-')}-{i:02d}"
        nb = new_notebook(cells=cells, metadata={"kernelspec": KERNELSPEC, "language_info": {"name": "python"}})
        nbformat.validate(nb)
        out[name] = nb
    return out


def render(nb: nbformat.NotebookNode) -> str:
    return nbformat.writes(nb) + "\n"


def main(argv: list[str]) -> int:
    stale = []
    for name, nb in build().items():
        path = HERE / f"{name}.ipynb"
        text = render(nb)
        if "--check" in argv:
            if not path.exists() or path.read_text(encoding="utf-8") != text:
                stale.append(path.name)
        else:
            path.write_text(text, encoding="utf-8")
    if stale:
        print("stale notebooks (run notebooks/_build.py):", ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
