"""The `derive identify` command line: its arguments only. The work (derive.calibrate.command) is
imported when the command runs, so that building the CLI parser costs no SymPy for the other commands."""

from __future__ import annotations

import argparse
from typing import Any

from derive.model.parse import ARMS


def _run(args: argparse.Namespace) -> int:
    from derive.calibrate.command import run

    return run(args)


def _count(text: str) -> int:
    """--plan N: a positive integer in plain digits (the plan's own bound is checked with the model)."""
    from derive.numeric.inputs import parse_integer

    try:
        n = parse_integer(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected a positive number of poses: {exc}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected a positive number of poses, got {n}")
    return n


def add_parser(subparsers: Any, **kwargs: Any) -> argparse.ArgumentParser:
    """Register ``identify`` on an argparse subparsers object (``kwargs``: more add_parser arguments,
    e.g. the epilog of the other commands)."""
    text = ("fit gravity parameters and torque offsets to sensor readings (CSV) and write a calibrated "
            "model file; --plan N proposes poses")
    p = subparsers.add_parser("identify", help=text, description=text, **kwargs)
    p.add_argument("csv", nargs="?", metavar="FILE.csv", help="readings: arm,q1_deg..q4_deg,m1_raw..m4_raw (docs/identify.md)")
    p.add_argument("--out", metavar="FILE", help="calibrated model file to write (TOML); never one of the input files")
    p.add_argument("--arm", choices=ARMS, help="the arm to identify (default: the file's only arm)")
    p.add_argument("--model", metavar="FILE", help="source model file (default: the shipped model data)")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--plan", type=_count, metavar="N", help="propose N in-limit poses instead of fitting")
    p.add_argument("--allow-outside-limits", action="store_true",
                   help="accept angles beyond the joint limits (the document's own poses need it), up to one turn")
    p.set_defaults(func=_run)
    return p
