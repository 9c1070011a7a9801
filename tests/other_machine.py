"""Another machine's floating point, on this one: the environment and the driver of
tests/test_machine_independent.py.

A fresh clone on another CPU must regenerate generated/ and the notebooks byte for byte. Machines with
the same package versions differ in the last ulp where the CPU picks the code path:
- libm: glibc's FMA or non-FMA variants (GLIBC_TUNABLES turns this machine's off) and, beyond them,
  any other libm: tests/fpnoise/ulp_noise.c moves every transcendental result by one ulp, chosen by a
  hash of the argument and ADE_ULP_NOISE_SEED (LD_PRELOAD);
- NumPy's SIMD dispatch (AVX2, AVX-512 SVML kernels): NPY_DISABLE_CPU_FEATURES turns every group above
  the baseline off;
- OpenBLAS kernels (NumPy's and CasADi's): OPENBLAS_CORETYPE selects another core than this machine's.

``python tests/other_machine.py report OUT`` writes generated/ into OUT/generated;
``python tests/other_machine.py notebook NAME OUT`` executes notebooks/NAME.py into OUT/NAME.ipynb
(with its inputs digest, as `derive all` writes it). Run them under :func:`environment`.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SHIM_SOURCE = HERE / "fpnoise" / "ulp_noise.c"
#: NumPy's dispatch groups above the x86-64 baseline (names unknown to a machine are ignored)
NUMPY_DISPATCH_OFF = "X86_V3 X86_V4 AVX512_ICL AVX512_SPR"
#: glibc's libm variants chosen by CPU feature
GLIBC_OFF = "glibc.cpu.hwcaps=-AVX2,-FMA"


def build_shim(out_dir: Path) -> Path:
    """Compile tests/fpnoise/ulp_noise.c into ``out_dir``/ulp_noise.so (RuntimeError without a C compiler)."""
    cc = shutil.which(os.environ.get("CC", "cc")) or shutil.which("gcc")
    if cc is None:
        raise RuntimeError("no C compiler (cc or gcc) to build tests/fpnoise/ulp_noise.c")
    out = Path(out_dir) / "ulp_noise.so"
    subprocess.run([cc, "-std=c99", "-O2", "-fno-builtin", "-Wall", "-Wextra", "-Werror", "-shared", "-fPIC",
                    str(SHIM_SOURCE), "-o", str(out), "-ldl"], check=True, capture_output=True, text=True)
    return out


def openblas_core() -> str | None:
    """The OpenBLAS core NumPy's OpenBLAS picked on this machine (None if it cannot say)."""
    import numpy as np

    for lib in sorted((Path(np.__file__).parent.parent / "numpy.libs").glob("libscipy_openblas*")):
        for name in ("scipy_openblas_get_corename64_", "scipy_openblas_get_corename", "openblas_get_corename"):
            fn = getattr(ctypes.CDLL(str(lib)), name, None)
            if fn is not None:
                fn.restype = ctypes.c_char_p
                return fn().decode()
    return None


def environment(shim: Path, seed: int = 1) -> dict[str, str]:
    """os.environ with every floating-point path of this machine replaced by another one."""
    other_core = "Nehalem" if openblas_core() == "Sandybridge" else "Sandybridge"
    env = dict(os.environ)
    env.update({"LD_PRELOAD": " ".join(filter(None, [str(shim), env.get("LD_PRELOAD")])),
                "ADE_ULP_NOISE_SEED": str(seed), "NPY_DISABLE_CPU_FEATURES": NUMPY_DISPATCH_OFF,
                "OPENBLAS_CORETYPE": other_core, "GLIBC_TUNABLES": GLIBC_OFF, "PYTHONHASHSEED": "0"})
    return env


def _report(out: Path) -> None:
    from derive.emit.generate import generate_all

    generate_all(out / "generated")


def _notebook(name: str, out: Path) -> None:
    from derive.emit import notebooks as nbs

    source = nbs.NOTEBOOK_DIR / f"{name}.py"
    nb = nbs.execute(nbs.to_notebook(source))
    nb.metadata["ade"] = {"inputs_sha256": nbs.inputs_digest(source)}
    out.mkdir(parents=True, exist_ok=True)
    (out / f"{name}.ipynb").write_text(nbs.render(nb), encoding="utf-8")


def main(argv: list[str]) -> int:
    if len(argv) == 2 and argv[0] == "report":
        _report(Path(argv[1]))
    elif len(argv) == 3 and argv[0] == "notebook":
        _notebook(argv[1], Path(argv[2]))
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
