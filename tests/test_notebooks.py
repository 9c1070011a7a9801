"""The verification notebooks fk_where, jacobian, gravity, pointing_ik and workspace.

Each is executed in memory with nbclient on the venv's python3 kernel, in an empty temporary working
directory (the notebook is never written back); a cell that raises — every claim in them is an assert —
fails the test. The committed .ipynb files must be exactly notebooks/_build.py's output, without outputs.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOK_DIR = Path(__file__).resolve().parents[1] / "notebooks"
NOTEBOOKS = ("fk_where", "jacobian", "gravity", "pointing_ik", "workspace")
CELL_TIMEOUT_S = 300  # a hang guard, not a performance claim


def _builder():
    spec = importlib.util.spec_from_file_location("notebooks_build", NOTEBOOK_DIR / "_build.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_executes(name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    workdir = tmp_path / "cwd"
    workdir.mkdir()
    # kernel connection files and IPython history go to the tmp dir, not to $HOME
    monkeypatch.setenv("JUPYTER_RUNTIME_DIR", str(tmp_path / "runtime"))
    monkeypatch.setenv("IPYTHONDIR", str(tmp_path / "ipython"))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = nbformat.read(NOTEBOOK_DIR / f"{name}.ipynb", as_version=4)
    client = NotebookClient(nb, timeout=CELL_TIMEOUT_S, kernel_name="python3",
                            resources={"metadata": {"path": str(workdir)}})
    client.execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors, errors
    assert list(workdir.iterdir()) == [], "a notebook wrote files into its working directory"
    images = sum(1 for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if "image/png" in o.get("data", {}))
    has_plot = any("plt.show()" in c.source for c in nb.cells if c.cell_type == "code")
    assert images >= 1 or not has_plot, "plots were not rendered inline"


@pytest.mark.parametrize("name", NOTEBOOKS + ("ik",))  # ik.ipynb executes in test_notebook_ik.py
def test_committed_notebook_is_generator_output_without_outputs(name: str) -> None:
    path = NOTEBOOK_DIR / f"{name}.ipynb"
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, f"{name}: committed with outputs"
    build = _builder()
    assert path.read_text(encoding="utf-8") == build.render(build.build()[name]), (
        f"{path.name} is stale: run .venv/bin/python notebooks/_build.py"
    )
