"""derive.trajectory and `derive move`: joint moves within the limits and synchronised, a straight
tool line that stays on the line and within the velocity/acceleration/torque limits, where a line
fails, the generated engine against Ruckig on the host path, the command's outputs and exit codes
(nothing written on an error), and the examples of docs/trajectories.md as written."""

from __future__ import annotations

import csv
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import derive
from derive.cli import main
from derive.trajectory import PathError, joint_move, line_move, naive_line_duration

pytest.importorskip("ruckig")
pytest.importorskip("toppra")

REPO = Path(__file__).resolve().parents[1]
MODEL = derive.load_model("left")
Q0 = np.array([0.0, -0.3, 0.2, 0.4])
Q1 = np.array([0.9, 0.5, -0.6, 1.1])
START = np.array([0.2, -0.3, 0.1, 0.8])
TARGET = derive.where([-0.3, 0.2, 0.3, 0.5])[:3, 3]


def test_joint_move_limits_goal_synchronised() -> None:
    m = joint_move(Q1, q0=Q0, dt=0.001)
    assert np.allclose(m.q[0], Q0) and np.allclose(m.q[-1], Q1, atol=1e-9) and np.allclose(m.qd[-1], 0, atol=1e-9)
    assert np.isclose(m.t[-1], m.duration) and np.allclose(np.diff(m.t[:-1]), 0.001)
    for name, p in m.peaks().items():
        assert np.all(p <= m.limits[name] * (1 + 1e-6)), name
    # synchronised: every joint is still moving just before the end
    k = int(0.95 * len(m.t))
    assert np.all(np.abs(m.q[k] - Q1) > 1e-6)
    # tau is the inverse dynamics of the samples
    assert np.allclose(m.tau, derive.inverse_dynamics(m.q, m.qd, m.qdd))
    # the generated C engine gives the same move (rest to rest)
    g = joint_move(Q1, q0=Q0, engine="generated")
    assert abs(g.duration - m.duration) < 1e-12 and np.abs(g.q - m.q).max() < 1e-9


def test_joint_move_from_a_moving_state() -> None:
    m = joint_move(Q1, q0=Q0)
    k = len(m.t) // 3
    r = joint_move([0.2, 0.9, 0.3, 0.1], m.q[k], m.qd[k], m.qdd[k])
    g = joint_move([0.2, 0.9, 0.3, 0.1], m.q[k], m.qd[k], m.qdd[k], engine="generated")
    assert abs(r.duration - g.duration) < 1e-9
    assert np.all(g.peaks()["velocity"] <= g.limits["velocity"] * (1 + 1e-9))
    # a target with velocity (Ruckig only)
    t = joint_move(Q1, q0=Q0, qd_goal=[0.1, 0, 0, 0])
    assert np.isclose(t.qd[-1, 0], 0.1)
    with pytest.raises(ValueError, match="at rest"):
        joint_move(Q1, q0=Q0, qd_goal=[0.1, 0, 0, 0], engine="generated")


def test_joint_move_input_errors() -> None:
    with pytest.raises(ValueError, match="joint 4 .* outside its limits"):
        joint_move([0, 0, 0, 3.0], q0=Q0)
    with pytest.raises(ValueError, match="velocity scale"):
        joint_move(Q1, q0=Q0, velocity_scale=0.0)
    with pytest.raises(ValueError, match="beyond its velocity limit"):
        joint_move(Q1, q0=Q0, qd0=[5.0, 0, 0, 0])
    with pytest.raises(ValueError):
        joint_move([np.nan, 0, 0, 0], q0=Q0)
    with pytest.raises(ValueError, match="dt"):
        joint_move(Q1, q0=Q0, dt=0.0)
    slow = joint_move(Q1, q0=Q0, velocity_scale=0.5)
    assert slow.duration > joint_move(Q1, q0=Q0).duration
    assert np.all(slow.peaks()["velocity"] <= 1.0 + 1e-9)


def test_line_move_stays_on_the_line_within_limits() -> None:
    line = line_move(TARGET, q0=START)
    tool = np.array([derive.where(q)[:3, 3] for q in line.q])
    p0 = tool[0]
    u = (TARGET - p0) / np.linalg.norm(TARGET - p0)
    off = np.linalg.norm((tool - p0) - ((tool - p0) @ u)[:, None] * u, axis=1).max()
    assert off < 1e-4 and np.linalg.norm(tool[-1] - TARGET) < 1e-9
    peaks = line.peaks()
    for name in ("velocity", "acceleration", "effort"):
        assert np.all(peaks[name] <= line.limits[name] * (1 + 1e-3)), name
    assert np.all(line.q >= np.array(MODEL.q_min) - 1e-9) and np.all(line.q <= np.array(MODEL.q_max) + 1e-9)
    assert line.duration < naive_line_duration(line)
    # torque limits that bind make the line slower
    weak = line_move(TARGET, q0=START, effort_scale=0.104)
    assert weak.duration > line.duration


def test_line_move_reports_where_it_fails() -> None:
    with pytest.raises(PathError) as e:
        line_move([0.6, 0.0, 0.0], q0=START)
    assert 0 < e.value.s < 1 and "leaves the workspace" in str(e.value)
    with pytest.raises(PathError, match="torque limit"):
        line_move(TARGET, q0=START, effort_scale=0.05)  # gravity alone needs more
    with pytest.raises(ValueError, match="start q0"):
        line_move(TARGET, q0=[0, 0, 0, 2.0])


def _run(args: list[str], capsys) -> tuple[int, str, str]:  # type: ignore[no-untyped-def]
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


def test_move_cli_outputs(tmp_path: Path, capsys) -> None:
    csv_path, png = tmp_path / "m.csv", tmp_path / "m.png"
    code, out, err = _run(["move", "--to-q", *map(str, Q1), "--from-q", *map(str, Q0), "--csv", str(csv_path),
                           "--plot", str(png)], capsys)
    assert code == 0 and "duration" in out and "peak |velocity|" in out, err
    rows = list(csv.reader(csv_path.open()))
    assert rows[0][:2] == ["t_s", "q1_rad"] and len(rows[0]) == 17 and len(rows) > 100
    assert png.stat().st_size > 1000
    code, out, _ = _run(["move", "--to-q", "50", "30", "-30", "60", "--deg", "--json"], capsys)
    d = json.loads(out)
    assert code == 0 and d["angle_unit"] == "deg" and np.allclose(d["q"][-1], [50, 30, -30, 60], atol=1e-6)
    assert d["peaks"]["velocity"][0] <= d["limits"]["velocity"][0] * (1 + 1e-9)
    code, out, _ = _run(["move", "--from-q", *map(str, START), "--to-point", *map(str, TARGET), "--dt", "0.002"], capsys)
    assert code == 0 and "TOPP-RA" in out


@pytest.mark.parametrize("args,code,message", [
    (["--to-q", "0", "0", "0", "3"], 2, "outside its limits"),
    (["--to-q", "0", "0", "0", "0.1", "--velocity-scale", "0"], 2, "velocity scale"),
    (["--to-q", "0", "0", "0", "0.1", "--dt", "0"], 2, "dt must be"),
    (["--to-q", "0", "0", "0", "0.1", "--from-q", "0", "0", "0", "2"], 2, "--from-q"),
    (["--to-point", "0.6", "0", "0", "--from-q", "0.2", "-0.3", "0.1", "0.8"], 1, "NOT reachable along the line"),
])
def test_move_cli_errors_write_nothing(tmp_path: Path, capsys, args: list[str], code: int, message: str) -> None:
    out_csv = tmp_path / "x.csv"
    got, out, err = _run(["move", *args, "--csv", str(out_csv)], capsys)
    assert not out_csv.exists() and got == code
    if code == 2:  # one error line
        assert message in err and len(err.strip().splitlines()) == 1 and out == "", err
    else:  # the negative answer on stdout, no error
        assert message in out and err == "", (out, err)


def test_move_cli_missing_folder(capsys) -> None:
    code, _, err = _run(["move", "--to-q", "0", "0", "0", "0.1", "--csv", "/nonexistent/dir/x.csv"], capsys)
    assert code == 2 and "does not exist" in err


def test_docs_examples_run_as_written(tmp_path: Path) -> None:
    """The Python block of docs/trajectories.md, and its `derive move` lines (in a temporary folder)."""
    text = (REPO / "docs" / "trajectories.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks
    exec(compile(blocks[0], "docs/trajectories.md", "exec"), {})
    shell = re.findall(r"```sh\n(.*?)```", text, flags=re.S)[0]
    for line in shell.strip().splitlines():
        argv = line.split("#")[0].split()
        assert argv[:2] == ["derive", "move"]
        cmd = [sys.executable, "-m", "derive.cli", *argv[1:]]
        if ">" in cmd:
            cmd = cmd[:cmd.index(">")]
        done = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, (line, done.stderr)
