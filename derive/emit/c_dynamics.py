"""Context of the generated C unit ade_dynamics.c (templates/c/ade_dynamics.c.j2, .h.j2).

The bodies are the left arm's SymPy recursive Newton-Euler (derive.symbolic.dynamics) after
``sympy.cse``, every model number a named constant ``ADE_DYN_<SYMBOL>``: inverse dynamics as the
recursion's straight-line program (rnea_program, linear in the links; the bias is the inverse dynamics
at qdd = 0, in C), the mass matrix as the composed expression (fewer operations there); the right arm is
computed through the sagittal mirror (derive.symbolic.arms.mirror_map): with S = diag(s),
tau_right(q, qd, qdd) = S tau_left(S q, S qd, S qdd) and M_right(q) = S M_left(S q) S, because the
mirror maps the right arm's motion onto the left's with the same kinetic and potential energy
(gravity lies in the mirror plane). tests/test_dynamics_c.py checks both arms against Pinocchio.
Registered in derive.emit.codegen.EXTRA_UNITS; rendered by codegen.write_c.
"""

from __future__ import annotations

import re
from functools import lru_cache

from typing import Mapping

import sympy as sp

from derive.emit.cprinter import AdePrinter, fuse_joint_trig
from derive.emit.opcount import cse_ops
from derive.model.parse import ArmModel
from derive.native.resources import templates_dir
from derive.symbolic import dynamics as dyn
from derive.symbolic.arms import mirror_map_of
from derive.symbolic.inertia import link_bodies
from derive.symbolic.symbols import COM, DISTANCES, FRAME_ORIGIN, G, LINK_NAMES, MASS, PAYLOAD, Q, model_symbols

ARM = "left"


_PRINTER = AdePrinter()


def const_name(sym: sp.Symbol) -> str:
    """C macro of a model symbol: I_pan_xx -> ADE_DYN_I_PAN_XX."""
    return f"ADE_DYN_{sym.name.upper()}"


def _source(sym: sp.Symbol, model: ArmModel) -> str:
    """Unit and origin of a constant, for its comment."""
    bodies = dict(zip(LINK_NAMES, link_bodies(model)))
    if sym in DISTANCES.values():
        return "m, DH distance ('Distance entre les differents reperes', p. 32-34)"
    for frame, syms in FRAME_ORIGIN.items():
        if sym in syms:
            return f"m, frame-4 origin of frame '{frame}' (p. 33-34)"
    for link in LINK_NAMES:
        if sym == MASS[link]:
            return f"kg, mass of link '{link}' (body {bodies[link]}, 'Proprietes de masse')"
        if sym in COM[link]:
            return f"m, COM of link '{link}' in its frame (body {bodies[link]})"
        if sym in dyn.INERTIA[link].values():
            return (f"kg*m^2, inertia of link '{link}' about its frame origin (body {bodies[link]}; "
                    "tensor entry = -printed product, mass.inertia_reference)")
    if sym == G:
        return "m/s^2, gravity ('Compensation de gravite', p. 17)"
    raise ValueError(f"c_dynamics: no source for {sym}")


def _body(exprs: list[sp.Expr], outputs: list[str], inputs: list[tuple[sp.Symbol, str]], names: dict) -> dict:
    """CSE the expressions (model symbols as named constants) into a straight-line C body.
    ``names`` maps a zero-valued model number to 0: C may not drop 0.0 * x (IEEE), SymPy may.
    Each joint's sine and cosine come from one ade_sincos call (cprinter.fuse_joint_trig)."""
    inits = dict(inputs)
    flat, trig = fuse_joint_trig([sp.sympify(e).xreplace(names) for e in exprs], [(q, inits[q]) for q in Q])
    temps, reduced = sp.cse(flat, symbols=sp.numbered_symbols("t"), order="canonical")
    used: set = set()
    for _, e in temps:
        used |= e.free_symbols
    for e in reduced:
        used |= e.free_symbols
    return {"trig": list(trig), "inputs": [(str(s), init) for s, init in inputs if s in used],
            "temps": [(str(t), _PRINTER.doprint(e)) for t, e in temps],
            "outputs": [(o, _PRINTER.doprint(e)) for o, e in zip(outputs, reduced)], "ops": cse_ops(temps, reduced)}


def _program_body(prog: list[tuple[sp.Symbol, sp.Expr]], exprs: list[sp.Expr], outputs: list[str],
                  inputs: list[tuple[sp.Symbol, str]]) -> dict:
    """A straight-line program (dyn.rnea_program: named intermediates defined in order, model numbers
    already C names) and its outputs into a C body: one CSE over all definitions, then each definition
    emitted after the shared subexpressions and intermediates it reads (depth first, in program order),
    so that the body follows the recursion. Joint sines and cosines as in _body."""
    inits = dict(inputs)
    flat, trig = fuse_joint_trig([e for _, e in prog] + list(exprs), [(q, inits[q]) for q in Q])
    temps, reduced = sp.cse(flat, symbols=sp.numbered_symbols("t"), order="canonical")
    defs = dict(temps)
    defs.update({sym: e for (sym, _), e in zip(prog, reduced)})
    outs = reduced[len(prog):]
    needed: set = set()
    stack = [s for e in outs for s in e.free_symbols]
    while stack:  # the definitions the outputs read (link 1's force, say, is not: only tau_1 = N_1z)
        sym = stack.pop()
        if sym in defs and sym not in needed:
            needed.add(sym)
            stack.extend(defs[sym].free_symbols)
    order: list[sp.Symbol] = []
    done: set = set()

    def emit(e: sp.Expr) -> None:
        for sym in sorted(e.free_symbols & needed - done, key=str):
            if sym in done:  # defined meanwhile, by a sibling's dependencies
                continue
            done.add(sym)
            emit(defs[sym])
            order.append(sym)

    for sym, _ in prog:
        if sym in needed:
            emit(defs[sym])
            if sym not in done:
                done.add(sym)
                order.append(sym)
    for e in outs:
        emit(e)
    used: set = set()
    for e in [defs[t] for t in order] + outs:
        used |= e.free_symbols
    return {"trig": list(trig), "inputs": [(str(s), init) for s, init in inputs if s in used],
            "temps": [(str(t), _PRINTER.doprint(defs[t])) for t in order],
            "outputs": [(o, _PRINTER.doprint(e)) for o, e in zip(outputs, outs)],
            "ops": cse_ops([(t, defs[t]) for t in order], outs)}


def dynamics_context(models: Mapping[str, ArmModel]) -> dict[str, object]:
    """Constants, bodies (inverse dynamics, lower-triangular M) and the mirror signs, for the
    arms ``models`` ({"left": ..., "right": ...}: the left arm's bodies, the right arm by the mirror)."""
    return _context(models["left"], models["right"])


@lru_cache(maxsize=None)
def _context(left: ArmModel, right: ArmModel) -> dict[str, object]:
    model = left
    values = dyn.dynamics_values(model)
    symbols = model_symbols() + dyn.inertia_symbols()
    names = {s: (sp.Integer(0) if values[s] == 0.0 else sp.Symbol(const_name(s), real=True)) for s in symbols}
    q_in = [(s, f"q[{i}]") for i, s in enumerate(Q)]
    qd_in = [(s, f"qd[{i}]") for i, s in enumerate(dyn.QD)]
    qdd_in = [(s, f"qdd[{i}]") for i, s in enumerate(dyn.QDD)]
    pay = [(PAYLOAD, "payload_kg")]
    m = dyn.mass_matrix(model)
    lower = [(r, c) for r in range(4) for c in range(r + 1)]
    bodies = {
        "id": _program_body(*dyn.rnea_program(model, list(dyn.QD), list(dyn.QDD), names),
                            [f"tau[{i}]" for i in range(4)], q_in + qd_in + qdd_in + pay),
        "mass": _body([m[r, c] for r, c in lower], [f"M[{4 * r + c}]" for r, c in lower], q_in + pay, names),
    }
    text = " ".join(e for b in bodies.values() for _, e in b["temps"] + b["outputs"])
    used = {s for s in symbols if re.search(rf"\b{const_name(s)}\b", text)}
    constants = [{"name": const_name(s), "value": f"ADE_R({values[s]!r})", "comment": _source(s, model)}
                 for s in symbols if s in used]
    mm = mirror_map_of(left, right)
    return {"ade_sincos_c": (templates_dir() / "c" / "ade_sincos.c").read_text(encoding="utf-8"),
            "dyn": {"constants": constants, **bodies, "signs": [int(v) for v in mm.joint_signs],
                    "qneg": [i for i, v in enumerate(mm.joint_signs) if v < 0],
                    "mneg": [4 * r + c for r in range(4) for c in range(4)
                             if mm.joint_signs[r] * mm.joint_signs[c] < 0],
                    "ops": sum(len(b["temps"]) for b in bodies.values())}}
