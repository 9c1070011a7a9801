"""The command line's help with common slips and its dynamics commands (docs/cli.md): the dynamics
from the command line equal the Python API's, typos get the nearest command or option, angles typed
in degrees without --deg get a warning, an unreachable target states the reach shell, and the
output prints no negative zero and no rad -> deg round-off."""

from __future__ import annotations

import json

import numpy as np
import pytest

import derive
from derive.cli import main

Q = [0.1, -0.2, 0.3, 0.4]
QD = [0.3, -0.2, 0.1, 0.4]
QDD = [1.0, -2.0, 0.5, 0.3]
TAU = [0.2, 3.0, -0.1, 1.0]


def run(argv, capsys):
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def one_error_line(code, err):
    assert code == 2, err
    assert err.startswith("derive: error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    return err


# ---- dynamics -----------------------------------------------------------------------------------------

DYNAMICS = [
    ("inverse-dynamics", {"qd": QD, "qdd": QDD}, lambda q, s, arm, p: derive.inverse_dynamics(q, s["qd"], s["qdd"], arm, p)),
    ("mass-matrix", {}, lambda q, s, arm, p: derive.mass_matrix(q, arm, p)),
    ("bias", {"qd": QD}, lambda q, s, arm, p: derive.bias(q, s["qd"], arm, p)),
    ("forward-dynamics", {"qd": QD, "tau": TAU}, lambda q, s, arm, p: derive.forward_dynamics(q, s["qd"], s["tau"], arm, p)),
]


@pytest.mark.parametrize("command, state, api", DYNAMICS, ids=[d[0] for d in DYNAMICS])
def test_dynamics_commands_equal_the_api(command, state, api, capsys):
    flags = [w for n, v in state.items() for w in (f"--{n}", *v)]
    code, out, err = run([command, *Q, *flags, "--arm", "right", "--payload", "0.25", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    np.testing.assert_allclose(d["value"], api(Q, state, "right", 0.25), rtol=1e-12, atol=1e-12)
    assert d["payload_kg"] == 0.25 and d["q"] == Q and all(d[n] == v for n, v in state.items())
    assert d["units"]["q"] == "rad" and d["units"]["value"] == {"inverse-dynamics": "N*m", "mass-matrix": "kg*m^2",
                                                                "bias": "N*m", "forward-dynamics": "rad/s^2"}[command]


@pytest.mark.parametrize("command, state, api", DYNAMICS, ids=[d[0] for d in DYNAMICS])
def test_dynamics_deg_reads_angles_and_their_rates_in_degrees(command, state, api, capsys):
    """With --deg: q in deg, qd in deg/s, qdd in deg/s^2 (tau stays N*m); forward dynamics answers in deg/s^2."""
    deg_state = {n: (v if n == "tau" else list(np.degrees(v))) for n, v in state.items()}
    flags = [w for n, v in deg_state.items() for w in (f"--{n}", *v)]
    code, out, err = run([command, *np.degrees(Q), *flags, "--deg", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    want = api(Q, state, "left", 0.0)
    if command == "forward-dynamics":
        want = np.degrees(want)
        assert d["units"]["value"] == "deg/s^2"
    np.testing.assert_allclose(d["value"], want, rtol=1e-9, atol=1e-9)
    assert d["angle_unit"] == "deg" and d["units"].get("qd", "deg/s") == "deg/s"


def test_dynamics_text_output_names_inputs_and_units(capsys):
    code, out, _ = run(["inverse-dynamics", *Q, "--qd", *QD, "--qdd", *QDD], capsys)
    assert code == 0
    lines = out.splitlines()
    assert "M(q) qdd + C(q, qd) qd + g(q), N*m" in lines[0]
    assert lines[2].startswith("  qd = [") and lines[2].endswith("rad/s")
    assert lines[3].startswith("  qdd = [") and lines[3].endswith("rad/s^2")
    tau = derive.inverse_dynamics(Q, QD, QDD)
    assert lines[4] == "  tau = [" + ", ".join(f"{v: .9f}" for v in tau) + "] N*m"


def test_forward_dynamics_inverts_inverse_dynamics_from_the_command_line(capsys):
    _, out, _ = run(["inverse-dynamics", *Q, "--qd", *QD, "--qdd", *QDD, "--json"], capsys)
    tau = json.loads(out)["value"]
    _, out, _ = run(["forward-dynamics", *Q, "--qd", *QD, "--tau", *tau, "--json"], capsys)
    np.testing.assert_allclose(json.loads(out)["value"], QDD, atol=1e-9)


def test_dynamics_inputs_are_required_and_bounded(capsys):
    code, _, err = run(["forward-dynamics", *Q, "--tau", *TAU], capsys)
    assert "the following arguments are required: --qd" in one_error_line(code, err)
    code, _, err = run(["bias", *Q, "--qd", "1e308", 0, 0, 0], capsys)
    assert "qd has a value beyond 1000 rad/s" in one_error_line(code, err)
    with pytest.raises(ValueError, match="row 1 of tau has a value beyond 10000 N\\*m"):
        derive.forward_dynamics([Q, Q], [QD, QD], [TAU, [1e5, 0, 0, 0]])


# ---- typos ----------------------------------------------------------------------------------------------

@pytest.mark.parametrize("argv, words", [
    (["wher", *Q], "unknown command 'wher', did you mean 'where'?"),
    (["mass-matirx", *Q], "did you mean 'mass-matrix'?"),
    (["fk", *Q, "--jsn"], "fk: unrecognized argument: --jsn; did you mean --json?"),
    (["gravity", *Q, "--payloda", "0.2"], "unrecognized arguments: --payloda 0.2; did you mean --payload?"),
    (["fk", *Q, "--jsn", "--dge"], "did you mean --json (for --jsn), --deg (for --dge)?"),
    (["--verison"], "unrecognized argument: --verison; did you mean --version?"),
    (["fk", *Q, "--arm", "lef"], "argument --arm: invalid choice: 'lef', did you mean 'left'?"),
    (["ik", "--fiel", "t.txt"], "did you mean --file?"),
    (["wher", "--jsn"], "unknown command 'wher', did you mean 'where'?"),
])
def test_typos_suggest_the_nearest_name_on_one_line(argv, words, capsys):
    code, _, err = run(argv, capsys)
    assert words in one_error_line(code, err)


def test_abbreviations_argparse_accepts_are_still_accepted(capsys):
    code, out, _ = run(["--ver"], capsys)
    assert code == 0 and out.startswith("derive ")
    code, out, _ = run(["fk", *Q, "--js"], capsys)
    assert code == 0 and json.loads(out)["command"] == "fk"


def test_no_suggestion_when_nothing_is_near(capsys):
    code, _, err = run(["nosuch"], capsys)
    err = one_error_line(code, err)
    assert "did you mean" not in err and "unknown command 'nosuch' (commands: all, export, fk," in err
    code, _, err = run(["fk", *Q, "--zzzzzz"], capsys)
    assert "did you mean" not in one_error_line(code, err)


# ---- degrees without --deg --------------------------------------------------------------------------------

def test_degrees_without_deg_warn_and_suggest_deg(capsys):
    code, out, err = run(["where", 10, -60, 20, 45], capsys)
    assert code == 0 and out.startswith("where: 4x4 transform")
    assert err == ("derive: warning: Q1..Q4 = [10, -60, 20, 45] read in rad: q1 = 10 rad is outside its joint limits "
                   "[-1.571, 1.571] rad; read in degrees, every angle is within the limits: add --deg if these are degrees\n")


@pytest.mark.parametrize("argv", [
    ["fk", 0.1, -0.2, 0.3, 0.4],                     # in the limits as rad
    ["fk", 10, -60, 20, 45, "--deg"],                # degrees, said so
    ["fk", 10, -600, 20, 45],                        # outside the limits either way: no --deg would help
    ["gravity", 0.1, -0.2, 0.3, 0.4, "--payload", "0.2"],
])
def test_no_degrees_warning_otherwise(argv, capsys):
    code, _, err = run(argv, capsys)
    assert code == 0 and "--deg" not in err


@pytest.mark.parametrize("argv, label", [
    (["ik", 0.3, 0.3, -0.3, "--q0", 10, -60, 20, 45], "--q0 = [10, -60, 20, 45]"),
    (["inverse-dynamics", 10, -60, 20, 45, "--qd", *QD, "--qdd", *QDD], "Q1..Q4 = [10, -60, 20, 45]"),
    (["mass-matrix", 10, -60, 20, 45], "Q1..Q4 = [10, -60, 20, 45]"),
    (["jacobian", 10, -60, 20, 45], "Q1..Q4 = [10, -60, 20, 45]"),
])
def test_every_command_taking_joint_angles_warns(argv, label, capsys):
    code, _, err = run(argv, capsys)
    assert code in (0, 1) and f"derive: warning: {label} read in rad" in err and "add --deg" in err


def test_degrees_warning_joins_a_following_error_line(capsys):
    """An input error after the warning's cause: still one line, the hint kept in it."""
    code, _, err = run(["point", 0.3, 0.2, -0.1, "--tool", "--elbow", 30], capsys)
    err = one_error_line(code, err)
    assert "elbow must be within" in err and "(note: --elbow = 30 read in rad: q4 = 30 rad is outside" in err


# ---- unreachable targets: the reach shell -------------------------------------------------------------------

def test_unreachable_beyond_the_shell_states_it(capsys):
    code, out, _ = run(["ik", 2, 0, 0], capsys)
    assert code == 1
    assert out.rstrip().endswith("; the target is 2.0000 m from the base origin, beyond the reach shell (0.407 to 0.603 m)")


def test_unreachable_in_the_hole_and_within_the_shell(capsys):
    code, out, _ = run(["ik", 0.1, 0.1, -0.1], capsys)
    assert code == 1 and "the target is 0.1732 m from the base origin, inside the reach shell's hole (0.407 to 0.603 m)" in out
    code, out, _ = run(["ik", 0.3, -0.25, 0.35], capsys)  # 0.524 m: a distance reached, not that direction
    assert code == 1 and "0.5244 m from the base origin, within the reach shell (0.407 to 0.603 m): out of reach for the joint limits" in out


def test_unreachable_json_has_the_shell_and_the_distance(capsys, tmp_path):
    f = tmp_path / "t.txt"
    f.write_text("0.3 0.3 -0.3\n0 0 2\n")
    code, out, _ = run(["ik", "--file", f, "--json"], capsys)
    assert code == 1
    reached, far = json.loads(out)
    assert "reach_shell_m" not in reached and "target_distance_m" not in reached
    assert far["target_distance_m"] == 2.0
    assert far["reach_shell_m"] == pytest.approx({"min": 0.406651408, "max": 0.603074415}, abs=1e-9)


def test_reach_shell_of_another_model_is_computed(tmp_path, capsys):
    from derive.model.parse import DATA_FILE

    path = tmp_path / "longer.toml"
    path.write_text(DATA_FILE.read_text(encoding="utf-8").replace("d3 = 0.31623 ", "d3 = 0.33623 ", 1), encoding="utf-8")
    from derive.ik.reach import reach_shell

    shell = reach_shell(derive.load_model("left", path))
    assert shell.max_m == pytest.approx(reach_shell("left").max_m + 0.02, abs=2e-3)
    assert shell.max_m > reach_shell("left").max_m + 0.015


# ---- cosmetic -------------------------------------------------------------------------------------------------

def test_degrees_echo_as_given(capsys):
    """np.degrees(np.radians(-60)) is -59.99999999999999: the echo rounds the round-off away."""
    code, out, _ = run(["fk", -60, 0, 0, 0, "--deg", "--json"], capsys)
    assert json.loads(out)["q"] == [-60.0, 0.0, 0.0, 0.0]
    code, out, _ = run(["ik", 0.3, 0.3, -0.3, "--deg", "--q0", -60, 10, 0, 20, "--json"], capsys)
    assert json.loads(out)["q_ref"] == [-60.0, 10.0, 0.0, 20.0]


def test_no_negative_zero_in_the_output(capsys):
    code, out, _ = run(["fk", -60, 0, 0, 0, "--deg"], capsys)
    assert code == 0 and "-0.000000000" not in out and " 0.000000000" in out
    code, out, _ = run(["fk", -60, 0, 0, 0, "--deg", "--json"], capsys)
    assert "-0.0," not in out and "-0.0\n" not in out
    code, out, _ = run(["where", 0, 0, 0, 0], capsys)
    assert "-0.000000000" not in out


def test_identify_plan_prints_the_condition_number_at_3_digits(capsys):
    code, out, _ = run(["identify", "--plan", "8", "--arm", "left"], capsys)
    assert code == 0 and "rank 10/10, condition 2.41\n" in out


def test_calibrated_file_never_says_was_minus_zero(tmp_path, capsys):
    from derive.native.resources import examples_dir

    out = tmp_path / "c.toml"
    code, _, err = run(["identify", examples_dir() / "document_readings.csv", "--allow-outside-limits", "--out", out], capsys)
    assert code == 0, err
    text = out.read_text(encoding="utf-8")
    assert "(was 0)" in text and "(was -0)" not in text and "= -0 " not in text
    from derive.model.parse import DATA_FILE
    from derive.model.write import read_raw

    new, old = read_raw(out)["bodies"], read_raw(DATA_FILE)["bodies"]
    unmoved = [n for n in old if new[n]["com"] == old[n]["com"]]
    assert "pan" in unmoved and all(new[n]["inertia"] == old[n]["inertia"] for n in unmoved)  # no round-off added


# ---- the pip user's path ------------------------------------------------------------------------------------

def test_point_names_a_report_that_exists(capsys, tmp_path, monkeypatch):
    """The erratum's report is named where this installation has it (not a checkout's path)."""
    import re
    from pathlib import Path

    monkeypatch.chdir(tmp_path)
    code, out, _ = run(["point", 0.3, 0.2, -0.2], capsys)
    assert code == 0
    path = re.search(r"erratum pointing\.solution1/2 of (\S+verification\.md)\)", out).group(1)
    assert Path(path).is_file()


def test_identify_outside_the_limits_says_when_allow_outside_limits_applies(capsys, tmp_path):
    from derive.native.resources import examples_dir

    code, _, err = run(["identify", examples_dir() / "document_readings.csv", "--out", tmp_path / "c.toml"], capsys)
    err = one_error_line(code, err)
    assert "document_readings.csv:4: q4_deg = -80 is outside the joint limits [-43, 80] deg; if the arm was really " \
           "measured there" in err and "add --allow-outside-limits, which accepts angles within one turn" in err
    assert not (tmp_path / "c.toml").exists()
    csv = tmp_path / "r.csv"
    csv.write_text("arm,q1_deg,q2_deg,q3_deg,q4_deg,m1_raw,m2_raw,m3_raw,m4_raw\nleft,0,400,0,0,1,2,3,4\n")
    code, _, err = run(["identify", csv], capsys)
    assert "--allow-outside-limits would not accept it either" in one_error_line(code, err)


# ---- derive where --json | derive solve --file - --------------------------------------------------------------

def test_solve_reads_what_where_json_writes(capsys, tmp_path):
    q = [0.3, -0.2, 0.5, 0.7]
    _, out, _ = run(["where", *q, "--json", "--arm", "right"], capsys)
    f = tmp_path / "pose.json"
    f.write_text(out)
    code, out, err = run(["solve", "--file", f, "--arm", "right", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["attainable"] and np.allclose(derive.where(d["q"], "right"), derive.where(q, "right"), atol=1e-9)
    code, _, err = run(["solve", "--file", f], capsys)  # the default arm is the left one
    assert "the pose is of the right arm (derive where --arm right); this solve is for the left arm: add --arm right" \
        in one_error_line(code, err)
    _, out, _ = run(["fk", *q, "--json"], capsys)
    f.write_text(out)
    code, _, err = run(["solve", "--file", f], capsys)
    assert "this is the output of derive fk (frame 4)" in one_error_line(code, err)


def test_where_json_piped_into_solve_and_targets_from_stdin():
    import subprocess
    import sys

    cli = [sys.executable, "-m", "derive.cli"]
    where = subprocess.run([*cli, "where", "0.3", "-0.2", "0.5", "0.7", "--json"], capture_output=True, text=True, timeout=120)
    solve = subprocess.run([*cli, "solve", "--file", "-"], input=where.stdout, capture_output=True, text=True, timeout=120)
    assert solve.returncode == 0 and solve.stdout.startswith("SOLVE (left arm): attainable"), solve.stderr
    ik = subprocess.run([*cli, "ik", "--file", "-"], input="0.3 0.3 -0.3\n2 0 0\n", capture_output=True, text=True, timeout=120)
    assert ik.returncode == 1 and ik.stdout.count("\n") == 2 and "beyond the reach shell" in ik.stdout
    bad = subprocess.run([*cli, "ik", "--file", "-"], input="0.3 0.3\n", capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stderr == "derive: error: <stdin>:1: expected 3 numbers, got 2\n"


# ---- derive all: its stages as it goes ------------------------------------------------------------------------

@pytest.fixture
def quick_generators(monkeypatch, capsys):
    """derive all with stand-in generators (one file each) that record what was printed before they ran."""
    from derive.emit import generate
    import derive.verify

    seen = {}

    def fake(name):
        def gen(root, path):
            seen[name] = capsys.readouterr().out
            f = root / f"{name}.txt"
            f.write_text(name)
            return [f]
        return gen

    monkeypatch.setattr(generate, "generators", lambda: [(n, fake(n)) for n in ("verification", "c", "python", "urdf", "ros")])
    monkeypatch.setattr(generate, "sync_readme", lambda root: pytest.fail("README synced for an --out DIR"))
    monkeypatch.setattr(generate, "write_notebooks", lambda **k: pytest.fail("notebooks executed for an --out DIR"))
    monkeypatch.setattr(derive.verify, "summary_line", lambda root: "verification: (summary)")
    return seen


def test_all_shows_each_stage_as_it_goes_and_what_it_skipped(quick_generators, capsys, tmp_path):
    import re

    code, out, err = run(["all", "--out", tmp_path / "gen"], capsys)
    assert code == 0, err
    out = "".join(quick_generators.values()) + out
    lines = out.splitlines()
    assert re.fullmatch(r"derive all: the shipped model \(model\.toml, sha256 [0-9a-f]{12}\.\.\.\) -> .*gen", lines[0])
    assert re.fullmatch(r"  model        both arms loaded and checked in \d+\.\d s", lines[1])
    for line, name in zip(lines[2:7], ("verification", "c", "python", "urdf", "ros")):
        assert re.fullmatch(rf"  {name:<13}1 file\(s\) in \d+\.\d s", line), line
    assert quick_generators["c"].endswith(" s\n  c            ")  # the stage's name is shown before it runs
    assert lines[7].startswith("  README/docs  skipped: synced only with the checkout's own generated/ (this run: --out ")
    assert lines[8].startswith("  notebooks    skipped: executed only for the checkout's own generated/ (this run: --out ")
    assert lines[9] == "verification: (summary)" and re.fullmatch(r"derive all: done in \d+\.\d s", lines[10])


def test_all_says_why_it_skips_for_a_model_file_and_no_notebooks(quick_generators, capsys, tmp_path):
    from derive.model.parse import DATA_FILE

    model = tmp_path / "mine.toml"
    model.write_bytes(DATA_FILE.read_bytes())
    code, out, _ = run(["all", "--model", model, "--out", tmp_path / "gen"], capsys)
    assert code == 0 and f"derive all: model file {model} (sha256 " in "".join(quick_generators.values()) + out
    assert f"  notebooks    skipped: they are of the shipped model (this run: --model {model})" in out
    code, out, _ = run(["all", "--out", tmp_path / "gen", "--no-notebooks"], capsys)
    assert code == 0 and "  notebooks    skipped: not executed (--no-notebooks)" in out


def test_all_into_the_checkouts_generated_syncs_and_shows_each_notebook(quick_generators, monkeypatch, capsys, tmp_path):
    from pathlib import Path

    from derive.emit import generate
    from derive.native import resources

    (tmp_path / "generated").mkdir()
    monkeypatch.setattr(resources, "repo_root", lambda: tmp_path)
    monkeypatch.setattr(resources, "default_out", lambda: tmp_path / "generated")
    monkeypatch.setattr(generate, "sync_readme", lambda root: True)

    def notebooks(progress):
        progress(Path("gravity.ipynb"), True, 12.34)
        progress(Path("ik.ipynb"), False, 0.01)
        return [Path("gravity.ipynb"), Path("ik.ipynb")]

    monkeypatch.setattr(generate, "write_notebooks", notebooks)
    code, out, err = run(["all"], capsys)
    assert code == 0, err
    assert "  README/docs  generated blocks updated\n" in out
    assert ("  notebooks    executing those whose inputs changed:\n    gravity.ipynb           executed in 12.3 s\n"
            "    ik.ipynb                unchanged (inputs as when executed)\n"
            "  notebooks    1 executed, 1 unchanged\n") in out
