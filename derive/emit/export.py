"""`derive export DIR`: what a user takes out of the installed package, for the shipped model or their own.

Writes into DIR (created if needed):
- c/: the generated C library (sources, CMakeLists.txt, Makefile, pkg-config and CMake package files);
- urdf/: the URDF of each arm and of both on a body frame; ros/ade_description: the ROS 2 package;
- model.toml: the model file the above were generated from (the shipped one by default: the
  starting point of a model file of one's own, docs/model-file.md);
- examples/: example inputs, e.g. document_readings.csv (the document's torque readings, for
  `derive identify`).

The same generators as `derive all` (same bytes for the same model), without the verification
against the document (`derive all --out DIR` writes that too) and without the notebooks.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from derive.model.parse import DATA_FILE

#: The generators of derive.emit.generate that export runs, in order.
EXPORTED = ("c", "urdf", "ros")


def export(out: Path, model_path: str | Path | None = None) -> dict[str, list[Path]]:
    """Write the exported files (module docstring) into ``out`` for the model file ``model_path``
    (default: the shipped one); {part: paths written}. A bad model file raises ValueError before
    anything is written."""
    from derive.emit.codegen import mirror_spec, models_at
    from derive.emit.generate import generators
    from derive.native.resources import examples_dir

    source = DATA_FILE if model_path is None else Path(model_path)
    mirror_spec(models_at(None if model_path is None else source))  # validate first
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = {name: gen(out, None if model_path is None else source)
               for name, gen in generators() if name in EXPORTED}
    model_copy = out / "model.toml"
    if source.resolve() != model_copy.resolve():
        shutil.copyfile(source, model_copy)
    written["model"] = [model_copy]
    examples = out / "examples"
    examples.mkdir(exist_ok=True)
    written["examples"] = []
    for f in sorted(examples_dir().glob("*.csv")):
        shutil.copyfile(f, examples / f.name)
        written["examples"].append(examples / f.name)
    return written
