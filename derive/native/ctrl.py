"""The generated C controller (generated/c/ade_ctrl.c, ``ade_ctrl_*``) for Python, through ctypes on the same
shared object as derive.native.clib (the compiled-in module or a run-time build): the code a firmware
compiles, not a Python copy of it.

    lib = CtrlLib(compiled.library("double"))
    ctrl = Controller(lib, "left", lib.default_config("left", "computed-torque"))
    ctrl.set_references(joint_references(q, qd, qdd))      # or cartesian_references(p, pd)
    tau = ctrl.step(frame)       # frame: 8 numbers, position sensors (rad) then torque sensors (raw units)
    ctrl.status, ctrl.flags, ctrl.output.q_ref ...

The structs are mirrored with ctypes in the library's precision, and the mirror is checked against the
C layout (sizeof and offsetof, derive/native/batch.c) when a CtrlLib is made.
"""

from __future__ import annotations

import ctypes
from functools import lru_cache

import numpy as np

from derive.native.clib import ARM_ID, PRECISIONS, STATUS, Library

MODES = {"computed-torque": 0, "pd": 1}
REF_JOINT, REF_CARTESIAN = 0, 1
#: ade_ctrl_output.flags, by name (ADE_CTRL_F_*)
FLAGS = {"saturated": 0x01, "ref_clamped": 0x02, "holding": 0x04, "open_loop": 0x08, "integrator_held": 0x10}
#: The fields of the config that hold four numbers, per joint.
PER_JOINT = ("kp", "kd", "ki", "i_max", "tau_max")
SCALARS = ("payload_kg", "period_s", "qd_alpha", "sensor_margin_rad")


@lru_cache(maxsize=None)
def structs(precision: str) -> dict[str, type[ctypes.Structure]]:
    """The ctypes mirror of ade_ctrl_sensors, _ref, _config, _state and _output in ``precision``."""
    real = PRECISIONS[precision][1]
    r4, r3 = real * 4, real * 3

    class Sensors(ctypes.Structure):
        _fields_ = [("position_rad", r4), ("torque_raw", r4)]

    class Ref(ctypes.Structure):
        _fields_ = [("kind", ctypes.c_int), ("q", r4), ("qd", r4), ("qdd", r4), ("p", r3), ("pd", r3)]

    class Config(ctypes.Structure):
        _fields_ = [("mode", ctypes.c_int), ("feedforward", ctypes.c_int), ("kp", r4), ("kd", r4), ("ki", r4),
                    ("i_max", r4), ("tau_max", r4), ("payload_kg", real), ("period_s", real), ("qd_alpha", real),
                    ("sensor_margin_rad", real)]

    class State(ctypes.Structure):
        _fields_ = [("magic", ctypes.c_uint), ("arm", ctypes.c_int), ("fault", ctypes.c_int), ("primed", ctypes.c_int),
                    ("have_ref", ctypes.c_int), ("cart_prev", ctypes.c_int), ("stale", ctypes.c_uint),
                    ("cycles", ctypes.c_ulong), ("q", r4), ("qd", r4), ("q_ref", r4), ("qd_ref", r4), ("integ", r4)]

    class Output(ctypes.Structure):
        _fields_ = [("tau", r4), ("q", r4), ("qd", r4), ("q_ref", r4), ("qd_ref", r4), ("tau_sensor", r4),
                    ("integral", r4), ("ik_err_m", real), ("flags", ctypes.c_uint)]

    return {"Sensors": Sensors, "Ref": Ref, "Config": Config, "State": State, "Output": Output}


def _layout(s: dict[str, type[ctypes.Structure]]) -> list[int]:
    """What ade_batch_ctrl_layout reports, computed from the ctypes mirror (same order as batch.c)."""
    sizes = [ctypes.sizeof(s[k]) for k in ("Sensors", "Ref", "Config", "State", "Output")]
    fields = [("Sensors", "torque_raw"), ("Ref", "q"), ("Ref", "qd"), ("Ref", "qdd"), ("Ref", "p"), ("Ref", "pd"),
              ("Config", "kp"), ("Config", "ki"), ("Config", "tau_max"), ("Config", "payload_kg"),
              ("Config", "sensor_margin_rad"), ("State", "cycles"), ("State", "q"), ("State", "integ"),
              ("Output", "tau_sensor"), ("Output", "ik_err_m"), ("Output", "flags")]
    return sizes + [getattr(s[c], f).offset for c, f in fields]


def numpy_dtype(struct: type[ctypes.Structure]) -> np.dtype:
    """The NumPy structured dtype of a ctypes struct of this module (same offsets and size)."""
    names, formats, offsets = [], [], []
    for name, ctype in struct._fields_:  # type: ignore[attr-defined]
        if hasattr(ctype, "_length_"):
            fmt = (np.dtype(ctype._type_), (ctype._length_,))
        else:
            fmt = np.dtype(ctype)
        names.append(name)
        formats.append(fmt)
        offsets.append(getattr(struct, name).offset)
    return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": ctypes.sizeof(struct)})


def as_records(obj: ctypes.Structure | ctypes.Array) -> np.ndarray:
    """A NumPy structured view of a ctypes struct (shape (1,)) or array of structs (shape (N,))."""
    struct = obj._type_ if isinstance(obj, ctypes.Array) else type(obj)
    return np.frombuffer(obj, dtype=numpy_dtype(struct))


def status_name(code: int) -> str:
    return STATUS[code] if 0 <= code < len(STATUS) else f"status {code}"


class CtrlLib:
    """ade_ctrl_default_config, _check_config, _init and _step of one loaded library (either precision)."""

    def __init__(self, lib: Library) -> None:
        self.lib = lib
        self.precision = lib.precision
        self.dtype = lib.dtype
        self.types = structs(lib.precision)
        so = lib._lib
        p = ctypes.c_void_p
        for name, args in (("ade_ctrl_default_config", [ctypes.c_int, ctypes.c_int, p]),
                           ("ade_ctrl_check_config", [ctypes.c_int, p]), ("ade_ctrl_init", [ctypes.c_int, p]),
                           ("ade_ctrl_step", [p, p, p, p, p]), ("ade_batch_ctrl_layout", [p, ctypes.c_long])):
            f = getattr(so, name)
            f.argtypes = args
            f.restype = ctypes.c_long if name == "ade_batch_ctrl_layout" else ctypes.c_int
        want = _layout(self.types)
        got = (ctypes.c_long * 64)()
        n = so.ade_batch_ctrl_layout(got, 64)
        if list(got[:n]) != want:
            raise RuntimeError(f"{lib.path}: the ctypes mirror of the controller's structs does not match the C "
                               f"layout (C {list(got[:n])}, ctypes {want})")
        self._step = so.ade_ctrl_step
        self._so = so

    def default_config(self, arm: str, mode: str = "computed-torque") -> ctypes.Structure:
        """ade_ctrl_default_config for ``arm`` and ``mode`` ('computed-torque' or 'pd')."""
        if mode not in MODES:
            raise ValueError(f"mode must be one of {sorted(MODES)}, got {mode!r}")
        cfg = self.types["Config"]()
        status = self._so.ade_ctrl_default_config(ARM_ID[arm], MODES[mode], ctypes.byref(cfg))
        if status != 0:
            raise RuntimeError(f"ade_ctrl_default_config: {status_name(status)}")
        return cfg

    def check_config(self, arm: str, cfg: ctypes.Structure) -> int:
        """ade_ctrl_check_config's status (0 = ADE_OK)."""
        return int(self._so.ade_ctrl_check_config(ARM_ID[arm], ctypes.byref(cfg)))

    def init(self, arm: str, state: ctypes.Structure | None = None) -> ctypes.Structure:
        st = self.types["State"]() if state is None else state
        status = self._so.ade_ctrl_init(ARM_ID[arm], ctypes.byref(st))
        if status != 0:
            raise RuntimeError(f"ade_ctrl_init: {status_name(status)}")
        return st

    def step(self, st: ctypes.Structure, cfg: ctypes.Structure, sensors: ctypes.Structure, ref: ctypes.Structure,
             out: ctypes.Structure) -> int:
        """One ade_ctrl_step; its status."""
        return int(self._step(ctypes.byref(st), ctypes.byref(cfg), ctypes.byref(sensors), ctypes.byref(ref),
                              ctypes.byref(out)))

    def references(self, n: int) -> ctypes.Array:
        """A zeroed ctypes array of ``n`` ade_ctrl_ref."""
        return (self.types["Ref"] * n)()


def set_config(cfg: ctypes.Structure, **values: object) -> ctypes.Structure:
    """Set fields of a config: per-joint fields from a number or 4 numbers, 'mode' by name, booleans."""
    for key, v in values.items():
        if key == "mode":
            cfg.mode = MODES[v] if isinstance(v, str) else int(v)  # type: ignore[index]
        elif key == "feedforward":
            cfg.feedforward = int(bool(v))
        elif key in PER_JOINT:
            a = np.broadcast_to(np.asarray(v, dtype=float), (4,))
            setattr(cfg, key, type(getattr(cfg, key))(*a.tolist()))
        elif key in SCALARS:
            setattr(cfg, key, float(v))  # type: ignore[arg-type]
        else:
            raise ValueError(f"no controller setting {key!r}")
    return cfg


def fill_joint(refs: ctypes.Array, q: np.ndarray, qd: np.ndarray | None = None, qdd: np.ndarray | None = None) -> None:
    """Rows of joint references: q (N, 4) rad, qd, qdd (default 0)."""
    a = as_records(refs)
    a["kind"] = REF_JOINT
    a["q"] = q
    a["qd"] = 0.0 if qd is None else qd
    a["qdd"] = 0.0 if qdd is None else qdd


def fill_cartesian(refs: ctypes.Array, p: np.ndarray, pd: np.ndarray | None = None) -> None:
    """Rows of Cartesian references: p (N, 3) m, pd (N, 3) m/s (default 0), base frame."""
    a = as_records(refs)
    a["kind"] = REF_CARTESIAN
    a["p"] = p
    a["pd"] = 0.0 if pd is None else pd


class Controller:
    """One arm's C controller as a control loop sees it: ``tau = step(frame)`` once per cycle.

    ``frame``: the raw sensor frame, 8 numbers: the position sensors (rad, sensor sign) then the torque
    sensors (raw units). The reference of cycle k is row k of the references set with
    :meth:`set_references` (the last row after the end). After a step: ``status`` (the ade_status code),
    ``flags`` (ADE_CTRL_F_*), ``output`` (the ade_ctrl_output struct) and ``tau`` (a view of its torques).
    A loop can swap in any object with this ``step``/``reset`` interface (another implementation of the
    same firmware, e.g. an emulated MCU)."""

    def __init__(self, lib: CtrlLib, arm: str, config: ctypes.Structure) -> None:
        self.lib, self.arm, self.config = lib, arm, config
        t = lib.types
        self.sensors, self.output = t["Sensors"](), t["Output"]()
        self._frame_all = np.frombuffer(self.sensors, dtype=lib.dtype, count=8)
        self.tau = np.ctypeslib.as_array(self.output.tau)
        self.output_records = as_records(self.output)  # the output as a 1-row NumPy structured view
        self.state = lib.init(arm)
        self._refs: ctypes.Array = lib.references(1)
        self._ref_size = ctypes.sizeof(t["Ref"])
        self._args = [ctypes.addressof(x) for x in (self.state, self.config, self.sensors)]
        self._out_addr = ctypes.addressof(self.output)
        self.cycle = 0
        self.status = 0

    def set_references(self, refs: ctypes.Array) -> None:
        """The references, one per cycle (a ctypes array of ade_ctrl_ref, lib.references + fill_*)."""
        if len(refs) == 0:
            raise ValueError("no reference")
        self._refs = refs

    def reset(self) -> None:
        """ade_ctrl_init: a new start (fault cleared, integral zero); the reference index back to 0."""
        self.lib.init(self.arm, self.state)
        self.cycle = 0

    @property
    def flags(self) -> int:
        return int(self.output.flags)

    def step(self, frame: np.ndarray) -> np.ndarray:
        """One control cycle on ``frame``; the torque commands (a view, valid until the next step)."""
        self._frame_all[:] = frame
        k = min(self.cycle, len(self._refs) - 1)
        ref = ctypes.addressof(self._refs) + k * self._ref_size
        self.status = int(self.lib._step(self._args[0], self._args[1], self._args[2], ref, self._out_addr))
        self.cycle += 1
        return self.tau
