"""Bad input to the Python API: a ValueError that names the argument, never a silent truncation, a
bare TypeError or a long solver run. One test per case of docs/cli.md "Input checks"."""

from __future__ import annotations

import time

import numpy as np
import pytest

import derive
from derive.numeric import inputs

Q = [0.1, -0.2, 0.3, 0.4]
TARGET = [0.3, 0.2, -0.2]

#: Every numeric entry point that takes joint angles, as f(q).
Q_FUNCTIONS = {
    "fk": lambda q: derive.fk(q),
    "where": lambda q: derive.where(q),
    "jacobian": lambda q: derive.jacobian(q),
    "gravity_torque": lambda q: derive.gravity_torque(q),
}


@pytest.mark.parametrize("name", sorted(Q_FUNCTIONS))
def test_complex_joint_angles_are_refused_not_truncated(name):
    with pytest.raises(ValueError, match="q must be real: complex"):
        Q_FUNCTIONS[name](np.array([1 + 1j, 0, 0, 0]))


def test_complex_target_is_refused_by_point():
    with pytest.raises(ValueError, match="target_xyz must be real: complex"):
        derive.point(np.array([0.3 + 0.1j, 0.2, -0.2]))


@pytest.mark.parametrize("bad, what", [(["1", "2", "3", "4"], "text"), ({"a": 1}, "dict"), (None, "NoneType"),
                                       ([True, False, True, True], "booleans"), ([1, None, 2, 3], "real numbers only")])
def test_non_numbers_are_a_value_error_naming_q(bad, what):
    with pytest.raises(ValueError, match=rf"^q must .*{what}"):
        derive.fk(bad)


@pytest.mark.parametrize("payload", [1e308, inputs.MAX_PAYLOAD_KG * 1.01, -1e-9, float("nan"), float("inf")])
def test_payload_out_of_range_is_refused(payload):
    with pytest.raises(ValueError, match="payload_kg must be"):
        derive.gravity_torque(Q, payload_kg=payload)


@pytest.mark.parametrize("payload", [[1.0], None, "1", True, 1 + 0j])
def test_payload_of_the_wrong_type_is_a_value_error(payload):
    with pytest.raises(ValueError, match="payload_kg must be a real number"):
        derive.gravity_torque(Q, payload_kg=payload)


def test_payload_at_the_documented_maximum_is_finite():
    tau = derive.gravity_torque(Q, payload_kg=inputs.MAX_PAYLOAD_KG)
    assert np.all(np.isfinite(tau)) and np.all(np.isfinite(tau.astype(np.float32)))


@pytest.mark.parametrize("tol", [-1, 0.0, float("nan"), "x", None, [1e-8], inputs.np.inf])
def test_ik_tol_is_checked(tol):
    with pytest.raises(ValueError, match="^tol must"):
        derive.solve_ik(TARGET, tol=tol)


def test_reached_target_succeeds_at_the_smallest_accepted_tol():
    """tol may not be set so small that round-off fails a target that is reached (~1e-15 m)."""
    from derive.ik.position import MIN_TOL

    target = derive.where(Q)[:3, 3]  # reachable by construction
    r = derive.solve_ik(target, tol=MIN_TOL)
    assert r.success and r.position_error_m <= MIN_TOL
    with pytest.raises(ValueError, match="tol must be within"):
        derive.solve_ik(target, tol=MIN_TOL / 10)


@pytest.mark.parametrize("station, why", [
    (np.diag([2.0, 2.0, 2.0, 1.0]), "not a rotation"),
    (np.diag([1.0, 1.0, -1.0, 1.0]), "not a rotation"),  # a reflection: det -1
    (np.vstack([np.eye(4)[:3], [0.0, 0.0, 1.0, 1.0]]), "last row"),
    (np.eye(3), "shape"),
])
def test_where_station_must_be_rigid(station, why):
    with pytest.raises(ValueError, match=f"station.*{why}"):
        derive.where(Q, station=station)


def test_where_accepts_a_rigid_station_and_inverts_it():
    c, s = np.cos(0.3), np.sin(0.3)
    station = np.array([[c, -s, 0, 0.1], [s, c, 0, -0.2], [0, 0, 1, 0.05], [0, 0, 0, 1]])
    assert np.allclose(station @ derive.where(Q, station=station), derive.where(Q), atol=1e-12)


def test_absurd_ik_target_is_refused_at_once(capfd):
    start = time.perf_counter()
    with pytest.raises(ValueError, match="beyond 1000 m"):
        derive.solve_ik([1e300, 0.0, 0.0])
    assert time.perf_counter() - start < 0.5  # refused before IPOPT runs (today: 1.8 s of warnings)
    assert "Inf detected" not in capfd.readouterr().err


def test_absurd_target_row_of_a_batch_is_named():
    with pytest.raises(ValueError, match="row 1 of target_xyz"):
        derive.solve_ik(np.array([TARGET, [0.0, -5e3, 0.0]]))


@pytest.mark.parametrize("solution", [True, 1.0, "1", 3, None])
def test_point_solution_must_be_the_integer_1_or_2(solution):
    with pytest.raises(ValueError, match="solution must be one of the integers"):
        derive.point(TARGET, solution=solution)


@pytest.mark.parametrize("solution", [True, 2.0])
def test_point_tool_solution_must_be_an_integer(solution):
    with pytest.raises(ValueError, match="solution must be one of the integers"):
        derive.point_tool(TARGET, solution=solution)


def test_point_accepts_numpy_integers():
    assert np.allclose(derive.point(TARGET, solution=np.int64(2)), derive.point(TARGET, solution=2))


def test_nan_row_of_a_batch_is_named():
    q = np.zeros((5, 4))
    q[3, 1] = np.nan
    with pytest.raises(ValueError, match="row 3 of q contains non-finite"):
        derive.fk(q)


def test_nan_in_a_single_vector_names_the_argument():
    with pytest.raises(ValueError, match="^q contains non-finite"):
        derive.gravity_torque([0.0, np.inf, 0.0, 0.0])


def test_point_tool_roll_must_be_real():
    with pytest.raises(ValueError, match="roll must be a real number"):
        derive.point_tool(TARGET, roll="0")


def test_solve_weights_and_tol_are_checked():
    t = derive.where(Q)
    with pytest.raises(ValueError, match=r"weights\[1\] must be > 0"):
        derive.solve(t, weights=(1.0, 0.0))
    with pytest.raises(ValueError, match="tol must be two numbers"):
        derive.solve(t, tol=1e-8)


def test_ik_layer_takes_a_model_object():
    """A caller holding a model (e.g. from load_model(path=...)) passes it instead of the name."""
    model = derive.load_model("left")
    target = derive.where(Q, model)[:3, 3]
    r = derive.solve_ik(target, arm=model)
    assert r.success and r.arm == "left"
    assert np.allclose(derive.where(r.q)[:3, 3], target, atol=1e-9)
