"""Shared by the MuJoCo tests: the generated MJCF loaded with MuJoCo's warnings captured, and the C library's
kinematics and dynamics called one state at a time (the compiled-in module, derive.native.compiled)."""

from __future__ import annotations

import ctypes
import os
from contextlib import contextmanager
from typing import Iterator

import numpy as np
import pytest

from derive.native import compiled

try:
    import mujoco
except ImportError:  # a skip on a machine without the extra, a failure in CI (which installs it with `test`)
    if os.environ.get("CI", "").strip().lower() == "true":
        raise
    pytest.skip("the MuJoCo tests need the `sim` extra (pip install -e '.[sim]')", allow_module_level=True)

ARM_ID = {"left": 0, "right": 1}
_P = ctypes.c_void_p
_SIGNATURES = {
    "ade_where": [ctypes.c_int, _P, _P],
    "ade_jacobian": [ctypes.c_int, _P, _P],
    "ade_mass_matrix": [ctypes.c_int, _P, _P],
    "ade_bias": [ctypes.c_int, _P, _P, ctypes.c_double, _P],
    "ade_inverse_dynamics": [ctypes.c_int, _P, _P, _P, ctypes.c_double, _P],
    "ade_forward_dynamics": [ctypes.c_int, _P, _P, _P, ctypes.c_double, _P],
}


class C:
    """The double-precision library's kinematics and dynamics on float64 vectors; each call asserts ADE_OK."""

    def __init__(self) -> None:
        self.so = compiled.library("double")._lib
        for name, args in _SIGNATURES.items():
            f = getattr(self.so, name)
            f.argtypes, f.restype = args, ctypes.c_int

    def _call(self, name: str, arm: str, shape: tuple[int, ...], *args: object) -> np.ndarray:
        out = np.zeros(shape)
        conv = [np.ascontiguousarray(a, dtype=float).ctypes.data if isinstance(a, np.ndarray) else a for a in args]
        status = getattr(self.so, name)(ARM_ID[arm], *conv, out.ctypes.data)
        assert status == 0, f"{name}: status {status}"
        return out

    def where(self, arm: str, q: np.ndarray) -> np.ndarray:
        return self._call("ade_where", arm, (4, 4), q)

    def jacobian(self, arm: str, q: np.ndarray) -> np.ndarray:
        return self._call("ade_jacobian", arm, (6, 4), q)

    def mass(self, arm: str, q: np.ndarray, payload: float = 0.0) -> np.ndarray:
        """ade_mass_matrix (no payload argument) plus the payload's point mass: m Jv^T Jv (ade_jacobian)."""
        jv = self.jacobian(arm, q)[:3]
        return self._call("ade_mass_matrix", arm, (4, 4), q) + payload * jv.T @ jv

    def bias(self, arm: str, q: np.ndarray, qd: np.ndarray, payload: float = 0.0) -> np.ndarray:
        return self._call("ade_bias", arm, (4,), q, qd, float(payload))

    def inverse(self, arm: str, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, payload: float = 0.0) -> np.ndarray:
        return self._call("ade_inverse_dynamics", arm, (4,), q, qd, qdd, float(payload))

    def forward(self, arm: str, q: np.ndarray, qd: np.ndarray, tau: np.ndarray, payload: float = 0.0) -> np.ndarray:
        return self._call("ade_forward_dynamics", arm, (4,), q, qd, tau, float(payload))


@contextmanager
def warnings_captured() -> Iterator[list[str]]:
    """MuJoCo's C-level warnings (mju_user_warning) collected into a list while the block runs."""
    messages: list[str] = []
    old = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(messages.append)
    try:
        yield messages
    finally:
        mujoco.set_mju_user_warning(old)


def comparison_model(xml: str):  # type: ignore[no-untyped-def]
    """The model compiled from ``xml`` with what qfrc_inverse would add beside the rigid-body dynamics
    turned off: joint damping (none in the files, zeroed all the same) and the limit constraints."""
    m = mujoco.MjModel.from_xml_string(xml)
    m.dof_damping[:] = 0.0
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
    return m


def full_mass(m, d) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The dense joint-space inertia: mj_fullM(m, d, dst) of the MuJoCo 4.0 API (it reads d.M)."""
    out = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, out)
    return out
