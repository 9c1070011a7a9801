"""C99 code generation: SymPy expressions -> a codegen spec -> Jinja2 templates (templates/c).

The C bodies are the SymPy expressions of derive.symbolic.kinematics, derive.symbolic.gravity and derive.symbolic.pointing after
``sympy.cse`` (each sine/cosine computed once per call), printed with every model number replaced by
a named per-arm constant (``ADE_LEFT_D2`` ...) and every literal wrapped in ``ADE_R()`` so that the
same source compiles in double and, under ``ADE_SINGLE_PRECISION``, in float with f-suffixed
literals and float math functions only.

The embedded IK uses the structure of these arms, derived here and checked by
:func:`ik_structure` (tested in tests/test_c_ik_structure.py):
  * the roll axis z_3 passes through the frame-2 origin O_2 and the tilt axis z_2 does too, so in
    frame 2 the tool point p_2(theta3, theta4) has |p_2|^2 = K0 + Kc cos theta4 + Ks sin theta4 (no theta3);
  * the frame-2 component p_2z = P(theta4) cos theta3 + S(theta4) sin theta3 + R(theta4);
  * frame 1 -> frame 2 is RotX(-90 deg) RotZ(theta2) with O_2 = (0, delta, 0) in frame 1.
For a fixed pan angle theta1 the target seen from O_2 in frame 1, u, then gives theta4 from |u|^2 (two
branches), theta3 from u_y = p_2z (two branches) and theta2 from an atan2: a closed-form solution
parametrised by the redundant pan angle, searched over the pan range in C (templates/c/ade_arm.c.j2).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import inspect
from typing import Callable, Mapping

import jinja2
import numpy as np
import sympy as sp

from derive.version import __version__
from derive.emit.c_ctrl import ctrl_context
from derive.emit.c_dynamics import dynamics_context
from derive.emit.cprinter import AdePrinter, SinCos, fuse_joint_trig
from derive.emit.opcount import OpCount, cse_ops
from derive.symbolic import gravity as grav
from derive.symbolic import kinematics as kin
from derive.numeric import api as numeric
from derive.numeric.inputs import MAX_PAYLOAD_KG
from derive.symbolic import pointing as pnt
from derive.model.parse import ARMS, ArmModel
from derive.symbolic.arms import load_model, mirror_map_of, per_structure, resolve
from derive.native.resources import templates_dir
from derive.emit.c_sensors import sensors_context
from derive.emit.c_traj import traj_context
from derive.symbolic.symbols import COM, DISTANCES, FRAME_ORIGIN, G, LINK_NAMES, MASS, PAYLOAD, Q, model_symbols, parameter_values

#: Bump when the generated C changes for a reason other than the model data.
GENERATOR_VERSION = f"derive {__version__} / codegen c-4"
TEMPLATE_DIR = templates_dir() / "c"
#: How generated files name the shipped model data.
SHIPPED_FILE = "derive/model/data/model.toml"
#: Rendered from templates/c/<name>.j2: the library, its build files, and the CMake package and
#: pkg-config files that CMakeLists.txt configures at install time.
OUTPUT_FILES = ("ade_arm.h", "ade_arm.c", "CMakeLists.txt", "Makefile", "ade_armConfig.cmake.in", "ade_arm.pc.in")
#: Hand-written C that ade_arm.c.j2 includes verbatim (context key: the file name with '.' -> '_'):
#: plain C files, so that editors, formatters and analyzers see C; the template keeps what it generates.
HAND_WRITTEN_C = ("ik_search.c", "ade_sincos.c")
#: Further translation units of the same library, each rendered from templates/c/<name>.j2 with the
#: context its function returns (merged over the main spec), and declared in ade_arm.h through a
#: header fragment templates/c/<stem>.h.j2. Separate units keep the firmware budget of ade_arm.o
#: measurable, and let a firmware that never calls them drop them at link time.
#: The context function takes the models being emitted, {"left": ArmModel, "right": ArmModel}; one
#: without parameters can only be emitted for the shipped model data (see :func:`_unit_context`).
UnitContext = Callable[..., dict[str, object]]
EXTRA_UNITS: tuple[tuple[str, UnitContext], ...] = (("ade_sensors.c", sensors_context), ("ade_dynamics.c", dynamics_context),
                                                     ("ade_traj.c", traj_context), ("ade_ctrl.c", ctrl_context))
Models = Mapping[str, ArmModel]

#: Local symbols of the IK helpers: cos/sin of theta3 and theta4.
C3, S3, C4, S4 = sp.symbols("c3 s3 c4 s4", real=True)

_BODY_PAGES = {"pan": "p. 23", "tilt": "p. 24", "roll": "p. 25", "forearm": "'Avant bras (avec la pince)' p. 27"}
_DISTANCE_SOURCES = {
    "d2": "'Distance entre le repere 1 et le repere 2' (p. 32-34)",
    "d3": "'Distance entre le repere 2 et le repere 3' (p. 32-34)",
    "a3": "'Distance entre le repere 3 et le repere 4' (p. 32-34)",
    "d4": "'Distance entre le repere 3 et le repere 4' (p. 32-34)",
}
_FRAME_SOURCES = {
    "tool": "'Distance entre le repere 4 et le repere Outil' (p. 34)",
    "finger_upper": "'Distance entre le repere 4 et le repere de la pince du haut' (p. 33)",
    "finger_lower": "'Distance entre le repere 4 et le repere de la pince du bas' (p. 34)",
}


_PRINTER = AdePrinter()


def c_code(expr: sp.Expr) -> str:
    """One expression as precision-generic C."""
    return _PRINTER.doprint(expr)


def const_name(arm: str, sym: sp.Symbol) -> str:
    """C macro of a model symbol for an arm: d2 -> ADE_LEFT_D2, c_pan_x -> ADE_RIGHT_C_PAN_X."""
    return f"ADE_{arm.upper()}_{sym.name.upper()}"


@dataclass(frozen=True)
class Constant:
    name: str
    value: str
    comment: str


def _symbol_source(arm: str, sym: sp.Symbol) -> str:
    mirrored = " -- right arm: sagittal mirror of the left value (derive/symbolic/mirror.py)" if arm == "right" else ""
    for key, s in DISTANCES.items():
        if s == sym:
            return f"m, {_DISTANCE_SOURCES[key]}"
    for frame, syms in FRAME_ORIGIN.items():
        if sym in syms:
            return f"m, frame-4 origin of frame '{frame}', {_FRAME_SOURCES[frame]}{mirrored}"
    for link in LINK_NAMES:
        if sym == MASS[link]:
            return f"kg, 'Proprietes de masse', {link} link, {_BODY_PAGES[link]}{mirrored}"
        if sym in COM[link]:
            return f"m, COM of the {link} link in its frame, 'Proprietes de masse' {_BODY_PAGES[link]}{mirrored}"
    if sym == G:
        return "m/s^2, 'Compensation de gravite' (p. 17)"
    raise ValueError(f"codegen: no source for model symbol {sym}")


def constants(arm: str | ArmModel) -> list[Constant]:
    """Every model number of ``arm`` (a name of the shipped data or a model) as a named C constant,
    in the fixed order of model_symbols()."""
    model = resolve(arm)
    arm = model.arm
    values = parameter_values(model)
    return [Constant(const_name(arm, s), f"ADE_R({values[s]!r})", _symbol_source(arm, s)) for s in model_symbols()]


#: The actuator limits of the header: (macro suffix, ArmModel field, unit).
ACTUATOR_MACROS = (("EFFORT_MAX", "effort_max", "N*m"), ("VELOCITY_MAX", "velocity_max", "rad/s"),
                   ("ACCEL_MAX", "acceleration_max", "rad/s^2"), ("JERK_MAX", "jerk_max", "rad/s^3"))


def public_constants(model: ArmModel) -> list[Constant]:
    """The model numbers ade_arm.h exposes to callers, per joint: the joint limits (rad) and the
    actuator limits of the model file's [actuators] table (magnitudes, both directions)."""
    arm, out = model.arm.upper(), []
    source = "placeholder of the model file" if model.actuator_placeholder else "the model file's [actuators]"
    for i in range(4):
        for kind, lim in (("MIN", model.q_min), ("MAX", model.q_max)):
            out.append(Constant(f"ADE_{arm}_Q{i + 1}_{kind}", f"ADE_REAL({lim[i]!r})",
                                f"rad, joint {i + 1} {kind.lower()} limit, 'Limitations des axes' (p. 5)"))
        for suffix, field, unit in ACTUATOR_MACROS:
            out.append(Constant(f"ADE_{arm}_Q{i + 1}_{suffix}", f"ADE_REAL({getattr(model, field)[i]!r})",
                                f"{unit}, joint {i + 1}, {source}"))
    return out


@dataclass(frozen=True)
class Body:
    """A straight-line C body: fused joint sines/cosines (ade_sincos calls), local inputs, CSE
    temporaries, and output assignments; ``ops``: its floating-point operations (derive.emit.opcount),
    the sines and cosines not included."""

    inputs: tuple[tuple[str, str], ...]
    temps: tuple[tuple[str, str], ...]
    outputs: tuple[tuple[str, str], ...]
    trig: tuple[SinCos, ...] = ()
    ops: OpCount = OpCount()


def _to_c_symbols(arm: str, exprs: list[sp.Expr]) -> list[sp.Expr]:
    mapping = {s: sp.Symbol(const_name(arm, s), real=True) for s in model_symbols()}
    return [sp.sympify(e).xreplace(mapping) for e in exprs]


def make_body(arm: str, exprs: list[sp.Expr], outputs: list[str], inputs: list[tuple[sp.Symbol, str]]) -> Body:
    """CSE the expressions (model numbers as named constants) into a C body; the sine and cosine of
    each joint angle among ``inputs`` come from one ade_sincos call (cprinter.fuse_joint_trig)."""
    inits = dict(inputs)
    flat, trig = fuse_joint_trig(_to_c_symbols(arm, exprs), [(q, inits[q]) for q in Q if q in inits])
    temps, reduced = sp.cse(flat, symbols=sp.numbered_symbols("t"), order="canonical")
    used: set[sp.Symbol] = set()
    for _, e in temps:
        used |= e.free_symbols
    for e in reduced:
        used |= e.free_symbols
    ins = tuple((str(s), init) for s, init in inputs if s in used and str(s) != init)
    return Body(ins, tuple((str(t), c_code(e)) for t, e in temps), tuple((o, c_code(e)) for o, e in zip(outputs, reduced)), trig,
                cse_ops(temps, reduced))


def nested_trig(m: sp.Matrix, extra: tuple[sp.Symbol, ...] = ()) -> sp.Matrix:
    """``m`` (polynomial in cos/sin of the joints and in ``extra``) collected recursively, one factor at
    a time (sin/cos of theta1, theta2, ... then ``extra``): an exact rewriting with far fewer
    operations than the expanded form, which CSE alone does not find (the gravity torque: 303 -> 164
    operations, 0.3 KiB less float .text on the M4F)."""
    c = [sp.Dummy(f"c{i}") for i in range(len(Q))]
    s = [sp.Dummy(f"s{i}") for i in range(len(Q))]
    fwd = {f(q): v for q, cv, sv in zip(Q, c, s) for f, v in ((sp.cos, cv), (sp.sin, sv))}
    back = {v: k for k, v in fwd.items()}
    gens = [v for pair in zip(s, c) for v in pair] + list(extra)

    def nest(e: sp.Expr, rest: list[sp.Symbol]) -> sp.Expr:
        e = sp.expand(e)
        if not rest or e == 0:
            return e
        return sp.Add(*[nest(coef, rest[1:]) * rest[0] ** k for (k,), coef in sp.Poly(e, rest[0]).terms()])

    return m.applyfunc(lambda e: nest(e.xreplace(fwd), gens).xreplace(back))


def _matrix_body(arm: str, m: sp.Matrix, out: str, extra: tuple[tuple[sp.Symbol, str], ...] = ()) -> Body:
    rows, cols = m.shape
    names = [f"{out}[{cols * r + c}]" for r in range(rows) for c in range(cols)]
    inputs = [(q, f"q[{i}]") for i, q in enumerate(Q)] + list(extra)
    return make_body(arm, list(m), names, inputs)


@per_structure
def ik_structure(arm: ArmModel) -> dict[str, sp.Expr]:
    """The closed-form IK building blocks of ``arm`` (see the module docstring), with checks.

    Returns K0, Kc, Ks (|p_2|^2 = K0 + Kc c4 + Ks s4), P, S, R (p_2z = P c3 + S s3 + R, functions of
    c4, s4), p2x, p2y (functions of c3, s3, c4, s4) and delta (O_2 = (0, delta, 0) in frame 1).
    Raises ValueError if the arm does not have this structure.
    """
    links = kin.link_transforms(arm)
    p2 = kin.simplify_matrix(links[2] * links[3] * kin.fixed_frame(arm, "tool"))[:3, 3]
    trig = {sp.cos(Q[2]): C3, sp.sin(Q[2]): S3, sp.cos(Q[3]): C4, sp.sin(Q[3]): S4}
    p2 = p2.applyfunc(lambda e: sp.expand(e.xreplace(trig)))
    if any(e.has(*Q) for e in p2):
        raise ValueError("codegen: p_2 is not a polynomial in cos/sin of theta3, theta4")
    norm = sp.Poly(sp.expand(p2.dot(p2)), C3, S3, C4, S4)
    norm = sp.expand(norm.as_expr().subs(S3**2, 1 - C3**2).subs(S4**2, 1 - C4**2))
    if norm.has(C3, S3):
        raise ValueError("codegen: |p_2| depends on theta3: the roll axis does not pass through O_2")
    poly4 = sp.Poly(norm, C4, S4)
    if poly4.total_degree() > 1:
        raise ValueError(f"codegen: |p_2|^2 is not linear in cos/sin theta4: {norm}")
    pz = sp.Poly(p2[2], C3, S3)
    if pz.total_degree() > 1:
        raise ValueError("codegen: p_2z is not linear in cos/sin theta3")
    for mono in ((1, 0), (0, 1), (0, 0)):  # P, S, R: the C closed-form theta3-limit pans need them affine
        if sp.Poly(pz.coeff_monomial(C3**mono[0] * S3**mono[1]), C4, S4).total_degree() > 1:
            raise ValueError("codegen: p_2z's coefficients are not affine in cos/sin theta4")
    r12 = links[1][:3, :3]
    expected = sp.Matrix([[sp.cos(Q[1]), -sp.sin(Q[1]), 0], [0, 0, 1], [-sp.sin(Q[1]), -sp.cos(Q[1]), 0]])
    if (r12 - expected).applyfunc(sp.simplify) != sp.zeros(3, 3):
        raise ValueError("codegen: frame 1 -> 2 is not RotX(-90 deg) RotZ(theta2)")
    return {
        "K0": poly4.coeff_monomial(1), "Kc": poly4.coeff_monomial(C4), "Ks": poly4.coeff_monomial(S4),
        "P": pz.coeff_monomial(C3), "S": pz.coeff_monomial(S3), "R": pz.coeff_monomial(1),
        "p2x": p2[0], "p2y": p2[1], "delta": pnt.frame2_offset(arm),
    }


def _ik_bodies(model: ArmModel) -> dict[str, Body]:
    s, arm = ik_structure(model), model.arm
    cs = [(C3, "c3"), (S3, "s3"), (C4, "c4"), (S4, "s4")]
    return {
        "ik_const": make_body(arm, [s["K0"], s["Kc"], s["Ks"], s["delta"]], ["k[0]", "k[1]", "k[2]", "k[3]"], []),
        "ik_plane": make_body(arm, [s["P"], s["S"], s["R"]], ["out[0]", "out[1]", "out[2]"], cs),
        "ik_p2xy": make_body(arm, [s["p2x"], s["p2y"]], ["out[0]", "out[1]"], cs),
    }


def _mirror_funcs(arm: ArmModel) -> dict[str, object]:
    """NumPy functions of ``arm``'s own SymPy expressions (derive.numeric.api's, shared with verify)."""
    funcs: dict[str, object] = {
        "fk": numeric._compiled(arm, "fk"),
        "where": numeric._compiled(arm, "where"),
        "jb": numeric._compiled(arm, "jacobian_base"),
        "tau": numeric._compiled(arm, "gravity"),
    }
    for sol in (1, 2):
        funcs[f"point{sol}"] = numeric._compiled_pointing(arm, sol)
    return funcs


def _wrapped(a: np.ndarray) -> np.ndarray:
    return np.angle(np.exp(1j * a))


def _check_mirror(models: Models, m3: np.ndarray, s: np.ndarray, d4: np.ndarray, dt: np.ndarray,
                  n: int = 64) -> dict[int, int]:
    """Check every relation the C code uses to compute the right arm from the left one, numerically
    against the right arm's own SymPy expressions (independent DH table); return the pointing
    solution map {right solution: left solution}. Raises ValueError on any violation."""
    rng = np.random.default_rng(20120)
    left, right = _mirror_funcs(models["left"]), _mirror_funcs(models["right"])
    q = rng.uniform(-np.pi, np.pi, (n, 4))
    ql = (q * s).T
    def homog(d3: np.ndarray) -> np.ndarray:  # a 3x3 diagonal as a 4x4 homogeneous transform
        return np.diag([*np.diag(d3), 1.0])

    checks = {
        "fk": (right["fk"](*q.T), homog(m3) @ left["fk"](*ql) @ homog(d4)),
        "where": (right["where"](*q.T), homog(m3) @ left["where"](*ql) @ homog(dt)),
    }
    jl = left["jb"](*ql)
    checks["jacobian"] = (right["jb"](*q.T), np.concatenate([m3 @ jl[:, :3] * s, -(m3 @ jl[:, 3:]) * s], axis=1))
    payload = rng.uniform(0.0, 0.5, n)
    checks["gravity"] = (right["tau"](*q.T, payload)[:, :, 0], left["tau"](*ql, payload)[:, :, 0] * s)
    for name, (got, want) in checks.items():
        err = float(np.abs(got - want).max())
        if not err < 1e-12:
            raise ValueError(f"codegen: mirror relation for {name} violated by {err:.3g}")
    ang = rng.uniform(-np.pi, np.pi, n)
    rho = rng.uniform(0.2, 0.9, n)
    x = np.stack([rho * np.cos(ang), rho * np.sin(ang), rng.uniform(-0.5, 0.5, n)])
    xl = m3 @ x
    sol_map = {}
    for sol in (1, 2):
        want = right[f"point{sol}"](*x)[:, :, 0]
        for other in (1, 2):
            got = left[f"point{other}"](*xl)[:, :, 0] * s[:2]
            if float(np.abs(_wrapped(got - want)).max()) < 1e-12:
                sol_map[sol] = other
        if sol not in sol_map:
            raise ValueError(f"codegen: right pointing solution {sol} is no mirrored left solution")
    return sol_map


def shipped_models() -> dict[str, ArmModel]:
    """{"left": ..., "right": ...} of the shipped model data."""
    return {a: load_model(a) for a in ARMS}


def models_at(model_path: str | Path | None) -> dict[str, ArmModel]:
    """{"left": ..., "right": ...} of the model file ``model_path`` (None: the shipped data)."""
    return {a: load_model(a, model_path) for a in ARMS}


def mirror_spec(models: Models | None = None) -> dict[str, object]:
    """The sagittal mirror as the C code applies it (derive.symbolic.arms.mirror_map, checked by _check_mirror):
    axis: the base axis M negates; qneg: joints with s_i = -1; d4neg / dtneg: the frame-4 / tool-frame
    axes D_4 / D_T = R_4T^T D_4 R_4T negate; point: {right solution: left solution}.
    ``models``: the two arms (default: the shipped data)."""
    models = shipped_models() if models is None else models
    return _mirror_spec(models["left"], models["right"])


@lru_cache(maxsize=None)
def _mirror_spec(left: ArmModel, right: ArmModel) -> dict[str, object]:
    models = {"left": left, "right": right}
    mm = mirror_map_of(left, right)
    axis = "xyz".index(mm.plane_normal)
    m3 = np.eye(3)
    m3[axis, axis] = -1.0
    s = np.array(mm.joint_signs, dtype=float)
    d4 = np.diag(np.array(mm.frame_flips[4], dtype=float))
    r4t = np.array(left.frames["tool"].rotation, dtype=float)
    if not np.array_equal(r4t, np.array(right.frames["tool"].rotation, dtype=float)):
        raise ValueError("codegen: the two arms' tool frames differ in rotation")
    dt = r4t.T @ d4 @ r4t
    if not np.array_equal(dt, np.diag(np.diag(dt))):
        raise ValueError("codegen: D_T is not diagonal")
    for i in range(4):
        lo, hi = (left.q_min[i], left.q_max[i]) if s[i] > 0 else (-left.q_max[i], -left.q_min[i])
        if (lo, hi) != (right.q_min[i], right.q_max[i]):
            raise ValueError(f"codegen: joint {i + 1} limits of the right arm are not the mirror of the left")
    sol_map = _check_mirror(models, m3, s, d4, dt)
    return {
        "axis": axis,
        "axis_name": mm.plane_normal,
        "signs": [int(v) for v in mm.joint_signs],
        "qneg": [i for i in range(4) if s[i] < 0],
        "d4neg": [i for i in range(3) if d4[i, i] < 0],
        "dtneg": [i for i in range(3) if dt[i, i] < 0],
        "point": sol_map,
    }


def _tool_body(arm: ArmModel, origin_only: bool = False) -> Body:
    """0_TT from 0_4T: the product A 4_TT for a homogeneous A (symbols f0..f11 = A's top rows; 4_TT is a
    constant signed permutation plus an offset), so that WHERE can reuse the FK body (the size-optimised
    build; the fast one has a WHERE body of its own, arm_spec); with ``origin_only`` just its translation
    column (the tool origin in the base frame, pos_left: the IK)."""
    a = sp.symbols("f0:12", real=True)  # not a0..: a3 is a model symbol
    if set(a) & set(model_symbols()):
        raise ValueError("codegen: matrix symbols collide with model symbols")
    m = sp.Matrix(3, 4, list(a)).col_join(sp.Matrix([[0, 0, 0, 1]]))
    prod = (m * kin.fixed_frame(arm, "tool"))[:3, :]
    if origin_only:
        exprs, names = list(prod[:, 3]), [f"p[{i}]" for i in range(3)]
    else:
        exprs, names = list(prod), [f"T[{i}]" for i in range(12)]
    return make_body(arm.arm, exprs, names, [(s, f"A[{i}]") for i, s in enumerate(a)])


def jacobian_axes(model: ArmModel) -> sp.Matrix:
    """6x4: column i = [p_T - o_i; z_i] (base frame, m and unit vectors), the ingredients of
    derive.symbolic.kinematics.jacobian_base's column [z_i x (p_T - o_i); z_i]. The C code forms the
    cross products itself, so each joint's sin/cos is computed once and no differentiated body is
    emitted. Joint 1's origin must be the base origin, so that column 0 is p_T itself (ValueError
    otherwise)."""
    p_t = kin.where(model)[:3, 3]
    frames = kin.base_transforms(model)
    if frames[0][:3, 3] != sp.zeros(3, 1):  # the C IK reads p_T from column 0
        raise ValueError("codegen: joint 1's origin is not the base origin")
    cols = [sp.Matrix.vstack(p_t - t[:3, 3], t[:3, 2]) for t in frames]
    return kin.simplify_matrix(sp.Matrix.hstack(*cols))


@per_structure
def arm_spec(model: ArmModel) -> dict[str, object]:
    """Everything the templates need for the arm whose expressions are emitted (the left one; the
    right arm is computed through the sagittal mirror, see :func:`mirror_spec`)."""
    arm = model.arm  # the name, for the constants' names; every expression comes from ``model``
    target = [(s, f"target[{i}]") for i, s in enumerate(pnt.TARGET)]
    points = {sol: make_body(arm, list(pnt.pointing(model)[sol]), ["out[0]", "out[1]"], target) for sol in (1, 2)}
    return {
        "name": arm,
        "upper": arm.upper(),
        # nested_trig before CSE: the products of the chain factored one joint at a time (fk 77 -> 53
        # operations; WHERE as one body 68, was fk + the tool product 95; the base Jacobian as one
        # body 72, was the axes 111 + the C cross products 36). "where" and "jacobian" are the fast
        # build's (ADE_FAST_KERNELS); the size-optimised one composes fk + tool and jac_axes + jac_cross.
        "fk": _matrix_body(arm, nested_trig(kin.fk(model)[:3, :]), "T"),
        "where": _matrix_body(arm, nested_trig(kin.where(model)[:3, :]), "T"),
        "tool": _tool_body(model),
        "tool_pos": _tool_body(model, origin_only=True),
        "jac_axes": _matrix_body(arm, nested_trig(jacobian_axes(model)), "J"),
        "jacobian": _matrix_body(arm, nested_trig(kin.jacobian_base(model)), "J"),
        "gravity": _matrix_body(arm, nested_trig(grav.gravity_torque(model), (PAYLOAD,)), "tau", ((PAYLOAD, "payload_kg"),)),
        "point1": points[1],
        "point2": points[2],
        **_ik_bodies(model),
    }


#: The public kernels of the benchmark (bench/bench_c.py) -> the bodies each call evaluates, in
#: arm_spec (ade_arm.c) or in the dynamics context (ade_dynamics.c, key "dyn.<body>").
KERNEL_BODIES = {"ade_fk": ("fk",), "ade_where": ("where",), "ade_jacobian": ("jacobian",), "ade_gravity": ("gravity",),
                 "ade_inverse_dynamics": ("dyn.id",), "ade_mass_matrix": ("dyn.mass",)}


def kernel_ops(models: Models | None = None) -> dict[str, tuple[OpCount, int]]:
    """Per public kernel: the floating-point operations of the bodies it evaluates (counted on their
    CSE output, derive.emit.opcount) and the number of joint sine/cosine pairs it computes (one
    ade_sincos4_near call: four pairs)."""
    models = shipped_models() if models is None else models
    arm = arm_spec(models["left"])
    dyn_bodies = dynamics_context(models)["dyn"]
    out = {}
    for kernel, names in KERNEL_BODIES.items():
        total = OpCount()
        for name in names:
            body = dyn_bodies[name[4:]] if name.startswith("dyn.") else arm[name]
            total = total + (body["ops"] if isinstance(body, dict) else body.ops)
        out[kernel] = (total, 4)
    return out


def spec(models: Models | None = None, model_file: str = SHIPPED_FILE) -> dict[str, object]:
    """The full codegen spec, deterministic: constants of both arms, expression bodies of the left arm
    and the mirror map to the right one (checked against the right arm's own expressions).
    ``models``: {"left", "right"} models to emit (default: the shipped data, :func:`models_at`);
    ``model_file``: how the headers name their source file."""
    models = shipped_models() if models is None else models
    hashes = sorted({models[a].data_hash for a in ARMS})
    return {
        "version": GENERATOR_VERSION,
        "model_file": model_file,
        "data_hash": ", ".join(hashes),
        "constants": [{"name": a, "upper": a.upper(), "constants": constants(models[a])} for a in ARMS],
        "public_constants": [{"name": a, "upper": a.upper(), "constants": public_constants(models[a])} for a in ARMS],
        "model_sha256": hashes[0] if len(hashes) == 1 else ", ".join(hashes),
        "actuator_placeholder": int(any(models[a].actuator_placeholder for a in ARMS)),
        "arm": arm_spec(models["left"]),
        "mirror": mirror_spec(models),
        "payload_max_kg": repr(float(MAX_PAYLOAD_KG)),  # kg, the bound of every payload_kg argument
        **{name.replace(".", "_"): (TEMPLATE_DIR / name).read_text(encoding="utf-8") for name in HAND_WRITTEN_C},
    }


def render(name: str, context: dict[str, object]) -> str:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    return env.get_template(name + ".j2").render(**context)


def _unit_context(name: str, fn: UnitContext, models: Models) -> dict[str, object]:
    """The context of extra unit ``name`` for ``models``. A context function without parameters
    knows only the shipped data: refused for another model rather than emitting mixed numbers."""
    if inspect.signature(fn).parameters:
        return fn(models)
    if dict(models) != shipped_models():
        raise ValueError(f"codegen: unit {name} cannot be emitted for another model file (its context takes no models)")
    return fn()


def write_c(out_root: Path, model_path: str | Path | None = None) -> list[Path]:
    """Write c/ (OUTPUT_FILES and the EXTRA_UNITS) under ``out_root``
    for the model file ``model_path`` (default: the shipped model data)."""
    out_dir = Path(out_root) / "c"
    models = models_at(model_path)
    out_dir.mkdir(parents=True, exist_ok=True)
    # The file's name only (not its folder), so the output does not depend on where it was built.
    context = spec(models, SHIPPED_FILE if model_path is None else f"model file {Path(model_path).name}")
    context["c_sources"] = ["ade_arm.c"] + [name for name, _ in EXTRA_UNITS]
    context["package_version"] = __version__  # CMake project() and pkg-config: numbers only
    units = {name: _unit_context(name, unit_context, models) for name, unit_context in EXTRA_UNITS}
    header = dict(context)
    for unit in units.values():  # ade_arm.h includes every unit's header fragment
        header.update(unit)
    written = []
    for name in OUTPUT_FILES:
        path = out_dir / name
        path.write_text(render(name, header), encoding="utf-8", newline="\n")
        written.append(path)
    for name, unit in units.items():
        path = out_dir / name
        path.write_text(render(name, {**context, **unit}), encoding="utf-8", newline="\n")
        written.append(path)
    return written
