"""Python bridge to the generated C library (generated/c): compile it on the fly with the system C
compiler into a shared library and call it through ctypes on NumPy arrays, in double or float.

    lib = CLib("double")                       # or CLib("float") (ADE_SINGLE_PRECISION)
    T, status = lib.where(q, "left")           # q (N, 4) rad -> T (N, 4, 4), status (N,) ade_status
    q, err, status = lib.ik(target, seed, "right")

Every call returns the C status codes (STATUS names them) beside the outputs; rows with an error
status keep the value ``fill`` (NaN by default) that the output buffers held before the call, so a
test can check that the C left them untouched. Builds are cached by the hash of sources and flags.
"""

from __future__ import annotations

import ctypes
import hashlib
import os
import shutil
import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np

GENERATED_C = Path(__file__).resolve().parents[2] / "generated" / "c"
ARM_ID = {"left": 0, "right": 1}
STATUS = ("ADE_OK", "ADE_E_ARG", "ADE_E_NONFINITE", "ADE_E_LIMITS", "ADE_E_UNREACHABLE", "ADE_E_SINGULAR",
          "ADE_E_NOCONVERGE")
PRECISIONS = {"double": (np.float64, ctypes.c_double, []), "float": (np.float32, ctypes.c_float, ["-DADE_SINGLE_PRECISION"])}
WARNINGS = ["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Wconversion", "-Wdouble-promotion", "-Wshadow", "-Werror"]

#: Batch shim: loops over rows so that one ctypes call covers a whole array.
_SHIM = r"""
#include "ade_arm.h"
#define ADE_BATCH(name, call) \
    void ade_batch_##name(int arm, long n, const ade_real *in, ade_real *out, int *st) { \
        long i; (void)out; for (i = 0; i < n; ++i) { st[i] = (int)(call); } }
ADE_BATCH(fk, ade_fk((ade_arm)arm, in + 4 * i, out + 16 * i))
ADE_BATCH(where, ade_where((ade_arm)arm, in + 4 * i, out + 16 * i))
ADE_BATCH(jacobian, ade_jacobian((ade_arm)arm, in + 4 * i, out + 24 * i))
ADE_BATCH(jacobian_tool, ade_jacobian_tool((ade_arm)arm, in + 4 * i, out + 24 * i))
ADE_BATCH(check_limits, ade_check_limits((ade_arm)arm, in + 4 * i))
void ade_batch_gravity(int arm, long n, const ade_real *q, const ade_real *payload, ade_real *tau, int *st) {
    long i; for (i = 0; i < n; ++i) { st[i] = (int)ade_gravity((ade_arm)arm, q + 4 * i, payload[i], tau + 4 * i); } }
void ade_batch_point(int arm, long n, const ade_real *target, int solution, ade_real *out, int *st) {
    long i; for (i = 0; i < n; ++i) { st[i] = (int)ade_point((ade_arm)arm, target + 3 * i, solution, out + 2 * i); } }
void ade_batch_ik(int arm, long n, const ade_real *target, const ade_real *seed, ade_real *q, ade_real *err, int *st) {
    long i; for (i = 0; i < n; ++i) {
        st[i] = (int)ade_ik((ade_arm)arm, target + 3 * i, seed + 4 * i, q + 4 * i, err + i); } }
"""


def find_cc(cc: str | None = None) -> str:
    """The C compiler: ``cc``, else $CC, else cc/gcc/clang on PATH. Raises ValueError if none."""
    for name in (cc, os.environ.get("CC"), "cc", "gcc", "clang"):
        if name and shutil.which(name):
            return name
    raise ValueError("no C compiler found (set CC)")


def build_shared(precision: str = "double", source_dir: Path = GENERATED_C, cc: str | None = None,
                 opt: str = "-O2", build_root: Path | None = None, extra: tuple[str, ...] = ()) -> Path:
    """Compile the library's units (ade_*.c) + the batch shim into a shared library (cached); returns its path.
    ``extra``: more compiler flags, e.g. ("-DADE_IK_SAMPLES=48",) to try IK tunings."""
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be 'double' or 'float', got {precision!r}")
    compiler = find_cc(cc)
    units = sorted(Path(source_dir).glob("ade_*.c"))  # ade_arm.c and any further unit of the library
    source = b"".join(u.read_bytes() for u in units) + (Path(source_dir) / "ade_arm.h").read_bytes()
    flags = [opt, "-fPIC", "-shared", *WARNINGS, *PRECISIONS[precision][2], *extra]
    key = hashlib.sha256(source + _SHIM.encode() + " ".join([compiler, *flags]).encode()).hexdigest()[:16]
    root = Path(build_root) if build_root else Path(tempfile.gettempdir()) / f"ade_cbridge_{os.getuid()}"
    out_dir = root / key
    lib = out_dir / "libade_bridge.so"
    if lib.exists():
        return lib
    out_dir.mkdir(parents=True, exist_ok=True)
    shim = out_dir / "shim.c"
    shim.write_text(_SHIM)
    tmp = out_dir / f"libade_bridge.{os.getpid()}.so"
    cmd = [compiler, *flags, "-I", str(source_dir), *map(str, units), str(shim), "-o", str(tmp), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"C build failed: {' '.join(cmd)}\n{proc.stderr}")
    os.replace(tmp, lib)
    return lib


class CLib:
    """The generated C library in one precision, called on NumPy arrays (see the module docstring)."""

    def __init__(self, precision: str = "double", source_dir: Path = GENERATED_C, cc: str | None = None,
                 fill: float = float("nan"), extra: tuple[str, ...] = ()) -> None:
        if precision not in PRECISIONS:
            raise ValueError(f"precision must be 'double' or 'float', got {precision!r}")
        self.precision = precision
        self.dtype = PRECISIONS[precision][0]
        self.fill = fill
        self._lib = ctypes.CDLL(str(build_shared(precision, source_dir, cc, extra=tuple(extra))))
        ptr = ctypes.c_void_p
        for name in ("fk", "where", "jacobian", "jacobian_tool"):
            getattr(self._lib, f"ade_batch_{name}").argtypes = [ctypes.c_int, ctypes.c_long, ptr, ptr, ptr]
        self._lib.ade_batch_check_limits.argtypes = [ctypes.c_int, ctypes.c_long, ptr, ptr, ptr]
        self._lib.ade_batch_gravity.argtypes = [ctypes.c_int, ctypes.c_long, ptr, ptr, ptr, ptr]
        self._lib.ade_batch_point.argtypes = [ctypes.c_int, ctypes.c_long, ptr, ctypes.c_int, ptr, ptr]
        self._lib.ade_batch_ik.argtypes = [ctypes.c_int, ctypes.c_long, ptr, ptr, ptr, ptr, ptr]

    def _arr(self, a: object, cols: int, name: str) -> np.ndarray:
        """(cols,) or (N, cols) -> contiguous (N, cols) in the library's precision. Non-finite values are
        passed on: the C answers them with ADE_E_NONFINITE."""
        x = np.asarray(a, dtype=self.dtype)
        if not ((x.ndim == 1 and x.shape[0] == cols) or (x.ndim == 2 and x.shape[1] == cols)):
            raise ValueError(f"{name} must have shape ({cols},) or (N, {cols}), got {x.shape}")
        return np.ascontiguousarray(x.reshape(-1, cols))

    def _out(self, n: int, *shape: int) -> np.ndarray:
        return np.full((n, *shape), self.fill, dtype=self.dtype)

    @staticmethod
    def _arm(arm: str | int) -> int:
        return arm if isinstance(arm, int) else ARM_ID[arm]

    @staticmethod
    def _p(a: np.ndarray) -> int:
        return a.ctypes.data

    def _matrix(self, name: str, q: object, arm: str | int, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
        x = self._arr(q, 4, "q")
        out = self._out(len(x), *shape)
        st = np.zeros(len(x), dtype=np.intc)
        getattr(self._lib, f"ade_batch_{name}")(self._arm(arm), len(x), self._p(x), self._p(out), self._p(st))
        return out, st

    def fk(self, q: object, arm: str | int = "left") -> tuple[np.ndarray, np.ndarray]:
        """ade_fk on rows of q (N, 4): (T04 (N, 4, 4), status (N,))."""
        return self._matrix("fk", q, arm, (4, 4))

    def where(self, q: object, arm: str | int = "left") -> tuple[np.ndarray, np.ndarray]:
        """ade_where: (T (N, 4, 4), status)."""
        return self._matrix("where", q, arm, (4, 4))

    def jacobian(self, q: object, arm: str | int = "left", frame: str = "base") -> tuple[np.ndarray, np.ndarray]:
        """ade_jacobian (frame="base") or ade_jacobian_tool (frame="tool"): (J (N, 6, 4), status)."""
        if frame not in ("base", "tool"):
            raise ValueError(f"frame must be 'base' or 'tool', got {frame!r}")
        return self._matrix("jacobian" if frame == "base" else "jacobian_tool", q, arm, (6, 4))

    def check_limits(self, q: object, arm: str | int = "left") -> np.ndarray:
        """ade_check_limits: status (N,)."""
        x = self._arr(q, 4, "q")
        st = np.zeros(len(x), dtype=np.intc)
        self._lib.ade_batch_check_limits(self._arm(arm), len(x), self._p(x), None, self._p(st))
        return st

    def gravity(self, q: object, arm: str | int = "left", payload_kg: object = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """ade_gravity: (tau (N, 4) N*m holding torque, status)."""
        x = self._arr(q, 4, "q")
        p = np.ascontiguousarray(np.broadcast_to(np.asarray(payload_kg, dtype=self.dtype), (len(x),)))
        out = self._out(len(x), 4)
        st = np.zeros(len(x), dtype=np.intc)
        self._lib.ade_batch_gravity(self._arm(arm), len(x), self._p(x), self._p(p), self._p(out), self._p(st))
        return out, st

    def point(self, target: object, arm: str | int = "left", solution: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """ade_point: (pan_tilt (N, 2) rad, status)."""
        x = self._arr(target, 3, "target")
        out = self._out(len(x), 2)
        st = np.zeros(len(x), dtype=np.intc)
        self._lib.ade_batch_point(self._arm(arm), len(x), self._p(x), int(solution), self._p(out), self._p(st))
        return out, st

    def ik(self, target: object, seed: object, arm: str | int = "left") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """ade_ik: (q (N, 4) rad, pos_err (N,) m, status (N,))."""
        t = self._arr(target, 3, "target")
        s = self._arr(seed, 4, "q_seed")
        if len(s) != len(t):
            raise ValueError(f"target and seed must have the same number of rows, got {len(t)} and {len(s)}")
        q = self._out(len(t), 4)
        err = self._out(len(t))
        st = np.zeros(len(t), dtype=np.intc)
        self._lib.ade_batch_ik(self._arm(arm), len(t), self._p(t), self._p(s), self._p(q), self._p(err), self._p(st))
        return q, err, st


@lru_cache(maxsize=None)
def load(precision: str = "double") -> CLib:
    """A cached CLib for the committed generated/c in ``precision``."""
    return CLib(precision)
