"""The verification notebooks: Jupytext percent scripts notebooks/*.py -> executed notebooks/*.ipynb.

Every ``notebooks/*.py`` with a ``# %%`` cell marker is a notebook source (nbhelpers.py, their shared
helpers, has none). `derive all` converts each with Jupytext, executes it with nbclient on the
``python3`` kernel of the running interpreter (cwd: an empty temporary directory; notebooks/ on
PYTHONPATH for nbhelpers; no bytecode written) and writes the .ipynb WITH its outputs. The result is
deterministic: cell ids ``<name>-NN``, no execution timestamps, fixed kernelspec, and the notebooks
themselves use fixed seeds and PNGs without metadata (nbhelpers). Needs the ``notebooks`` extra
(jupytext, nbclient, nbformat, ipykernel).

A notebook is executed again only when one of its inputs changed: its source, nbhelpers.py, the
package's code and data, generated/verification.json, or the generated C library and MJCF files (their
SHA-256 is kept in the notebook's metadata ``ade.inputs_sha256``). Delete a .ipynb to force its execution.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import tempfile
from pathlib import Path
from typing import Any, Callable, Iterator

REPO = Path(__file__).resolve().parents[2]
NOTEBOOK_DIR = REPO / "notebooks"
KERNELSPEC = {"name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}
CELL_TIMEOUT_S = 600  # a hang guard, not a performance claim
_MARKER = re.compile(r"^# %%", re.M)


def sources(directory: Path = NOTEBOOK_DIR) -> list[Path]:
    """The notebook sources: ``directory``/*.py with at least one ``# %%`` cell marker, sorted by name."""
    return sorted(p for p in Path(directory).glob("*.py") if _MARKER.search(p.read_text(encoding="utf-8")))


def to_notebook(source: Path) -> Any:
    """The unexecuted notebook of a percent script: deterministic cell ids, fixed kernelspec, no Jupytext metadata."""
    import jupytext

    nb = jupytext.read(source, fmt="py:percent")
    nb.metadata.pop("jupytext", None)
    nb.metadata["kernelspec"] = dict(KERNELSPEC)
    for k, cell in enumerate(nb.cells):
        cell.id = f"{source.stem}-{k:02d}"
        cell.metadata = {}
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    return nb


@contextlib.contextmanager
def _kernel_environment(tmp: Path) -> Iterator[None]:
    """Environment of the kernel: nbhelpers importable, runtime/IPython dirs and bytecode out of the tree."""
    saved = dict(os.environ)
    os.environ.update({"PYTHONPATH": os.pathsep.join(filter(None, [str(NOTEBOOK_DIR), saved.get("PYTHONPATH")])),
                       "PYTHONDONTWRITEBYTECODE": "1", "MPLBACKEND": "module://matplotlib_inline.backend_inline",
                       "JUPYTER_RUNTIME_DIR": str(tmp / "runtime"), "IPYTHONDIR": str(tmp / "ipython"),
                       "PYTHONHASHSEED": "0"})
    try:
        yield
    finally:
        os.environ.clear()
        os.environ.update(saved)


def execute(nb: Any, workdir: Path | None = None) -> Any:
    """Execute ``nb`` in place (cwd ``workdir``, default a fresh empty temporary directory); returns it.
    A cell that raises raises nbclient's CellExecutionError."""
    from nbclient import NotebookClient

    with tempfile.TemporaryDirectory(prefix="ade-nb-") as tmp:
        cwd = Path(workdir) if workdir is not None else Path(tmp) / "cwd"
        cwd.mkdir(exist_ok=True)
        with _kernel_environment(Path(tmp)):
            NotebookClient(nb, timeout=CELL_TIMEOUT_S, kernel_name=KERNELSPEC["name"], record_timing=False,
                           resources={"metadata": {"path": str(cwd)}}).execute()
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type == "code":
            cell.outputs = _coalesce_streams(cell.outputs)
    nb.metadata.pop("widgets", None)
    return nb


def _coalesce_streams(outputs: list) -> list:
    """Consecutive stdout (or stderr) outputs as one: how the kernel splits a cell's printed text into
    messages depends on timing, and the committed outputs must not."""
    out: list = []
    for o in outputs:
        if out and o.get("output_type") == "stream" and out[-1].get("output_type") == "stream" \
                and out[-1].get("name") == o.get("name"):
            out[-1]["text"] = out[-1]["text"] + o["text"]
        else:
            out.append(o)
    return out


def render(nb: Any) -> str:
    """The notebook file's text (nbformat 4, sorted keys, final newline)."""
    import nbformat

    return nbformat.writes(nb) + "\n"


def build(source: Path) -> str:
    """The executed notebook of one percent script, as file text."""
    return render(execute(to_notebook(source)))


def inputs_digest(source: Path) -> str:
    """SHA-256 of everything a notebook's outputs depend on: its source, notebooks/nbhelpers.py, the
    package's .py and data files, generated/verification.json, and the generated C and MJCF the notebooks
    run (paths relative, sorted)."""
    files = {Path(source), NOTEBOOK_DIR / "nbhelpers.py", REPO / "generated" / "verification.json"}
    files |= set((REPO / "generated" / "c").glob("ade_*.[ch]")) | set((REPO / "generated" / "mujoco").glob("*.xml"))
    package = REPO / "derive"
    files |= {p for p in package.rglob("*") if p.suffix in (".py", ".toml") and "__pycache__" not in p.parts}
    h = hashlib.sha256()
    for p in sorted(f for f in files if f.exists()):
        h.update(str(p.relative_to(REPO) if p.is_relative_to(REPO) else p.name).encode() + b"\0")
        h.update(p.read_bytes() + b"\0")
    return h.hexdigest()


def _committed_digest(target: Path) -> str | None:
    import json

    if not target.exists():
        return None
    return json.loads(target.read_text(encoding="utf-8")).get("metadata", {}).get("ade", {}).get("inputs_sha256")


def write_notebooks(directory: Path = NOTEBOOK_DIR, progress: Callable[[Path, bool, float], None] | None = None) -> list[Path]:
    """Execute every source whose inputs changed and write ``<name>.ipynb`` beside it; the paths of all.
    ``progress(target, executed, seconds)``, when given, is called after each notebook."""
    import time

    out = []
    for src in sources(directory):
        start = time.perf_counter()
        target = src.with_suffix(".ipynb")
        digest = inputs_digest(src)
        executed = _committed_digest(target) != digest
        if executed:
            nb = execute(to_notebook(src))
            nb.metadata["ade"] = {"inputs_sha256": digest}
            target.write_text(render(nb), encoding="utf-8")
        out.append(target)
        if progress is not None:
            progress(target, executed, time.perf_counter() - start)
    return out
