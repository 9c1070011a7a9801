"""The examples of README.md and docs/*.md, collected and run as written (tests/test_docs_examples.py).

An example is a fenced block in ``sh``, ``python`` or ``c``. How it runs is said by an HTML comment on
the line just before its fence (none: the default):

- default: as a user who installed the package runs it, in an empty temporary directory outside any
  checkout, with the package's ``derive`` and ``python`` first on PATH. All the default examples of one
  document run in one such directory, in order, so a later block may use a file an earlier one wrote;
  the Python blocks of a document share one interpreter session (a later block may use ``q``);
- ``<!-- example: checkout -->``: it needs a checkout: it runs in a fresh copy of the repository's
  tracked files (``.venv/bin/...`` there is the running environment's), one copy per block;
- ``<!-- example: ci -->``: the commands are CI's own job (the README's quick start): each must appear
  verbatim in .ci/run, which runs them on every change.

``needs=prog,prog`` after the mode names programs the example runs (a cross compiler, colcon): where
one is missing the example is skipped with that reason (CI installs them all, so it runs them all).

Outputs are checked where a document shows one: in an ``sh`` block, lines starting with ``$ `` are
commands and the lines below them, up to the next command, are the output they must print (``...``
matches any text; ``# exit N`` at the end of a command expects status N, else 0); in a ``python``
block, ``>>>`` lines are a doctest. A block without either runs as one bash script (``set -e``: every
command must succeed; heredocs and ``cd`` work as in a terminal).
"""

from __future__ import annotations

import dataclasses
import doctest
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DOCS = ["README.md", *sorted(str(p.relative_to(REPO)) for p in (REPO / "docs").glob("*.md"))]
LANGUAGES = ("sh", "python", "c")
MODES = ("default", "checkout", "ci")
_FENCE = re.compile(r"^```(\w*)\s*$")
_MARKER = re.compile(r"^<!--\s*example:\s*(\w+)((?:\s+needs=[\w.,+-]+)?)\s*-->\s*$")
_EXIT = re.compile(r"\s+#\s*exit\s+(\d+)\s*$")
TIMEOUT_S = 600


@dataclasses.dataclass(frozen=True)
class Example:
    doc: str      # path relative to the repository
    line: int     # 1-based line of the opening fence
    lang: str
    mode: str
    code: str
    needs: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        return f"{self.doc}:{self.line}"


def collect(docs: list[str] = DOCS) -> list[Example]:
    """Every example of ``docs`` in order; ValueError for an unknown marker or an unclosed fence."""
    out = []
    for doc in docs:
        lines = (REPO / doc).read_text(encoding="utf-8").splitlines()
        i = 0
        while i < len(lines):
            m = _FENCE.match(lines[i])
            if not m:
                i += 1
                continue
            end = next((j for j in range(i + 1, len(lines)) if lines[j].startswith("```")), None)
            if end is None:
                raise ValueError(f"{doc}:{i + 1}: unclosed code fence")
            marker = _MARKER.match(lines[i - 1]) if i else None
            if i and lines[i - 1].startswith("<!-- example") and marker is None:
                raise ValueError(f"{doc}:{i}: malformed example marker {lines[i - 1]!r}")
            mode = marker.group(1) if marker else "default"
            needs = tuple(marker.group(2).split("=", 1)[1].split(",")) if marker and marker.group(2) else ()
            if mode not in MODES:
                raise ValueError(f"{doc}:{i}: unknown example marker {mode!r} (known: {', '.join(MODES)})")
            if m.group(1) in LANGUAGES:
                out.append(Example(doc, i + 1, m.group(1), mode, "\n".join(lines[i + 1:end]) + "\n", needs))
            i = end + 1
    return out


# ----------------------------------------------------------------------------- shell
@dataclasses.dataclass(frozen=True)
class Command:
    text: str
    status: int
    output: tuple[str, ...] | None  # None: not checked


def commands(code: str) -> list[Command]:
    """The commands of an sh block (continuation lines joined), with their expected output and status."""
    lines = code.splitlines()
    transcript = any(l.startswith("$ ") for l in lines)
    out: list[Command] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        i += 1
        if transcript and not line.startswith("$ "):
            if line.strip():
                raise ValueError(f"output line before any command: {line!r}")
            continue
        text = line[2:] if transcript else line
        while text.endswith("\\") and i < len(lines):
            text = text[:-1] + " " + lines[i].strip()
            i += 1
        if not text.strip() or text.lstrip().startswith("#"):
            continue
        m = _EXIT.search(text)
        status = int(m.group(1)) if m else 0
        expected = None
        if transcript:
            expected = []
            while i < len(lines) and not lines[i].startswith("$ "):
                expected.append(lines[i])
                i += 1
            while expected and not expected[-1].strip():
                expected.pop()
            expected = tuple(expected)
        out.append(Command(text, status, expected))
    return out


def output_matches(expected: tuple[str, ...], actual: str) -> bool:
    """``actual`` is ``expected`` line by line, with ``...`` in an expected line matching any text
    (a line of only ``...`` matches any number of lines)."""
    pattern = []
    for line in expected:
        if line.strip() == "...":
            pattern.append(r"(?:.*\n)*?")
        else:
            pattern.append(".*?".join(re.escape(part) for part in line.rstrip().split("...")) + r"[ \t]*\n")
    text = actual.rstrip()
    return re.fullmatch("".join(pattern), text + "\n" if text else "") is not None


def environment(bin_dir: Path) -> dict[str, str]:
    """os.environ with ``bin_dir`` (the package's derive and python) first on PATH, plots off-screen."""
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([str(bin_dir), env.get("PATH", "")])
    env["MPLBACKEND"] = "Agg"
    env.pop("PYTHONPATH", None)
    return env


def missing(example: Example, bin_dir: Path = Path(sys.executable).parent) -> list[str]:
    """The programs of the example's ``needs=`` that are not on the PATH the example runs with."""
    path = environment(bin_dir)["PATH"]
    return [p for p in example.needs if shutil.which(p, path=path) is None]


def run_shell(example: Example, cwd: Path, env: dict[str, str]) -> None:
    """Run an sh block with bash in ``cwd``: a transcript command by command, else as one script;
    AssertionError naming the example (and the command) on a wrong status or output."""
    if not any(l.startswith("$ ") for l in example.code.splitlines()):
        done = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", example.code], cwd=cwd, env=env,
                              capture_output=True, text=True, timeout=TIMEOUT_S)
        assert done.returncode == 0, (f"{example.name} exited {done.returncode}\nstdout:\n{done.stdout[-2000:]}"
                                      f"\nstderr:\n{done.stderr[-3000:]}")
        return
    for cmd in commands(example.code):
        done = subprocess.run(["bash", "-o", "pipefail", "-c", cmd.text], cwd=cwd, env=env, capture_output=True,
                              text=True, timeout=TIMEOUT_S)
        where = f"{example.name}: `{cmd.text}`"
        assert done.returncode == cmd.status, (
            f"{where} exited {done.returncode}, the doc expects {cmd.status}\nstdout:\n{done.stdout[-2000:]}"
            f"\nstderr:\n{done.stderr[-2000:]}")
        if cmd.output is not None:
            shown = done.stdout + (done.stderr if cmd.status else "")
            assert output_matches(cmd.output, shown), (
                f"{where} printed\n{shown}\nthe doc shows\n" + "\n".join(cmd.output))


# ----------------------------------------------------------------------------- python
_SESSION = r'''
import doctest, json, sys
blocks = json.loads(sys.stdin.read())
namespace = {"__name__": "__main__"}
for name, code in blocks:
    if ">>>" in code:
        test = doctest.DocTestParser().get_doctest(code, namespace, name, name, 0)
        runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
        runner.run(test, clear_globs=False)
        if runner.failures:
            sys.exit(f"{name}: {runner.failures} doctest failure(s) (above)")
    else:
        try:
            exec(compile(code, name, "exec"), namespace)
        except BaseException as exc:
            import traceback
            traceback.print_exc()
            sys.exit(f"{name}: {type(exc).__name__}: {exc}")
'''


def run_python(examples: list[Example], cwd: Path, env: dict[str, str], python: str) -> None:
    """Run the Python blocks in one interpreter session, in order (doctests where ``>>>`` is shown)."""
    import json

    blocks = json.dumps([(e.name, e.code) for e in examples])
    done = subprocess.run([python, "-c", _SESSION], input=blocks, cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=TIMEOUT_S)
    assert done.returncode == 0, f"{done.stdout[-3000:]}\n{done.stderr[-3000:]}"


# ----------------------------------------------------------------------------- C
def run_c(example: Example, include: Path, cwd: Path) -> None:
    """Compile a C block against the generated header (-std=c99 -Wall -Wextra -Werror; no link): a
    fragment without #include is the body of a main function."""
    cc = shutil.which("cc") or shutil.which("gcc")
    assert cc, "no C compiler"
    code = example.code
    if "#include" not in code:
        code = '#include "ade_arm.h"\nint main(void)\n{\n' + code + "    return 0;\n}\n"
    src = cwd / "example.c"
    src.write_text(code, encoding="utf-8")
    done = subprocess.run([cc, "-std=c99", "-Wall", "-Wextra", "-Werror", "-Wno-unused-variable",
                           "-Wno-unused-but-set-variable", f"-I{include}", "-c", str(src), "-o", str(cwd / "example.o")],
                          capture_output=True, text=True)
    assert done.returncode == 0, f"{example.name} does not compile:\n{done.stderr}"


def copy_checkout(dest: Path) -> Path:
    """A fresh copy of the repository's tracked files (as they are in the working tree) in ``dest``,
    with ``.venv`` pointing at the running environment."""
    files = subprocess.run(["git", "ls-files", "-z"], cwd=REPO, capture_output=True, check=True).stdout
    for rel in filter(None, files.decode().split("\0")):
        src = REPO / rel
        if src.is_file():
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / rel)
    (dest / ".venv").symlink_to(Path(sys.prefix), target_is_directory=True)
    return dest
