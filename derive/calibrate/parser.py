"""The `derive identify` command line: its arguments only. The work (derive.calibrate.command) is
imported when the command runs, so that building the CLI parser costs no SymPy for the other commands."""

from __future__ import annotations

import argparse
from typing import Any

from derive.model.parse import ARMS


def _run(args: argparse.Namespace) -> int:
    from derive.calibrate.command import run

    return run(args)


def add_parser(subparsers: Any) -> None:
    """Register ``identify`` on an argparse subparsers object."""
    p = subparsers.add_parser("identify", help="fit gravity parameters and torque offsets to sensor readings "
                              "(CSV) and write a calibrated model file; --plan N proposes poses")
    p.add_argument("csv", nargs="?", help="readings: arm,q1_deg..q4_deg,m1_raw..m4_raw (docs/identify.md)")
    p.add_argument("--out", help="calibrated model file to write (TOML)")
    p.add_argument("--arm", choices=ARMS, help="the arm to identify (default: the file's only arm)")
    p.add_argument("--model", help="source model file (default: the shipped model data)")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument("--plan", type=int, metavar="N", help="propose N in-limit poses instead of fitting")
    p.add_argument("--allow-outside-limits", action="store_true",
                   help="accept angles beyond the joint limits (the document's own poses need it)")
    p.set_defaults(func=_run)


