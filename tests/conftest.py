"""Shared fixtures: random in-limit joint vectors per arm, with a fixed seed."""

import numpy as np
import pytest

import derive

ARMS = ("left", "right")


@pytest.fixture(params=ARMS)
def arm(request) -> str:
    return request.param


def random_q(arm: str, n: int, seed: int = 0) -> np.ndarray:
    """n joint vectors drawn uniformly within the joint limits of ``arm`` (rad)."""
    m = derive.load_model(arm)
    return np.random.default_rng(seed).uniform(m.q_min, m.q_max, (n, 4))


def pytest_terminal_summary(terminalreporter) -> None:  # type: ignore[no-untyped-def]
    """The executions and time of each fuzz harness that ran (tests/test_fuzz.py), one line each; the
    screenshots of the browser tests (tests/test_view.py)."""
    lines, shots = [], []
    for key in ("passed", "failed"):
        for rep in terminalreporter.stats.get(key, []):
            for name, value in getattr(rep, "user_properties", ()):
                if name == "screenshot":
                    shots.append(f"{value}  ({rep.nodeid.split('::')[-1]}, {key})")
                if name == "fuzz_executions" and rep.when == "call":
                    lines.append(f"{rep.nodeid.rsplit('[', 1)[-1].rstrip(']'):<28} {value:>9} executions "
                                 f"{rep.duration:6.1f} s {key}")
    if lines:
        terminalreporter.write_sep("-", "fuzz harnesses")
        for line in sorted(lines):
            terminalreporter.write_line(line)
    if shots:
        terminalreporter.write_sep("-", "view screenshots")
        for line in shots:
            terminalreporter.write_line(line)
