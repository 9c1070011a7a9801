"""The `derive view` command line: its arguments only. The work (derive.view.command) is imported when the
command runs, so that building the CLI parser costs no viser for the other commands."""

from __future__ import annotations

import argparse
from typing import Any


def _number(text: str) -> float:
    """argparse type of a finite number (the syntax of every other command)."""
    from derive.numeric.inputs import parse_number

    try:
        return parse_number(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _port(text: str) -> int:
    """argparse type of a TCP port: an integer in [0, 65535] (0: any free port)."""
    from derive.numeric.inputs import parse_integer

    try:
        v = parse_integer(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"must be a port number: {exc}") from None
    if not 0 <= v <= 65535:
        raise argparse.ArgumentTypeError(f"must be a port in [0, 65535] (0: any free port), got {v}")
    return v


def _run(args: argparse.Namespace) -> int:
    from derive.view.command import run

    return run(args)


def add_parser(subparsers: Any, **kwargs: Any) -> argparse.ArgumentParser:
    """Register ``view`` on an argparse subparsers object (``kwargs``: more add_parser arguments)."""
    text = ("the arms in the browser (viser), from the generated URDF: joint sliders, the tool position, a "
            "draggable IK target (ade_ik), playback of a derive sim --record file (docs/view.md)")
    kwargs.setdefault("formatter_class", argparse.RawDescriptionHelpFormatter)
    p = subparsers.add_parser("view", help=text, description=text, **kwargs)
    p.add_argument("--arm", choices=("left", "right", "both"), default="both", help="arm(s) to show (default: both)")
    p.add_argument("--model", metavar="FILE", help="model file instead of the shipped one (the geometry and limits "
                   "come from it; the IK target needs the shipped model, which the compiled ade_ik knows)")
    p.add_argument("--port", type=_port, default=8080, metavar="N", help="TCP port (default 8080; 0: any free port)")
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1: this machine only)")
    p.add_argument("--q", nargs=4, type=_number, metavar=("Q1", "Q2", "Q3", "Q4"),
                   help="initial joint angles of every shown arm (rad, or deg with --deg; default 0), within the limits")
    p.add_argument("--deg", action="store_true", help="--q in degrees")
    p.add_argument("--play", metavar="RUN.json", help="a derive sim --record file to play back with a time slider")
    p.add_argument("--workspace", action="store_true",
                   help="show the workspace shell: spheres at the exact min/max tool distance (a few seconds of IPOPT)")
    p.add_argument("--check", action="store_true",
                   help="build the scene, start the server on the port, print what it serves, stop, exit 0")
    p.set_defaults(func=_run)
    return p
