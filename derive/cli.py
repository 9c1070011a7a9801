"""Command-line interface: `derive all` (derive, verify, regenerate generated/) and tool subcommands."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

REPO_GENERATED = Path(__file__).resolve().parent.parent / "generated"


def _cmd_all(args: argparse.Namespace) -> int:
    from derive.generate import generate_all

    start = time.perf_counter()
    written = generate_all(Path(args.out))
    for name, paths in written.items():
        print(f"{name:>14}: {len(paths)} file(s)")
    from derive.verify import summary_line

    print(summary_line(Path(args.out)))
    print(f"derive all: done in {time.perf_counter() - start:.1f} s")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="derive", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p_all = sub.add_parser("all", help="derive the model, verify it against the document, regenerate generated/")
    p_all.add_argument("--out", default=str(REPO_GENERATED), help="output folder (default: the repository's generated/)")
    p_all.set_defaults(func=_cmd_all)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as exc:
        print(f"derive: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
