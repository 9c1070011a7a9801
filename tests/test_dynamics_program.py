"""The straight-line Newton-Euler program that the C inverse dynamics and bias follow
(derive.symbolic.dynamics.rnea_program), evaluated definition by definition in floating point,
against the composed SymPy expressions that derive.numeric.dynamics compiles (another route through
the same recursion: one expression tree per torque, no named intermediates), both arms."""

import numpy as np
import pytest
import sympy as sp

import derive
from derive.numeric import dynamics as nd
from derive.symbolic import dynamics as dyn
from derive.symbolic.symbols import PAYLOAD, Q


def _run(program, tau, values: dict) -> np.ndarray:
    env = dict(values)
    for sym, e in program:
        env[sym] = sp.Float(e.xreplace(env).evalf(30))
    return np.array([float(t.xreplace(env)) for t in tau])


@pytest.mark.parametrize("arm", ["left", "right"])
def test_program_equals_the_composed_recursion(arm: str) -> None:
    model = derive.load_model(arm)
    constants = dyn.dynamics_values(model)
    prog_id, tau_id = dyn.rnea_program(model, list(dyn.QD), list(dyn.QDD))
    prog_h, tau_h = dyn.rnea_program(model, list(dyn.QD), [0] * 4)
    rng = np.random.default_rng(31)
    for _ in range(8):
        q = rng.uniform(model.q_min, model.q_max)
        qd, qdd, m = rng.uniform(-3, 3, 4), rng.uniform(-10, 10, 4), rng.uniform(0, 0.5)
        values = {**constants, **dict(zip(Q, q)), **dict(zip(dyn.QD, qd)), **dict(zip(dyn.QDD, qdd)), PAYLOAD: m}
        np.testing.assert_allclose(_run(prog_id, tau_id, values), nd.inverse_dynamics(q, qd, qdd, arm, m), atol=1e-12)
        np.testing.assert_allclose(_run(prog_h, tau_h, values), nd.bias(q, qd, arm, m), atol=1e-12)


def test_program_names_every_intermediate_once() -> None:
    prog, tau = dyn.rnea_program(derive.load_model("left"), list(dyn.QD), list(dyn.QDD))
    names = [s for s, _ in prog]
    assert len(names) == len(set(names))
    defined: set = set()
    for sym, e in prog:  # each definition reads only inputs and earlier definitions
        assert not (e.free_symbols & set(names)) - defined, sym
        defined.add(sym)
    assert tau.free_symbols & set(names)
