"""Every example of README.md and docs/*.md runs as written (tests/docs_examples.py says how).

In a checkout (`make test`) the default examples run against the package installed in this
environment, from a directory outside the checkout; .ci/wheel_check runs them again from the wheel
installed in a fresh venv (ADE_EXPECT_INSTALLED=1), where the checkout examples are not run.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests import docs_examples as dx

EXAMPLES = dx.collect()
INSTALLED = os.environ.get("ADE_EXPECT_INSTALLED") == "1"
BIN = Path(sys.executable).parent


def _docs_with(mode: str) -> list[str]:
    return sorted({e.doc for e in EXAMPLES if e.mode == mode})


def _include_dir() -> Path:
    from derive.native.resources import generated_dir

    return Path(generated_dir()) / "c"


def test_examples_are_collected():
    """The collector sees the documents' examples (a parser that finds none would pass everything)."""
    assert len(EXAMPLES) >= 20 and {e.lang for e in EXAMPLES} == set(dx.LANGUAGES)
    assert any(e.mode == "checkout" for e in EXAMPLES) and any(e.mode == "ci" for e in EXAMPLES)


@pytest.mark.parametrize("doc", _docs_with("default"))
def test_the_documents_default_examples_run_outside_a_checkout(doc: str, tmp_path: Path) -> None:
    """The doc's default sh and python blocks, in order, in one empty directory; C blocks compile."""
    env = dx.environment(BIN)
    examples = [e for e in EXAMPLES if e.doc == doc and e.mode == "default"]
    python = [e for e in examples if e.lang == "python"]
    unrunnable = [f"{e.name} needs {', '.join(dx.missing(e))}" for e in examples if dx.missing(e)]
    if unrunnable:  # the examples of a document build on each other: all or none
        pytest.skip("; ".join(unrunnable))
    for e in examples:
        if e.lang == "sh":
            dx.run_shell(e, tmp_path, env)
        elif e.lang == "c":
            dx.run_c(e, _include_dir(), tmp_path)
    if python:
        dx.run_python(python, tmp_path, env, sys.executable)


@pytest.mark.skipif(INSTALLED, reason="from an installed wheel there is no checkout to copy (make test runs these)")
@pytest.mark.parametrize("example", [e for e in EXAMPLES if e.mode == "checkout"], ids=lambda e: e.name)
def test_checkout_examples_run_in_a_fresh_copy(example: dx.Example, tmp_path: Path) -> None:
    if dx.missing(example):
        pytest.skip(f"{example.name} needs {', '.join(dx.missing(example))}")
    root = dx.copy_checkout(tmp_path / "checkout")
    env = dx.environment(root / ".venv" / "bin")
    if example.lang == "sh":
        assert ".venv/bin/pip install" not in example.code, (
            f"{example.name}: a checkout example must not reinstall the running environment (use a new venv)")
        dx.run_shell(example, root, env)
    elif example.lang == "python":
        dx.run_python([example], root, env, sys.executable)
    else:
        dx.run_c(example, root / "generated" / "c", tmp_path)


@pytest.mark.skipif(INSTALLED, reason="checked against the checkout's .ci/run (make test runs it)")
@pytest.mark.parametrize("example", [e for e in EXAMPLES if e.mode == "ci"], ids=lambda e: e.name)
def test_ci_examples_are_the_ci_job(example: dx.Example) -> None:
    """The quick start's commands are CI's own: .ci/run runs each of them verbatim."""
    ci = (dx.REPO / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    for cmd in dx.commands(example.code):
        bare = cmd.text.split("#")[0].strip()
        assert bare in [line.strip() for line in ci], f"{example.name}: `{bare}` is not a step of .ci/run"


def test_the_runner_checks_what_it_claims(tmp_path: Path) -> None:
    """A wrong output, a wrong status and a failing Python block are failures (the runner can fail)."""
    env = dx.environment(BIN)
    bad_output = dx.Example("x.md", 1, "sh", "default", "$ echo 1\n2\n")
    bad_status = dx.Example("x.md", 1, "sh", "default", "false\n")
    expected_status = dx.Example("x.md", 1, "sh", "default", "$ false  # exit 1\n$ echo a b c\na ... c\n")
    with pytest.raises(AssertionError, match="printed"):
        dx.run_shell(bad_output, tmp_path, env)
    with pytest.raises(AssertionError, match="exited 1"):
        dx.run_shell(bad_status, tmp_path, env)
    dx.run_shell(dx.Example("x.md", 1, "sh", "default", "$ echo a b c\na ... c\n"), tmp_path, env)
    with pytest.raises(AssertionError):
        dx.run_python([dx.Example("x.md", 1, "python", "default", ">>> 1 + 1\n3\n")], tmp_path, env, sys.executable)
    with pytest.raises(AssertionError):
        dx.run_python([dx.Example("x.md", 1, "python", "default", "undefined_name\n")], tmp_path, env, sys.executable)
    assert dx.commands(expected_status.code)[0].status == 1
    dx.run_shell(expected_status, tmp_path, env)  # a command expected to fail, then an output with "..."
