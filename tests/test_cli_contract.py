"""The CLI contract under bad inputs (docs/cli.md), table-driven over every subcommand: each case of
tests/cli_contract_cases.py ends with its expected status (2: exactly one stderr line
"derive: error: ...", 1: the closest answer printed), never a traceback, writes nothing and changes
no input file on a refusal, and prints no NaN or Infinity. bench/cli_contract.py runs the same table
with one process per case and a timeout, and prints the table of outcomes."""

from __future__ import annotations

import pytest

from tests import cli_contract_cases as cc

CASES = cc.cases()


def test_the_table_covers_every_subcommand():
    from derive.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    assert set(sub.choices) <= {c.command for c in CASES}
    assert len([c for c in CASES if c.expect]) >= 250


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_case_ends_to_the_contract(case: cc.Case, tmp_path, capfd) -> None:
    o = cc.run_in_process(case, tmp_path, capture=capfd.readouterr)
    kind, why = cc.classify(case, o)
    assert kind == "to the contract", f"{kind}: {why}\nstdout: {o.stdout[-600:]}\nstderr: {o.stderr[-1500:]}"
