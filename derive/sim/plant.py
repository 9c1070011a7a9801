"""The simulated arms: the generated MJCF in MuJoCo, stepped at the control period, with the arm's sensors
modelled from the model data.

The plant's sensors are the arm's, as the firmware reads them (docs/sim.md): a position sensor per joint
(rad, in the sensor's own sign: ``sensor = (q - position_offset) * position_sign``) and a torque sensor
per joint (raw units: ``raw = tau / (torque_sign * torque_nm_per_unit) + torque_offset_units``, tau the
torque the motor applied over the last period). These are the inverse conversions of the model file's
[sensors] table, written here from the model data, not from the C library, so that a sign error in the
C conversions would show in closed loop instead of cancelling out.
"""

from __future__ import annotations

import numpy as np

from derive.emit.urdf import JOINTS, MOUNT_Y_M
from derive.model.parse import ArmModel

try:
    import mujoco
except ImportError:  # reported by derive.sim.require_mujoco with the extra that brings it
    mujoco = None  # type: ignore[assignment]

MJCF = {"left": "ade_left.xml", "right": "ade_right.xml", "both": "ade_arms.xml"}


def mjcf_text(arms: tuple[str, ...], model_path: str | None = None) -> str:
    """The MJCF of ``arms`` (("left",), ("right",) or ("left", "right")): the committed generated/mujoco
    file for the shipped model, rendered from the model file ``model_path`` otherwise."""
    key = arms[0] if len(arms) == 1 else "both"
    if model_path is None:
        from derive.native.resources import generated_dir

        return (generated_dir() / "mujoco" / MJCF[key]).read_text(encoding="utf-8")
    from derive.emit import mjcf
    from derive.symbolic.arms import load_model

    if key == "both":
        return mjcf.render_both(model_path=model_path)
    return mjcf.render_mjcf(load_model(key, model_path))


class ArmIO:
    """One arm's views into MuJoCo's arrays and its sensor model (everything preallocated: no allocation
    per step)."""

    def __init__(self, m, d, model: ArmModel, base_y_m: float) -> None:  # type: ignore[no-untyped-def]
        a = model.arm
        self.arm, self.model = a, model
        qadr = [int(m.joint(f"{a}_{j}_joint").qposadr[0]) for j in JOINTS]
        vadr = [int(m.joint(f"{a}_{j}_joint").dofadr[0]) for j in JOINTS]
        uadr = [int(m.actuator(f"{a}_{j}").id) for j in JOINTS]
        for adr in (qadr, vadr, uadr):
            if adr != list(range(adr[0], adr[0] + 4)):
                raise RuntimeError(f"{a}: the MJCF's joints or actuators are not contiguous")
        self.qpos = d.qpos[qadr[0]:qadr[0] + 4]
        self.qvel = d.qvel[vadr[0]:vadr[0] + 4]
        self.ctrl = d.ctrl[uadr[0]:uadr[0] + 4]
        self.force = d.actuator_force[uadr[0]:uadr[0] + 4]
        self.site = int(m.site(f"{a}_tool").id)
        self.payload_body = int(m.body(f"{a}_payload").id)
        self.base = np.array([0.0, base_y_m, 0.0])
        sign = np.asarray(model.position_sign, dtype=float)
        self._pos_gain = sign
        self._pos_bias = -np.asarray(model.position_offset, dtype=float) * sign
        k = np.asarray(model.torque_sign, dtype=float) * np.asarray(model.torque_nm_per_unit, dtype=float)
        self._tor_gain = 1.0 / k
        self._tor_bias = np.asarray(model.torque_offset_units, dtype=float)
        self._offsets = bool(self._pos_bias.any() or self._tor_bias.any())
        self.frame = np.zeros(8)
        self._fpos, self._ftor = self.frame[:4], self.frame[4:]

    def read_frame(self) -> np.ndarray:
        """The raw sensor frame now: 4 position readings (rad), 4 torque readings (raw units)."""
        np.multiply(self.qpos, self._pos_gain, out=self._fpos)
        np.multiply(self.force, self._tor_gain, out=self._ftor)
        if self._offsets:
            self._fpos += self._pos_bias
            self._ftor += self._tor_bias
        return self.frame


class Plant:
    """MuJoCo with the arms ``arms`` of the model file ``model_path`` (None: the shipped data), limits and
    contacts as the MJCF has them, at the MJCF's time step (the control period, 1 ms)."""

    def __init__(self, arms: tuple[str, ...], model_path: str | None = None) -> None:
        from derive.symbolic.arms import load_model

        self.arms = arms
        self.m = mujoco.MjModel.from_xml_string(mjcf_text(arms, model_path))
        self.d = mujoco.MjData(self.m)
        self.dt = float(self.m.opt.timestep)
        both = len(arms) == 2
        self.io = {a: ArmIO(self.m, self.d, load_model(a, model_path),
                            (MOUNT_Y_M if a == "left" else -MOUNT_Y_M) if both else 0.0) for a in arms}

    def reset(self, q0: dict[str, np.ndarray]) -> None:
        """At rest at q0 (per arm), time 0, no payload; positions computed (mj_forward)."""
        mujoco.mj_resetData(self.m, self.d)
        for a, io in self.io.items():
            io.qpos[:] = q0[a]
            self.set_payload(a, 0.0)
        mujoco.mj_forward(self.m, self.d)

    def set_payload(self, arm: str, kg: float) -> None:
        """The payload body's mass (a point mass at the tool origin), from now on."""
        self.m.body_mass[self.io[arm].payload_body] = kg
