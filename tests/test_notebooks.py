"""The verification notebooks: notebooks/*.py (Jupytext percent scripts) -> notebooks/*.ipynb with outputs.

Each notebook is executed once per test process (nbclient, the python3 kernel of this interpreter, an
empty temporary working directory; cached by ``fresh``) and that one execution is shared by the tests:
- it runs without error, and every claim in it is an assert, so a false claim fails here;
- it writes nothing into its working directory, and a notebook that calls plt.show() renders PNGs;
- the committed .ipynb is fresh: its cells equal the source converted by Jupytext, and its outputs equal
  the fresh execution (text exactly; images by presence and pixel size).
A stale .ipynb fails with the hint to run `derive all`.
"""

from __future__ import annotations

import functools
import struct
import tempfile
from pathlib import Path

import nbformat
import numpy as np
import pytest

from derive.emit import notebooks as nbs

SOURCES = {p.stem: p for p in nbs.sources()}


@functools.lru_cache(maxsize=None)
def fresh(name: str) -> tuple[nbformat.NotebookNode, list[str]]:
    """(the executed notebook of notebooks/<name>.py, files it left in its working directory)."""
    with tempfile.TemporaryDirectory() as tmp:
        nb = nbs.execute(nbs.to_notebook(SOURCES[name]), workdir=Path(tmp))
        return nb, sorted(p.name for p in Path(tmp).iterdir())


def committed(name: str) -> nbformat.NotebookNode:
    return nbformat.read(SOURCES[name].with_suffix(".ipynb"), as_version=4)


def _code(nb: nbformat.NotebookNode) -> list[nbformat.NotebookNode]:
    return [c for c in nb.cells if c.cell_type == "code"]


def _png_size(b64: str) -> tuple[int, int]:
    """(width, height) in pixels from a base64 PNG's IHDR chunk."""
    import base64

    raw = base64.b64decode(b64)
    assert raw[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    return struct.unpack(">II", raw[16:24])


def _comparable(output: nbformat.NotebookNode) -> dict:
    """An output with every PNG replaced by its pixel size (text and other data kept as they are)."""
    out = {k: v for k, v in output.items() if k not in ("data", "metadata")}
    data = dict(output.get("data", {}))
    if "image/png" in data:
        data["image/png"] = _png_size(data["image/png"])
    return {**out, "data": data}


def test_every_source_has_a_committed_notebook_and_back():
    directory = nbs.NOTEBOOK_DIR
    assert SOURCES, "no notebooks/*.py sources found"
    assert {p.stem for p in directory.glob("*.ipynb")} == set(SOURCES), "a .ipynb without source or a source without .ipynb"
    assert "nbhelpers" not in SOURCES  # the shared helpers are a module, not a notebook


@pytest.mark.parametrize("name", sorted(SOURCES))
def test_committed_cells_equal_the_source(name: str) -> None:
    """The committed notebook's cells are the Jupytext conversion of notebooks/<name>.py (code and text)."""
    want = [(c.cell_type, c.source) for c in nbs.to_notebook(SOURCES[name]).cells]
    have = [(c.cell_type, c.source) for c in committed(name).cells]
    assert have == want, f"notebooks/{name}.ipynb does not match notebooks/{name}.py: run `derive all`"


@pytest.mark.parametrize("name", sorted(SOURCES))
def test_notebook_executes_and_its_committed_outputs_are_fresh(name: str) -> None:
    """One test per notebook, so that under pytest-xdist each notebook executes once (in one worker)."""
    nb, left = fresh(name)
    assert left == [], f"{name} wrote files into its working directory: {left}"
    errors = [o for c in _code(nb) for o in c.outputs if o.output_type == "error"]
    assert not errors, errors
    has_plot = any("plt.show()" in c.source for c in _code(nb))
    images = sum("image/png" in o.get("data", {}) for c in _code(nb) for o in c.outputs)
    assert images >= 1 or not has_plot, "plots were not rendered inline"
    old = committed(name)
    assert len(_code(old)) == len(_code(nb))
    for k, (a, b) in enumerate(zip(_code(old), _code(nb))):
        assert a.execution_count == b.execution_count, f"{name} cell {k}: execution count"
        assert [_comparable(o) for o in a.outputs] == [_comparable(o) for o in b.outputs], (
            f"notebooks/{name}.ipynb cell {k} has stale outputs: run `derive all`")
    CLAIMS.get(name, lambda _: None)(nb)


def _stream_text(nb: nbformat.NotebookNode) -> str:
    return "".join(o.get("text", "") for c in _code(nb) for o in c.outputs if o.output_type == "stream")


def _ik_claims(nb: nbformat.NotebookNode) -> None:
    text = _stream_text(nb)
    assert "100 % success" in text and "attainable pose recovered" in text
    assert sum("image/png" in o.get("data", {}) for c in _code(nb) for o in c.outputs) >= 3


def _jacobian_claims(nb: nbformat.NotebookNode) -> None:
    """The marked theta4 is the in-limit minimum of sigma_3(J_v) along the sweep, recomputed here with
    numpy from derive.jacobian (independently of the notebook's code)."""
    import re

    import derive

    m = re.search(r"marked: theta4 = (-?[0-9.]+) deg", _stream_text(nb))
    assert m, "the Jacobian notebook does not print the marked near-singularity"
    model = derive.load_model("left")
    th4 = np.radians(np.linspace(-180, 180, 1441))
    th4 = th4[(th4 >= model.q_min[3]) & (th4 <= model.q_max[3])]
    q = np.column_stack([np.tile(np.radians([0.0, -45.0, 30.0]), (len(th4), 1)), th4])
    s3 = np.linalg.svd(derive.jacobian(q, "left")[:, :3, :], compute_uv=False)[:, -1]
    assert float(m.group(1)) == pytest.approx(np.degrees(th4[np.argmin(s3)]), abs=0.005)
    assert -10 < float(m.group(1)) < 0  # the reader's "theta4 near -6 deg"


def _pointing_claims(nb: nbformat.NotebookNode) -> None:
    """The pointing plot draws a ray for every quadrant and reports the lower quadrants' failures."""
    text = _stream_text(nb)
    line = next(l for l in text.splitlines() if l.startswith("document rays that miss their target:"))
    for quadrant in ("(+1, -1)", "(-1, -1)"):  # the lower quadrants, where atan(x/y) loses the half-plane
        assert f"quadrant {quadrant} solution 1" in line


#: notebook-specific claims checked on the shared execution, beside the notebooks' own asserts
CLAIMS = {"ik": _ik_claims, "jacobian": _jacobian_claims, "pointing_ik": _pointing_claims}
