"""Round trip: derive identify -> calibrated.toml -> generated C -> the C gravity equals the calibrated
Python gravity (both arms), and the calibrated file is complete (it loads; only the COMs of the
gravity links and the identified arm's torque offsets differ from the source model).

The C comes from the user's command, `derive all --model calibrated.toml --out DIR`.
"""

import argparse
import json

import numpy as np
import pytest

from derive.calibrate import command
from derive import cli
from derive.model.write import read_raw
from derive.native import cbridge
from derive.numeric.api import gravity_torque
from derive.symbolic import arms, inertia
from derive.model.parse import DATA_FILE
from tests.conftest import random_q


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory):
    out = tmp_path_factory.mktemp("ident")
    path = out / "calibrated.toml"
    args = argparse.Namespace(csv=str(command.EXAMPLE), out=str(path), arm=None, model=None, json=True,
                              plan=None, allow_outside_limits=True)
    assert command.run(args) == 0
    return out, path


@pytest.fixture(scope="module")
def c_library(calibrated):
    out, path = calibrated
    assert cli.main(["all", "--model", str(path), "--out", str(out / "gen")]) == 0
    return cbridge.CLib("double", source_dir=out / "gen" / "c")


def test_c_gravity_equals_calibrated_python_gravity(calibrated, c_library, arm):
    _, path = calibrated
    model = arms.load_model(arm, path)
    q = random_q(arm, 100, seed=31)
    tau_c, st = c_library.gravity(q, arm, 0.3)
    assert np.all(st == 0)
    np.testing.assert_allclose(tau_c, gravity_torque(q, model, 0.3), rtol=1e-12, atol=1e-12)
    assert np.max(np.abs(gravity_torque(q, model) - gravity_torque(q, arm))) > 1e-3  # it did change


def test_calibrated_file_changes_only_identified_quantities(calibrated):
    _, path = calibrated
    new, old = read_raw(path), read_raw(DATA_FILE)
    calibrated_left, shipped_left = arms.load_model("left", path), arms.load_model("left")
    for name in ("pan", "tilt", "roll", "forearm_with_gripper"):
        assert new["bodies"][name].pop("com") is not None and old["bodies"][name].pop("com") is not None
        # the printed numbers may move with the COM (tensors about the frame origin), the tensor about
        # the COM does not
        new["bodies"][name].pop("inertia"), old["bodies"][name].pop("inertia")
        reading = inertia.declared(shipped_left)
        np.testing.assert_allclose(inertia.about_com(calibrated_left.bodies[name], reading),
                                   inertia.about_com(shipped_left.bodies[name], reading), rtol=0, atol=1e-15)
    assert new["sensors"].pop("torque_offset_units")["right"] == old["sensors"].pop("torque_offset_units")["right"]
    assert new == old
    text = path.read_text()
    assert "examples" not in text.splitlines()[0] and "document_readings.csv" in text and "Unchanged:" in text
    assert "bodies.pan.com = " in text and "(unchanged)" in text


def test_json_report_fields(calibrated, capsys):
    args = argparse.Namespace(csv=str(command.EXAMPLE), out=None, arm="left", model=None, json=True,
                              plan=None, allow_outside_limits=True)
    assert command.run(args) == 0
    rep = json.loads(capsys.readouterr().out)
    assert [j["joint"] for j in rep["joints"]] == [1, 2, 3, 4]
    for j in rep["joints"]:
        assert {"rms_before_nm", "rms_after_nm", "offset_nm", "offset_u_nm", "offset_raw", "torque_sign"} <= set(j)
    assert all(rep["joints"][k]["rms_after_nm"] < rep["joints"][k]["rms_before_nm"] for k in range(4))
    for p in rep["base_parameters"]:
        assert {"name", "expression", "fitted", "fitted_u", "cad", "cad_prior_u", "identifiable"} <= set(p)
    assert any("not excited" in w for w in rep["warnings"])
    assert rep["joints"][0]["torque_sign"]["decided_by_data"] is False  # the pan axis carries no gravity
