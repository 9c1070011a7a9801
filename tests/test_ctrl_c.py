"""The generated controller (generated/c/ade_ctrl.c, ade_ctrl_*), both precisions, through the compiled-in
library: defaults, configuration checks, the status contract (ADE_E_ARG writes nothing; a fault writes a
finite hold command and latches), the control law against the NumPy dynamics (an independent route), the
Cartesian reference against ade_ik and the Jacobian's minimum-norm velocity, limit clamping, saturation and
anti-windup, random inputs; builds warning-free under gcc and clang and clean under ASan/UBSan; its own
M4F size, stack and instructions per cycle (tests/firmware/ctrl_fw.py)."""

from __future__ import annotations

import ctypes
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import derive
from derive.native import compiled
from derive.native import ctrl as nctrl
from derive.native.cbridge import GENERATED_C, WARNINGS
from derive.numeric import dynamics as nd
from derive.numeric import sensors
from tests.conftest import random_q

OK, E_ARG, E_NONFINITE, E_LIMITS, E_UNREACHABLE = 0, 1, 2, 3, 4
OMEGA = 20.0
DT = 1e-3
TOL = {"double": 1e-9, "float": 2e-3}  # relative torque agreement with the NumPy route


@pytest.fixture(scope="module", params=["double", "float"])
def lib(request: pytest.FixtureRequest) -> nctrl.CtrlLib:
    return nctrl.CtrlLib(compiled.library(request.param))


def frame(lib: nctrl.CtrlLib, arm: str, q, tau=(0.0, 0.0, 0.0, 0.0)):  # type: ignore[no-untyped-def]
    """The raw sensor frame the arm gives at joint angles q (rad) and motor torques tau (N*m)."""
    s = lib.types["Sensors"]()
    s.position_rad[:] = sensors.sensor_from_joint(np.asarray(q, dtype=float), arm).tolist()
    s.torque_raw[:] = sensors.torque_to_sensor_units(np.asarray(tau, dtype=float), arm).tolist()
    return s


def joint_ref(lib: nctrl.CtrlLib, q, qd=(0.0,) * 4, qdd=(0.0,) * 4):  # type: ignore[no-untyped-def]
    r = lib.types["Ref"](kind=nctrl.REF_JOINT)
    r.q[:], r.qd[:], r.qdd[:] = list(q), list(qd), list(qdd)
    return r


def cart_ref(lib: nctrl.CtrlLib, p, pd=(0.0,) * 3):  # type: ignore[no-untyped-def]
    r = lib.types["Ref"](kind=nctrl.REF_CARTESIAN)
    r.p[:], r.pd[:] = list(p), list(pd)
    return r


def arr(x) -> np.ndarray:  # type: ignore[no-untyped-def]
    return np.array(list(x), dtype=float)


class Run:
    """A controller being stepped: config, state, output."""

    def __init__(self, lib: nctrl.CtrlLib, arm: str, mode: str = "computed-torque", **cfg: object) -> None:
        self.lib, self.arm = lib, arm
        self.cfg = nctrl.set_config(lib.default_config(arm, mode), **cfg)
        self.st = lib.init(arm)
        self.out = lib.types["Output"]()

    def step(self, sensors_frame, ref) -> int:  # type: ignore[no-untyped-def]
        return self.lib.step(self.st, self.cfg, sensors_frame, ref, self.out)


def expected_law(arm: str, mode: str, q, qd, q_ref, qd_ref, qdd_ref, kp, kd, integ, payload, ff=True):  # type: ignore[no-untyped-def]
    """The header's law, from the NumPy dynamics (derive.numeric.dynamics), unsaturated."""
    fb = kp * (q_ref - q) + kd * (qd_ref - qd) + integ
    if mode == "computed-torque":
        v = qdd_ref + fb
        if not ff:
            return nd.mass_matrix(q, arm) @ v
        return nd.inverse_dynamics(q, qd, v, arm, payload)
    return (nd.inverse_dynamics(q, qd_ref, qdd_ref, arm, payload) if ff else 0.0) + fb


# ---- defaults and configuration ---------------------------------------------------------------------

def test_defaults(lib: nctrl.CtrlLib, arm: str) -> None:
    model = derive.load_model(arm)
    ct = lib.default_config(arm, "computed-torque")
    assert (ct.mode, ct.feedforward) == (0, 1)
    assert arr(ct.kp) == pytest.approx([3 * OMEGA**2] * 4) and arr(ct.kd) == pytest.approx([3 * OMEGA] * 4)
    assert arr(ct.ki) == pytest.approx([OMEGA**3] * 4)
    assert arr(ct.tau_max).tolist() == pytest.approx(list(model.effort_max))
    assert (ct.payload_kg, ct.period_s, ct.qd_alpha) == pytest.approx((0.0, 1e-3, 1.0))
    pd = lib.default_config(arm, "pd")
    q_mid = (np.array(model.q_min) + np.array(model.q_max)) / 2
    nominal = [float(f"{v:.3g}") for v in np.diag(nd.mass_matrix(q_mid, arm))]
    assert arr(pd.kp) == pytest.approx(arr(ct.kp) * nominal, rel=1e-6)
    assert arr(pd.i_max) == pytest.approx(arr(ct.i_max) * nominal, rel=1e-6)
    assert lib.check_config(arm, ct) == OK and lib.check_config(arm, pd) == OK


@pytest.mark.parametrize("field,value,status", [
    ("kp", -1.0, E_ARG), ("kd", -1e-9, E_ARG), ("ki", -5.0, E_ARG), ("i_max", -1.0, E_ARG), ("tau_max", 0.0, E_ARG),
    ("tau_max", 30.5, E_ARG), ("kp", np.nan, E_NONFINITE), ("kd", np.inf, E_NONFINITE), ("tau_max", -np.inf, E_NONFINITE),
    ("payload_kg", -0.1, E_ARG), ("payload_kg", np.nan, E_NONFINITE), ("period_s", 0.0, E_ARG), ("period_s", 1.5, E_ARG),
    ("qd_alpha", 0.0, E_ARG), ("qd_alpha", 1.01, E_ARG), ("sensor_margin_rad", -0.01, E_ARG), ("mode", 2, E_ARG),
    ("feedforward", 2, E_ARG)])
def test_check_config_refuses(lib: nctrl.CtrlLib, field: str, value: float, status: int) -> None:
    cfg = lib.default_config("left")
    if field in nctrl.PER_JOINT:
        getattr(cfg, field)[2] = value
    else:
        setattr(cfg, field, value)
    assert lib.check_config("left", cfg) == status


def test_null_and_bad_arm(lib: nctrl.CtrlLib) -> None:
    so = lib._so
    cfg = lib.default_config("left")
    assert so.ade_ctrl_default_config(0, 0, None) == E_ARG and so.ade_ctrl_default_config(2, 0, ctypes.byref(cfg)) == E_ARG
    assert so.ade_ctrl_default_config(0, 7, ctypes.byref(cfg)) == E_ARG
    assert so.ade_ctrl_check_config(0, None) == E_ARG and so.ade_ctrl_check_config(-1, ctypes.byref(cfg)) == E_ARG
    assert so.ade_ctrl_init(0, None) == E_ARG and so.ade_ctrl_init(3, ctypes.byref(lib.types["State"]())) == E_ARG


def test_step_refuses_and_writes_nothing(lib: nctrl.CtrlLib, arm: str) -> None:
    """ADE_E_ARG: NULLs, a state ade_ctrl_init never set up, a bad configuration, an unknown reference kind;
    neither the output nor the state changes."""
    run = Run(lib, arm)
    q = np.array([0.2, 1.0, -0.3, 0.8])
    f, r = frame(lib, arm, q), joint_ref(lib, q)
    assert run.step(f, r) == OK
    ctypes.memset(ctypes.addressof(run.out), 0x5A, ctypes.sizeof(run.out))
    out_before, st_before = bytes(run.out), bytes(run.st)
    so, by = lib._so, ctypes.byref
    for args in ((None, by(run.cfg), by(f), by(r), by(run.out)), (by(run.st), None, by(f), by(r), by(run.out)),
                 (by(run.st), by(run.cfg), None, by(r), by(run.out)), (by(run.st), by(run.cfg), by(f), None, by(run.out)),
                 (by(run.st), by(run.cfg), by(f), by(r), None)):
        assert so.ade_ctrl_step(*args) == E_ARG
    blank = lib.types["State"]()
    assert lib.step(blank, run.cfg, f, r, run.out) == E_ARG and bytes(blank) == bytes(lib.types["State"]())
    bad = nctrl.set_config(lib.default_config(arm), kp=-1.0)
    assert lib.step(run.st, bad, f, r, run.out) == E_ARG
    nan_cfg = nctrl.set_config(lib.default_config(arm), payload_kg=float("nan"))
    assert lib.step(run.st, nan_cfg, f, r, run.out) == E_ARG
    r.kind = 9
    assert lib.step(run.st, run.cfg, f, r, run.out) == E_ARG
    assert bytes(run.out) == out_before and bytes(run.st) == st_before


# ---- the law ----------------------------------------------------------------------------------------

@pytest.mark.parametrize("mode", ["computed-torque", "pd"])
@pytest.mark.parametrize("ff", [True, False])
def test_law_against_numpy(lib: nctrl.CtrlLib, arm: str, mode: str, ff: bool) -> None:
    """Three cycles on random states: the velocity estimate is the backward difference, the integral term
    accumulates ki e period, and the torque is the header's law from the NumPy dynamics."""
    rng = np.random.default_rng(5 + (mode == "pd") + 2 * ff)
    payload = 0.3
    for q0 in random_q(arm, 20, 7):
        run = Run(lib, arm, mode, feedforward=ff, payload_kg=payload, ki=lib.default_config(arm, mode).ki[0] * 0.5)
        cfg = run.cfg
        kp, kd, ki = arr(cfg.kp), arr(cfg.kd), arr(cfg.ki)
        model = derive.load_model(arm)
        q0 = np.clip(q0, np.array(model.q_min) + 0.01, np.array(model.q_max) - 0.01)
        v = rng.normal(0, 0.05, 4)
        qs = [q0 + v * DT * k for k in range(3)]
        q_ref, qd_ref, qdd_ref = q0 + rng.normal(0, 2e-3, 4), rng.normal(0, 0.05, 4), rng.normal(0, 0.5, 4)
        r = joint_ref(lib, q_ref, qd_ref, qdd_ref)
        integ, prev = np.zeros(4), None
        for q in qs:
            assert run.step(frame(lib, arm, q), r) == OK
            qd = np.zeros(4) if prev is None else (q - prev) / DT
            want = expected_law(arm, mode, q, qd, q_ref, qd_ref, qdd_ref, kp, kd, integ, payload, ff)
            got = arr(run.out.tau)
            assert np.all(np.abs(got) <= arr(cfg.tau_max) * (1 + 1e-7))
            assert not (run.out.flags & nctrl.FLAGS["saturated"]), "the test states should not saturate"
            assert got == pytest.approx(want, rel=TOL[lib.precision], abs=TOL[lib.precision] * 30)
            assert arr(run.out.qd) == pytest.approx(qd, rel=1e-6, abs=0.2 if lib.precision == "float" else 1e-9)
            integ = np.clip(integ + ki * (q_ref - q) * DT, -arr(cfg.i_max), arr(cfg.i_max))
            tol = (1e-9, 1e-12) if lib.precision == "double" else (1e-3, 1e-5)  # float: e is a difference of floats
            assert arr(run.out.integral) == pytest.approx(integ, rel=tol[0], abs=tol[1])
            prev = q


def test_cartesian_reference(lib: nctrl.CtrlLib, arm: str) -> None:
    """q_ref is ade_ik's answer seeded with the measured pose, then with the previous q_ref; qd_ref is the
    damped minimum-norm Jv^+ pd (NumPy, derive.jacobian), which is also the derivative of the tracking path."""
    c_lib = compiled.library(lib.precision)
    rng = np.random.default_rng(17)
    tol = 1e-9 if lib.precision == "double" else 2e-3
    for q_true in random_q(arm, 10, 9):
        model = derive.load_model(arm)
        q_meas = np.clip(q_true + 0.01, model.q_min, model.q_max)
        p = derive.where(q_true, arm)[:3, 3]
        pd = rng.normal(0, 0.1, 3)
        run = Run(lib, arm)
        assert run.step(frame(lib, arm, q_meas), cart_ref(lib, p, pd)) == OK
        q_ik, err, st = c_lib.ik(p, q_meas, arm)
        assert st[0] == OK and arr(run.out.q_ref) == pytest.approx(q_ik[0], abs=1e-12 if lib.precision == "double" else 1e-6)
        assert run.out.ik_err_m == pytest.approx(err[0], abs=1e-12)
        jv = derive.jacobian(arr(run.out.q_ref), arm)[:3]
        damping = 1e-9 if lib.precision == "double" else 1e-6  # ADE_CTRL_DAMPING_M2
        want = jv.T @ np.linalg.solve(jv @ jv.T + damping * np.eye(3), pd)
        assert arr(run.out.qd_ref) == pytest.approx(want, abs=tol * max(1.0, np.abs(want).max()))
        if lib.precision == "double":
            h = 1e-5  # the tracking path's derivative: ade_ik at p + pd h seeded with q_ref
            q_next, _, _ = c_lib.ik(p + pd * h, arr(run.out.q_ref), arm)
            slope = (q_next[0] - arr(run.out.q_ref)) / h
            assert slope == pytest.approx(np.linalg.pinv(jv) @ pd, abs=1e-3 * np.abs(want).max() + 1e-6)


def test_joint_reference_is_clamped_into_the_limits(lib: nctrl.CtrlLib, arm: str) -> None:
    model = derive.load_model(arm)
    q = np.array([0.0, 1.0, 0.0, 0.5])
    beyond = np.array([model.q_max[0] + 0.3, model.q_min[1] - 0.2, 0.1, model.q_max[3] + 1.0])
    run = Run(lib, arm)
    assert run.step(frame(lib, arm, q), joint_ref(lib, beyond, qd=(1.0, -1.0, 0.5, -2.0), qdd=(3.0, -3.0, 1.0, -1.0))) == OK
    assert run.out.flags & nctrl.FLAGS["ref_clamped"]
    got = arr(run.out.q_ref)
    assert got.tolist() == pytest.approx([model.q_max[0], model.q_min[1], 0.1, model.q_max[3]], abs=1e-6)
    assert arr(run.out.qd_ref).tolist() == pytest.approx([0.0, 0.0, 0.5, -2.0])  # outward zeroed, inward kept


def test_saturation_and_no_windup(lib: nctrl.CtrlLib) -> None:
    """A reference far away: the torques stop at tau_max, and the integral terms do not grow while a torque
    saturates (they would have to unwind afterwards)."""
    q = np.array([0.0, 1.0, 0.0, 0.5])
    run = Run(lib, "left", tau_max=[5.0, 5.0, 5.0, 5.0])
    for _ in range(50):
        status = run.step(frame(lib, "left", q), joint_ref(lib, q + np.array([0.5, 0.5, -0.5, 0.5])))
        assert status == OK
        assert np.all(np.abs(arr(run.out.tau)) <= 5.0 + 1e-6)
        assert run.out.flags & nctrl.FLAGS["saturated"] and run.out.flags & nctrl.FLAGS["integrator_held"]
    assert np.all(arr(run.out.integral) == 0.0)


# ---- faults and the hold ----------------------------------------------------------------------------

def test_sensor_fault_latches_and_holds(lib: nctrl.CtrlLib, arm: str) -> None:
    """A NaN position reading: ADE_E_NONFINITE, the open-loop hold (the feed-forward at the last valid pose,
    at rest, with the integral term); later valid frames: the same status, closed loop on the hold pose (the
    last accepted reference), the integral frozen; ade_ctrl_init resumes."""
    payload = 0.2
    q = np.array([0.1, 1.2, -0.2, 0.7])
    ref_q = q + 0.002
    run = Run(lib, arm, payload_kg=payload)
    for _ in range(5):
        assert run.step(frame(lib, arm, q), joint_ref(lib, ref_q)) == OK
    integ = arr(run.out.integral)
    bad = frame(lib, arm, q)
    bad.position_rad[2] = float("nan")
    assert run.step(bad, joint_ref(lib, ref_q + 0.1)) == E_NONFINITE
    assert run.out.flags & nctrl.FLAGS["holding"] and run.out.flags & nctrl.FLAGS["open_loop"]
    want = nd.inverse_dynamics(q, np.zeros(4), integ, arm, payload)
    tol = 1e-9 if lib.precision == "double" else 1e-3
    assert arr(run.out.tau) == pytest.approx(want, rel=tol, abs=tol)
    assert np.all(np.isfinite(arr(run.out.tau))) and arr(run.out.tau_sensor).tolist() == [0.0] * 4
    for _ in range(3):  # the sensors are back, the fault stays latched: hold the last accepted reference
        assert run.step(frame(lib, arm, q + 0.01), joint_ref(lib, ref_q + 0.3)) == E_NONFINITE
        assert run.out.flags & nctrl.FLAGS["holding"] and not run.out.flags & nctrl.FLAGS["open_loop"]
        assert arr(run.out.q_ref) == pytest.approx(ref_q, abs=1e-6) and arr(run.out.qd_ref).tolist() == [0.0] * 4
        assert arr(run.out.integral) == pytest.approx(integ, abs=0.0)
    lib.init(arm, run.st)
    assert run.step(frame(lib, arm, q), joint_ref(lib, ref_q)) == OK


@pytest.mark.parametrize("what", ["position_range", "torque_nan", "torque_inf"])
def test_other_sensor_faults(lib: nctrl.CtrlLib, arm: str, what: str) -> None:
    model = derive.load_model(arm)
    q = np.array([0.1, 1.2, -0.2, 0.7])
    run = Run(lib, arm)
    assert run.step(frame(lib, arm, q), joint_ref(lib, q)) == OK
    f = frame(lib, arm, q)
    if what == "position_range":
        f = frame(lib, arm, [q[0], model.q_max[1] + 0.2, q[2], q[3]])  # beyond the 0.1 rad margin
    else:
        f.torque_raw[1] = float("nan") if what == "torque_nan" else float("inf")
    want = E_LIMITS if what == "position_range" else E_NONFINITE
    assert run.step(f, joint_ref(lib, q)) == want and np.all(np.isfinite(arr(run.out.tau)))
    within = frame(lib, arm, [q[0], model.q_max[1] + 0.05, q[2], q[3]])  # inside the margin: no fault
    fresh = Run(lib, arm)
    assert fresh.step(within, joint_ref(lib, q)) == OK


def test_unreachable_and_nonfinite_reference_hold(lib: nctrl.CtrlLib, arm: str) -> None:
    """A Cartesian reference outside the workspace: ADE_E_UNREACHABLE, the hold on the last reachable
    reference's joint solution; a NaN reference: ADE_E_NONFINITE, the same hold."""
    q = np.array([0.3, 1.0, -0.4, 0.9])
    p = derive.where(q, arm)[:3, 3]
    for target, status in (([3.0, 0.0, 0.0], E_UNREACHABLE), ([np.nan, 0.0, 0.0], E_NONFINITE)):
        run = Run(lib, arm)
        assert run.step(frame(lib, arm, q), cart_ref(lib, p)) == OK
        accepted = arr(run.out.q_ref)
        assert run.step(frame(lib, arm, q), cart_ref(lib, target)) == status
        assert run.out.flags & nctrl.FLAGS["holding"] and arr(run.out.q_ref) == pytest.approx(accepted, abs=0.0)
        assert run.step(frame(lib, arm, q), cart_ref(lib, p)) == status  # latched


def test_no_valid_frame_yet_gives_zero_torque(lib: nctrl.CtrlLib) -> None:
    run = Run(lib, "left")
    f = frame(lib, "left", [0.0, 1.0, 0.0, 0.5])
    f.position_rad[0] = float("inf")
    assert run.step(f, joint_ref(lib, [0.0, 1.0, 0.0, 0.5])) == E_NONFINITE
    assert arr(run.out.tau).tolist() == [0.0] * 4


def test_random_inputs_never_give_a_bad_command(lib: nctrl.CtrlLib, arm: str) -> None:
    """Random frames (some non-finite or far out of range), references (joint, Cartesian, reachable or not,
    some non-finite) and valid configurations: every status is one of the documented ones and the command is
    finite and within tau_max; re-initialised every 20 cycles."""
    rng = np.random.default_rng(99)
    specials = [np.nan, np.inf, -np.inf, 1e30, -1e30]
    run = Run(lib, arm)
    for k in range(3000):
        if k % 20 == 0:
            mode = ("computed-torque", "pd")[rng.integers(2)]
            cfg = lib.default_config(arm, mode)
            nctrl.set_config(cfg, kp=rng.uniform(0, 2, 4) * arr(cfg.kp), kd=rng.uniform(0, 2, 4) * arr(cfg.kd),
                             ki=rng.uniform(0, 2, 4) * arr(cfg.ki), tau_max=rng.uniform(0.1, 30, 4),
                             payload_kg=rng.uniform(0, 2), feedforward=bool(rng.integers(2)), qd_alpha=rng.uniform(0.05, 1))
            run.cfg = cfg
            lib.init(arm, run.st)
        q = rng.uniform(-3, 3.5, 4)
        f = frame(lib, arm, q, rng.uniform(-40, 40, 4))
        if rng.random() < 0.1:
            f.position_rad[rng.integers(4)] = specials[rng.integers(len(specials))]
        if rng.random() < 0.1:
            f.torque_raw[rng.integers(4)] = specials[rng.integers(len(specials))]
        if rng.random() < 0.5:
            r = joint_ref(lib, rng.uniform(-4, 4, 4), rng.normal(0, 3, 4), rng.normal(0, 30, 4))
        else:
            r = cart_ref(lib, rng.uniform(-1, 1, 3), rng.normal(0, 0.5, 3))
        if rng.random() < 0.05:
            r.q[1] = np.nan
            r.p[0] = np.inf
        status = run.step(f, r)
        assert status in (OK, E_NONFINITE, E_LIMITS, E_UNREACHABLE)
        tau = arr(run.out.tau)
        assert np.all(np.isfinite(tau)) and np.all(np.abs(tau) <= arr(run.cfg.tau_max) * (1 + 1e-6))
        for name in ("q", "qd", "q_ref", "qd_ref", "tau_sensor", "integral"):
            assert np.all(np.isfinite(arr(getattr(run.out, name)))), name


def test_corrupted_state_is_refused(lib: nctrl.CtrlLib) -> None:
    """A state with the right magic but garbage elsewhere (a memory fault, an uninitialised struct that
    happens to hold the magic): ADE_E_ARG, nothing written; random bytes likewise never reach the law."""
    q = np.array([0.1, 1.0, -0.2, 0.6])
    f, r = frame(lib, "left", q), joint_ref(lib, q)
    run = Run(lib, "left")
    assert run.step(f, r) == OK
    for field, value in (("fault", 7), ("arm", 2), ("primed", 3), ("have_ref", -1), ("cart_prev", 9)):
        st = lib.types["State"].from_buffer_copy(bytes(run.st))
        setattr(st, field, value)
        assert lib.step(st, run.cfg, f, r, run.out) == E_ARG
    for field in ("q", "qd", "q_ref", "qd_ref", "integ"):
        st = lib.types["State"].from_buffer_copy(bytes(run.st))
        getattr(st, field)[1] = float("nan")
        before = bytes(run.out)
        assert lib.step(st, run.cfg, f, r, run.out) == E_ARG and bytes(run.out) == before
    rng = np.random.default_rng(3)
    size = ctypes.sizeof(lib.types["State"])
    for _ in range(500):
        st = lib.types["State"].from_buffer_copy(rng.integers(0, 256, size, dtype=np.uint8).tobytes())
        st.magic = 0x41444543
        status = lib.step(st, run.cfg, f, r, run.out)
        assert status in (OK, E_ARG, E_NONFINITE, E_LIMITS, E_UNREACHABLE)
        if status != E_ARG:
            assert np.all(np.isfinite(arr(run.out.tau))) and np.all(np.abs(arr(run.out.tau)) <= 30.0 + 1e-6)


# ---- builds -----------------------------------------------------------------------------------------

COMPILERS = [c for c in ("gcc", "clang") if shutil.which(c)]
LIBRARY_CALLS = {"ade_sensor_to_q", "ade_sensor_to_torque", "ade_ik", "ade_jacobian", "ade_inverse_dynamics",
                 "ade_mass_matrix"}


@pytest.mark.parametrize("opt", ["-O2", "-Os"])
@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("cc", COMPILERS)
def test_builds_warning_free(cc: str, precision: str, opt: str, tmp_path: Path) -> None:
    obj = tmp_path / "ade_ctrl.o"
    flags = ["-DADE_SINGLE_PRECISION"] if precision == "float" else []
    subprocess.run([cc, opt, *WARNINGS, *flags, "-c", str(GENERATED_C / "ade_ctrl.c"), "-o", str(obj)], check=True,
                   capture_output=True, text=True)
    undefined = set(subprocess.run(["nm", "-u", str(obj)], capture_output=True, text=True, check=True).stdout.split()) - {"U"}
    allowed = LIBRARY_CALLS | ({"sqrtf"} if precision == "float" else {"sqrt"}) | {"memset", "memcpy"}  # freestanding C
    assert undefined <= allowed, sorted(undefined - allowed)


PROGRAM = r"""
#include "ade_arm.h"
#include <math.h>
#include <stdio.h>
int main(void) {
    ade_ctrl_config cfg; ade_ctrl_state st; ade_ctrl_sensors in; ade_ctrl_ref ref; ade_ctrl_output out;
    ade_real q[4] = {(ade_real)0.3, (ade_real)1.0, (ade_real)-0.4, (ade_real)0.9}, T[16];
    int arm, k, i, fails = 0;
    for (arm = 0; arm < 2; ++arm) {
        ade_arm a = (ade_arm)arm;
        fails += ade_ctrl_default_config(a, ADE_CTRL_COMPUTED_TORQUE, &cfg) != ADE_OK;
        fails += ade_ctrl_check_config(a, &cfg) != ADE_OK;
        fails += ade_ctrl_init(a, &st) != ADE_OK;
        fails += ade_where(a, q, T) != ADE_OK;
        ref.kind = ADE_CTRL_REF_CARTESIAN;
        for (i = 0; i < 3; ++i) { ref.p[i] = T[4 * i + 3]; ref.pd[i] = (ade_real)0.01; }
        for (k = 0; k < 20; ++k) {
            fails += ade_q_to_sensor(a, k ? out.q_ref : q, in.position_rad) != ADE_OK;
            for (i = 0; i < 4; ++i) { in.torque_raw[i] = (ade_real)10.0; }
            fails += ade_ctrl_step(&st, &cfg, &in, &ref, &out) != ADE_OK;
        }
        ref.p[0] = (ade_real)5.0;
        fails += ade_ctrl_step(&st, &cfg, &in, &ref, &out) != ADE_E_UNREACHABLE;
        in.position_rad[1] = (ade_real)NAN;
        fails += ade_ctrl_step(&st, &cfg, &in, &ref, &out) != ADE_E_UNREACHABLE;
        fails += ade_ctrl_init(a, &st) != ADE_OK;
        fails += ade_ctrl_step(&st, &cfg, &in, &ref, &out) != ADE_E_NONFINITE;
        cfg.mode = ADE_CTRL_PD; cfg.feedforward = 0;
        fails += ade_ctrl_init(a, &st) != ADE_OK;
        ref.kind = ADE_CTRL_REF_JOINT;
        for (i = 0; i < 4; ++i) { ref.q[i] = q[i]; ref.qd[i] = 0; ref.qdd[i] = 0; }
        fails += ade_q_to_sensor(a, q, in.position_rad) != ADE_OK;
        fails += ade_ctrl_step(&st, &cfg, &in, &ref, &out) != ADE_OK;
        fails += ade_ctrl_step(NULL, &cfg, &in, &ref, &out) != ADE_E_ARG;
    }
    printf("fails=%d\n", fails);
    return fails != 0;
}
"""


@pytest.mark.parametrize("precision", ["double", "float"])
def test_sanitizers(precision: str, tmp_path: Path) -> None:
    from tests.test_c_build import SANITIZE, require_sanitizer_runtime

    cc = "gcc" if shutil.which("gcc") else COMPILERS[0]
    require_sanitizer_runtime(cc, tmp_path)
    (tmp_path / "prog.c").write_text(PROGRAM)
    exe = tmp_path / "prog"
    flags = ["-DADE_SINGLE_PRECISION"] if precision == "float" else []
    units = [str(p) for p in sorted(GENERATED_C.glob("ade_*.c"))]
    subprocess.run([cc, "-O1", "-g", "-std=c99", *SANITIZE, "-fno-sanitize-recover=all", *flags, "-I", str(GENERATED_C),
                    str(tmp_path / "prog.c"), *units, "-o", str(exe), "-lm"], check=True, capture_output=True, text=True)
    done = subprocess.run([str(exe)], capture_output=True, text=True)
    assert done.returncode == 0 and "fails=0" in done.stdout and "runtime error" not in done.stderr, done.stdout + done.stderr


# ---- the M4F: size, stack, instructions per cycle ---------------------------------------------------

#: budgets of the float build (the firmware's): ade_ctrl.o's own .text at -Os, the deepest stack of
#: ade_ctrl_step (static sum along the four units' call graph, and measured on QEMU with libm), and the
#: mean instructions per cycle at -Os (a 168 MHz M4F has 168k cycles per millisecond)
TEXT_BUDGET_OS = 4096
STACK_BUDGET = 1024
CYCLE_BUDGET = {"joint": 5_000, "cartesian": 20_000}


@pytest.fixture(scope="module")
def m4f(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    sys.path.insert(0, str(Path(__file__).resolve().parent / "firmware"))
    from fwtest import require_toolchain

    import ctrl_fw

    require_toolchain()
    out = tmp_path_factory.mktemp("ctrl_fw")
    return {opt: ctrl_fw.build(out, "float", opt) for opt in ("-Os", "-O2")}, ctrl_fw


def test_m4f_size_and_static_stack(m4f) -> None:  # type: ignore[no-untyped-def]
    builds, _ = m4f
    b = builds["-Os"]
    print(f"ade_ctrl.o float -Os: .text {b.ctrl.text} B; stack {b.stack_static} along {b.path['ade_ctrl_step']}")
    assert 0 < b.ctrl.text <= TEXT_BUDGET_OS and (b.ctrl.data, b.ctrl.bss) == (0, 0)
    for opt, bb in builds.items():
        assert not bb.recursion and not bb.ctrl.indirect
        assert all(k == "static" for k in bb.ctrl.stack_kinds.values())
        assert bb.stack_static["ade_ctrl_step"] <= STACK_BUDGET, (opt, bb.stack_static, bb.path["ade_ctrl_step"])
        assert "ade_ik" in bb.path["ade_ctrl_step"] or "ade_inverse_dynamics" in bb.path["ade_ctrl_step"]


def test_m4f_cycles_and_measured_stack(m4f) -> None:  # type: ignore[no-untyped-def]
    builds, ctrl_fw = m4f
    counts, stack = ctrl_fw.cycle_counts(builds["-Os"])
    print(f"float -Os: instructions per cycle {counts}, measured stack {stack} B")
    assert stack <= STACK_BUDGET
    for kind, budget in CYCLE_BUDGET.items():
        assert 100 < counts[kind][0] <= budget, (kind, counts[kind])


# ---- the fuzzer's findings (tests/fuzz/fuzz_ctrl.inc, docs/testing.md) ----------------------------------

def test_velocity_estimate_overflow_latches_a_fault(lib: nctrl.CtrlLib, arm: str) -> None:
    """The smallest positive period_s (ade_ctrl_check_config accepts it): the backward difference of a pose
    that moved overflows. The frame counts as invalid (ADE_E_NONFINITE, the open-loop hold), the state keeps
    finite numbers and the fault latches; it used to store the Inf, and the next cycle refused the state
    (ADE_E_ARG) instead of returning the latched fault."""
    tiny = float(np.nextafter(lib.dtype(0), lib.dtype(1)))
    run = Run(lib, arm, period_s=tiny)
    assert lib.check_config(arm, run.cfg) == OK
    q = np.array([0.1, 1.0, -0.2, 0.6])
    assert run.step(frame(lib, arm, q), joint_ref(lib, q)) == OK
    for k in range(3):
        assert run.step(frame(lib, arm, q + 0.01 * (k + 1)), joint_ref(lib, q)) == E_NONFINITE
        assert run.out.flags & nctrl.FLAGS["holding"] and run.out.flags & nctrl.FLAGS["open_loop"]
        for name in ("tau", "q", "qd", "q_ref", "qd_ref", "tau_sensor", "integral"):
            assert np.all(np.isfinite(arr(getattr(run.out, name)))), name
        assert arr(run.out.q) == pytest.approx(q, abs=1e-6)  # the last valid pose
    lib.init(arm, run.st)
    assert run.step(frame(lib, arm, q + 0.05), joint_ref(lib, q)) == OK


def test_stale_count_beyond_its_saturation_is_refused(lib: nctrl.CtrlLib) -> None:
    """The invalid-frame count saturates at 0xFFFF; a state holding more was not written by the controller
    (0xFFFFFFFF would wrap the velocity estimate's period to 0): ADE_E_ARG, nothing written. It was
    accepted."""
    q = np.array([0.1, 1.0, -0.2, 0.6])
    f, r = frame(lib, "left", q), joint_ref(lib, q)
    run = Run(lib, "left")
    assert run.step(f, r) == OK
    for stale, want in ((0x10000, E_ARG), (0xFFFFFFFF, E_ARG), (0xFFFF, OK)):
        st = lib.types["State"].from_buffer_copy(bytes(run.st))
        st.stale = stale
        before = bytes(run.out)
        assert lib.step(st, run.cfg, f, r, run.out) == want
        if want == E_ARG:
            assert bytes(run.out) == before


def test_law_overflow_reports_the_hold_pose(lib: nctrl.CtrlLib, arm: str) -> None:
    """A valid frame whose law overflows (a huge measured pose inside a huge sensor margin, then a jump: the
    velocity estimate squared passes the range): ADE_E_NONFINITE latches and the cycle reports the hold
    pose, the reference accepted last, at rest, like every later cycle; it used to report the new,
    rejected reference and its velocity."""
    huge = 1e19 if lib.precision == "float" else 1e152
    run = Run(lib, arm, sensor_margin_rad=huge * 10)
    far = np.array([huge, 1.0, -0.2, 0.6])
    ref0 = np.array([0.1, 1.0, -0.2, 0.6])
    assert run.step(frame(lib, arm, far), joint_ref(lib, ref0)) == OK
    accepted = arr(run.out.q_ref)
    for k in range(3):
        assert run.step(frame(lib, arm, ref0), joint_ref(lib, ref0 + 0.1 * (k + 1), qd=(0.5,) * 4)) == E_NONFINITE
        assert run.out.flags & nctrl.FLAGS["holding"]
        assert arr(run.out.q_ref).tolist() == accepted.tolist() and arr(run.out.qd_ref).tolist() == [0.0] * 4
