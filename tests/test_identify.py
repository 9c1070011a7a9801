"""derive identify: synthetic recovery (coverage of the stated uncertainty), the calibrated model's
predictions at fresh poses, malformed CSV errors (file and 1-based line), and the example file."""

import dataclasses
import tomllib
from pathlib import Path

import numpy as np
import pytest

from derive.calibrate import command
from derive.symbolic import inertia
from derive.calibrate.calibrated import calibrated_raw, model_from_raw
from derive.calibrate.fit import fit, measured_nm
from derive.calibrate.plan import conditioning, plan_poses
from derive.calibrate.readings import HEADER, format_readings, parse_readings
from derive.model.parse import Body, DATA_FILE
from derive.numeric import sensors
from derive.numeric.api import gravity_torque
from derive.symbolic.arms import load_model
from derive.symbolic.regressor import base_values

SIGMA_NM = 0.05
SEEDS = 30
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "document_readings.csv"


def _true_model(seed: int):
    """CAD perturbed: every gravity link's COM moved by up to 15 mm, torque offsets of a few hundred units."""
    rng = np.random.default_rng(seed)
    m = load_model("left")
    bodies = dict(m.bodies)
    for name in m.gravity_links:
        b = bodies[name]
        bodies[name] = Body(b.name, b.frame, b.mass, tuple(np.add(b.com, rng.uniform(-0.015, 0.015, 3))), b.inertia)
    return dataclasses.replace(m, bodies=bodies, torque_offset_units=tuple(rng.uniform(-400, 400, 4)))


@pytest.fixture(scope="module")
def campaign():
    """A true model, 8 planned poses measured twice, and 30 noisy campaigns made through
    torque_to_sensor_units (noise sigma in N*m)."""
    true = _true_model(7)
    cad = load_model("left")
    q = np.repeat(plan_poses(cad, 8), 2, axis=0)
    tau = gravity_torque(q, true)
    raws = [sensors.torque_to_sensor_units(tau + np.random.default_rng(100 + s).normal(0, SIGMA_NM, tau.shape), true)
            for s in range(SEEDS)]
    return true, cad, q, raws


def test_recovery_coverage(campaign):
    """|fitted - true| <= 1.96 u for about 95 % of (seed, parameter) pairs, base parameters and offsets."""
    true, cad, q, raws = campaign
    truth = np.concatenate([base_values(true), np.array(true.torque_nm_per_unit) * np.array(true.torque_sign)
                            * np.array(true.torque_offset_units)])
    z, sig = [], []
    for raw in raws:
        f = fit(cad, q, measured_nm(cad, raw))
        assert not f.warnings and f.rank == len(truth)
        z.append((f.x - truth) / f.uncertainty)
        sig.append(f.sigma_nm)
    inside = np.mean(np.abs(np.array(z)) <= 1.96)
    assert 0.89 <= inside <= 0.995, inside
    assert abs(np.median(sig) / SIGMA_NM - 1) < 0.15


def test_calibrated_model_predicts_fresh_poses(campaign):
    true, cad, q, raws = campaign
    f = fit(cad, q, measured_nm(cad, raws[0]))
    calibrated = model_from_raw(calibrated_raw(cad, f), "left")
    fresh = np.random.default_rng(5).uniform(np.array(cad.q_min) + 0.2, np.array(cad.q_max) - 0.2, (50, 4))
    err = gravity_torque(fresh, calibrated) - gravity_torque(fresh, true)
    assert np.max(np.abs(err)) <= 3 * SIGMA_NM
    np.testing.assert_allclose(calibrated.torque_offset_units, true.torque_offset_units, atol=3 * SIGMA_NM / 0.000546185)
    reading = inertia.declared(cad)
    for name in cad.gravity_links:  # only the COMs changed; the masses and inertias about the COM are the CAD ones
        assert calibrated.bodies[name].mass == cad.bodies[name].mass
        np.testing.assert_allclose(inertia.about_com(calibrated.bodies[name], reading),
                                   inertia.about_com(cad.bodies[name], reading), rtol=0, atol=1e-15)


def test_plan_beats_the_documents_poses():
    cad = load_model("left")
    plan = conditioning(cad, plan_poses(cad, 6))
    doc = conditioning(cad, np.radians(command.DOCUMENT_POSES_DEG))
    assert plan["rank"] == plan["unknowns"] and doc["rank"] < doc["unknowns"]
    poses = plan_poses(cad, 6)
    assert np.all(poses[:, 1:] >= np.array(cad.q_min)[1:] + np.radians(9.99))
    assert np.all(poses[:, 1:] <= np.array(cad.q_max)[1:] - np.radians(9.99))
    with pytest.raises(ValueError, match="at least"):
        plan_poses(cad, 2)


# ----------------------------------------------------------------------------- CSV errors
MODELS = {a: load_model(a) for a in ("left", "right")}
GOOD = ",".join(HEADER) + "\nleft,0,-45,10,20,1,2,3,4\n"


@pytest.mark.parametrize("text, line, words", [
    ("", None, "empty file"),
    (",".join(HEADER) + "\n", None, "no readings"),
    ("arm,q1_deg,q2_deg,q3_deg,q4_deg,m1_raw,m2_raw,m3_raw\nleft,0,0,0,0,1,2,3\n", 1, "missing column(s) m4_raw"),
    (GOOD + "left,0,abc,0,0,1,2,3,4\n", 3, "q2_deg: not a number"),
    (GOOD + "left,0,0,0,0,1,2,x,4\n", 3, "m3_raw: not a number"),
    (GOOD + "\nmiddle,0,0,0,0,1,2,3,4\n", 4, "unknown arm"),
    (GOOD + "left,0,0,0,-80,1,2,3,4\n", 3, "outside the joint limits"),
    (GOOD + "left,0,0,0,0,1,2,3\n", 3, "expected 9 cells"),
])
def test_malformed_csv_names_file_and_line(text, line, words):
    """A problem of one line names it (FILE:LINE:); a problem of the whole file names the file only."""
    with pytest.raises(ValueError) as exc:
        parse_readings(text, "campaign.csv", MODELS)
    assert str(exc.value).startswith(f"campaign.csv:{line}: " if line else "campaign.csv: ") and words in str(exc.value)


def test_command_exit_status_2_on_bad_csv(tmp_path, capsys):
    from derive.cli import main

    bad = tmp_path / "bad.csv"
    bad.write_text(GOOD + "left,0,0,0,0,1,2,nan,4\n")
    assert main(["identify", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err == f"derive: error: {bad}:3: m3_raw: not a finite number: 'nan'\n"


def test_missing_cells_and_format_round_trip():
    r = parse_readings(GOOD + "left,0,-90,0,0,,5,,7\n", "x.csv", MODELS)
    assert np.isnan(r.raw[1, 0]) and np.isnan(r.raw[1, 2]) and r.count == 6 and r.lines == (2, 3)
    again = parse_readings(format_readings("left", r.q, r.raw), "y.csv", MODELS)
    np.testing.assert_array_equal(again.q, r.q)
    np.testing.assert_array_equal(again.raw, r.raw)


def test_example_file_is_the_documents_table():
    """examples/document_readings.csv holds the measured table of document.toml, '???' as empty."""
    doc = tomllib.loads((DATA_FILE.parent / "document.toml").read_text(encoding="utf-8"))["items"]
    rows = np.array([[np.nan if v == "???" else float(v) for v in r] for r in doc["gravity.table.measured"]["rows"]])
    with pytest.raises(ValueError, match="outside the joint limits"):  # theta4 = -80 deg < -43 deg (p. 5)
        parse_readings(EXAMPLE.read_text(), str(EXAMPLE), MODELS)
    r = parse_readings(EXAMPLE.read_text(), str(EXAMPLE), MODELS, check_limits=False)
    np.testing.assert_array_equal(np.degrees(r.q), rows[:, :4])
    np.testing.assert_array_equal(r.raw, rows[:, 4:])


def test_right_arm_calibration_goes_through_the_mirror():
    """Right-arm readings of a true right arm (the mirror of a perturbed left arm): the calibrated file
    stores left-arm values whose mirror predicts the true right arm's torques (noise-free readings)."""
    from derive.symbolic.mirror import mirror_model

    true_left = _true_model(11)
    true_right = mirror_model(true_left, dataclasses.replace(load_model("right"), torque_offset_units=(50.0, -20.0, 10.0, 5.0)))
    cad = load_model("right")
    q = plan_poses(cad, 6)
    raw = sensors.torque_to_sensor_units(gravity_torque(q, true_right), true_right)
    f = fit(cad, q, measured_nm(cad, raw))
    calibrated = model_from_raw(calibrated_raw(cad, f), "right")
    fresh = np.random.default_rng(6).uniform(np.array(cad.q_min) + 0.2, np.array(cad.q_max) - 0.2, (30, 4))
    np.testing.assert_allclose(gravity_torque(fresh, calibrated), gravity_torque(fresh, true_right), atol=2e-3)
    np.testing.assert_allclose(calibrated.torque_offset_units, true_right.torque_offset_units, atol=2.0)


# ----------------------------------------------------------------------------- the command's contract
def _identify(argv, capsys):
    from derive.cli import main

    try:
        code = main(["identify", *map(str, argv)])
    except SystemExit as exc:  # argparse
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def _campaign_csv(tmp_path, poses=8, name="r.csv"):
    cad = load_model("left")
    q = plan_poses(cad, poses)
    raw = sensors.torque_to_sensor_units(gravity_torque(q, cad) + np.random.default_rng(3).normal(0, 0.05, (poses, 4)), cad)
    path = tmp_path / name
    path.write_text(format_readings("left", q, raw))
    return path


@pytest.mark.parametrize("rows, words", [
    (["left,0,-45,10,20,,,,4"], "1 reading(s) at 1 pose(s) excite 1 of the 10 unknowns"),
    (["left,0,-45,10,20,1,2,3,4"], "4 reading(s) at 1 pose(s) excite 4 of the 10 unknowns"),
])
def test_under_determined_campaign_is_refused_and_nothing_written(tmp_path, capsys, rows, words):
    """No residual degree of freedom: no noise level, hence no uncertainty, comes from the data. An
    input error (status 2): the readings cannot answer the question, more of them are needed."""
    csv = tmp_path / "r.csv"
    csv.write_text(",".join(HEADER) + "\n" + "\n".join(rows) + "\n")
    code, out, err = _identify([csv, "--out", tmp_path / "o.toml"], capsys)
    assert code == 2 and out == ""
    assert err == f"derive: error: {csv}: under-determined: {words} and leave no residual to estimate the noise; " \
                  "nothing is identified (more readings are needed; derive identify --plan N proposes poses)\n"
    assert not (tmp_path / "o.toml").exists()


def test_partly_determined_campaign_reports_what_it_can(tmp_path, capsys):
    """One pose read 20 times: rank 4 of 10, 76 residual degrees of freedom. Reported with status 0,
    strict JSON, every value finite, the unexcited directions named in the warnings."""
    import json

    csv = tmp_path / "r.csv"
    csv.write_text(",".join(HEADER) + "\n" + "left,0,-80,0,-13,53,-17763,-399,-5056\n" * 20)
    code, out, err = _identify([csv, "--json"], capsys)
    assert code == 0 and err == ""
    rep = json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} in the JSON report"))
    assert rep["rank"] == 4 and rep["dof"] == 76
    assert all(p["fitted_u"] is not None for p in rep["base_parameters"])
    assert sum("not excited" in w for w in rep["warnings"]) == 6


def test_out_that_is_an_input_is_refused(tmp_path, capsys):
    csv = _campaign_csv(tmp_path)
    before = csv.read_bytes()
    for out in (csv, tmp_path / "sub" / ".." / "r.csv"):
        (tmp_path / "sub").mkdir(exist_ok=True)
        code, _, err = _identify([csv, "--out", out], capsys)
        assert code == 2 and err.startswith(f"derive: error: --out {out}: is the input file") and err.count("\n") == 1
    model = tmp_path / "m.toml"
    model.write_bytes(DATA_FILE.read_bytes())
    code, _, err = _identify([csv, "--model", model, "--out", model], capsys)
    assert code == 2 and "is the input file" in err
    assert csv.read_bytes() == before and model.read_bytes() == DATA_FILE.read_bytes()


def test_out_is_written_whole_with_the_usual_mode(tmp_path, capsys):
    import os
    import stat

    csv = _campaign_csv(tmp_path)
    code, out, err = _identify([csv, "--out", tmp_path / "o.toml"], capsys)
    assert code == 0, err
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE((tmp_path / "o.toml").stat().st_mode) == 0o666 & ~umask
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o.toml", "r.csv"]  # no temporary file left
    assert load_model("left", tmp_path / "o.toml").arm == "left"


@pytest.mark.parametrize("text, message", [
    (None, "nofile.csv: no such file"),
    (b"\xef\xbb\xbf" + (",".join(HEADER) + "\nleft,0,0,0,0,1,2,3,x\n").encode(), "r.csv:2: m4_raw: not a number: 'x'"),
    ((",".join(HEADER) + "\nleft,0,0,0,0,1,2,3,4\n# caf\xe9\n").encode("latin-1"), "r.csv:3: not UTF-8 text (byte 0xe9"),
    (",".join(HEADER) + "\nleft,0,0,0,0,1,2,3," + "4" * 200000 + "\n", "r.csv:2: malformed CSV: a cell longer than 131072 characters"),
    (",".join(HEADER) + '\n"left\n\n",0,0,0,0,1,2,3,4\nleft,0,0,0,0,1,2,3,x\n', "r.csv:5: m4_raw: not a number: 'x'"),
    (",".join(HEADER) + '\nleft,0,0,0,0,1,2,"3\n\n",4\nleft,0,0,0,0,1,2,3,x\n', "r.csv:2: m3_raw: not a number: '3\\n\\n'"),
    (",".join(HEADER) + '\nleft,0,0,0,0,1,2,3,"4\n', "r.csv:2: malformed CSV: unexpected end of data"),
    (",".join(HEADER) + "\nleft,0,1e308,0,0,1,2,3,4\n", "r.csv:2: q2_deg = 1e+308 is beyond one turn"),
    (",".join(HEADER) + "\nleft,0,0,0,0,1e308,2,3,4\n", "r.csv:2: m1_raw = 1e+308 units is 8.6e+304 N*m"),
    (",".join(HEADER) + "\nleft,0,0,0,0,1,2,3,-9_0\n", "r.csv:2: m4_raw: not a number: '-9_0'"),
    (",".join(HEADER) + "\nleft,0,\uff10,0,0,1,2,3,4\n", "r.csv:2: q2_deg: not a number: '\uff10'"),
])
def test_csv_errors_name_the_file_and_a_real_line(tmp_path, capsys, text, message):
    """A missing file has no line; a BOM is no part of the header; a record of several lines (a quoted
    cell holding line breaks) counts all its lines, and is reported at the line where it starts;
    --allow-outside-limits still stops at one turn."""
    path = tmp_path / ("nofile.csv" if text is None else "r.csv")
    if text is not None:
        path.write_bytes(text if isinstance(text, bytes) else text.encode())
    code, out, err = _identify([path, "--allow-outside-limits"], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1, err
    assert err.startswith(f"derive: error: {tmp_path}/{message}"), err


def test_plan_bounds(capsys):
    code, _, err = _identify(["--plan", "1000000000"], capsys)
    assert code == 2 and "--plan 1000000000: at most 1000 poses per plan" in err
    code, _, err = _identify(["--plan", "1_0"], capsys)
    assert code == 2 and "not an integer: '1_0'" in err


def test_out_through_a_link_or_to_a_stream(tmp_path, capfd):
    """--out as a symbolic link writes its target and keeps the link; --out /dev/stdout writes the
    model to standard output (it is not replaced by a file)."""
    from derive.cli import main

    csv = _campaign_csv(tmp_path)
    target = tmp_path / "real.toml"
    target.write_text("old\n")
    link = tmp_path / "link.toml"
    link.symlink_to(target)
    assert main(["identify", str(csv), "--out", str(link)]) == 0
    assert link.is_symlink() and target.read_text().startswith("#")
    capfd.readouterr()
    assert main(["identify", str(csv), "--out", "/dev/stdout"]) == 0
    out = capfd.readouterr().out
    assert 'schema = "ade-arm-model/1"' in out and "calibrated model: /dev/stdout" in out


def test_semicolon_csv_gets_a_hint(tmp_path, capsys):
    csv = tmp_path / "r.csv"
    csv.write_text(";".join(HEADER) + "\nleft;0;0;0;0;1;2;3;4\n")
    code, _, err = _identify([csv], capsys)
    assert code == 2 and "r.csv:1: bad header" in err and "separated by commas" in err
