"""The CLI as a user runs it: `derive workspace` (bounds + plot); `derive all` is covered by test_generated."""

import json

from derive.cli import main


def test_workspace_json_and_plot(tmp_path, capsys):
    png = tmp_path / "ws.png"
    assert main(["workspace", "--json", "--plot", str(png), "--samples", "500"]) == 0
    out = json.loads(capsys.readouterr().out.split("\nplot:")[0])
    assert 0.3 < out["min"]["distance_m"] < out["max"]["distance_m"] < 0.7
    for k in ("min", "max"):  # the optimum is never beaten by the dense grid
        better = out[k]["grid_distance_m"] - out[k]["distance_m"]
        assert (better >= -1e-12) if k == "min" else (better <= 1e-12)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_arm_is_a_usage_error(capsys):
    """main returns the status of a usage error too (argparse's SystemExit does not escape it)."""
    assert main(["workspace", "--arm", "middle"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("derive: error: workspace: argument --arm: invalid choice: 'middle'") and err.count("\n") == 1
