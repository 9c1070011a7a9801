"""Generated C dynamics (generated/c/ade_dynamics.c) against Pinocchio and the SymPy route; the status
contract; physics checks (M SPD, Mdot - 2C skew, energy of the unactuated arm); M4F stack and .text."""

import ctypes
import sys
from pathlib import Path

import numpy as np
import pytest

from derive.native import cbridge
from derive.numeric import dynamics as nd
from tests.conftest import random_q
from tests.pinocchio_support import build, full_q

N = 1000
D = ctypes.POINTER(ctypes.c_double)


@pytest.fixture(scope="module")
def lib():
    so = ctypes.CDLL(str(cbridge.build_shared("double")))
    for name in ("ade_inverse_dynamics", "ade_mass_matrix", "ade_bias", "ade_forward_dynamics"):
        getattr(so, name).restype = ctypes.c_int
    so.ade_inverse_dynamics.argtypes = [ctypes.c_int, D, D, D, ctypes.c_double, D]
    so.ade_mass_matrix.argtypes = [ctypes.c_int, D, D]
    so.ade_bias.argtypes = [ctypes.c_int, D, D, ctypes.c_double, D]
    so.ade_forward_dynamics.argtypes = [ctypes.c_int, D, D, D, ctypes.c_double, D]
    return so


def _p(a):
    return None if a is None else a.ctypes.data_as(D)


class C:
    """Thin callers of the four C functions on float64 arrays; return (status, output)."""

    def __init__(self, so):
        self.so = so

    def id(self, arm, q, qd, qdd, m=0.0, out=None):
        out = np.full(4, 7.0) if out is None else out
        return self.so.ade_inverse_dynamics(arm, _p(q), _p(qd), _p(qdd), m, _p(out)), out

    def mass(self, arm, q, out=None):
        out = np.full(16, 7.0) if out is None else out
        return self.so.ade_mass_matrix(arm, _p(q), _p(out)), out

    def bias(self, arm, q, qd, m=0.0, out=None):
        out = np.full(4, 7.0) if out is None else out
        return self.so.ade_bias(arm, _p(q), _p(qd), m, _p(out)), out

    def fd(self, arm, q, qd, tau, m=0.0, out=None):
        out = np.full(4, 7.0) if out is None else out
        return self.so.ade_forward_dynamics(arm, _p(q), _p(qd), _p(tau), m, _p(out)), out


ARM_ID = {"left": 0, "right": 1}


def test_c_against_pinocchio(arm, lib):
    pin = pytest.importorskip("pinocchio")
    c = C(lib)
    payload = 0.4
    model, data, idx = build(arm, payload)
    model0, data0, _ = build(arm)
    rng = np.random.default_rng(61)
    qs, qds, qdds = random_q(arm, N, 61), rng.uniform(-3, 3, (N, 4)), rng.uniform(-10, 10, (N, 4))
    err = {"rnea": 0.0, "crba": 0.0, "bias": 0.0, "aba": 0.0}
    for q, qd, qdd in zip(qs, qds, qdds):
        qq, v, a = full_q(model, idx, q), np.zeros(model.nv), np.zeros(model.nv)
        v[idx[:4]], a[idx[:4]] = qd, qdd
        st, tau = c.id(ARM_ID[arm], q, qd, qdd, payload)
        assert st == 0
        err["rnea"] = max(err["rnea"], np.abs(pin.rnea(model, data, qq, v, a)[idx[:4]] - tau).max())
        st, h = c.bias(ARM_ID[arm], q, qd, payload)
        err["bias"] = max(err["bias"], np.abs(pin.rnea(model, data, qq, v, 0 * a)[idx[:4]] - h).max())
        st, m = c.mass(ARM_ID[arm], q)
        mp = pin.crba(model0, data0, qq, pin.Convention.WORLD)
        mp = np.triu(mp) + np.triu(mp, 1).T
        err["crba"] = max(err["crba"], np.abs(mp[np.ix_(idx[:4], idx[:4])] - m.reshape(4, 4)).max())
        st, acc = c.fd(ARM_ID[arm], q, qd, tau, payload)
        assert st == 0
        err["aba"] = max(err["aba"], np.abs(acc - qdd).max())  # tau from rnea checked above
    assert max(err.values()) <= 1e-10, err


def test_status_contract(lib):
    c = C(lib)
    q, qd, qdd = np.array([0.1, 0.2, 0.3, 0.4]), np.ones(4), np.ones(4)
    nan = q.copy()
    nan[2] = np.nan
    for call in (lambda o: c.id(2, q, qd, qdd, 0.0, o), lambda o: c.id(0, None, qd, qdd, 0.0, o),
                 lambda o: c.id(0, q, qd, qdd, -1.0, o), lambda o: c.bias(-1, q, qd, 0.0, o),
                 lambda o: c.bias(0, q, qd, -0.1, o), lambda o: c.fd(5, q, qd, qdd, 0.0, o),
                 lambda o: c.fd(0, q, None, qdd, 0.0, o), lambda o: c.fd(0, q, qd, qdd, -2.0, o)):
        out = np.full(4, 7.0)
        assert call(out)[0] == 1 and np.all(out == 7.0)  # ADE_E_ARG, untouched
    out16 = np.full(16, 7.0)
    assert c.mass(3, q, out16)[0] == 1 and np.all(out16 == 7.0)
    assert lib.ade_mass_matrix(0, _p(q), None) == 1
    for call in (lambda o: c.id(0, nan, qd, qdd, 0.0, o), lambda o: c.id(1, q, nan, qdd, 0.0, o),
                 lambda o: c.id(0, q, qd, nan, 0.0, o), lambda o: c.id(0, q, qd, qdd, np.inf, o),
                 lambda o: c.bias(1, nan, qd, 0.0, o), lambda o: c.fd(0, q, qd, nan, 0.0, o),
                 lambda o: c.fd(1, q, qd, qdd, np.nan, o), lambda o: c.id(0, q, qd * 1e300, qdd, 0.0, o)):
        out = np.full(4, 7.0)
        assert call(out)[0] == 2 and np.all(out == 7.0)  # ADE_E_NONFINITE, untouched (also on overflow)
    assert c.mass(0, nan, out16)[0] == 2 and np.all(out16 == 7.0)


def test_mass_matrix_spd_and_skew_property(arm):
    rng = np.random.default_rng(62)
    qs, qds = random_q(arm, 200, 62), rng.uniform(-2, 2, (200, 4))
    m = nd.mass_matrix(qs, arm, 0.3)
    np.testing.assert_allclose(m, np.swapaxes(m, 1, 2), atol=1e-15)
    assert np.linalg.eigvalsh(m).min() > 0
    # Mdot by central differences along qd; C qd from the bias minus gravity. qd^T (Mdot - 2C) qd = 0
    # for every qd (skew symmetry along the motion), and the full matrix form with C from Christoffel
    # symbols of the same M (numerical derivatives) is skew.
    eps = 1e-6
    mdot = (nd.mass_matrix(qs + eps * qds, arm, 0.3) - nd.mass_matrix(qs - eps * qds, arm, 0.3)) / (2 * eps)
    cqd = nd.bias(qs, qds, arm, 0.3) - nd.bias(qs, 0 * qds, arm, 0.3)
    quad = np.einsum("ni,nij,nj->n", qds, mdot, qds) - 2 * np.einsum("ni,ni->n", qds, cqd)
    assert np.abs(quad).max() < 1e-7
    for k in range(20):
        dm = np.stack([(nd.mass_matrix(qs[k] + eps * e, arm) - nd.mass_matrix(qs[k] - eps * e, arm)) / (2 * eps) for e in np.eye(4)])
        christoffel = 0.5 * (dm.transpose(1, 2, 0) + dm.transpose(1, 0, 2) - dm)  # c_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)/2
        cmat = np.einsum("ijk,k->ij", christoffel, qds[k])
        np.testing.assert_allclose(cmat @ qds[k], nd.bias(qs[k], qds[k], arm) - nd.bias(qs[k], 0 * qds[k], arm), atol=1e-7)
        n = np.einsum("kij,k->ij", dm, qds[k]) - 2 * cmat
        np.testing.assert_allclose(n, -n.T, atol=1e-7)


def test_energy_conserved_unactuated(arm, lib):
    """RK4 on the C forward dynamics, tau = 0: kinetic (from the C M) + potential energy stays constant."""
    from derive.symbolic.gravity import potential_energy
    from derive.numeric.api import compile_matrix
    from derive.symbolic.symbols import PAYLOAD, Q
    import sympy as sp

    c = C(lib)
    a = ARM_ID[arm]
    payload = 0.2
    v = compile_matrix(sp.Matrix([potential_energy(arm)]), tuple(Q) + (PAYLOAD,), arm)

    def f(x):
        st, acc = c.fd(a, x[:4].copy(), x[4:].copy(), np.zeros(4), payload)
        assert st == 0
        return np.concatenate([x[4:], acc])

    def energy(x):
        mp = nd.mass_matrix(x[:4], arm, payload)  # the C's ade_mass_matrix has no payload argument
        return 0.5 * x[4:] @ mp @ x[4:] + float(v(*x[:4], payload)[0, 0])

    x = np.concatenate([random_q(arm, 1, 63)[0], [0.5, -0.5, 1.0, 0.8]])
    e0, h = energy(x), 1e-3
    drift = 0.0
    for _ in range(300):  # 0.3 s; the arm swings up to ~9 rad/s
        k1 = f(x); k2 = f(x + h / 2 * k1); k3 = f(x + h / 2 * k2); k4 = f(x + h * k3)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        drift = max(drift, abs(energy(x) - e0))
    assert drift < 1e-9 * max(1.0, abs(e0)), drift  # RK4 error at h = 1 ms: ~5e-11 J


def test_right_arm_is_the_mirror_of_the_left(lib):
    """The C computes the right arm through the mirror; the SymPy route derives it from the right model."""
    c = C(lib)
    rng = np.random.default_rng(64)
    for q, qd, qdd in zip(random_q("right", 100, 64), rng.uniform(-2, 2, (100, 4)), rng.uniform(-5, 5, (100, 4))):
        st, tau = c.id(1, q, qd, qdd, 0.25)
        np.testing.assert_allclose(tau, nd.inverse_dynamics(q, qd, qdd, "right", 0.25), atol=1e-10)


def test_m4f_stack_and_text(tmp_path):
    sys.path.insert(0, str(Path(__file__).resolve().parent / "firmware"))
    from fwtest import fwbuild, require_toolchain

    require_toolchain()
    roots = ("ade_inverse_dynamics", "ade_mass_matrix", "ade_bias", "ade_forward_dynamics")
    for opt in fwbuild.OPTS:
        obj = tmp_path / f"ade_dynamics{opt}.o"
        fwbuild._run([fwbuild.CC, *fwbuild.CPU, *fwbuild.WARN, *fwbuild.precision_flags("float"), opt, *fwbuild.LIB_FLAGS,
                      "-I", str(fwbuild.LIB_DIR), "-c", str(fwbuild.LIB_DIR / "ade_dynamics.c"), "-o", str(obj)], cwd=tmp_path)
        b = fwbuild.analyse_object(obj, "float", opt, roots)
        assert (b.data, b.bss) == (0, 0)
        assert not b.recursion and not b.indirect
        print(f"float {opt}: .text {b.text} B, deepest stack {b.deepest}")
        for r in roots:
            assert b.deepest[r] <= fwbuild.STACK_BUDGET, (r, b.deepest[r])
