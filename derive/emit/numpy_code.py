"""Python code generation: the model's numeric functions as straight-line Python (generated/python).

``derive all`` writes ``generated/python/ade_model.py``: for each arm, the SymPy expressions of
derive.symbolic.kinematics (fk, where, both Jacobians), derive.symbolic.gravity (holding torque) and
derive.symbolic.pointing (both pan/tilt solutions) and the IK's analytic starts (the document's
simplified IK, derive.ik.position.analytic_expr) with the model numbers substituted, after
``sympy.cse``, printed as plain Python over a math namespace ``m`` passed by the caller:

    where_left(q, m) -> 16 entries of 0_TT, row-major     (q: 4 joint angles, rad)

With ``m`` = a NumPy namespace the entries are arrays (a batch of joint vectors at once); with
``m`` = casadi they are SX expressions, from which the IK builds its NLPs. So the query path (derive.fk,
derive.where, ..., the IK problems) needs neither SymPy nor a derivation at run time, and computes the
very expressions the derivation produced (never re-typed). Why Python source and not serialized
CasADi functions: the file is readable, byte-reproducible whatever the CasADi version (a CasADi
serialization embeds its version), and serves NumPy and CasADi alike.

The module states the sha256 of the model data it was generated from (``MODEL_SHA256``); the run-time
loader (derive.numeric.generated) uses it only for the model it was generated from.
"""

from __future__ import annotations

from pathlib import Path

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from derive.model.parse import ARMS, ArmModel
from derive.symbolic import dynamics as dyn
from derive.symbolic import gravity as grav
from derive.symbolic import kinematics as kin
from derive.symbolic import pointing as pnt
from derive.ik.position import analytic_expr
from derive.symbolic.arms import load_model
from derive.symbolic.symbols import PAYLOAD, Q

#: Bump when the generated Python changes for a reason other than the model data.
GENERATOR_VERSION = "python-2"
OUTPUT = Path("python") / "ade_model.py"
#: name -> (the expression's builder, its input symbols in order, the input names of the signature)
FUNCTIONS = {
    "fk": (kin.fk, tuple(Q), ("q",)),
    "where": (kin.where, tuple(Q), ("q",)),
    "jacobian_base": (kin.jacobian_base, tuple(Q), ("q",)),
    "jacobian_tool": (kin.jacobian_tool, tuple(Q), ("q",)),
    "gravity": (grav.gravity_torque, tuple(Q) + (PAYLOAD,), ("q", "payload_kg")),
    "point1": (lambda arm: sp.Matrix(pnt.pointing(arm)[1]), pnt.TARGET, ("target",)),
    "point2": (lambda arm: sp.Matrix(pnt.pointing(arm)[2]), pnt.TARGET, ("target",)),
    "simplified_ik": (analytic_expr, pnt.TARGET, ("target",)),
    "inverse_dynamics": (dyn.inverse_dynamics, tuple(Q) + dyn.QD + dyn.QDD + (PAYLOAD,), ("q", "qd", "qdd", "payload_kg")),
    "mass_matrix": (dyn.mass_matrix, tuple(Q) + (PAYLOAD,), ("q", "payload_kg")),
    "bias": (dyn.bias, tuple(Q) + dyn.QD + (PAYLOAD,), ("q", "qd", "payload_kg")),
}
#: The inputs that are one number; every other input is a vector (q, qd, qdd: 4 entries, target: 3).
SCALAR_INPUTS = ("payload_kg",)


class _Printer(PythonCodePrinter):
    """Python printer whose math functions come from the namespace ``m`` (m.sin, m.atan2, m.sqrt, m.pi)
    and whose floats are printed exactly (repr: shortest round-trip form)."""

    def _module_format(self, fqn: str, register: bool = True) -> str:
        return "m." + fqn.split(".")[-1]

    def _print_Float(self, expr: sp.Float) -> str:
        return repr(float(expr))

    def _print_Max(self, expr: sp.Max) -> str:  # NumPy and CasADi both name it fmax (NaN-ignoring)
        return self._fold("m.fmax", expr.args)

    def _print_Min(self, expr: sp.Min) -> str:
        return self._fold("m.fmin", expr.args)

    def _fold(self, fn: str, args: tuple) -> str:  # type: ignore[type-arg]
        out = self._print(args[0])
        for a in args[1:]:
            out = f"{fn}({out}, {self._print(a)})"
        return out


def _function_source(arm: ArmModel, name: str) -> str:
    """``def <name>_<arm>(inputs..., m)``: the expression of FUNCTIONS[name], model numbers of ``arm``
    substituted, common subexpressions first, returning the entries row-major as a tuple."""
    build, symbols, names = FUNCTIONS[name]
    expr = build(arm)
    flat = [e.xreplace(dyn.dynamics_values(arm)) for e in expr]  # every model number (inertias included)
    subs, reduced = sp.cse(flat, symbols=sp.numbered_symbols("x"), order="canonical")
    p = _Printer({"fully_qualified_modules": True, "standard": "python3"})
    lines = [f"def {name}_{arm.arm}({', '.join(names)}, m):",
             f'    """{name} of the {arm.arm} arm: {expr.shape[0]}x{expr.shape[1]} entries, row-major."""']
    rest = list(symbols)
    for arg in names:  # the symbols in order: a vector input takes its entries, a scalar one symbol
        count = 1 if arg in SCALAR_INPUTS else (3 if arg == "target" else 4)
        taken, rest = rest[:count], rest[count:]
        lines += [f"    {taken[0]} = {arg}"] if arg in SCALAR_INPUTS else [f"    {s} = {arg}[{i}]" for i, s in enumerate(taken)]
    lines += [f"    {s} = {p.doprint(e)}" for s, e in subs]
    lines.append("    return (" + ", ".join(p.doprint(e) for e in reduced) + ",)")
    return "\n".join(lines)


def render(models: dict[str, ArmModel], model_file: str) -> str:
    """The text of ade_model.py for the two ``models`` (same data hash), read from ``model_file``."""
    sha = models["left"].data_hash
    shapes = {name: tuple(FUNCTIONS[name][0](models["left"]).shape) for name in FUNCTIONS}
    head = [
        '"""ade_model.py -- the ADE arms\' numeric model as straight-line Python (fk, where, jacobians, gravity, pointing,',
        "dynamics).",
        "",
        "GENERATED FILE -- do not edit. Regenerate with `derive all` (derive/emit/numpy_code.py).",
        f"Model data ({model_file}) sha256: {sha}",
        "",
        "Every function takes its inputs and a math namespace m (NumPy-like: sin, cos, atan2, acos, sqrt, pi;",
        "or casadi) and returns the entries of its matrix row-major (SHAPES). q = (theta1..theta4) in rad,",
        "lengths in m, torques in N*m (holding torque tau = dV/dq), payload in kg, target in m (base frame);",
        "dynamics: qd rad/s, qdd rad/s^2, tau = M(q) qdd + C(q, qd) qd + g(q) N*m, M kg*m^2.",
        '"""',
        "",
        f"MODEL_SHA256 = {sha!r}",
        f"GENERATOR_VERSION = {GENERATOR_VERSION!r}",
        f"SHAPES = {shapes!r}",
    ]
    body = [_function_source(models[arm], name) for arm in ARMS for name in FUNCTIONS]
    table = "FUNCTIONS = {\n" + "".join(f"    ({arm!r}, {name!r}): {name}_{arm},\n" for arm in ARMS for name in FUNCTIONS) + "}"
    return "\n".join(head) + "\n\n\n" + "\n\n\n".join(body) + "\n\n\n" + table + "\n"


def write_python(out_root: Path, model_path: str | Path | None = None) -> list[Path]:
    """Write python/ade_model.py under ``out_root`` for the model file ``model_path`` (default: shipped)."""
    models = {a: load_model(a, model_path) for a in ARMS}
    name = "derive/model/data/model.toml" if model_path is None else f"model file {Path(model_path).name}"
    path = Path(out_root) / OUTPUT
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render(models, name), encoding="utf-8", newline="\n")
    return [path]
