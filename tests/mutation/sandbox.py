"""A throw-away copy of the checkout in which mutants are applied, regenerated, rebuilt and tested.

The checkout itself is never written: :class:`Sandbox` copies the source tree (without .venv, build/,
.git) into a temporary folder, and every command runs there with ``PYTHONPATH`` set to the copy, so
``import derive`` (and the ``derive`` command the CLI tests start) resolves to the copy's package, its
templates/ and generated/ (derive.native.resources finds a checkout by its pyproject.toml), and the
copy's own compiled modules (built in place by ``setup.py build_ext --inplace``). After each mutant the
touched files are copied back from a pristine copy kept beside it; the whole folder is removed on exit,
Ctrl-C included (a ``with`` block: KeyboardInterrupt unwinds through it).

Standard library only (plus tomllib): it runs under the project's .venv interpreter.
"""

from __future__ import annotations

import filecmp
import os
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SELECTION = Path(__file__).resolve().parent / "selection.toml"
#: Not copied: the interpreter, build products, VCS data, mutmut's work folder, caches.
IGNORED = (".venv", "build", ".git", "mutants", "__pycache__", ".pytest_cache", "*.egg-info", ".ipynb_checkpoints",
           "dist")
#: Which generators of derive.emit.generate a source file feeds (the rest of generated/ cannot change
#: when it changes, so regenerating these is the same as `derive all --no-notebooks`). Longest prefix wins.
REGENERATE = {
    "templates/c/": ("c",),
    "templates/urdf/": ("urdf", "ros"),
    "templates/ros/": ("ros",),
    "templates/mujoco/": ("mujoco",),
    "templates/verification.md.j2": ("verification",),
    "derive/native/": (),
    "derive/model/data/": ("verification", "c", "python", "urdf", "mujoco", "ros"),
}
ALL_GENERATORS = ("verification", "c", "python", "urdf", "mujoco", "ros")


def stop_on_sigterm() -> None:
    """Turn SIGTERM into SystemExit, so that a stopped run still unwinds and removes its copies."""
    import signal

    def _raise(signum: int, _frame: object) -> None:
        raise SystemExit(128 + signum)

    signal.signal(signal.SIGTERM, _raise)


def load_selection() -> dict:
    """tests/mutation/selection.toml: the staleness tests and the tests selected per source file."""
    return tomllib.loads(SELECTION.read_text(encoding="utf-8"))


def selected_tests(path: str, selection: dict | None = None) -> list[str]:
    """The tests selected for a source file (its own entry, else its folder's; longest prefix wins)."""
    sel = (selection or load_selection())["tests"]
    keys = [k for k in sel if path == k or (k.endswith("/") and path.startswith(k))]
    if not keys:
        raise KeyError(f"tests/mutation/selection.toml: no tests selected for {path}")
    return list(sel[max(keys, key=len)])


def generators_for(path: str) -> tuple[str, ...]:
    """The generators to rerun after ``path`` changed (every one for Python code of the package)."""
    keys = [k for k in REGENERATE if path.startswith(k)]
    return REGENERATE[max(keys, key=len)] if keys else ALL_GENERATORS


@dataclass
class Outcome:
    """What one mutant did: ``killed`` (a selected test failed), ``survived`` (all passed),
    ``build`` (regeneration or compilation failed: caught, but not by behaviour), ``error``."""
    status: str
    seconds: float
    detail: str = ""


def _ignore(_dir: str, names: list[str]) -> set[str]:
    from fnmatch import fnmatch
    return {n for n in names if any(fnmatch(n, pat) for pat in IGNORED)}


class Sandbox:
    """A temporary copy of the checkout (``work``) and a pristine twin (``pristine``)."""

    def __init__(self, root: Path = ROOT, keep: bool = False) -> None:
        self.root = Path(root)
        self.keep = keep
        self._tmp: tempfile.TemporaryDirectory | None = None

    def __enter__(self) -> "Sandbox":
        self._tmp = tempfile.TemporaryDirectory(prefix="ade-mutate-")
        base = Path(self._tmp.name)
        self.pristine = base / "pristine"
        self.work = base / "work"
        shutil.copytree(self.root, self.pristine, ignore=_ignore, symlinks=True)
        shutil.copytree(self.pristine, self.work, symlinks=True)
        self.env = {**os.environ, "PYTHONPATH": str(self.work), "PYTHONDONTWRITEBYTECODE": "1"}
        self.env.pop("MUTANT_UNDER_TEST", None)
        where = self.run([sys.executable, "-c", "import derive, derive.native.compiled; print(derive.__file__)"],
                         timeout=120)
        if where.returncode != 0 or not where.stdout.strip().startswith(str(self.work)):
            raise RuntimeError(f"the sandbox does not import its own package: {where.stdout}{where.stderr}")
        return self

    def __exit__(self, *exc: object) -> None:
        if self._tmp is not None and not self.keep:
            self._tmp.cleanup()

    def run(self, argv: list[str], timeout: float, **kw) -> subprocess.CompletedProcess:
        """``argv`` in the work copy, its package first on the path; output captured as text."""
        return subprocess.run(argv, cwd=self.work, env=self.env, capture_output=True, text=True,
                              timeout=timeout, stdin=subprocess.DEVNULL, **kw)

    # -- one mutant ---------------------------------------------------------------------------------
    def apply(self, path: str, old: str, new: str) -> None:
        """Replace the one occurrence of ``old`` by ``new`` in the work copy's ``path``."""
        f = self.work / path
        text = f.read_text(encoding="utf-8")
        if text.count(old) != 1:
            raise ValueError(f"{path}: the mutant's text occurs {text.count(old)} times, not once: {old!r}")
        f.write_text(text.replace(old, new), encoding="utf-8")

    def regenerate(self, generators: tuple[str, ...], timeout: float = 600) -> subprocess.CompletedProcess | None:
        """Rerun the named generators of derive.emit.generate into the work copy's generated/."""
        if not generators:
            return None
        code = ("import sys; from pathlib import Path; from derive.emit.generate import generators\n"
                f"want = {list(generators)!r}\n"
                "for name, gen in generators():\n"
                "    if name in want: gen(Path('generated'), None)\n")
        return self.run([sys.executable, "-c", code], timeout=timeout)

    def c_changed(self) -> bool:
        """True when the C the compiled modules are built from differs from the pristine copy's."""
        for sub, pat in (("generated/c", "ade_*"), ("derive/native", "*.c")):
            names = {p.name for p in (self.work / sub).glob(pat)} | {p.name for p in (self.pristine / sub).glob(pat)}
            for n in names:
                a, b = self.work / sub / n, self.pristine / sub / n
                if not (a.exists() and b.exists() and filecmp.cmp(a, b, shallow=False)):
                    return True
        return False

    def rebuild(self, timeout: float = 900) -> subprocess.CompletedProcess:
        """Compile the work copy's extension modules in place (what `make install` does for a checkout)."""
        return self.run([sys.executable, "-c", _BUILD], timeout=timeout)

    def pytest(self, tests: list[str], deselect: list[str], timeout: float) -> subprocess.CompletedProcess:
        """The selected tests, stopping at the first failure (a kill needs one), staleness tests deselected."""
        argv = [sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:cacheprovider", "-p", "no:randomly",
                "-o", "addopts=", *tests]
        for d in deselect:
            argv += ["--deselect", d]
        return self.run(argv, timeout=timeout)

    def restore(self, path: str) -> None:
        """Put back the mutated file, generated/ and the compiled modules from the pristine copy."""
        shutil.copy2(self.pristine / path, self.work / path)
        shutil.rmtree(self.work / "generated")
        shutil.copytree(self.pristine / "generated", self.work / "generated", symlinks=True)
        for so in (self.pristine / "derive" / "native").glob("*.so"):
            shutil.copy2(so, self.work / "derive" / "native" / so.name)

    def judge(self, path: str, old: str, new: str, tests: list[str], deselect: list[str],
              test_timeout: float = 900) -> Outcome:
        """Apply one mutant, regenerate what it feeds, rebuild when the C changed, run its tests, restore."""
        start = time.monotonic()
        try:
            self.apply(path, old, new)
            regen = self.regenerate(generators_for(path))
            if regen is not None and regen.returncode != 0:
                return Outcome("build", time.monotonic() - start, "regeneration failed: " + _tail(regen.stderr))
            if self.c_changed():
                build = self.rebuild()
                if build.returncode != 0:
                    return Outcome("build", time.monotonic() - start, "compilation failed: " + _tail(build.stderr))
            try:
                res = self.pytest(tests, deselect, test_timeout)
            except subprocess.TimeoutExpired:
                return Outcome("killed", time.monotonic() - start, f"timeout after {test_timeout:.0f} s")
            if res.returncode == 1:
                return Outcome("killed", time.monotonic() - start, _first_failure(res.stdout))
            if res.returncode == 0 and " passed" not in _tail(res.stdout, 1):
                return Outcome("error", time.monotonic() - start, "no test ran (all skipped?): " + _tail(res.stdout, 1))
            if res.returncode == 0:
                return Outcome("survived", time.monotonic() - start, _tail(res.stdout, 1))
            return Outcome("error", time.monotonic() - start, f"pytest exit {res.returncode}: " + _tail(res.stdout + res.stderr))
        finally:
            self.restore(path)


#: setup.py's extension modules built in place without reading pyproject.toml (the .venv's setuptools may be
#: older than the one a PEP 517 build would fetch; the extension modules do not depend on it).
_BUILD = """
import sys
from setuptools.dist import Distribution
src = open('setup.py', encoding='utf-8').read().replace('\\nsetup(', '\\n_setup_kwargs = dict(')
ns = {'__file__': 'setup.py', '__name__': 'ade_mutation_build'}
exec(compile(src, 'setup.py', 'exec'), ns)
kw = ns['_setup_kwargs']
dist = Distribution({'name': 'derive-ade', 'ext_modules': kw['ext_modules'], 'cmdclass': kw['cmdclass'],
                     'script_name': 'setup.py',
                     'script_args': ['-q', 'build_ext', '--inplace', '--build-temp', 'build/tmp']})
dist.parse_command_line()
dist.run_commands()
"""


def _tail(text: str, n: int = 3) -> str:
    return " | ".join(line for line in text.strip().splitlines()[-n:])


def _first_failure(stdout: str) -> str:
    for line in stdout.splitlines():
        if line.startswith("FAILED") or line.startswith("ERROR"):
            return line[:200]
    return _tail(stdout, 1)
