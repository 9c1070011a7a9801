"""The verification notebooks: Jupytext percent scripts notebooks/*.py -> executed notebooks/*.ipynb.

Every ``notebooks/*.py`` with a ``# %%`` cell marker is a notebook source (nbhelpers.py, their shared
helpers, has none). `derive all` converts each with Jupytext, executes it with nbclient on the
``python3`` kernel of the running interpreter (cwd: an empty temporary directory; notebooks/ on
PYTHONPATH for nbhelpers; no bytecode written) and writes the .ipynb WITH its outputs. The result is
deterministic: cell ids ``<name>-NN``, no execution timestamps, fixed kernelspec, and the notebooks
themselves use fixed seeds and PNGs without metadata (nbhelpers). Needs the ``notebooks`` extra
(jupytext, nbclient, nbformat, ipykernel).
"""

from __future__ import annotations

import contextlib
import os
import re
import tempfile
from pathlib import Path
from typing import Any, Iterator

NOTEBOOK_DIR = Path(__file__).resolve().parents[2] / "notebooks"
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
    nb.metadata.pop("widgets", None)
    return nb


def render(nb: Any) -> str:
    """The notebook file's text (nbformat 4, sorted keys, final newline)."""
    import nbformat

    return nbformat.writes(nb) + "\n"


def build(source: Path) -> str:
    """The executed notebook of one percent script, as file text."""
    return render(execute(to_notebook(source)))


def write_notebooks(directory: Path = NOTEBOOK_DIR) -> list[Path]:
    """Execute every source and write ``<name>.ipynb`` beside it (only when its text changed); the paths."""
    out = []
    for src in sources(directory):
        target = src.with_suffix(".ipynb")
        text = build(src)
        if not target.exists() or target.read_text(encoding="utf-8") != text:
            target.write_text(text, encoding="utf-8")
        out.append(target)
    return out
