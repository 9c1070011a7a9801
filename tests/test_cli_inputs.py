"""The CLI's contract (docs/cli.md): exit 0 answered, 1 negative answer, 2 usage/input error printed
as one line "derive: error: ..." with no traceback; bad paths checked before computing."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import derive
from derive import cli
from derive.cli import main

Q = [0.1, -0.2, 0.3, 0.4]


def run(argv, capsys):
    """(exit status, stdout, stderr) of ``derive argv`` run in this process."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:  # argparse: --help, --version, usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_line_error(code, err, *fragments):
    assert code == 2, err
    assert err.startswith("derive: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err
    for f in fragments:
        assert f in err, err


@pytest.fixture
def no_compute(monkeypatch):
    """Fail the test if a solver or generator runs (the input must be refused before)."""
    def boom(*a, **k):
        raise AssertionError("computation started before the input was checked")

    from derive.emit import generate
    from derive.ik import position, workspace

    for mod, name in ((workspace, "optimize_bounds"), (workspace, "grid_bounds"), (generate, "generate_all"),
                      (position, "iter_solve_ik")):
        monkeypatch.setattr(mod, name, boom, raising=False)


# ---- files given to ik / solve ----------------------------------------------------------------------

def test_ik_file_missing(capsys, tmp_path, no_compute):
    code, _, err = run(["ik", "--file", tmp_path / "missing.txt"], capsys)
    assert_one_line_error(code, err, "missing.txt: no such file")


def test_ik_file_is_a_directory(capsys, tmp_path, no_compute):
    code, _, err = run(["ik", "--file", tmp_path], capsys)
    assert_one_line_error(code, err, "is a directory")


def test_ik_file_names_file_and_one_based_line(capsys, tmp_path, no_compute):
    f = tmp_path / "targets.txt"
    f.write_text("# x y z\n0.3 0.2 -0.2\n\n0.3 0.2\n")
    code, _, err = run(["ik", "--file", f], capsys)
    assert_one_line_error(code, err, "targets.txt:4: expected 3 numbers, got 2")
    assert "usecols" not in err and "row" not in err


def test_ik_file_non_number_names_the_line(capsys, tmp_path, no_compute):
    f = tmp_path / "targets.txt"
    f.write_text("0.3 0.2 -0.2\n0.3 abc -0.2\n")
    code, _, err = run(["ik", "--file", f], capsys)
    assert_one_line_error(code, err, "targets.txt:2: not a number: 'abc'")


def test_ik_file_empty(capsys, tmp_path, no_compute):
    f = tmp_path / "empty.txt"
    f.write_text("")
    code, _, err = run(["ik", "--file", f], capsys)
    assert_one_line_error(code, err, "empty.txt: no data")
    assert "shape" not in err


def test_ik_positional_and_file_together_are_refused(capsys, tmp_path, no_compute):
    f = tmp_path / "t.txt"
    f.write_text("0.3 0.2 -0.2\n")
    code, _, err = run(["ik", "0.3", "0.2", "-0.2", "--file", f], capsys)
    assert_one_line_error(code, err, "not both")


def test_solve_file_with_unknown_key(capsys, tmp_path):
    f = tmp_path / "pose.json"
    f.write_text(json.dumps({"pose": np.eye(4).tolist()}))
    code, _, err = run(["solve", "--file", f], capsys)
    assert_one_line_error(code, err, "pose.json", "'pose'")


def test_solve_file_truncated_json(capsys, tmp_path):
    f = tmp_path / "pose.json"
    f.write_text('{"T":\n  [[1, 0, 0, 0],\n')
    code, _, err = run(["solve", "--file", f], capsys)
    assert_one_line_error(code, err, "pose.json: invalid JSON at line 3 column 1")
    assert "float64" not in err


def test_solve_positional_and_file_together_are_refused(capsys, tmp_path):
    f = tmp_path / "pose.json"
    f.write_text(json.dumps(np.eye(4).tolist()))
    code, _, err = run(["solve", *np.eye(4).ravel(), "--file", f], capsys)
    assert_one_line_error(code, err, "not both")


def test_solve_non_rigid_pose_is_an_input_error(capsys):
    code, _, err = run(["solve", *np.diag([2, 2, 2, 1]).ravel()], capsys)
    assert_one_line_error(code, err, "T_goal rotation part is not a rotation")


# ---- outputs checked before computing ---------------------------------------------------------------

def test_workspace_plot_folder_missing_is_refused_before_computing(capsys, tmp_path, no_compute):
    code, _, err = run(["workspace", "--plot", tmp_path / "nonexistent" / "x.png"], capsys)
    assert_one_line_error(code, err, "does not exist")


def test_workspace_negative_samples_refused_before_computing(capsys, no_compute):
    code, _, err = run(["workspace", "--samples", "-5"], capsys)
    assert_one_line_error(code, err, "--samples", "positive")


def test_all_out_unwritable(capsys, tmp_path, no_compute):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    code, _, err = run(["all", "--out", blocker / "out"], capsys)
    assert_one_line_error(code, err, "cannot create the output folder")


def test_all_model_goes_to_generate_all_and_leaves_the_readme(monkeypatch, capsys, tmp_path):
    from derive.emit import generate
    from derive.model.parse import DATA_FILE

    calls = []
    monkeypatch.setattr(generate, "generate_all", lambda root, model_path=None: calls.append((root, model_path)) or {})
    monkeypatch.setattr(generate, "sync_readme", lambda root: pytest.fail("README synced for another model"))
    import derive.verify

    monkeypatch.setattr(derive.verify, "summary_line", lambda root: "summary")
    model = tmp_path / "other.toml"
    shutil.copy(DATA_FILE, model)
    code, out, err = run(["all", "--model", model, "--out", tmp_path / "gen"], capsys)
    assert code == 0, err
    assert calls == [(tmp_path / "gen", model)]


def test_model_file_missing_is_an_input_error(capsys, tmp_path):
    code, _, err = run(["fk", *Q, "--model", tmp_path / "nope.toml"], capsys)
    assert_one_line_error(code, err, "nope.toml: no such model file")


# ---- exit status, pipes, parser ---------------------------------------------------------------------

def test_usage_errors_are_one_line_with_exit_2(capsys):
    code, _, err = run(["fk", "1", "2"], capsys)
    assert_one_line_error(code, err, "fk:", "required")


def test_version(capsys):
    code, out, _ = run(["--version"], capsys)
    assert code == 0 and out.strip() == f"derive {derive.__version__}"


def test_help_documents_the_exit_codes(capsys):
    for argv in (["--help"], ["ik", "--help"]):
        code, out, _ = run(argv, capsys)
        assert code == 0
        assert "exit status:" in out and "  1  the answer is negative" in out and "  2  usage or input error" in out


def test_point_usage_names_x_y_z_once(capsys):
    _, out, _ = run(["point", "--help"], capsys)
    usage = out.split("\n\n")[0]
    assert "X Y Z" in usage and "X Y Z X" not in usage


def _result(target, success):
    """An IKResult as the solver would return it (the CLI's exit status depends only on success)."""
    from derive.ik.position import IKResult

    return IKResult(q=np.array(Q), success=success, position_error_m=0.0 if success else 1.5, iterations=3,
                    solve_time_s=0.01, start="rest", target=np.array(target, dtype=float), arm="left",
                    objective=0.1, q_ref=np.zeros(4), starts_tried=1, status="Solve_Succeeded")


def test_unreachable_is_exit_1_and_answered_is_0(monkeypatch, capsys):
    from derive.ik import position

    monkeypatch.setattr(position, "iter_solve_ik",
                        lambda targets, arm, q0=None: (_result(t, t[0] < 1) for t in targets))
    code, out, _ = run(["ik", 0.3, 0.2, -0.2], capsys)
    assert code == 0 and "reached" in out
    code, out, _ = run(["ik", 2, 0, 0], capsys)
    assert code == 1 and "UNREACHABLE (closest configuration)" in out


def test_ik_file_streams_one_line_per_target(monkeypatch, capsys, tmp_path):
    """Each result is printed (and flushed) before the next target is solved."""
    from derive.ik import position

    seen_before_second = []
    r = _result([0.3, 0.2, -0.2], True)

    def fake(targets, arm, q0=None):
        yield r
        seen_before_second.append(capsys.readouterr().out)
        yield r

    monkeypatch.setattr(position, "iter_solve_ik", fake)
    f = tmp_path / "t.txt"
    f.write_text("0.3 0.2 -0.2\n0.3 0.2 -0.1\n")
    code, out, _ = run(["ik", "--file", f, "--json", "--polish"], capsys)  # the solve_ik route streams
    assert code == 0
    first = seen_before_second[0]
    assert first.count("\n") == 1 and first.startswith("[") and json.loads(first[1:])["success"]
    assert out.startswith(",") and out.count("\n") == 2  # the second target, then the closing "]"
    rows = json.loads(first + out)  # the whole output is one JSON list
    assert len(rows) == 2 and all(r["success"] for r in rows)


def test_broken_pipe_exits_quietly():
    """`derive fk ... | head -0`: no traceback, no "Exception ignored", SIGPIPE status."""
    read, write = os.pipe()
    os.close(read)  # the reader is gone before anything is written
    proc = subprocess.run([sys.executable, "-m", "derive.cli", "fk", *map(str, Q)], stdout=write,
                          stderr=subprocess.PIPE, text=True, timeout=120)
    os.close(write)
    assert proc.returncode == cli.EXIT_PIPE, proc.stderr
    assert proc.stderr == ""


# ---- the new subcommands, --deg, --model, point -----------------------------------------------------

@pytest.mark.parametrize("command, expected", [
    ("fk", lambda q, arm: derive.fk(q, arm)),
    ("where", lambda q, arm: derive.where(q, arm)),
    ("jacobian", lambda q, arm: derive.jacobian(q, arm)),
    ("gravity", lambda q, arm: derive.gravity_torque(q, arm, payload_kg=0.25)),
])
def test_eval_commands_match_the_api_in_rad_and_deg(command, expected, capsys):
    extra = ["--payload", "0.25"] if command == "gravity" else []
    code, out, _ = run([command, *Q, "--arm", "right", "--json", *extra], capsys)
    assert code == 0
    rad = json.loads(out)
    assert np.allclose(rad["value"], expected(Q, "right"), atol=1e-12)
    code, out, _ = run([command, *np.degrees(Q), "--arm", "right", "--json", "--deg", *extra], capsys)
    deg = json.loads(out)
    assert deg["angle_unit"] == "deg" and np.allclose(deg["q"], np.degrees(Q))
    assert np.allclose(deg["value"], rad["value"], atol=1e-12)


def test_gravity_payload_out_of_range_is_exit_2(capsys):
    code, _, err = run(["gravity", *Q, "--payload", "1e308"], capsys)
    assert_one_line_error(code, err, "payload_kg must be within")


def test_model_file_gives_the_same_answers_as_the_shipped_one(capsys, tmp_path):
    from derive.model.parse import DATA_FILE

    model = tmp_path / "copy.toml"
    shutil.copy(DATA_FILE, model)
    _, shipped, _ = run(["where", *Q, "--json"], capsys)
    code, loaded, err = run(["where", *Q, "--json", "--model", model], capsys)
    assert code == 0, err
    assert json.loads(loaded)["value"] == json.loads(shipped)["value"]


def test_point_warns_beyond_the_joint_limits(capsys):
    code, out, err = run(["point", "-0.3", "-0.4", "-0.2", "--deg"], capsys)
    assert code == 0
    assert "derive: warning: solution 1: pan = -137.8 deg is beyond the joint limit [-90, 90] deg" in err
    assert "solution 2" not in err  # its pan 64 deg and tilt 68 deg are inside the limits


def test_point_names_the_corrected_atan2_form(capsys):
    code, out, _ = run(["point", "0.3", "0.2", "-0.2"], capsys)
    assert code == 0 and "corrected atan2 form" in out and "nan" not in out


def test_point_on_the_pan_axis_is_a_clear_error(capsys):
    code, _, err = run(["point", "0", "0", "1", "--tool"], capsys)
    assert_one_line_error(code, err, "undefined on the pan axis")


def test_point_deg_output_is_the_rad_output_in_degrees(capsys):
    _, rad, _ = run(["point", "0.3", "0.2", "-0.2", "--json"], capsys)
    _, deg, _ = run(["point", "0.3", "0.2", "-0.2", "--json", "--deg"], capsys)
    r, d = json.loads(rad)["solutions"], json.loads(deg)["solutions"]
    assert all(np.allclose(np.degrees(r[s]), d[s]) for s in ("1", "2"))


def test_ik_deg_q0_in_and_q_out(capsys):
    target = derive.where(Q)[:3, 3]
    code, out, _ = run(["ik", *target, "--json", "--deg", "--q0", *np.degrees(Q)], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["angle_unit"] == "deg" and np.allclose(d["q_ref"], np.degrees(Q))
    assert np.allclose(derive.where(np.radians(d["q"]))[:3, 3], target, atol=1e-9)


def test_non_finite_argument_is_an_input_error(capsys):
    code, _, err = run(["fk", "nan", "0", "0", "0"], capsys)
    assert_one_line_error(code, err, "argument Q1: not a finite number: 'nan'")


# ---- numbers on the command line ----------------------------------------------------------------------

@pytest.mark.parametrize("text, value", [("-2.17e-1", -0.217), ("-0.3", -0.3), ("-.5", -0.5), ("+1", 1.0),
                                         ("1.", 1.0), ("1E-1", 0.1), ("-3", -3.0), (" 2 ", 2.0)])
def test_numbers_in_plain_and_scientific_notation(text, value):
    from derive.numeric.inputs import parse_number

    assert parse_number(text) == value


@pytest.mark.parametrize("text, words", [
    ("-9_0", "not a number"), ("1_000", "not a number"), ("\uff19\uff10", "not a number"), ("\u0663", "not a number"),
    ("0x10", "not a number"), ("1,5", "not a number"), ("", "not a number"), ("e3", "not a number"),
    ("nan", "not a finite number"), ("-Infinity", "not a finite number"), ("1e999", "beyond the range of a double"),
])
def test_what_python_reads_but_a_number_here_is_not(text, words):
    """float() accepts digit separators, Unicode digits, 'nan' and 'inf'; the command line does not."""
    from derive.numeric.inputs import parse_number

    with pytest.raises(ValueError, match=words):
        parse_number(text)


def test_a_negative_number_in_scientific_notation_is_a_value_not_an_option(capsys):
    """argparse alone reads -2.17e-1 as an unknown option (and -0.3 as a number), here both are numbers,
    for positionals and for option values alike."""
    code, out, err = run(["fk", "-2.17e-1", "-1E-1", "-.5", "-0.3", "--json"], capsys)
    assert code == 0, err
    assert json.loads(out)["q"] == [-0.217, -0.1, -0.5, -0.3]
    code, out, err = run(["gravity", *Q, "--payload", "2.5e-1", "--json"], capsys)
    assert code == 0, err
    code, _, err = run(["fk", "-9_0", "0", "0", "0"], capsys)
    assert_one_line_error(code, err, "argument Q1: not a number: '-9_0'")
    code, _, err = run(["fk", "0", "-nan", "0", "0"], capsys)
    assert_one_line_error(code, err, "argument Q2: not a finite number: '-nan'")


def test_numbers_in_files_follow_the_same_syntax(capsys, tmp_path, no_compute):
    f = tmp_path / "t.txt"
    f.write_text("0.2 0.3 -0.3\n0.2 \uff10.3 -0.3\n")
    code, _, err = run(["ik", "--file", f], capsys)
    assert_one_line_error(code, err, "t.txt:2: not a number: '\uff10.3'")


def test_ik_file_target_beyond_1000_m_names_file_and_line(capsys, tmp_path, no_compute):
    f = tmp_path / "t.txt"
    f.write_text("0.2 0.3 -0.3\n\n# far\n1e308 0 0\n")
    code, _, err = run(["ik", "--file", f], capsys)
    assert_one_line_error(code, err, "t.txt:4: target [1e+308, 0.0, 0.0] has a coordinate beyond 1000 m")


def test_text_files_with_a_byte_order_mark_are_read(capsys, tmp_path):
    f = tmp_path / "pose.json"
    f.write_text("\ufeff" + json.dumps(derive.where([0, 0, 0, 0]).tolist()), encoding="utf-8")
    code, out, err = run(["solve", "--file", f, "--json"], capsys)
    assert code == 0, err
    assert json.loads(out)["attainable"]


def test_non_utf8_file_names_the_file(capsys, tmp_path, no_compute):
    f = tmp_path / "t.txt"
    f.write_bytes("0.2 0.3 -0.3\n0.2 0.3 -0.3 # caf\xe9\n".encode("latin-1"))
    code, _, err = run(["ik", "--file", f], capsys)
    assert_one_line_error(code, err, "t.txt:2: not UTF-8 text (byte 0xe9")


def test_output_file_that_is_an_input_is_refused_before_computing(capsys, tmp_path, no_compute):
    from derive.model.parse import DATA_FILE

    model = tmp_path / "m.toml"
    shutil.copy(DATA_FILE, model)
    before = model.read_bytes()
    code, _, err = run(["workspace", "--model", model, "--plot", tmp_path / "." / "m.toml"], capsys)
    assert_one_line_error(code, err, "is the input file")
    assert model.read_bytes() == before


def test_all_checks_the_model_before_creating_the_output_folder(capsys, tmp_path, no_compute):
    code, _, err = run(["all", "--model", tmp_path / "nope.toml", "--out", tmp_path / "gen"], capsys)
    assert_one_line_error(code, err, "nope.toml: no such model file")
    assert not (tmp_path / "gen").exists()


@pytest.mark.parametrize("edit, words", [
    (("mass = 1.19220892", "mass = 1" + "0" * 400), "bodies.shoulder_fixed.mass: an integer of about 401 digits"),
    (("mass = 1.19220892", "mass = 1" + "0" * 5000), "(file): invalid TOML"),
    (("d2 = 0.09471141", "d2 = nan"), "distances.d2: non-finite value nan"),
])
def test_model_file_errors_name_the_file(capsys, tmp_path, edit, words):
    from derive.model.parse import DATA_FILE

    model = tmp_path / "bad.toml"
    model.write_text(DATA_FILE.read_text(encoding="utf-8").replace(*edit, 1), encoding="utf-8")
    for argv in (["fk", *Q], ["ik", "0.2", "0.3", "-0.3"], ["identify", "--plan", "8"]):
        code, _, err = run([*argv, "--model", model], capsys)
        assert_one_line_error(code, err, f"{model}: model data: {words}")


def test_json_output_never_holds_nan_or_infinity(monkeypatch, capsys):
    """A non-finite value reaching the JSON output is a bug (status 3, the traceback kept), never
    'Infinity' on stdout, which JSON readers refuse."""
    from dataclasses import replace

    from derive.ik import position

    monkeypatch.setattr(position, "iter_solve_ik",
                        lambda targets, arm, q0=None: (replace(_result(t, True), objective=float("inf")) for t in targets))
    code, out, err = run(["ik", 0.3, 0.2, -0.2, "--json"], capsys)
    assert code == cli.EXIT_INTERNAL and "Infinity" not in out
    assert "a non-finite number reached the JSON output" in err
