"""The generated C sensor conversions (ade_sensors.c): exact inverses, equal to derive.numeric.sensors,
on random readings and on the inputs of the MCU test vectors (tests/firmware/gen_vectors.py), and the
library's status contract (NULL / unknown arm -> ADE_E_ARG, NaN/Inf or overflow -> ADE_E_NONFINITE,
outputs untouched)."""

import ctypes
import sys
from pathlib import Path

import numpy as np
import pytest

from derive.native import cbridge
from derive.numeric import sensors
from derive.symbolic.arms import load_model

sys.path.insert(0, str(Path(__file__).resolve().parent / "firmware"))
import gen_vectors  # noqa: E402

ARM_ID = {"left": 0, "right": 1}
FUNCS = ("ade_sensor_to_q", "ade_q_to_sensor", "ade_sensor_to_torque", "ade_torque_to_sensor")
PY = {"ade_sensor_to_q": sensors.joint_from_sensor, "ade_q_to_sensor": sensors.sensor_from_joint,
      "ade_sensor_to_torque": sensors.holding_torque_from_sensor_units,
      "ade_torque_to_sensor": sensors.torque_to_sensor_units}
INVERSE = {"ade_sensor_to_q": "ade_q_to_sensor", "ade_sensor_to_torque": "ade_torque_to_sensor"}


@pytest.fixture(scope="module", params=["double", "float"])
def lib(request) -> cbridge.CLib:
    return cbridge.CLib(request.param)


def call(lib: cbridge.CLib, name: str, arm: int, x: np.ndarray, fill: float = np.nan) -> tuple[np.ndarray, np.ndarray]:
    """Row by row: (outputs (N, 4), statuses (N,))."""
    fn = getattr(lib._lib, name)
    fn.argtypes = [ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p]
    x = np.ascontiguousarray(np.atleast_2d(x), dtype=lib.dtype)
    out = np.full(x.shape, fill, dtype=lib.dtype)
    st = np.array([fn(arm, x[i].ctypes.data, out[i].ctypes.data) for i in range(len(x))])
    return out, st


def vectors(arm: str) -> dict[str, np.ndarray]:
    """The MCU vectors' joint inputs, and readings/torques of the same size (float32-representable)."""
    rng = np.random.default_rng(gen_vectors.SEED)
    q = gen_vectors.inside(arm, gen_vectors.N_RANDOM_Q, rng)
    return {"ade_sensor_to_q": q, "ade_q_to_sensor": q,
            "ade_sensor_to_torque": gen_vectors.f32(rng.uniform(-20000, 20000, q.shape)),
            "ade_torque_to_sensor": gen_vectors.f32(rng.normal(0, 8, q.shape))}


def _tol(lib: cbridge.CLib) -> float:
    return 4 * float(np.finfo(lib.dtype).eps)


@pytest.mark.parametrize("name", FUNCS)
def test_c_equals_python(lib, arm, name):
    x = vectors(arm)[name]
    out, st = call(lib, name, ARM_ID[arm], x)
    assert np.all(st == 0)
    expected = PY[name](x.astype(np.float64), arm)
    np.testing.assert_allclose(out, expected, rtol=_tol(lib), atol=_tol(lib) * np.max(np.abs(expected)))
    if lib.precision == "double":
        np.testing.assert_array_equal(out, expected)  # same operations in the same order


@pytest.mark.parametrize("name", INVERSE)
def test_c_pairs_are_inverses(lib, arm, name):
    x = vectors(arm)[name]
    y, st1 = call(lib, name, ARM_ID[arm], x)
    back, st2 = call(lib, INVERSE[name], ARM_ID[arm], y)
    assert np.all(st1 == 0) and np.all(st2 == 0)
    np.testing.assert_allclose(back, x, rtol=_tol(lib), atol=_tol(lib) * np.max(np.abs(x)))


@pytest.mark.parametrize("name", FUNCS)
def test_status_contract(lib, name):
    fn = getattr(lib._lib, name)
    fn.argtypes = [ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p]
    good = np.zeros(4, dtype=lib.dtype)
    out = np.full(4, 7.0, dtype=lib.dtype)
    assert fn(2, good.ctypes.data, out.ctypes.data) == 1  # unknown arm: ADE_E_ARG
    assert fn(0, None, out.ctypes.data) == 1 and fn(0, good.ctypes.data, None) == 1
    for bad in (np.nan, np.inf):
        x = good.copy()
        x[2] = bad
        assert fn(0, x.ctypes.data, out.ctypes.data) == 2  # ADE_E_NONFINITE
    assert np.all(out == 7.0)  # untouched on every error


def test_overflow_is_nonfinite(lib):
    """A torque so large that raw = tau / (N*m per unit) overflows: ADE_E_NONFINITE, output untouched."""
    big = np.full((1, 4), np.finfo(lib.dtype).max / 2, dtype=lib.dtype)
    out, st = call(lib, "ade_torque_to_sensor", 0, big, fill=7.0)
    assert st[0] == 2 and np.all(out == 7.0)


def test_generated_constants_are_the_model_data(arm):
    """The C tables carry the model's numbers: a reading of offset + 1 unit gives sign * scale."""
    m = load_model(arm)
    lib = cbridge.CLib("double")
    out, _ = call(lib, "ade_sensor_to_torque", ARM_ID[arm], np.array(m.torque_offset_units) + 1.0)
    np.testing.assert_allclose(out[0], np.array(m.torque_sign) * np.array(m.torque_nm_per_unit), rtol=1e-12)


def test_offsets_of_another_model_file_reach_the_c(tmp_path):
    """The shipped offsets are all 0, so a sign error on an offset in the template would not show on
    the shipped C: a model file with non-zero position and torque offsets, its C generated and compiled
    (double), agrees with derive.numeric.sensors for that model on every conversion."""
    import derive
    from derive.emit.codegen import write_c

    text = (Path(derive.__file__).parent / "model" / "data" / "model.toml").read_text(encoding="utf-8")
    changed = text.replace("position_offset.left = [0.0, 0.0, 0.0, 0.0]", "position_offset.left = [0.01, -0.02, 0.03, -0.04]")
    changed = changed.replace("position_offset.right = [0.0, 0.0, 0.0, 0.0]", "position_offset.right = [-0.05, 0.06, -0.07, 0.08]")
    changed = changed.replace("torque_offset_units.left = [0.0, 0.0, 0.0, 0.0]", "torque_offset_units.left = [12.0, -7.0, 3.0, -5.0]")
    changed = changed.replace("torque_offset_units.right = [0.0, 0.0, 0.0, 0.0]", "torque_offset_units.right = [-9.0, 4.0, 8.0, -2.0]")
    assert changed.count("0.0, 0.0, 0.0, 0.0]") == text.count("0.0, 0.0, 0.0, 0.0]") - 4
    path = tmp_path / "offsets.toml"
    path.write_text(changed, encoding="utf-8")
    write_c(tmp_path / "out", path)
    lib = cbridge.CLib("double", source_dir=tmp_path / "out" / "c")
    for arm in ("left", "right"):
        model = load_model(arm, path)
        assert any(model.position_offset) and any(model.torque_offset_units)
        for name in FUNCS:
            x = vectors(arm)[name]
            out, st = call(lib, name, ARM_ID[arm], x)
            assert np.all(st == 0)
            expected = PY[name](x.astype(np.float64), model)
            np.testing.assert_allclose(out, expected, rtol=_tol(lib), atol=_tol(lib) * np.max(np.abs(expected)))
