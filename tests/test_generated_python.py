"""The generated model code (generated/python/ade_model.py, the query path) against the SymPy route it was
printed from, and the numeric mirror map (used on load) against the symbolically proved one."""

from __future__ import annotations

import numpy as np
import pytest

import derive
from derive.numeric import api, generated
from derive.symbolic.arms import load_model, mirror_map
from derive.symbolic.mirror import numeric_map

NAMES = ("fk", "where", "jacobian_base", "jacobian_tool", "gravity", "point1", "point2")


@pytest.mark.parametrize("name", NAMES)
def test_generated_code_equals_the_sympy_route(arm, name):
    from derive.symbolic.pointing import TARGET
    from derive.symbolic.symbols import PAYLOAD, Q

    model = load_model(arm)
    fn = generated.function(model, name)
    assert fn is not None and generated.module().MODEL_SHA256 == model.data_hash
    point = name.startswith("point")
    args = TARGET if point else tuple(Q) + ((PAYLOAD,) if name == "gravity" else ())
    slow = api.compile_matrix(api._source(model, name), args, model)
    x = np.random.default_rng(5).uniform(-1.5, 1.5, (40, 3 if point else 4))
    if point:
        x[:, :2] += 0.5 * np.sign(x[:, :2])  # off the pan axis
    extra = (0.4,) if name == "gravity" else ()
    np.testing.assert_allclose(generated.evaluate(fn, name, x.T, *extra), slow(*x.T, *extra), rtol=0, atol=1e-12)


def test_generated_code_is_refused_for_another_model():
    import dataclasses

    model = load_model("left")
    other = dataclasses.replace(model, q_max=(1.0,) * 4)
    assert generated.function(other, "where") is None and generated.function(model, "where") is not None


def test_numeric_mirror_map_is_the_proved_one():
    assert numeric_map(derive.load_model("left"), derive.load_model("right")) == mirror_map()


@pytest.mark.parametrize("name", ("id", "bias", "M"))
def test_generated_dynamics_equals_the_sympy_route(arm, name):
    """derive.inverse_dynamics / bias / mass_matrix evaluate the generated code for the shipped model: the
    same numbers as the SymPy expressions compiled for a copy of the model (equal content, other data
    hash: the generated code is refused for it, so it takes the SymPy route)."""
    import dataclasses

    from derive.numeric import dynamics as nd

    model = load_model(arm)
    copy = dataclasses.replace(model, data_hash="not the shipped file")
    assert generated.function(copy, "bias") is None and generated.function(model, "bias") is not None
    rng = np.random.default_rng(7)
    cols = [*rng.uniform(-1.5, 1.5, (4, 30)), *rng.uniform(-2, 2, (8, 30)), 0.35]
    k = {"id": 12, "bias": 8, "M": 4}[name]
    fast, slow = nd._compiled(model, name), nd._compiled(copy, name)
    np.testing.assert_allclose(fast(*cols[:k], cols[-1]), slow(*cols[:k], cols[-1]), rtol=0, atol=1e-12)
