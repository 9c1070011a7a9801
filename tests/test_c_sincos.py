"""The fused sine/cosine kernel ade_sincos (templates/c/ade_sincos.c) against its proven error bound
(docs/kernels.md), in double and float.

The kernel is compiled as it ships, through the generated unit ade_dynamics.c (included by a tiny
harness that exports a batch wrapper), and compared with independent references: NumPy's extended
precision sin/cos (x86 80-bit long double, glibc's sinl/cosl) on dense and random sets, mpmath at
50 digits on the special points and a random subset (which also checks the long-double reference).
The a priori bound itself is recomputed here from the error analysis of docs/kernels.md, so that a
change of the kernel's constants (term counts, split, fallback bound) that breaks the proof fails.
"""

from __future__ import annotations

import ctypes
import math
import re
import shutil
import subprocess
from pathlib import Path

import mpmath
import numpy as np
import pytest

from derive.native.cbridge import GENERATED_C, WARNINGS

ROOT = Path(__file__).resolve().parents[1]
KERNEL = ROOT / "templates" / "c" / "ade_sincos.c"
DOC = ROOT / "docs" / "kernels.md"
#: the absolute bounds stated in docs/kernels.md (and in the kernel's header comment)
STATED = {"double": 4e-16, "float": 2.5e-7}
#: fast-path limit ADE_SC_MAX of each precision (beyond it: first reduced by 2 pi, ade_wrap_pi)
X_MAX = {"double": 2.0**19, "float": 2.0**15}
#: ADE_WRAP_BIG: up to it, that reduction is Cody-Waite (head exact); beyond, fmod by the rounded 2 pi
WRAP_BIG = {"double": 1.0e13, "float": 4.0e5}
#: stated bound (docs/kernels.md) of the error that the 2 pi reduction adds between X_MAX and WRAP_BIG
STATED_BEYOND = {"double": 1e-6, "float": 2e-5}
DTYPE = {"double": np.float64, "float": np.float32}
CTYPE = {"double": ctypes.c_double, "float": ctypes.c_float}
PRECISIONS = ("double", "float")

HARNESS = """#include "ade_dynamics.c"
void sc_batch(const ade_real *x, ade_real *s, ade_real *c, size_t n);
void sc_batch(const ade_real *x, ade_real *s, ade_real *c, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        const ade_sc r = ade_sincos(x[i]);
        s[i] = r.s;
        c[i] = r.c;
    }
}
void sc4_batch(const ade_real *x, ade_real *s, ade_real *c, size_t n);
void sc4_batch(const ade_real *x, ade_real *s, ade_real *c, size_t n)
{
    size_t i, j;
    for (i = 0; i + 4 <= n; i += 4) {
        ade_sc sc[4];
        ade_sincos4_near(x + i, sc);
        for (j = 0; j < 4; ++j) {
            s[i + j] = sc[j].s;
            c[i + j] = sc[j].c;
        }
    }
}
"""


def a_priori_bound(precision: str) -> dict[str, float]:
    """The error bound of docs/kernels.md, term by term, from the kernel's parameters: unit roundoff
    u, fast-path limit X, Taylor terms, Cody-Waite parts; gamma_n = n u / (1 - n u)."""
    if precision == "double":
        u, terms = 2.0**-53, 7
        pio2 = [1.5707963267341256, 6.077100506506192e-11]
    else:
        u, terms = 2.0**-24, 4
        pio2 = [1.5703125, 0.0004825592041015625, 1.2675908465098473e-06]
    x_max = X_MAX[precision]
    rep = abs(float(mpmath.mpf(mpmath.pi) / 2 - sum(mpmath.mpf(p) for p in pio2)))

    def gamma(n: int) -> float:
        return n * u / (1 - n * u)

    k_max = math.floor(x_max * 2 / math.pi * (1 + 2 * u) + 0.5)
    r_max = math.pi / 4 + 4 * u * x_max  # k may miss the nearest integer by the rounding of x 2/pi
    if len(pio2) == 2:  # k P1 and x - k P1 exact; k P2 and the last subtraction rounded
        red = u * r_max + u * k_max * pio2[1] + k_max * rep
    else:  # k P1, k P2, x - k P1 exact; (x - k P1) - k P2, k P3 and the last subtraction rounded
        red = u * (2 * r_max + 2 * k_max * pio2[2]) + k_max * rep
    r = r_max + red
    trunc_s = r ** (2 * terms + 3) / math.factorial(2 * terms + 3)
    trunc_c = r ** (2 * terms + 4) / math.factorial(2 * terms + 4)
    horner_s = sum(gamma(3 * i + 2) * r ** (2 * i + 1) / math.factorial(2 * i + 1) for i in range(1, terms + 1))
    horner_c = sum(gamma(3 * i + 3) * r ** (2 * i + 2) / math.factorial(2 * i + 2) for i in range(1, terms + 1))
    return {"reduction": red, "sin": red + trunc_s + horner_s + u * r * (1 + u),
            "cos": red + trunc_c + horner_c + u * r * r / 2 + 2 * u * (1 + u)}


@pytest.fixture(scope="module")
def kernels(tmp_path_factory) -> dict[str, object]:
    """{precision: batch function x -> (sin x, cos x)} of the kernel compiled from the generated unit."""
    cc = shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        pytest.fail("no C compiler")
    out = tmp_path_factory.mktemp("sincos")
    (out / "harness.c").write_text(HARNESS, encoding="utf-8")
    funcs = {}
    for precision in PRECISIONS:
        lib = out / f"sincos_{precision}.so"
        flags = ["-DADE_SINGLE_PRECISION"] if precision == "float" else []
        subprocess.run([cc, "-O2", *WARNINGS, *flags, "-shared", "-fPIC", f"-I{GENERATED_C}", str(out / "harness.c"),
                        "-o", str(lib), "-lm"], check=True, capture_output=True)
        dll = ctypes.CDLL(str(lib))
        ptr = ctypes.POINTER(CTYPE[precision])

        def run(x, dll=dll, ptr=ptr, dt=DTYPE[precision], fn="sc_batch"):
            x = np.ascontiguousarray(x, dtype=dt)
            s, c = np.empty_like(x), np.empty_like(x)
            getattr(dll, fn)(x.ctypes.data_as(ptr), s.ctypes.data_as(ptr), c.ctypes.data_as(ptr), ctypes.c_size_t(x.size))
            return s, c

        funcs[precision] = run
    return funcs


def _errors(run, x: np.ndarray) -> tuple[float, float]:
    """max |sin error|, max |cos error| of the kernel at x (exactly the values passed, in their
    precision), against long-double sin/cos."""
    s, c = run(x)
    xl = np.asarray(x).astype(np.longdouble)
    return (float(np.max(np.abs(s.astype(np.longdouble) - np.sin(xl)))),
            float(np.max(np.abs(c.astype(np.longdouble) - np.cos(xl)))))


def test_kernel_is_in_the_generated_units() -> None:
    """Both units paste the kernel verbatim, and their bodies call it instead of libm sin/cos."""
    kernel = KERNEL.read_text(encoding="utf-8")
    for unit, bodies in (("ade_arm.c", ("fk_left", "jac_axes_left", "gravity_left")),
                         ("ade_dynamics.c", ("inverse_dynamics_left", "mass_matrix_left"))):
        text = (GENERATED_C / unit).read_text(encoding="utf-8")
        assert kernel in text, unit
        for name in bodies:
            body = re.search(rf"^static void {name}\(.*?^}}", text, re.S | re.M).group(0)
            assert "ADE_SIN(" not in body and "ADE_COS(" not in body, name
            # the sines and cosines come from one ade_sincos4 (here, or in the caller, which passes sc),
            # or from one ade_sincos call per joint the body reads
            own = re.findall(r"const ade_sc sc(\d) = ade_sincos\(q\[(\d)\]\);", body)
            if own:
                assert all(int(n) == int(j) + 1 for n, j in own), name
                reads = re.findall(r"const ade_real s(\d) = sc(\d)\.s, c(\d) = sc(\d)\.c;", body)
                assert reads and all(n == j == c == k for n, j, c, k in reads), name
            else:
                assert "const ade_sc sc[4]" in body.split("{", 1)[0] or "ade_sincos4(q, sc);" in body, name
                reads = re.findall(r"const ade_real s(\d) = sc\[(\d)\]\.s, c(\d) = sc\[(\d)\]\.c;", body)
                assert reads and all(int(n) == int(j) + 1 == int(c) == int(k) + 1 for n, j, c, k in reads), name
            assert len({j for _, j, _, _ in reads}) == len(reads), f"{name}: a joint's sin/cos read twice"


@pytest.mark.parametrize("precision", PRECISIONS)
def test_stated_bound_covers_the_proof(precision: str) -> None:
    """The bound docs/kernels.md states is at least the a priori bound, and well below 1e-12 in double."""
    b = a_priori_bound(precision)
    assert max(b["sin"], b["cos"]) <= STATED[precision]
    doc = DOC.read_text(encoding="utf-8")
    assert f"{STATED[precision]:g}".replace("e-0", "e-") in doc
    if precision == "double":
        assert STATED[precision] <= 1e-15


@pytest.mark.parametrize("precision", PRECISIONS)
def test_dense_joint_range(kernels, precision: str) -> None:
    """A dense grid over two turns (every joint range is within [-pi, pi]) and its tiny arguments."""
    x = np.concatenate([np.linspace(-2 * np.pi, 2 * np.pi, 400_001), np.geomspace(1e-30, 1e-2, 2001)])
    x = x.astype(DTYPE[precision])
    x = np.concatenate([x, -x])
    es, ec = _errors(kernels[precision], x)
    assert es <= STATED[precision] and ec <= STATED[precision], (es, ec)


@pytest.mark.parametrize("precision", PRECISIONS)
def test_random_up_to_the_bound_and_beyond(kernels, precision: str) -> None:
    """Random x up to the fast-path limit (uniform and log-uniform), beyond it (reduced by 2 pi first)
    up to ADE_WRAP_BIG, and beyond that up to the largest finite value of the precision."""
    rng = np.random.default_rng(2012)
    x_max = X_MAX[precision]
    top = math.log10(float(np.finfo(DTYPE[precision]).max)) - 1e-3
    big = WRAP_BIG[precision]
    fast = np.concatenate([rng.uniform(-x_max, x_max, 200_000), rng.choice([-1, 1], 50_000) * 10 ** rng.uniform(-3, math.log10(x_max), 50_000)])
    beyond = rng.choice([-1, 1], 50_000) * 10 ** rng.uniform(math.log10(x_max) + 1e-9, math.log10(big), 50_000)
    for x, bound in ((fast, STATED[precision]), (beyond, STATED[precision] + STATED_BEYOND[precision])):
        x = x.astype(DTYPE[precision])
        es, ec = _errors(kernels[precision], x)
        assert es <= bound and ec <= bound, (es, ec, bound)
    # beyond ADE_WRAP_BIG an ulp of x exceeds 0.002 rad (double) / 0.03 rad (float): a unit pair
    huge = (rng.choice([-1, 1], 20_000) * 10 ** rng.uniform(math.log10(big) + 1e-9, top, 20_000)).astype(DTYPE[precision])
    s, c = kernels[precision](huge)
    assert np.all(np.isfinite(s)) and np.all(np.isfinite(c))
    assert np.max(np.abs(s.astype(float) ** 2 + c.astype(float) ** 2 - 1.0)) <= 8 * STATED[precision]


def _special_points(precision: str) -> list[float]:
    dt = DTYPE[precision]
    x_max = X_MAX[precision]
    pts = [0.0, math.pi / 4, math.pi / 2, math.pi, 3 * math.pi / 4, 2 * math.pi]
    pts += [k * math.pi / 2 for k in range(-16, 17)] + [k * math.pi / 4 for k in (-7, -5, -3, -1, 1, 3, 5, 7)]
    k_top = int(x_max * 2 / math.pi)
    pts += [k * math.pi / 2 for k in (k_top - 2, k_top - 1, k_top)] + [(k_top + 0.5) * math.pi / 2]
    pts += [x_max, float(np.nextafter(dt(x_max), dt(np.inf))), float(np.nextafter(dt(x_max), dt(0)))]
    out = sorted({float(dt(p)) for p in pts})
    return out + [-p for p in out if p != 0.0]


@pytest.mark.parametrize("precision", PRECISIONS)
def test_special_points_against_mpmath(kernels, precision: str) -> None:
    """0, +-pi/4, +-pi/2, multiples of pi/2 and pi/4, the top quadrants, the fast-path limit and its
    neighbours (the first is reduced by 2 pi first), each as the nearest value of the precision, against 50-digit
    mpmath; exact values where the kernel must be exact."""
    x = np.array(_special_points(precision), dtype=DTYPE[precision])
    s, c = kernels[precision](x)
    with mpmath.workdps(50):
        for xi, si, ci in zip(x, s, c):
            xm = mpmath.mpf(float(xi))  # the exact binary value passed to the kernel
            err = max(abs(float(mpmath.sin(xm) - mpmath.mpf(float(si)))), abs(float(mpmath.cos(xm) - mpmath.mpf(float(ci)))))
            bound = STATED[precision] + (STATED_BEYOND[precision] if abs(float(xi)) > X_MAX[precision] else 0.0)
            assert err <= bound, (float(xi), err)
    zero = kernels[precision](np.array([0.0, -0.0]))
    assert list(zero[0]) == [0.0, 0.0] and list(zero[1]) == [1.0, 1.0]  # sin(-0) is +0 (docs/kernels.md)


@pytest.mark.parametrize("precision", PRECISIONS)
def test_random_subset_against_mpmath(kernels, precision: str) -> None:
    """An independent reference for the long-double one: 50-digit mpmath at 2000 random points."""
    rng = np.random.default_rng(7)
    x = np.concatenate([rng.uniform(-4.0, 4.0, 1000), rng.uniform(-X_MAX[precision], X_MAX[precision], 1000)]).astype(DTYPE[precision])
    s, c = kernels[precision](x)
    xl = x.astype(np.longdouble)
    with mpmath.workdps(50):
        ref = [(mpmath.sin(mpmath.mpf(float(v))), mpmath.cos(mpmath.mpf(float(v)))) for v in x]
        err = max(max(abs(float(rs - mpmath.mpf(float(si)))), abs(float(rc - mpmath.mpf(float(ci)))))
                  for (rs, rc), si, ci in zip(ref, s, c))
        ref_err = max(max(abs(float(rs - mpmath.mpf(str(ls)))), abs(float(rc - mpmath.mpf(str(lc)))))
                      for (rs, rc), ls, lc in zip(ref, np.sin(xl), np.cos(xl)))
    assert err <= STATED[precision]
    assert ref_err <= 1e-18  # the long-double reference is far more accurate than the bounds


@pytest.mark.parametrize("precision", PRECISIONS)
def test_non_finite_gives_nan(kernels, precision: str) -> None:
    """NaN and infinities give NaN (the library's callers reject them first)."""
    s, c = kernels[precision](np.array([np.nan, np.inf, -np.inf]))
    assert np.isnan(s).all() and np.isnan(c).all()


@pytest.mark.parametrize("precision", PRECISIONS)
def test_four_angle_kernel_is_the_scalar_one(kernels, precision: str) -> None:
    """ade_sincos4_near (the kernels' and the IK's: step 4 as an exact rotation by k quarter turns,
    docs/kernels.md) gives ade_sincos's values to the bit over its whole range |x| <= X: a dense grid
    over two turns, the multiples of pi/4 (the quadrant boundaries) and uniform random angles."""
    rng = np.random.default_rng(424)
    x_max = X_MAX[precision]
    x = np.concatenate([np.linspace(-4 * np.pi, 4 * np.pi, 40000), np.arange(-64, 64) * (np.pi / 4),
                        rng.uniform(-x_max, x_max, 40000), [x_max, -x_max, 0.0, -0.0]])
    x = x[: x.size - x.size % 4].astype(DTYPE[precision])
    s1, c1 = kernels[precision](x)
    s4, c4 = kernels[precision](x, fn="sc4_batch")
    assert np.array_equal(s1, s4) and np.array_equal(c1, c4), (
        f"{int(np.sum((s1 != s4) | (c1 != c4)))} angles differ")
