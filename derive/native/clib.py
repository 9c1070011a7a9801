"""The generated C library called on NumPy arrays through ctypes, over one loaded shared object (the
run-time build of derive.native.cbridge or the compiled-in module of derive.native.compiled).

    lib.where(q, "left")            # q (N, 4) rad -> (T (N, 4, 4), status (N,) ade_status)
    lib.ik(target, seed, "right")   # -> (q (N, 4) rad, pos_err (N,) m, status (N,))

Every call returns the C status codes (STATUS names them) beside the outputs; rows with an error
status keep the value ``fill`` (NaN by default) that the output buffers held before the call, so a
test can check that the C left them untouched.

ctypes, not cffi or the CPython/NumPy C API: it needs no dependency at build or run time (the NumPy
C API would make NumPy's headers a build requirement), and one wrapper serves both the run-time
build and the installed module, so the tests of the one exercise the other. Its cost, a few
microseconds per call, is paid once per batch, not per row (batch.c loops over the rows).
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np

ARM_ID = {"left": 0, "right": 1}
STATUS = ("ADE_OK", "ADE_E_ARG", "ADE_E_NONFINITE", "ADE_E_LIMITS", "ADE_E_UNREACHABLE", "ADE_E_SINGULAR",
          "ADE_E_NOCONVERGE")
#: precision -> (NumPy dtype, ctypes scalar, compiler flags)
PRECISIONS = {"double": (np.float64, ctypes.c_double, []), "float": (np.float32, ctypes.c_float, ["-DADE_SINGLE_PRECISION"])}
#: ade_traj_limits: q_min[4], q_max[4], vel[4], acc[4], jerk[4]; ade_traj: duration, then per joint
#: t[8], j[7], p[7], v[7], a[7] (ade_arm.h). Offsets within one joint's block of TRAJ_JOINT reals:
TRAJ_LIMIT_FIELDS = ("q_min", "q_max", "vel", "acc", "jerk")
TRAJ_SEGMENTS = 7
TRAJ_JOINT = (TRAJ_SEGMENTS + 1) + 4 * TRAJ_SEGMENTS
TRAJ_REALS = 1 + 4 * TRAJ_JOINT
#: The batch shim compiled beside the library's units (both builds).
BATCH_SOURCE = Path(__file__).resolve().parent / "batch.c"


def check_precision(precision: str) -> str:
    """``precision`` if it is 'double' or 'float'; ValueError otherwise."""
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be 'double' or 'float', got {precision!r}")
    return precision


class Library:
    """The library in one precision from the shared object at ``path`` (see the module docstring)."""

    def __init__(self, path: Path, precision: str = "double", fill: float = float("nan")) -> None:
        self.precision = check_precision(precision)
        self.dtype = PRECISIONS[precision][0]
        self.fill = fill
        self.path = Path(path)
        self._lib = ctypes.CDLL(str(path))
        size = self._lib.ade_batch_real_size()
        if size != np.dtype(self.dtype).itemsize:
            raise RuntimeError(f"{path}: ade_real has {size} bytes, expected {precision}")
        ptr = ctypes.c_void_p
        for name in ("fk", "where", "jacobian", "jacobian_tool"):
            getattr(self._lib, f"ade_batch_{name}").argtypes = [ctypes.c_int, ctypes.c_long, ptr, ptr, ptr]
        self._lib.ade_batch_check_limits.argtypes = [ctypes.c_int, ctypes.c_long, ptr, ptr, ptr]
        self._lib.ade_batch_gravity.argtypes = [ctypes.c_int, ctypes.c_long, ptr, ptr, ptr, ptr]
        self._lib.ade_batch_point.argtypes = [ctypes.c_int, ctypes.c_long, ptr, ctypes.c_int, ptr, ptr]
        self._lib.ade_batch_ik.argtypes = [ctypes.c_int, ctypes.c_long, ptr, ptr, ptr, ptr, ptr]
        self._lib.ade_batch_traj_plan.argtypes = [ctypes.c_long, ptr, ptr, ptr, ptr, ptr, ptr, ptr]
        self._lib.ade_batch_traj_sample.argtypes = [ctypes.c_long, ctypes.c_long, ptr, ptr, ptr, ptr, ptr, ptr]
        self._lib.ade_batch_traj_limits_of.argtypes = [ctypes.c_int, ptr, ptr]
        if self._lib.ade_batch_traj_reals() != TRAJ_REALS:
            raise RuntimeError(f"{path}: ade_traj has {self._lib.ade_batch_traj_reals()} reals, expected {TRAJ_REALS}")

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

    def traj_limits_of(self, arm: str | int = "left") -> np.ndarray:
        """ade_traj_limits_of: the model's limits, (5, 4): q_min, q_max, vel, acc, jerk per joint."""
        lim = np.zeros(20, dtype=self.dtype)
        st = np.zeros(1, dtype=np.intc)
        self._lib.ade_batch_traj_limits_of(self._arm(arm), self._p(lim), self._p(st))
        if st[0] != 0:
            raise ValueError(f"ade_traj_limits_of: {STATUS[st[0]]}")
        return lim.reshape(5, 4)

    def traj_plan(self, limits: object, q0: object, qd0: object, qdd0: object, q_goal: object) -> tuple[np.ndarray, np.ndarray]:
        """ade_traj_plan on N rows: limits (5, 4) or (N, 5, 4) (q_min, q_max, vel, acc, jerk), states
        (N, 4): (traj (N, TRAJ_REALS) raw ade_traj structs, status (N,)). :func:`traj_fields` reads them."""
        a = [self._arr(x, 4, name) for x, name in ((q0, "q0"), (qd0, "qd0"), (qdd0, "qdd0"), (q_goal, "q_goal"))]
        n = max(len(x) for x in a)
        a = [np.ascontiguousarray(np.broadcast_to(x, (n, 4))) for x in a]
        lim = np.ascontiguousarray(np.broadcast_to(np.asarray(limits, dtype=self.dtype).reshape(-1, 20), (n, 20)))
        out = self._out(n, TRAJ_REALS)
        st = np.zeros(n, dtype=np.intc)
        self._lib.ade_batch_traj_plan(n, self._p(lim), *(self._p(x) for x in a), self._p(out), self._p(st))
        return out, st

    def traj_sample(self, traj: np.ndarray, t: object) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """ade_traj_sample of each trajectory (N, TRAJ_REALS) at its row of times t (N, M) (or (M,) for
        one trajectory): (q, qd, qdd) each (N, M, 4), status (N, M)."""
        tr = np.ascontiguousarray(np.asarray(traj, dtype=self.dtype).reshape(-1, TRAJ_REALS))
        tt = np.asarray(t, dtype=self.dtype)
        tt = np.ascontiguousarray(np.broadcast_to(tt.reshape(-1, tt.shape[-1]) if tt.ndim else tt.reshape(1, 1),
                                                  (len(tr), tt.shape[-1] if tt.ndim else 1)))
        n, m = tt.shape
        q, qd, qdd = (self._out(n * m, 4) for _ in range(3))
        st = np.zeros(n * m, dtype=np.intc)
        self._lib.ade_batch_traj_sample(n, m, self._p(tr), self._p(tt), self._p(q), self._p(qd), self._p(qdd), self._p(st))
        return q.reshape(n, m, 4), qd.reshape(n, m, 4), qdd.reshape(n, m, 4), st.reshape(n, m)


def traj_fields(traj: np.ndarray) -> dict[str, np.ndarray]:
    """The fields of raw ade_traj structs (N, TRAJ_REALS): duration (N,), and per joint (N, 4, ...):
    t (8 segment boundaries), j, p, v, a (7 segments)."""
    tr = np.asarray(traj).reshape(-1, TRAJ_REALS)
    joints = tr[:, 1:].reshape(-1, 4, TRAJ_JOINT)
    k = TRAJ_SEGMENTS
    out = {"duration": tr[:, 0], "t": joints[:, :, :k + 1]}
    for i, name in enumerate(("j", "p", "v", "a")):
        out[name] = joints[:, :, k + 1 + i * k:k + 1 + (i + 1) * k]
    return out
