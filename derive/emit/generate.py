"""Everything `derive all` writes into generated/, in one place so the staleness test can replay it.

Each generator takes the output root and the model file (None: the shipped model data) and returns
the paths it wrote. Output must be deterministic: sorted keys, fixed float formatting, no timestamps.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Optional

#: gen(out_root, model_path) -> paths written.
Generator = Callable[[Path, Optional[Path]], list[Path]]
#: progress(stage name, run) -> what run() returns: runs one stage, free to show it (derive all
#: prints each stage as it starts, then its files and time).
Progress = Callable[[str, Callable[[], list[Path]]], list[Path]]


def generators() -> list[tuple[str, Generator]]:
    """(name, generator) in the order `derive all` runs them."""
    from derive import verify
    from derive.emit import codegen
    from derive.emit import figure, mjcf, numpy_code, ros, urdf

    return [("verification", verify.write_reports), ("c", codegen.write_c), ("python", numpy_code.write_python),
            ("urdf", urdf.write_urdf), ("mujoco", mjcf.write_mjcf), ("ros", ros.write_ros),
            ("figures", figure.write_figures)]


def _run(name: str, run: Callable[[], list[Path]]) -> list[Path]:
    return run()


def check_model(model_path: str | Path | None) -> list[Path]:
    """Load both arms of the model file (None: the shipped data), validated and mirrored, with the C
    mirror relations checked: every problem of the file shows here, before any output exists. Returns
    no path (nothing is written)."""
    from derive.emit.codegen import mirror_spec, models_at

    mirror_spec(models_at(None if model_path is None else Path(model_path)))
    return []


def generate_all(root: Path, model_path: str | Path | None = None,
                 progress: Progress | None = None) -> dict[str, list[Path]]:
    """Derive, verify and emit everything for one model file into ``root``.

    ``root``: output folder (created if needed); normally the repository's generated/, any other
    folder for another model. ``model_path``: a model file of the schema of docs/model-file.md
    (default None: the shipped derive/model/data/model.toml). Writes ``root``/verification.{json,md}
    (the document checked against this model), ``root``/c/ (C library: the model's numbers as named
    constants, its sha256 in the headers), ``root``/urdf/ade_{left,right,arms}.urdf and
    ``root``/mujoco/ade_{left,right,arms}.xml (MJCF), ``root``/figures/arms.png (the README's picture of
    the URDF geometry, derive.emit.figure). Returns
    {generator name: paths written}.

    The model file is validated before anything is written (the stage "model", :func:`check_model`):
    bad data raise ``ValueError("model data: <field>: ...")``, an unreadable file OSError. This never
    touches the README; :func:`sync_readme` is for the shipped model into the repository's generated/
    only. ``progress``: runs each stage (see Progress); the stages are "model", then the generators.
    """
    path = None if model_path is None else Path(model_path)
    step = progress or _run
    step("model", lambda: check_model(path))  # all cached for the generators below
    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    return {name: step(name, lambda gen=gen: gen(root, path)) for name, gen in generators()}  # type: ignore[misc]


def sync_readme(root: Path) -> bool:
    """Rewrite the generated blocks of README.md and docs/*.md from ``root``/verification.json; True
    when any changed. Only for the shipped model's report (the README describes the shipped model)."""
    import json

    from derive.emit.readme import owned_blocks, sync_block

    items = json.loads((root / "verification.json").read_text(encoding="utf-8"))
    changed = [sync_block(name, content) for name, content in owned_blocks(items).items()]
    return any(changed)


def write_notebooks(progress: Callable[[Path, bool, float], None] | None = None) -> list[Path]:
    """Execute notebooks/*.py (Jupytext sources) and write notebooks/*.ipynb with outputs; needs the
    `notebooks` extra and a current generated/verification.json (the notebooks read it).
    ``progress(notebook, executed, seconds)`` is called after each one (executed False: its inputs
    had not changed)."""
    from derive.emit.notebooks import write_notebooks as write

    return write(progress=progress)
