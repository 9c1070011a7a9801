"""Rigid-body dynamics of one arm (SymPy): recursive Newton-Euler in the DH link frames.

tau = M(q) qdd + C(q, qd) qd + g(q), tau in N*m (the torque the motors apply; at rest it is the
holding torque of derive.symbolic.gravity). Links 1..4 carry the bodies of
derive.symbolic.inertia.link_bodies (pan, tilt, roll, forearm with gripper), each with mass m, COM c
and inertia I_O about its frame ORIGIN (the document's reading, mass.inertia_reference); a point
payload (kg) sits at the tool origin on link 4. Gravity: g along the model's direction in frame 0,
entered as a base acceleration -0g (the usual RNEA trick). The base and the fingers do not move
(the fingers are part of link 4's measured block).

Recursion (modified DH, Craig ch. 6), link i in frame i, R = i-1_iR, p = origin of i in frame i-1:
  w_i = R^T w_{i-1} + qd_i z;  wd_i = R^T wd_{i-1} + (R^T w_{i-1}) x qd_i z + qdd_i z
  a_i = R^T (wd_{i-1} x p + w_{i-1} x (w_{i-1} x p) + a_{i-1})            (origin acceleration)
  f_i = m a_i + wd_i x h + w_i x (w_i x h),  h = m c                      (force on link i)
  n_i = I_O wd_i + w_i x I_O w_i + h x a_i                                 (moment about O_i)
  backward: F_i = f_i + R' F_{i+1};  N_i = n_i + R' N_{i+1} + p' x R' F_{i+1};  tau_i = N_i . z
Every model number is a symbol (named C constants); cos/sin of q_i appear as such, CSE does the rest.
"""

from __future__ import annotations

import sympy as sp

from derive.model.parse import ArmModel
from derive.symbolic.arms import per_model
from derive.symbolic.gravity import gravity_vector
from derive.symbolic.inertia import link_bodies, origin_tensor
from derive.symbolic.kinematics import fixed_frame, link_transforms
from derive.symbolic.symbols import COM, LINK_NAMES, MASS, PAYLOAD, parameter_values

#: Joint velocities (rad/s) and accelerations (rad/s^2).
QD = sp.symbols("dtheta1:5", real=True)
QDD = sp.symbols("ddtheta1:5", real=True)
_COMPONENTS = ("xx", "xy", "xz", "yy", "yz", "zz")
#: Inertia about the link frame origin (kg*m^2), per link: I_<link>_xx ... (tensor entries).
INERTIA = {n: {c: sp.Symbol(f"I_{n}_{c}", real=True) for c in _COMPONENTS} for n in LINK_NAMES}
_Z = sp.Matrix([0, 0, 1])


def inertia_symbols() -> list[sp.Symbol]:
    """The inertia symbols in a fixed order (links, then xx, xy, xz, yy, yz, zz)."""
    return [INERTIA[n][c] for n in LINK_NAMES for c in _COMPONENTS]


def inertia_values(model: ArmModel) -> dict[sp.Symbol, float]:
    """Numeric value of every inertia symbol for ``model``: the link bodies' tensors about their frame
    origins under the model's declared reading."""
    out = {}
    for n, body in zip(LINK_NAMES, link_bodies(model)):
        t = origin_tensor(model, body)
        for c in _COMPONENTS:
            out[INERTIA[n][c]] = float(t["xyz".index(c[0]), "xyz".index(c[1])])
    return out


def dynamics_values(model: ArmModel) -> dict[sp.Symbol, float]:
    """Every model symbol the dynamics use (kinematics, masses, COMs, g, inertias) for ``model``."""
    return {**parameter_values(model), **inertia_values(model)}


def _tensor(n: str) -> sp.Matrix:
    s = INERTIA[n]
    return sp.Matrix([[s["xx"], s["xy"], s["xz"]], [s["xy"], s["yy"], s["yz"]], [s["xz"], s["yz"], s["zz"]]])


def _skew(v: sp.Matrix) -> sp.Matrix:
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def link_parameters(arm: str | ArmModel) -> list[tuple[sp.Expr, sp.Matrix, sp.Matrix]]:
    """(mass, first moment h = m c, inertia about the origin I_O) of links 1..4 in their own frames,
    symbolic; link 4 includes the point payload at the tool origin (m_p, m_p p, m_p S(p)^T S(p))."""
    out = []
    for n in LINK_NAMES:
        out.append((MASS[n], MASS[n] * sp.Matrix(COM[n]), _tensor(n)))
    p = fixed_frame(arm, "tool")[:3, 3]
    m4, h4, i4 = out[3]
    out[3] = (m4 + PAYLOAD, h4 + PAYLOAD * p, i4 + PAYLOAD * _skew(p).T * _skew(p))
    return out


def rnea(arm: str | ArmModel, qd: list, qdd: list, gravity: bool = True) -> sp.Matrix:
    """tau (4x1, N*m) by recursive Newton-Euler for velocities ``qd`` and accelerations ``qdd``
    (symbols or numbers), with or without gravity."""
    links = link_transforms(arm)
    params = link_parameters(arm)
    w, wd = sp.zeros(3, 1), sp.zeros(3, 1)
    a = -gravity_vector(arm) if gravity else sp.zeros(3, 1)
    forces = []
    for i, t in enumerate(links):
        r, p = t[:3, :3], t[:3, 3]
        rt = r.T
        a = rt * (wd.cross(p) + w.cross(w.cross(p)) + a)
        w_prev = rt * w
        w = w_prev + qd[i] * _Z
        wd = rt * wd + w_prev.cross(qd[i] * _Z) + qdd[i] * _Z
        m, h, io = params[i]
        f = m * a + wd.cross(h) + w.cross(w.cross(h))
        n = io * wd + w.cross(io * w) + h.cross(a)
        forces.append((f, n))
    tau = [sp.Integer(0)] * 4
    big_f, big_n = sp.zeros(3, 1), sp.zeros(3, 1)
    for i in range(3, -1, -1):
        f, n = forces[i]
        if i < 3:
            t = links[i + 1]
            r, p = t[:3, :3], t[:3, 3]
            rf = r * big_f
            big_n = n + r * big_n + p.cross(rf)
            big_f = f + rf
        else:
            big_f, big_n = f, n
        tau[i] = big_n[2]
    return sp.Matrix(tau)


def _named(v: sp.Matrix, name: str, program: list[tuple[sp.Symbol, sp.Expr]]) -> sp.Matrix:
    """v with each component that is not a number or a (negated) symbol replaced by a new symbol
    <name>x/y/z, its definition appended to ``program``."""
    out = []
    for axis, e in zip("xyz", v):
        if e.is_Number or e.is_Symbol or (-e).is_Symbol:
            out.append(e)
        else:
            sym = sp.Symbol(f"{name}{axis}", real=True)
            program.append((sym, e))
            out.append(sym)
    return sp.Matrix(out)


def rnea_program(arm: str | ArmModel, qd: list, qdd: list, subs: dict | None = None,
                 gravity: bool = True) -> tuple[list[tuple[sp.Symbol, sp.Expr]], sp.Matrix]:
    """The recursion of ``rnea`` as a straight-line program: each link's w, wd, a (w<i>x ..., wd<i>,
    a<i>), its f, n and the backward sums F, N (f<i>, n<i>, F<i>, N<i>) become named intermediates,
    defined in order, so that code follows the recursion (operations linear in the links) instead of
    its composed expression. ``subs`` (model numbers: zeros, or C names) is applied to the link data
    first. Returns (definitions, tau): tau (4x1, N*m) in terms of the intermediates; substituting the
    definitions back gives ``rnea`` (the tests check it numerically)."""
    subs = subs or {}
    links = [t.xreplace(subs) for t in link_transforms(arm)]
    params = [(m.xreplace(subs), h.xreplace(subs), io.xreplace(subs)) for m, h, io in link_parameters(arm)]
    prog: list[tuple[sp.Symbol, sp.Expr]] = []
    w, wd = sp.zeros(3, 1), sp.zeros(3, 1)
    a = _named((-gravity_vector(arm)).xreplace(subs), "a0", prog) if gravity else sp.zeros(3, 1)
    forces = []
    for i, t in enumerate(links):
        r, p = t[:3, :3], t[:3, 3]
        rt = r.T
        a = _named(rt * (wd.cross(p) + w.cross(w.cross(p)) + a), f"a{i + 1}", prog)
        w_prev = rt * w
        w_new = _named(w_prev + qd[i] * _Z, f"w{i + 1}", prog)
        wd = _named(rt * wd + w_prev.cross(qd[i] * _Z) + qdd[i] * _Z, f"wd{i + 1}", prog)
        w = w_new
        m, h, io = params[i]
        f = _named(m * a + wd.cross(h) + w.cross(w.cross(h)), f"f{i + 1}", prog)
        n = _named(io * wd + w.cross(io * w) + h.cross(a), f"n{i + 1}", prog)
        forces.append((f, n))
    tau = [sp.Integer(0)] * 4
    big_f, big_n = forces[3]
    tau[3] = big_n[2]
    for i in range(2, -1, -1):
        f, n = forces[i]
        r, p = links[i + 1][:3, :3], links[i + 1][:3, 3]
        rf = _named(r * big_f, f"R{i + 2}F", prog)
        big_n = _named(n + r * big_n + p.cross(rf), f"N{i + 1}", prog)
        big_f = _named(f + rf, f"F{i + 1}", prog) if i > 0 else None
        tau[i] = big_n[2]
    return prog, sp.Matrix(tau)


@per_model
def inverse_dynamics(arm: str) -> sp.Matrix:
    """tau(q, qd, qdd, m_payload) = M qdd + C qd + g (4x1, N*m)."""
    return rnea(arm, list(QD), list(QDD))


@per_model
def bias(arm: str) -> sp.Matrix:
    """h(q, qd, m_payload) = C(q, qd) qd + g(q) (4x1, N*m): RNEA at qdd = 0."""
    return rnea(arm, list(QD), [0] * 4)


@per_model
def mass_matrix(arm: str) -> sp.Matrix:
    """M(q, m_payload) (4x4, kg*m^2): column j = RNEA at qd = 0, qdd = e_j, no gravity. Symmetric by
    construction of the physics, not of the code (the tests check it)."""
    cols = [rnea(arm, [0] * 4, [1 if k == j else 0 for k in range(4)], gravity=False) for j in range(4)]
    return sp.Matrix.hstack(*cols)
