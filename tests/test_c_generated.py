"""generated/c is fresh (byte-identical to a new generation, also under another hash seed), carries
its banner, and names every model number."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

from derive.emit import codegen
from derive.native.cbridge import GENERATED_C
from derive.symbolic.arms import load_model

ROOT = Path(__file__).resolve().parent.parent


def test_committed_generated_c_is_fresh(tmp_path: Path) -> None:
    code = "import sys; from pathlib import Path; from derive.emit import codegen; codegen.write_c(Path(sys.argv[1]))"
    env = dict(os.environ, PYTHONHASHSEED="12345")
    subprocess.run([sys.executable, "-c", code, str(tmp_path)], check=True, cwd=ROOT, env=env)
    for name in codegen.OUTPUT_FILES:
        fresh = (tmp_path / "c" / name).read_bytes()
        assert fresh == (GENERATED_C / name).read_bytes(), f"generated/c/{name} is stale: run `derive all`"


def test_banner_and_no_timestamp() -> None:
    for name in codegen.OUTPUT_FILES:
        text = (GENERATED_C / name).read_text()
        assert load_model("left").data_hash in text and codegen.GENERATOR_VERSION in text
        assert not re.search(r"20\d\d-\d\d-\d\d|\d\d:\d\d:\d\d", text), f"{name} looks timestamped"


def test_bodies_use_named_constants() -> None:
    """Outside the #define lines, the only numeric literals are small exact integers (structural
    coefficients such as 2.0), the IK tuning macros and 1.0/0.0: no model number is inlined."""
    text = (GENERATED_C / "ade_arm.c").read_text()
    body = "\n".join(line for line in text.splitlines() if not line.startswith("#define"))
    body = re.sub(r"/\*.*?\*/", "", body, flags=re.S)
    literals = set(re.findall(r"ADE_R\(([-+0-9.e]+)\)", body))
    allowed = {"0.0", "1.0", "2.0", "-1.0", "10.0", "0.1", "0.01", "1e-12", "1e-3", "0.6180339887498949"}
    assert literals <= allowed, f"unexpected literals in bodies: {sorted(literals - allowed)}"
    values = {repr(v) for arm in ("left", "right") for v in (load_model(arm).distances.values())}
    assert not values & literals
