"""CasADi functions converted from the SymPy expressions equal the NumPy evaluation (an independent
route: sympy.lambdify to NumPy) at random joint vectors, and their CasADi derivatives agree with the
symbolic Jacobian."""

import casadi as ca
import numpy as np
import pytest
import sympy as sp

import derive
from derive.ik import casadi_model as cm
from tests.conftest import random_q

N = 25


def _eval(f: ca.Function, q: np.ndarray, *extra: float) -> np.ndarray:
    return np.array([np.array(f(qi, *extra), dtype=float) for qi in q])


def test_where_equals_numpy(arm):
    q = random_q(arm, N, seed=1)
    assert np.abs(_eval(cm.where_function(arm), q) - derive.where(q, arm)).max() < 1e-13


def test_fk_equals_numpy(arm):
    q = random_q(arm, N, seed=2)
    assert np.abs(_eval(cm.fk_function(arm), q) - derive.fk(q, arm)).max() < 1e-13


@pytest.mark.parametrize("frame", ["base", "tool"])
def test_jacobian_equals_numpy(arm, frame):
    q = random_q(arm, N, seed=3)
    assert np.abs(_eval(cm.jacobian_function(arm, frame), q) - derive.jacobian(q, arm, frame)).max() < 1e-13


def test_gravity_equals_numpy(arm):
    q = random_q(arm, N, seed=4)
    for payload in (0.0, 0.7):
        got = _eval(cm.gravity_function(arm), q, payload)[..., 0]
        assert np.abs(got - derive.gravity_torque(q, arm, payload)).max() < 1e-12


def test_ad_of_where_is_the_linear_jacobian(arm):
    """CasADi's automatic derivative of the WHERE position equals the symbolic Jacobian's top rows."""
    q = ca.SX.sym("q", 4)
    dp = ca.Function("dp", [q], [ca.jacobian(cm.where_function(arm)(q)[:3, 3], q)])
    for qi in random_q(arm, 10, seed=5):
        assert np.abs(np.array(dp(qi)) - derive.jacobian(qi, arm)[:3]).max() < 1e-13


def test_walker_handles_every_node_type():
    x, y = sp.symbols("x y", real=True)
    expr = sp.Matrix([[sp.atan2(y, x) + sp.acos(x / 2) + sp.sqrt(y) + 1 / sp.sqrt(x) + x**-2 + sp.pi,
                       sp.Max(x, y) - sp.Min(x, 0.2) + sp.Abs(-y) * sp.exp(x) + sp.log(y) + sp.tan(x) + y**sp.Rational(3, 2)]])
    sx = ca.SX.sym("v", 2)
    f = ca.Function("f", [sx], [cm.to_casadi(expr, (x, y), [sx[0], sx[1]])])
    ref = sp.lambdify((x, y), expr, "numpy")
    for point in ((0.3, 0.8), (1.1, 0.25)):
        assert np.allclose(np.array(f(point)), ref(*point), rtol=1e-14, atol=0)


def test_walker_rejects_unknown_symbol_and_node():
    x, z = sp.symbols("x z")
    sx = ca.SX.sym("x")
    with pytest.raises(ValueError, match="free symbol"):
        cm.to_casadi(sp.Matrix([x + z]), (x,), [sx])
    with pytest.raises(ValueError, match="unsupported"):
        cm.to_casadi(sp.Matrix([sp.gamma(x)]), (x,), [sx])


def test_bad_arguments():
    with pytest.raises(ValueError, match="arm"):
        cm.where_function("middle")
    with pytest.raises(ValueError, match="frame"):
        cm.jacobian_function("left", "world")
