"""Software in the loop (derive.sim, `derive sim`): MuJoCo at 1 kHz driven by the compiled-in C controller.

The done-when figures: hold <= 1 mrad with the feed-forward, and without it the sag the feed-forward removes
(kp^-1 M^-1 g, computed independently from the NumPy dynamics); line: 20 cm in 2 s, tool error <= 2 mm,
0 limit violations, 0 faults; payload-step: back within 1 mrad <= 0.5 s after an unannounced 0.35 kg, no
saturation, the integral within its bound; both: the right arm's trajectory = the mirrored left's <= 1e-9 rad.
Also: the C loop (MuJoCo's control callback) and the Python loop give identical traces; two runs give
identical JSON; the record format; bad input exits 2 with one line; without MuJoCo the message names the
extra."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tests.mujoco_support import mujoco  # noqa: F401  (skips without the sim extra; fails in CI)

import derive
from derive.numeric import dynamics as nd
from derive.sim import scenarios as sc
from derive.sim.parser import SCENARIOS
from derive.sim.report import RECORD_FORMAT, record, summary
from derive.sim.run import Settings, simulate

ROOT = Path(__file__).resolve().parents[1]
DERIVE = [sys.executable, "-m", "derive.cli"]


@pytest.fixture(scope="module")
def runs() -> dict[tuple[str, str], object]:
    """Each scenario once per arm choice (cached for the tests of this module)."""
    cache: dict[tuple[str, str], object] = {}

    def get(scenario: str, arm: str = "left", **kw: object):  # type: ignore[no-untyped-def]
        key = (scenario, arm, tuple(sorted(kw.items())))
        if key not in cache:
            cache[key] = simulate(scenario, arm, Settings(**kw))  # type: ignore[arg-type]
        return cache[key]

    return get  # type: ignore[return-value]


def test_parser_lists_the_scenarios() -> None:
    assert SCENARIOS == sc.SCENARIOS


@pytest.mark.parametrize("arm", ["left", "right"])
def test_hold(runs, arm: str) -> None:  # type: ignore[no-untyped-def]
    """<= 1 mrad with the feed-forward; without it the steady state sags by kp^-1 M(q)^-1 g(q) (computed
    torque without the bias: M (kp e) = g at rest), within 10 %, far above 1 mrad."""
    r = runs("hold", arm)
    f = r.figures[arm]
    assert f["steady_state_joint_error_rad"] <= 1e-3 and f["max_joint_error_rad"] <= 1e-3
    assert f["faults"] == 0 and f["limit_violations"] == 0 and f["saturated_cycles"] == 0
    off = r.without_feedforward
    assert off is not None and not off.configs[arm].feedforward
    tr = off.trace.arms[arm]
    q_end = tr.q[-1]
    kp = np.array(list(off.configs[arm].kp))
    sag = np.linalg.solve(nd.mass_matrix(q_end, arm), derive.gravity_torque(q_end, arm, r.payload_kg)) / kp
    e_end = tr.out["q_ref"][-1] - q_end
    assert np.abs(e_end - sag).max() <= 0.1 * np.abs(sag).max()
    assert off.figures[arm]["steady_state_joint_error_rad"] >= 10 * max(f["steady_state_joint_error_rad"], 1e-3)


@pytest.mark.parametrize("arm", ["left", "right"])
def test_line(runs, arm: str) -> None:  # type: ignore[no-untyped-def]
    r = runs("line", arm)
    f = r.figures[arm]
    p = r.plans[arm].p
    assert np.linalg.norm(p[-1] - p[0]) == pytest.approx(sc.LINE_LENGTH_M, abs=1e-12)
    assert np.abs(np.diff(p, 2, axis=0)).max() < 1e-6  # smooth: no jump in velocity (min-jerk, 1 ms steps)
    assert f["max_tool_error_m"] <= 2e-3 and f["limit_violations"] == 0 and f["faults"] == 0
    assert f["saturated_cycles"] == 0


@pytest.mark.parametrize("arm", ["left", "right"])
def test_payload_step(runs, arm: str) -> None:  # type: ignore[no-untyped-def]
    """The controller is not told (payload 0 in its configuration); the integral action brings the error back
    within 1 mrad in <= 0.5 s, with no torque saturated and the integral term inside its bound."""
    r = runs("payload-step", arm)
    f = r.figures[arm]
    assert r.configs[arm].payload_kg == 0.0 and r.payload_kg == 0.35
    assert f["max_joint_error_after_step_rad"] > 2e-3  # the step is felt
    assert f["recovery_s"] is not None and f["recovery_s"] <= 0.5
    assert f["saturated_cycles"] == 0 and f["faults"] == 0 and f["limit_violations"] == 0
    assert all(m < b for m, b in zip(f["max_integral"], f["integral_bound"]))
    assert all(t < lim for t, lim in zip(f["max_torque_nm"], f["torque_limit_nm"]))


def test_both_arms_mirror(runs) -> None:  # type: ignore[no-untyped-def]
    r = runs("both")
    assert r.arms == ("left", "right")
    assert r.extra["mirror_error_rad"] <= 1e-9
    for a in r.arms:
        assert r.figures[a]["max_tool_error_m"] <= 2e-3 and r.figures[a]["faults"] == 0


@pytest.mark.parametrize("scenario", ["line", "payload-step"])
def test_float_controller_meets_the_figures(runs, scenario: str) -> None:  # type: ignore[no-untyped-def]
    """The firmware's precision: the compiled-in float library in the same loop."""
    f = runs(scenario, precision="float").figures["left"]
    if scenario == "line":
        assert f["max_tool_error_m"] <= 2e-3 and f["faults"] == 0 and f["limit_violations"] == 0
    else:
        assert f["recovery_s"] is not None and f["recovery_s"] <= 0.5


def test_pd_mode_meets_the_figures(runs) -> None:  # type: ignore[no-untyped-def]
    assert runs("line", mode="pd").figures["left"]["max_tool_error_m"] <= 2e-3
    f = runs("payload-step", mode="pd").figures["left"]
    assert f["recovery_s"] is not None and f["recovery_s"] <= 0.5


@pytest.mark.parametrize("scenario", ["line", "payload-step", "both"])
def test_c_loop_equals_python_loop(runs, scenario: str) -> None:  # type: ignore[no-untyped-def]
    """The cycle in MuJoCo's control callback (batch.c) and the Python loop (derive.sim.loop.run, the
    one an emulated firmware plugs into) give bit-identical trajectories, torques, statuses and outputs."""
    c, py = runs(scenario), runs(scenario, loop="python")
    for a in c.arms:
        ta, tb = c.trace.arms[a], py.trace.arms[a]
        for name in ("q", "qd", "tool", "tau", "status"):
            assert np.array_equal(getattr(ta, name), getattr(tb, name)), (a, name)
        assert np.array_equal(ta.out, tb.out)


def _cli(*args: str, env: dict | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([*DERIVE, "sim", *args], capture_output=True, text=True, cwd=ROOT, env=env, timeout=600)


def test_two_runs_give_identical_json() -> None:
    a, b = _cli("payload-step", "--json", "--no-timing"), _cli("payload-step", "--json", "--no-timing")
    assert a.returncode == 0 and a.stdout == b.stdout and a.stderr == ""
    assert "timing" not in json.loads(a.stdout)
    c = json.loads(_cli("payload-step", "--json").stdout)
    assert c.pop("timing")["real_time_factor"] > 0
    assert c == json.loads(a.stdout)


def test_json_has_the_figures(runs) -> None:  # type: ignore[no-untyped-def]
    s = summary(runs("hold"), timing=False)
    f = s["figures"]["left"]
    for key in ("max_joint_error_rad", "steady_state_joint_error_rad", "max_tool_error_m", "max_torque_nm",
                "limit_violations", "faults"):
        assert key in f
    assert len(f["max_torque_nm"]) == 4 and "without_feedforward" in s
    json.dumps(s, allow_nan=False)


def test_record(runs, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    """The record format (docs/sim.md): every array one row per sample, the tool reference, the events."""
    r = runs("payload-step", "both")
    rec = json.loads(json.dumps(record(r)))
    n = rec["samples"]
    assert rec["format"] == RECORD_FORMAT and rec["mjcf"] == "ade_arms.xml" and len(rec["t_s"]) == n == len(r.trace.t)
    assert sorted(rec["events"], key=lambda e: (e["t_s"], e["arm"])) == [
        {"t_s": 0.0, "arm": "left", "payload_kg": 0.0}, {"t_s": 0.0, "arm": "right", "payload_kg": 0.0},
        {"t_s": 1.0, "arm": "left", "payload_kg": 0.35}, {"t_s": 1.0, "arm": "right", "payload_kg": 0.35}]
    for a in ("left", "right"):
        arm = rec["arms"][a]
        assert arm["joints"] == ["pan", "tilt", "roll", "elbow"] and arm["reference"] == "joint"
        for key, width in (("q_rad", 4), ("q_ref_rad", 4), ("tool_m", 3), ("tool_ref_m", 3), ("tau_nm", 4)):
            assert np.shape(arm[key]) == (n, width), key
        assert len(arm["status"]) == n
        np.testing.assert_allclose(arm["q_rad"], r.trace.arms[a].q, atol=1e-9)
        tool_world = np.array(arm["tool_m"]) + arm["base_m"]
        np.testing.assert_allclose(tool_world, derive.where(np.array(arm["q_rad"]), a)[:, :3, 3] + arm["base_m"], atol=1e-8)
    assert rec["arms"]["left"]["base_m"] == [0.0, 0.15, 0.0] and rec["arms"]["right"]["base_m"] == [0.0, -0.15, 0.0]


def test_cli_writes_plot_and_record(tmp_path: Path) -> None:
    png, rec = tmp_path / "line.png", tmp_path / "line.json"
    done = _cli("line", "--arm", "right", "--plot", str(png), "--record", str(rec))
    assert done.returncode == 0, done.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads(rec.read_text())
    assert data["scenario"] == "line" and list(data["arms"]) == ["right"] and data["arms"]["right"]["reference"] == "cartesian"
    assert "right:" in done.stdout and "x real time" in done.stdout


@pytest.mark.parametrize("args,message", [
    (["walk"], "invalid choice: 'walk'"),
    (["hold", "--payload", "-0.1"], "--payload must be a mass in [0, 1000] kg"),
    (["hold", "--payload", "2000"], "--payload must be a mass in [0, 1000] kg"),
    (["hold", "--payload", "nan"], "--payload"),
    (["hold", "--kp", "-1"], "--kp: gains must be >= 0"),
    (["hold", "--kd", "inf"], "argument --kd: not a finite number"),
    (["line", "--ki", "1", "2"], "--ki: give one value"),
    (["line", "--kp", "10", "--kd", "0.1", "--ki", "500"], "not stable"),
    (["line", "--kd", "5000"], "too fast for the 1000 Hz loop"),
    (["hold", "--arm", "middle"], "invalid choice: 'middle'"),
    (["hold", "--plot", "/nonexistent/dir/x.png"], "does not exist"),
    (["hold", "--model", "/nonexistent/model.toml"], "no such model file"),
])
def test_bad_input_exits_2_with_one_line(args: list[str], message: str) -> None:
    done = _cli(*args)
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("derive: error: ") and message in lines[0], done.stderr


def test_without_mujoco_the_message_names_the_extra(tmp_path: Path) -> None:
    fake = tmp_path / "mujoco"
    fake.mkdir()
    (fake / "__init__.py").write_text("raise ImportError('No module named mujoco (test stand-in)')\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(tmp_path), os.environ.get("PYTHONPATH")]))}
    done = _cli("hold", env=env)
    assert done.returncode == 2 and "derive-ade[sim]" in done.stderr and len(done.stderr.strip().splitlines()) == 1


def test_model_file(tmp_path: Path) -> None:
    """--model: the MJCF and the controller are generated from the file (here the shipped data with a heavier
    forearm): the plant and the controller agree, so hold stays exact."""
    text = (ROOT / "derive" / "model" / "data" / "model.toml").read_text(encoding="utf-8")
    text = text.replace("mass = 1.75776037", "mass = 1.85776037")
    path = tmp_path / "heavier.toml"
    path.write_text(text, encoding="utf-8")
    r = simulate("hold", "left", Settings(model_path=str(path)))
    assert r.figures["left"]["steady_state_joint_error_rad"] <= 1e-6
    assert r.plans["left"].n == 2000 and r.figures["left"]["max_torque_nm"][1] > simulate("hold").figures["left"]["max_torque_nm"][1]


def test_c_loop_holds_the_last_reference_past_the_table() -> None:
    """More cycles than references (run_native's n is the caller's): the C callback holds the table's last
    reference, as the Python loop and the controller do (min(cycle, last)), so both traces stay
    bit-identical; the line's first 200 references end while the tool still moves."""
    from derive.native import ctrl as nctrl
    from derive.sim import run as sr
    from derive.sim.loop import run, run_native
    from derive.sim.plant import Plant

    lib = sr._library("double", None)
    traces = []
    for loop in (run_native, run):
        plant = Plant(("left",), None)
        plan = sc.resized(sc.plan("line", 0.0, plant.dt, lambda q: sr._where(lib, "left", q)), 200)
        cfg = sr.configure(lib, "left", sr.Settings(), plan)
        c = nctrl.Controller(lib, "left", cfg)
        c.set_references(sr._references(lib, plan))
        plant.reset({"left": plan.q0})
        traces.append(loop(plant, {"left": c}, 400, []).arms["left"])
    ta, tb = traces
    assert np.abs(np.diff(ta.q[150:200], axis=0)).max() > 0  # still moving when the table ends
    for name in ("q", "qd", "tau", "status"):
        assert np.array_equal(getattr(ta, name), getattr(tb, name)), name
