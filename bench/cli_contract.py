"""The CLI contract under bad inputs: run every case of tests/cli_contract_cases.py in its own process
(``python -m derive.cli``, working directory a fresh temporary folder, a timeout per case), classify
each outcome and print the table (Markdown), then every case that is not exactly to the contract.

    .venv/bin/python bench/cli_contract.py [--jobs 2] [--timeout 60] [--only identify] [--all] [--json out.json]

``--all`` lists every case with its status and time; ``--only WORD`` runs the cases whose name
contains WORD. Not a test: tests/test_cli_contract.py runs the same table in process and asserts it.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

import cli_contract_cases as cc  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", type=int, default=2, help="cases run at once (default 2)")
    ap.add_argument("--timeout", type=float, default=cc.TIMEOUT_S, help="seconds per case (default %(default)s)")
    ap.add_argument("--only", default="", help="run only the cases whose name contains this text")
    ap.add_argument("--all", action="store_true", help="list every case, not only those off the contract")
    ap.add_argument("--json", help="write every outcome to this JSON file")
    args = ap.parse_args()
    cases = [c for c in cc.cases() if args.only in c.name]

    def one(case: cc.Case) -> tuple[cc.Case, cc.Outcome, str, str]:
        with tempfile.TemporaryDirectory(prefix="derive-contract-") as tmp:
            o = cc.run_subprocess(case, Path(tmp), timeout=args.timeout)
        kind, why = cc.classify(case, o)
        return case, o, kind, why

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(one, cases))
    print(cc.table([(c, k, w) for c, _, k, w in results]))
    print()
    slowest = max(results, key=lambda r: r[1].seconds)
    print(f"slowest case: {slowest[0].name!r}, {slowest[1].seconds:.1f} s (process start-up included)")
    shown = [r for r in results if args.all or r[2] != "to the contract"]
    if shown:
        print()
        print("| case | expected | status | class | detail |")
        print("| --- | --- | --- | --- | --- |")
        for c, o, k, w in shown:
            detail = (w or o.stderr.strip().splitlines()[-1] if o.stderr.strip() else w).replace("|", "\\|")[:160]
            print(f"| {c.name} | {c.expect} | {o.status} | {k} | {detail} |")
    if args.json:
        Path(args.json).write_text(json.dumps([
            {"case": c.name, "argv": list(c.argv), "expected": c.expect, "status": o.status, "class": k, "why": w,
             "seconds": round(o.seconds, 2), "stderr": o.stderr[-2000:]} for c, o, k, w in results], indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
