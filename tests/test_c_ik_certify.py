"""The tracking start's certificate (ik_certify in templates/c/ik_search.c) judged by a dense closed-form
pan sweep in NumPy: an independent route (the closed form written here from derive.emit.codegen's
structure, every swept point checked by the NumPy model derive.where).

A test build (-DADE_IK_PROBE) exposes ade_ik_probe: the tracking start from a seed and each of the
certificate's three checks evaluated on its own at the point q it reaches (cost c0 = |q - seed|^2,
r = sqrt(c0)). Each check's claim is tested where it is closest to failing, on targets next to the
folds of the theta4 and theta3 branches (the straight elbow; theta3 where the acos argument is +-1)
and seeds a step away:
  (a) passed => no solution of the other theta4 branch within 2 r of q in every joint;
  (b) passed => no solution of the other theta3 branch within 2 r of q in every joint;
  all passed => no solution at all costs less than c0 (the certificate's conclusion; (c), convexity
  along the curve, is estimated from ik_track's step ratio, not proved: docs/c-ik.md).
Left arm only (the right arm is solved as its mirror by the same code)."""

from __future__ import annotations

import ctypes
from functools import lru_cache

import numpy as np
import pytest
import sympy as sp

import derive
from derive.emit import codegen
from derive.native import cbridge
from derive.symbolic.symbols import parameter_values

from tests.ik_support import limits

ARM = "left"
N_PAN = 1201     # swept pans per case over [q_1 - 2 r, q_1 + 2 r]
FK_TOL = 1e-9    # m: a swept point counts as a solution within this error (derive.where)


@lru_cache(maxsize=None)
def _structure() -> dict:
    """Numeric closed-form structure of the left arm: K0, Kc, Ks (|p_2|^2 in theta4), P, S, R (theta3
    equation) and p2x, p2y (theta2) as NumPy functions of (c3, s3, c4, s4), delta (m)."""
    s = codegen.ik_structure(ARM)
    v = parameter_values(derive.load_model(ARM))
    c3, s3, c4, s4 = sp.symbols("c3 s3 c4 s4")
    out = {k: float(s[k].xreplace(v)) for k in ("K0", "Kc", "Ks", "delta")}
    for k in ("P", "S", "R", "p2x", "p2y"):
        e = sp.sympify(s[k]).xreplace(v)
        e = e.xreplace({sym: {"c3": c3, "s3": s3, "c4": c4, "s4": s4}[sym.name] for sym in e.free_symbols
                        if sym.name in ("c3", "s3", "c4", "s4")})
        f = sp.lambdify((c3, s3, c4, s4), e, "numpy")
        out[k] = (lambda f: lambda *a: np.broadcast_to(f(*a), np.broadcast(*a).shape))(f)
    out["beta4"] = float(np.arctan2(out["Ks"], out["Kc"]))
    return out


def _wrap_into(x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """x or x -/+ 2 pi, the one inside [lo, hi] if any."""
    for k in (0.0, 2 * np.pi, -2 * np.pi):
        y = x + k
        x = np.where((x < lo) | (x > hi), np.where((y >= lo) & (y <= hi), y, x), x)
    return x


def _gamma(theta4: np.ndarray) -> np.ndarray:
    st = _structure()
    z = np.zeros_like(theta4)
    return np.arctan2(st["S"](z, z, np.cos(theta4), np.sin(theta4)), st["P"](z, z, np.cos(theta4), np.sin(theta4)))


def branch_bits(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(theta4 branch, theta3 branch) of q (..., 4): theta4 above beta4, theta3 above gamma(theta4) (mod 2 pi)."""
    b4 = q[..., 3] > _structure()["beta4"]
    b3 = np.sin(q[..., 2] - _gamma(q[..., 3])) > 0.0
    return b4, b3


def sweep(target: np.ndarray, t1: np.ndarray) -> np.ndarray:
    """Closed-form solutions (len(t1), 4 branches, 4 joints) at pans t1 for target (base frame, m), NaN
    where a branch does not exist or leaves the limits or misses the target by more than FK_TOL."""
    st, (lo, hi) = _structure(), limits(ARM)
    c1, s1 = np.cos(t1), np.sin(t1)
    ux = c1 * target[0] + s1 * target[1]
    uy = c1 * target[1] - s1 * target[0] - st["delta"]
    uz = np.full_like(t1, target[2])
    r4 = np.hypot(st["Kc"], st["Ks"])
    arg4 = (ux * ux + uy * uy + uz * uz - st["K0"]) / r4
    a4 = np.where(np.abs(arg4) <= 1.0, np.arccos(np.clip(arg4, -1.0, 1.0)), np.nan)
    out = np.full((len(t1), 4, 4), np.nan)
    for b in range(4):
        th4 = _wrap_into(st["beta4"] + (1 if b & 1 else -1) * a4, lo[3], hi[3])
        c4, s4 = np.cos(th4), np.sin(th4)
        z = np.zeros_like(th4)
        p, s_ = st["P"](z, z, c4, s4), st["S"](z, z, c4, s4)
        r3 = np.hypot(p, s_)
        arg = (uy - st["R"](z, z, c4, s4)) / r3
        a3 = np.where(np.abs(arg) <= 1.0, np.arccos(np.clip(arg, -1, 1)), np.nan)
        th3 = _wrap_into(np.arctan2(s_, p) + (1 if b & 2 else -1) * a3, lo[2], hi[2])
        c3, s3 = np.cos(th3), np.sin(th3)
        th2 = _wrap_into(np.arctan2(-uz, ux) - np.arctan2(st["p2y"](c3, s3, c4, s4), st["p2x"](c3, s3, c4, s4)),
                         lo[1], hi[1])
        out[:, b] = np.stack([t1, th2, th3, th4], axis=1)
    q = out.reshape(-1, 4)
    ok = np.all(np.isfinite(q), axis=1)
    good = np.zeros(len(q), bool)
    qs = q[ok]
    inlim = np.all((qs >= lo) & (qs <= hi), axis=1)
    err = np.linalg.norm(derive.where(np.nan_to_num(qs), ARM)[:, :3, 3] - target, axis=1)
    good[np.where(ok)[0]] = inlim & (err <= FK_TOL)
    q[~good] = np.nan
    return q.reshape(len(t1), 4, 4)


@lru_cache(maxsize=None)
def _probe_lib() -> cbridge.CLib:
    lib = cbridge.CLib("double", extra=("-DADE_IK_PROBE=1",))
    ptr = ctypes.POINTER(ctypes.c_double)
    lib._lib.ade_ik_probe.argtypes = [ptr, ptr, ptr]
    lib._lib.ade_ik_probe.restype = ctypes.c_int
    return lib


def probe(targets: np.ndarray, seeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(q (n, 4), check bits (n,)) of ade_ik_probe for each target/seed row (left arm, double)."""
    f = _probe_lib()._lib.ade_ik_probe
    ptr = ctypes.POINTER(ctypes.c_double)
    q = np.zeros((len(targets), 4))
    bits = np.zeros(len(targets), int)
    for i, (t, s) in enumerate(zip(np.ascontiguousarray(targets, float), np.ascontiguousarray(seeds, float))):
        out = np.zeros(4)
        bits[i] = f(t.ctypes.data_as(ptr), s.ctypes.data_as(ptr), out.ctypes.data_as(ptr))
        q[i] = out
    return q, bits


def fold_cases(kind: str, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """(q_true, seeds) (n, 4), in limits: q_true next to a fold ('a': theta4 within 0.25 rad of beta4,
    the straight elbow; 'b': theta3 within 0.25 rad of gamma(theta4) mod pi), the seed a step away
    (N(0, 0.03..0.15 rad)), half of them on the far side of the fold (the folded joint mirrored)."""
    lo, hi = limits(ARM)
    rng = np.random.default_rng(seed)
    qt = rng.uniform(lo, hi, (n, 4))
    eps = rng.uniform(-0.25, 0.25, n)
    if kind == "a":
        qt[:, 3] = _structure()["beta4"] + eps
        centre, j = np.full(n, _structure()["beta4"]), 3
    else:
        g = _gamma(qt[:, 3])
        g = np.where(g < lo[2], g + np.pi, np.where(g > hi[2], g - np.pi, g))
        qt[:, 2] = g + eps
        centre, j = g, 2
    qt = np.clip(qt, lo, hi)
    s = qt.copy()
    mirror = rng.random(n) < 0.5
    s[mirror, j] = 2 * centre[mirror] - qt[mirror, j]
    s = np.clip(s + rng.normal(0.0, 1.0, (n, 4)) * rng.uniform(0.03, 0.15, (n, 1)), lo, hi)
    return qt, s


def _judge(qt: np.ndarray, seeds: np.ndarray) -> dict[str, np.ndarray]:
    """Per case: the probe's bits and, from the sweep, whether another theta4 / theta3 branch has a
    solution within 2 r of q (max norm) and the least swept cost."""
    n = len(qt)
    targets = derive.where(qt, ARM)[:, :3, 3]
    q, bits = probe(targets, seeds)
    lo, hi = limits(ARM)
    other4 = np.zeros(n, bool)
    other3 = np.zeros(n, bool)
    least = np.full(n, np.inf)
    c0 = np.sum((q - seeds) ** 2, axis=1)
    b4, b3 = branch_bits(q)
    for i in np.where(bits & 8)[0]:
        r2 = 2.0 * np.sqrt(c0[i])
        t1 = np.linspace(max(lo[0], q[i, 0] - r2), min(hi[0], q[i, 0] + r2), N_PAN)
        sw = sweep(targets[i], t1).reshape(-1, 4)
        sw = sw[np.all(np.isfinite(sw), axis=1)]
        if not len(sw):
            continue
        near = np.max(np.abs(sw - q[i]), axis=1) < r2 * (1.0 - 1e-9)
        s4, s3 = branch_bits(sw)
        other4[i] = np.any(near & (s4 != b4[i]))
        other3[i] = np.any(near & (s3 != b3[i]))
        least[i] = np.min(np.sum((sw - seeds[i]) ** 2, axis=1))
    return {"bits": bits, "other4": other4, "other3": other3, "least": least, "c0": c0, "q": q,
            "targets": targets, "seeds": seeds}


@lru_cache(maxsize=None)
def _judged(kind: str) -> dict[str, np.ndarray]:
    """The judged sets: 'a', 'b' (fold_cases), 'convex' (weakly_convex_cases)."""
    if kind == "convex":
        qt, seeds, _ = weakly_convex_cases(800, 65)
    else:
        qt, seeds = fold_cases(kind, 1500, 61 if kind == "a" else 62)
    return _judge(qt, seeds)


def test_sweep_reproduces_q_true() -> None:
    """The independent route itself: at q_true's pan the sweep holds q_true (to 1e-7 rad)."""
    qt, _ = fold_cases("a", 50, 60)
    targets = derive.where(qt, ARM)[:, :3, 3]
    for q, t in zip(qt, targets):
        sw = sweep(t, np.array([q[0]]))[0]
        assert np.nanmin(np.max(np.abs(sw - q), axis=1)) < 1e-7, q


@pytest.mark.parametrize("kind", ["a", "b"])
def test_theta4_check_excludes_the_other_branch(kind: str) -> None:
    """(a) passed => no solution of the other theta4 branch within 2 r of q; next to the elbow's fold the
    check must also fail somewhere (the set exercises it)."""
    j = _judged(kind)
    ok = (j["bits"] & 8) > 0
    passed = ok & ((j["bits"] & 1) > 0)
    wrong = passed & j["other4"]
    assert not wrong.any(), f"{wrong.sum()} cases: (a) passed with another theta4 branch within 2 r"
    if kind == "a":
        assert (ok & j["other4"]).sum() >= 20, "the fold set does not put the other theta4 branch within 2 r"


@pytest.mark.parametrize("kind", ["a", "b"])
def test_theta3_check_excludes_the_other_branch(kind: str) -> None:
    """(b) passed => no solution of the other theta3 branch within 2 r of q."""
    j = _judged(kind)
    ok = (j["bits"] & 8) > 0
    wrong = ok & ((j["bits"] & 2) > 0) & j["other3"]
    assert not wrong.any(), f"{wrong.sum()} cases: (b) passed with another theta3 branch within 2 r"
    if kind == "b":
        assert (ok & j["other3"]).sum() >= 20, "the fold set does not put the other theta3 branch within 2 r"


@pytest.mark.parametrize("kind", ["a", "b", "convex"])
def test_certified_start_is_the_closest(kind: str) -> None:
    """All three checks passed => no swept solution costs less than c0 (relative 1e-6): in particular
    no second minimum on q's own branch within the ball, which (c) assumes (docs/c-ik.md)."""
    j = _judged(kind)
    cert = (j["bits"] & 15) == 15
    wrong = cert & (j["least"] < j["c0"] * (1.0 - 1e-6) - 1e-12)
    assert cert.sum() >= 30, f"only {cert.sum()} certified cases"
    assert not wrong.any(), (f"{wrong.sum()} certified starts with a closer solution: c0 {j['c0'][wrong][:4]}, "
                             f"swept {j['least'][wrong][:4]}")


def curve_convexity(target: np.ndarray, q: np.ndarray, seed: np.ndarray, h: float = 1e-4) -> float:
    """a = (1/2) d^2 |q(s) - seed|^2 / ds^2 at q along its branch's curve (s the arc length, rad), by
    central differences of the closed form in the pan; NaN where the branch is not found at q."""
    b4, b3 = branch_bits(q)
    b = int(b4) | (int(b3) << 1)
    qs = sweep(target, q[0] + h * np.array([-1.0, 0.0, 1.0]))[:, b]
    if not np.all(np.isfinite(qs)) or np.max(np.abs(qs[1] - q)) > 1e-6:
        return float("nan")
    f = np.sum((qs - seed) ** 2, axis=1)
    ft, ftt = (f[2] - f[0]) / (2 * h), (f[2] - 2 * f[1] + f[0]) / (h * h)
    qt, qtt = (qs[2] - qs[0]) / (2 * h), (qs[2] - 2 * qs[1] + qs[0]) / (h * h)
    st = np.linalg.norm(qt)
    stt = qt @ qtt / st
    return 0.5 * (ftt - ft * stt / st) / (st * st)


def curve_frame(target: np.ndarray, q: np.ndarray, h: float = 1e-4) -> tuple[np.ndarray, np.ndarray] | None:
    """(unit tangent, curvature vector q_ss) at q of its branch's curve (arc length s), by central
    differences of the closed form in the pan; None where the branch is not found at q."""
    b4, b3 = branch_bits(q)
    qs = sweep(target, q[0] + h * np.array([-1.0, 0.0, 1.0]))[:, int(b4) | (int(b3) << 1)]
    if not np.all(np.isfinite(qs)) or np.max(np.abs(qs[1] - q)) > 1e-6:
        return None
    qt, qtt = (qs[2] - qs[0]) / (2 * h), (qs[2] - 2 * qs[1] + qs[0]) / (h * h)
    st = np.linalg.norm(qt)
    n = qt / st
    return n, (qtt - n * (qt @ qtt / st)) / (st * st)


def weakly_convex_cases(n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q_true, seeds, a) where (c)'s assumption is closest to failing: the seed on q_true's curvature
    vector, seed = q_true - lambda q_ss, so that q_true is a fixed point of the tracking start's
    Gauss-Newton projection with a = 1 - lambda |q_ss|^2 drawn in [0.05, 1] (a < 1/2: the
    tangential contraction 1 - a is slower than the certificate's margin), plus a tangential offset
    of 1e-4..1e-2 rad; only seeds in limits within 0.6 rad."""
    lo, hi = limits(ARM)
    rng = np.random.default_rng(seed)
    rows = []
    while len(rows) < n:
        q = rng.uniform(lo, hi)
        fr = curve_frame(derive.where(q, ARM)[:3, 3], q)
        if fr is None or not np.all(np.isfinite(fr[1])) or fr[1] @ fr[1] < 1e-6:
            continue
        t, k = fr
        a = rng.uniform(0.05, 1.0)
        s = q - (1.0 - a) / (k @ k) * k + rng.choice([-1, 1]) * 10 ** rng.uniform(-4, -2) * t
        if np.all((s >= lo) & (s <= hi)) and np.linalg.norm(s - q) < 0.6:
            rows.append((q, s, a))
    qt, s, a = (np.array(x) for x in zip(*rows))
    return qt, s, a


def test_convexity_check_where_its_assumption_is_closest_to_failing() -> None:
    """(c) passed => the cost is convex along the curve at q with the certificate's margin, a >= 1/2
    (a = (1/2) d^2 cost / ds^2, measured here from the closed form), on seeds built to make a small
    (weakly_convex_cases: a in [0.05, 1] at q_true); and the set does reach accepted starts."""
    j = _judged("convex")
    sel = np.where((j["bits"] & 12) == 12)[0]
    a = np.array([curve_convexity(j["targets"][i], j["q"][i], j["seeds"][i]) for i in sel])
    assert len(sel) >= 200 and np.isfinite(a).mean() > 0.95, (len(sel), np.isfinite(a).mean())
    assert np.nanmin(a) >= 0.5, f"{np.sum(a < 0.5)} starts pass (c) with a < 1/2 (min {np.nanmin(a):.3f})"
