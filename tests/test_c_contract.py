"""Regression tests of the C library's contract at the edges of its input domain, one per defect found
by the fuzzer (tests/fuzz, docs/testing.md), in both precisions and both arms:

- ade_ik with a finite but huge seed: the seed is clamped into the joint limits (no undefined float ->
  int conversion in the pan grid; the answer is the one of the clamped seed, bit for bit);
- the payload bound ADE_PAYLOAD_MAX_KG: every function taking payload_kg refuses a payload outside
  [0, ADE_PAYLOAD_MAX_KG] with ADE_E_ARG, and within it the forward dynamics answers (it returned
  ADE_E_NONFINITE for a finite answer once the Cholesky broke down at huge payloads);
- ade_point with a finite target whose squared coordinates overflow (a float target beyond 1.8e19 m):
  the pointing direction, not a wrong tilt or a wrong status.
"""

from __future__ import annotations

import ctypes
import shutil
import subprocess

import numpy as np
import pytest

import derive
from derive.native import cbridge
from tests.ik_support import limits, position

OK, E_ARG, E_NONFINITE, E_UNREACHABLE = 0, 1, 2, 4
SENTINEL = 12345.0
PRECISIONS = ("double", "float")
PAYLOAD_MAX_KG = 1000.0  # ADE_PAYLOAD_MAX_KG of generated/c/ade_arm.h (checked below)
#: the target of the fuzzer's report, left arm (base frame, m); the right arm's is its mirror (y -> -y)
TARGET = {"left": (-0.0758, -0.5127, -0.0231), "right": (-0.0758, 0.5127, -0.0231)}


@pytest.fixture(scope="module", params=PRECISIONS)
def lib(request) -> cbridge.CLib:
    return cbridge.CLib(request.param, fill=SENTINEL)


def _huge_seeds(dtype: type) -> np.ndarray:
    """Seeds (N, 4) rad far outside the limits: the report's pans, every joint huge, the largest finite
    values, and angles 2 pi beyond a limit."""
    big = float(np.finfo(dtype).max)
    rows = [[p, 0, 0, 0] for p in (5e9, -5e9, 3e9, -3e9, 1e19, -1e19, big, -big)]
    rows += [[big, -big, big, -big], [-big, big, -big, big], [1e30, 1e30, -1e30, 1e30]]
    rows += [[2 * np.pi + 0.1, 0, 0, 0], [0, np.pi + 0.05, 0, 0], [0, 0, 0, -7.0]]
    return np.array(rows, dtype=dtype)


def test_ik_huge_seed_is_clamped_to_the_limits(lib: cbridge.CLib, arm: str) -> None:
    """Any finite seed: ADE_OK for the reachable target of the report, q_out in the limits within
    ADE_IK_TOL_M, and exactly the answer of the seed clamped to the limits."""
    lo, hi = limits(arm)
    seeds = _huge_seeds(lib.dtype)
    targets = np.tile(np.array(TARGET[arm], dtype=lib.dtype), (len(seeds), 1))
    q, err, st = lib.ik(targets, seeds, arm)
    assert np.all(st == OK), st
    assert np.all((q >= lo.astype(lib.dtype)) & (q <= hi.astype(lib.dtype)))
    assert np.all(err <= (1e-9 if lib.precision == "double" else 1e-5))
    reach = np.linalg.norm(position(q.astype(float), arm) - targets.astype(float), axis=1)
    assert reach.max() <= (1e-9 if lib.precision == "double" else 1e-5)
    clamped = np.clip(seeds, lo.astype(lib.dtype), hi.astype(lib.dtype))
    q2, err2, st2 = lib.ik(targets, clamped, arm)
    assert np.array_equal(q, q2) and np.array_equal(err, err2) and np.array_equal(st, st2)


def test_ik_random_out_of_limit_seeds_equal_their_clamp(lib: cbridge.CLib, arm: str) -> None:
    """Log-uniform seed magnitudes up to 1e30 rad, random targets (reachable or not): the answer depends
    on the seed only through its clamp into the limits."""
    rng = np.random.default_rng(91)
    lo, hi = limits(arm)
    n = 400
    seeds = (rng.choice([-1.0, 1.0], (n, 4)) * 10.0 ** rng.uniform(-3, 30, (n, 4))).astype(lib.dtype)
    m = derive.load_model(arm)
    targets = np.concatenate([position(rng.uniform(m.q_min, m.q_max, (n // 2, 4)), arm),
                              rng.uniform(-0.8, 0.8, (n - n // 2, 3))]).astype(lib.dtype)
    a = lib.ik(targets, seeds, arm)
    b = lib.ik(targets, np.clip(seeds, lo.astype(lib.dtype), hi.astype(lib.dtype)), arm)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert np.all(np.isin(a[2], (OK, E_UNREACHABLE))) and np.all(np.isfinite(a[0])) and np.all(np.isfinite(a[1]))


def _sanitizer_cc() -> tuple[str, list[str]] | None:
    """A compiler with UBSan including float -> int overflow checks (gcc needs it named), or None."""
    for cc, flags in (("clang", ["-fsanitize=undefined", "-fsanitize=float-cast-overflow"]),
                      ("gcc", ["-fsanitize=undefined", "-fsanitize=float-cast-overflow"])):
        if shutil.which(cc):
            return cc, flags + ["-fno-sanitize-recover=all"]
    return None


IK_PROGRAM = r"""
#include <float.h>
#include <stdio.h>
#include "ade_arm.h"
#ifdef ADE_SINGLE_PRECISION
#define BIG FLT_MAX
#else
#define BIG DBL_MAX
#endif
int main(void)
{
    const ade_real pans[] = {(ade_real)5e9, (ade_real)-5e9, (ade_real)3e9, BIG, -BIG};
    int a, i, bad = 0;
    for (a = 0; a < 2; ++a) {
        const ade_real t[3] = {(ade_real)-0.0758, (ade_real)(a ? 0.5127 : -0.5127), (ade_real)-0.0231};
        for (i = 0; i < 5; ++i) {
            const ade_real s[4] = {pans[i], 0, 0, 0};
            ade_real q[4], e;
            bad += ade_ik(a ? ADE_RIGHT : ADE_LEFT, t, s, q, &e) != ADE_OK;
        }
    }
    printf("not ok: %d\n", bad);
    return bad != 0;
}
"""


@pytest.mark.parametrize("precision", PRECISIONS)
def test_ik_huge_seed_has_no_undefined_behaviour(tmp_path, precision: str) -> None:
    """The report's repro under UBSan (float -> int overflow included), aborting on the first finding."""
    found = _sanitizer_cc()
    if found is None:
        pytest.skip("no clang or gcc for a UBSan build")
    cc, flags = found
    src = tmp_path / "ik_huge_seed.c"
    src.write_text(IK_PROGRAM)
    exe = tmp_path / "ik_huge_seed"
    defs = ["-DADE_SINGLE_PRECISION"] if precision == "float" else []
    units = [str(p) for p in sorted(cbridge.GENERATED_C.glob("ade_*.c"))]
    build = subprocess.run([cc, "-O1", "-g", *flags, *defs, "-I", str(cbridge.GENERATED_C), str(src), *units,
                            "-o", str(exe), "-lm"], capture_output=True, text=True)
    if build.returncode != 0 and "sanitize" in build.stderr:
        pytest.skip(f"{cc} cannot link UBSan here: {build.stderr[-200:]}")
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and "runtime error" not in run.stderr, run.stdout + run.stderr


# ---- payload range ----

class Dyn:
    """ade_gravity and the three dynamics functions taking payload_kg, one call at a time, in one precision."""

    def __init__(self, lib: cbridge.CLib) -> None:
        self.so, self.dtype = lib._lib, lib.dtype
        real = ctypes.c_float if lib.precision == "float" else ctypes.c_double
        p = ctypes.c_void_p
        self.so.ade_gravity.argtypes = [ctypes.c_int, p, real, p]
        self.so.ade_inverse_dynamics.argtypes = [ctypes.c_int, p, p, p, real, p]
        self.so.ade_bias.argtypes = [ctypes.c_int, p, p, real, p]
        self.so.ade_forward_dynamics.argtypes = [ctypes.c_int, p, p, p, real, p]

    def _v(self, x: object) -> np.ndarray:
        return np.ascontiguousarray(x, dtype=self.dtype)

    def call(self, name: str, arm: int, payload: float, q: object, *vecs: object) -> tuple[int, np.ndarray]:
        """ade_<name>(arm, q, vecs..., payload, out): (status, out), out filled with SENTINEL before."""
        args = [self._v(q), *map(self._v, vecs)]
        out = np.full(4, SENTINEL, dtype=self.dtype)
        st = getattr(self.so, f"ade_{name}")(arm, *(a.ctypes.data for a in args), self.dtype(payload), out.ctypes.data)
        return st, out


PAYLOAD_FUNCTIONS = {"gravity": 0, "bias": 1, "inverse_dynamics": 2, "forward_dynamics": 2}  # vectors after q


def test_header_states_the_payload_bound() -> None:
    text = (cbridge.GENERATED_C / "ade_arm.h").read_text()
    assert "#define ADE_PAYLOAD_MAX_KG 1000.0f" in text and "#define ADE_PAYLOAD_MAX_KG 1000.0\n" in text
    from derive.numeric.inputs import MAX_PAYLOAD_KG

    assert MAX_PAYLOAD_KG == PAYLOAD_MAX_KG  # the C and the Python API accept the same payloads


@pytest.mark.parametrize("name", PAYLOAD_FUNCTIONS)
def test_payload_range_is_the_same_for_every_function(lib: cbridge.CLib, arm: str, name: str) -> None:
    """[0, ADE_PAYLOAD_MAX_KG] (bounds and -0 included): ADE_OK and finite; outside: ADE_E_ARG; NaN/Inf:
    ADE_E_NONFINITE; the output untouched on every error."""
    dyn = Dyn(lib)
    big = float(np.finfo(lib.dtype).max)
    top = float(np.nextafter(lib.dtype(PAYLOAD_MAX_KG), lib.dtype(np.inf)))
    tiny = float(np.finfo(lib.dtype).smallest_subnormal)
    q, vecs = (0.3, 0.4, 0.5, 0.6), [np.full(4, 0.1)] * PAYLOAD_FUNCTIONS[name]
    for payload, want in [(0.0, OK), (-0.0, OK), (tiny, OK), (0.25, OK), (PAYLOAD_MAX_KG, OK), (top, E_ARG),
                          (1e7, E_ARG), (big, E_ARG), (-tiny, E_ARG), (-1.0, E_ARG), (-big, E_ARG),
                          (np.nan, E_NONFINITE), (np.inf, E_NONFINITE), (-np.inf, E_NONFINITE)]:
        st, out = dyn.call(name, cbridge.ARM_ID[arm], payload, q, *vecs)
        assert st == want, (name, payload, st)
        assert np.all(np.isfinite(out)) if st == OK else np.all(out == SENTINEL)


def _fd_reference(arm: str, q: np.ndarray, qd: np.ndarray, tau: np.ndarray, payload: float) -> np.ndarray:
    """q'' by the NumPy route (derive.numeric.dynamics, double, numpy's solver)."""
    from derive.numeric import dynamics as nd

    return nd.forward_dynamics(q, qd, tau, arm, payload)


def test_forward_dynamics_answers_up_to_the_payload_bound(lib: cbridge.CLib, arm: str) -> None:
    """The report's state (q = (0.3, 0.4, 0.5, 0.6), qd = tau = 0): 1e7 kg is refused (ADE_E_ARG, no
    longer ADE_E_NONFINITE for a finite answer); at the bound and over random states at the bound the C
    answers, near the double reference (float: 3e-3 relative, the conditioning of M at 1000 kg) and
    with ID(FD(tau)) = tau."""
    dyn = Dyn(lib)
    a = cbridge.ARM_ID[arm]
    st, out = dyn.call("forward_dynamics", a, 1e7, (0.3, 0.4, 0.5, 0.6), np.zeros(4), np.zeros(4))
    assert st == E_ARG and np.all(out == SENTINEL)
    rng = np.random.default_rng(92)
    n = 300
    qs = np.concatenate([[[0.3, 0.4, 0.5, 0.6]], rng.uniform(-np.pi, np.pi, (n, 4))]).astype(lib.dtype)
    qds = np.concatenate([[np.zeros(4)], rng.uniform(-3, 3, (n, 4))]).astype(lib.dtype)
    taus = np.concatenate([[np.zeros(4)], rng.uniform(-20, 20, (n, 4))]).astype(lib.dtype)
    rel = 3e-3 if lib.precision == "float" else 1e-9
    for q, qd, tau in zip(qs, qds, taus):
        st, qdd = dyn.call("forward_dynamics", a, PAYLOAD_MAX_KG, q, qd, tau)
        assert st == OK, (q, qd, tau)
        ref = _fd_reference(arm, q.astype(float), qd.astype(float), tau.astype(float), PAYLOAD_MAX_KG)
        assert np.abs(qdd - ref).max() <= rel * max(1.0, np.abs(ref).max()), (qdd, ref)
        st, back = dyn.call("inverse_dynamics", a, PAYLOAD_MAX_KG, q, qd, qdd)
        assert st == OK
        _, h = dyn.call("bias", a, PAYLOAD_MAX_KG, q, qd)
        scale = np.abs(tau).max() + np.abs(h).max()  # the size of the terms that cancel in tau - h
        assert np.abs(back - tau).max() <= (1e-4 if lib.precision == "float" else 1e-12) * scale


# ---- pointing at far targets ----

def _point_reference(arm: str, target: np.ndarray, solution: int) -> np.ndarray:
    """(pan, tilt) rad of the document's pointing (derive.symbolic.pointing, the right arm's own
    expressions) at ``target``, evaluated exactly at 40 digits (no overflow for any double)."""
    import sympy as sp

    from derive.symbolic.pointing import TARGET as XYZ, pointing
    from derive.symbolic.symbols import parameter_values

    values = {k: sp.Float(v, 40) for k, v in parameter_values(derive.load_model(arm)).items()}
    at = dict(zip(XYZ, (sp.Float(float(v), 40) for v in target)))
    return np.array([float(sp.N(e.subs(values).subs(at), 40)) for e in pointing(arm)[solution]])


def test_point_far_targets_give_the_direction(lib: cbridge.CLib, arm: str) -> None:
    """Targets whose squared coordinates overflow the precision (up to the largest finite value): ADE_OK
    and the exact angles of that target to rounding (the float build's tilt was -pi/2 for every target
    beyond 1.8e19 m, and its status ADE_E_UNREACHABLE for some)."""
    big = float(np.finfo(lib.dtype).max)
    rows = np.array([[1e20, 0, 1e20], [1e30, 1e30, 1e30], [-3e25, 1e25, -2e25], [big, big, big],
                     [0.3 * big, -big, 0.0], [1.0, 0.0, 1e35], [2e19, -1e19, -big]], dtype=lib.dtype)
    tol = 1e-6 if lib.precision == "float" else 1e-14
    for solution in (1, 2):
        out, st = lib.point(rows, arm, solution)
        assert np.all(st == OK), st
        for row, got in zip(rows, out):
            ref = _point_reference(arm, row, solution)
            d = np.abs(np.angle(np.exp(1j * (got.astype(float) - ref))))  # angle difference, wrapped
            assert d.max() <= tol, (row, got, ref)
