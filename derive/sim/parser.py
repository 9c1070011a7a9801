"""The `derive sim` command line: its arguments only. The work (derive.sim.command) is imported when the
command runs, so that building the CLI parser costs no MuJoCo or NumPy for the other commands."""

from __future__ import annotations

import argparse
from typing import Any

SCENARIOS = ("hold", "line", "payload-step", "both")  # derive.sim.scenarios.SCENARIOS (checked by the tests)


def _number(text: str) -> float:
    """argparse type of a numeric value: a finite number in plain decimal or scientific notation (the
    syntax of every other command, derive.numeric.inputs.parse_number)."""
    from derive.numeric.inputs import parse_number

    try:
        return parse_number(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _run(args: argparse.Namespace) -> int:
    from derive.sim.command import run

    return run(args)


def add_parser(subparsers: Any, **kwargs: Any) -> argparse.ArgumentParser:
    """Register ``sim`` on an argparse subparsers object (``kwargs``: more add_parser arguments, e.g. the
    epilog)."""
    text = ("closed loop in simulation: MuJoCo (the generated MJCF) at 1 kHz driven by the generated C controller "
            "(ade_ctrl_step, compiled into the package); scenarios hold, line, payload-step, both (docs/sim.md)")
    kwargs.setdefault("formatter_class", argparse.RawDescriptionHelpFormatter)
    p = subparsers.add_parser("sim", help=text, description=text, **kwargs)
    p.add_argument("scenario", choices=SCENARIOS, metavar="SCENARIO", help=f"one of: {', '.join(SCENARIOS)}")
    p.add_argument("--arm", choices=("left", "right", "both"), default="left",
                   help="arm(s) to simulate; the right arm runs the mirror image of the left's scenario (default: "
                        "left; the scenario 'both' always runs both)")
    p.add_argument("--payload", type=_number, metavar="KG",
                   help="payload at the tool origin, kg >= 0 (default: 0.35 for hold and payload-step, 0 for line and "
                        "both; payload-step: the step the controller is not told of)")
    p.add_argument("--mode", choices=("computed-torque", "pd"), default="computed-torque",
                   help="control law (default computed-torque; docs/sim.md)")
    for name, unit in (("kp", "1/s^2 (pd: N*m/rad)"), ("kd", "1/s (pd: N*m*s/rad)"), ("ki", "1/s^3 (pd: N*m/(rad*s))")):
        default = "the controller's" + ("; hold: 0, no integral action" if name == "ki" else "")
        p.add_argument(f"--{name}", type=_number, nargs="+", metavar="K",
                       help=f"{name}, one value for every joint or four, >= 0, {unit} (default: {default})")
    p.add_argument("--no-feedforward", action="store_true", help="turn the model feed-forward off")
    p.add_argument("--precision", choices=("double", "float"), default=None,
                   help="the compiled-in library to run (float: the firmware's precision; default double, "
                        "float with --pil)")
    p.add_argument("--pil", action="store_true",
                   help="firmware in the loop: the controller's firmware image (examples/firmware/pil, float) on an "
                        "emulated Cortex-M4F (QEMU mps2-an386, -icount) in lockstep over its Ethernet controller; needs "
                        "a checkout, arm-none-eabi-gcc with newlib and qemu-system-arm (docs/pil.md)")
    p.add_argument("--fw-opt", choices=("Os", "O2"), default=None,
                   help="with --pil: the image's optimisation, -Os (default) or -O2")
    p.add_argument("--fw-link", choices=("eth", "uart"), default=None,
                   help="with --pil: the board's device for the frames, eth (default: a packet per frame) or uart "
                        "(UART0, the same bytes, slower)")
    p.add_argument("--cycles", type=int, metavar="N",
                   help="run N control cycles (10 to 100000): the scenario cut short, or held at its last reference")
    p.add_argument("--model", metavar="FILE", help="model file instead of the shipped one (the MJCF and the C "
                   "controller are generated from it, and the C built now: needs a C compiler)")
    p.add_argument("--json", action="store_true", help="the figures as JSON")
    p.add_argument("--no-timing", action="store_true",
                   help="leave the wall-clock figures (real-time factor) out, so that two runs print the same bytes")
    p.add_argument("--plot", metavar="FILE.png", help="write joint errors, torques and the tool path (PNG)")
    p.add_argument("--record", metavar="FILE.json", help="write the run as a joint trajectory (docs/sim.md)")
    p.set_defaults(func=_run)
    return p
