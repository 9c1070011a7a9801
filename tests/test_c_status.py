"""Status codes of the non-IK functions: non-finite input -> ADE_E_NONFINITE, unknown arm / bad option
-> ADE_E_ARG, NULL -> ADE_E_ARG, pointing too close to the pan axis -> ADE_E_UNREACHABLE; outputs
untouched on every error."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

import derive
from derive.native import cbridge

OK, E_ARG, E_NONFINITE, E_UNREACHABLE = 0, 1, 2, 4
SENTINEL = 12345.0
BAD = [np.nan, np.inf, -np.inf]


@pytest.fixture(scope="module")
def lib() -> cbridge.CLib:
    return cbridge.CLib("double", fill=SENTINEL)


def _q_with_bad(n_good: int = 2) -> np.ndarray:
    q = np.full((3 + n_good, 4), 0.2)
    for i, v in enumerate(BAD):
        q[i, (i + 1) % 4] = v
    return q


@pytest.mark.parametrize("name,shape", [("fk", (4, 4)), ("where", (4, 4)), ("jacobian", (6, 4))])
def test_nonfinite_and_bad_arm(lib: cbridge.CLib, arm: str, name: str, shape: tuple[int, int]) -> None:
    out, st = getattr(lib, name)(_q_with_bad(), arm)
    assert list(st) == [E_NONFINITE] * 3 + [OK] * 2
    assert np.all(out[:3] == SENTINEL) and np.all(np.isfinite(out[3:]))
    out, st = getattr(lib, name)(np.zeros((2, 4)), 2)
    assert np.all(st == E_ARG) and np.all(out == SENTINEL)


def test_jacobian_tool_nonfinite(lib: cbridge.CLib, arm: str) -> None:
    out, st = lib.jacobian(_q_with_bad(), arm, "tool")
    assert list(st) == [E_NONFINITE] * 3 + [OK] * 2 and np.all(out[:3] == SENTINEL)


def test_gravity_statuses(lib: cbridge.CLib, arm: str) -> None:
    tau, st = lib.gravity(_q_with_bad(), arm, 0.1)
    assert list(st) == [E_NONFINITE] * 3 + [OK] * 2 and np.all(tau[:3] == SENTINEL)
    tau, st = lib.gravity(np.zeros((4, 4)), arm, np.array([np.nan, np.inf, -1.0, 0.0]))
    assert list(st) == [E_NONFINITE, E_NONFINITE, E_ARG, OK] and np.all(tau[:3] == SENTINEL)
    tau, st = lib.gravity(np.full((1, 4), 0.3), arm, 1e308)  # beyond ADE_PAYLOAD_MAX_KG: refused
    assert st[0] == E_ARG and np.all(tau == SENTINEL)


def test_point_statuses(lib: cbridge.CLib, arm: str) -> None:
    d2 = derive.load_model(arm).distances["d2"]
    targets = np.array([[np.nan, 0.3, 0.0], [0.3, np.inf, 0.0], [0.5 * d2, 0.5 * d2, 0.1], [0.0, d2, 0.2], [0.3, 0.3, 0.1]])
    out, st = lib.point(targets, arm, 1)
    assert list(st) == [E_NONFINITE, E_NONFINITE, E_UNREACHABLE, E_UNREACHABLE, OK]
    assert np.all(out[:4] == SENTINEL)
    for solution in (0, 3, -1):
        out, st = lib.point(targets[4:], arm, solution)
        assert st[0] == E_ARG and np.all(out == SENTINEL)


def test_check_limits_statuses(lib: cbridge.CLib, arm: str) -> None:
    st = lib.check_limits(_q_with_bad(), arm)
    assert list(st) == [E_NONFINITE] * 3 + [OK] * 2
    assert np.all(lib.check_limits(np.zeros((1, 4)), 9) == E_ARG)


@pytest.mark.parametrize("fn", ["ade_fk", "ade_where", "ade_jacobian", "ade_jacobian_tool"])
def test_null_pointers(lib: cbridge.CLib, arm: str, fn: str) -> None:
    f = getattr(lib._lib, fn)
    f.argtypes = [ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p]
    q, out = np.zeros(4), np.full(24, SENTINEL)
    assert f(cbridge.ARM_ID[arm], None, out.ctypes.data) == E_ARG
    assert f(cbridge.ARM_ID[arm], q.ctypes.data, None) == E_ARG
    assert np.all(out == SENTINEL)
    g = lib._lib.ade_gravity
    g.argtypes = [ctypes.c_int, ctypes.c_void_p, ctypes.c_double, ctypes.c_void_p]
    assert g(cbridge.ARM_ID[arm], q.ctypes.data, 0.0, None) == E_ARG
    p = lib._lib.ade_point
    p.argtypes = [ctypes.c_int, ctypes.c_void_p, ctypes.c_int, ctypes.c_void_p]
    assert p(cbridge.ARM_ID[arm], None, 1, out.ctypes.data) == E_ARG
    c = lib._lib.ade_check_limits
    c.argtypes = [ctypes.c_int, ctypes.c_void_p]
    assert c(cbridge.ARM_ID[arm], None) == E_ARG
    assert np.all(out == SENTINEL)


def test_bridge_rejects_bad_shapes(lib: cbridge.CLib) -> None:
    with pytest.raises(ValueError, match="q must have shape"):
        lib.fk(np.zeros(5))
    with pytest.raises(ValueError, match="target must have shape"):
        lib.point(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="same number of rows"):
        lib.ik(np.zeros((2, 3)), np.zeros((3, 4)))
    with pytest.raises(ValueError, match="precision"):
        cbridge.CLib("half")
