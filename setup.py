"""Build steps that pyproject.toml cannot state (the rest of the packaging is there):

* the generated C library (every generated/c/ade_*.c unit) and its batch shim compiled into two
  extension modules, derive.native._ade_double and _ade_float (ADE_SINGLE_PRECISION), each carrying
  the sha256 of the C sources it was built from (derive/native/digest.py);
* the repository's templates/ and generated/ copied into the package as derive/_resources/, where
  derive.native.resources finds them when the package runs installed. In the repository they stay
  where they are; a checkout reads them in place.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
STABLE_ABI = "cp311"  # module.c uses the limited API of CPython 3.11: one wheel for 3.11 and later


def _load(name: str):
    """derive/native/<name>.py, loaded by path: the package's dependencies are not installed yet."""
    spec = importlib.util.spec_from_file_location(f"_ade_{name}", HERE / "derive" / "native" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


#: what is shipped (templates/, generated/) and what in it is a build product, not a resource
resources = _load("resources")



def _extensions() -> list[Extension]:
    """One extension module per precision over the same sources (relative paths, as setuptools wants)."""
    c_dir = Path("generated") / "c"
    units = sorted((c_dir / p.name).as_posix() for p in (HERE / c_dir).glob("ade_*.c"))
    if not units:
        raise RuntimeError(f"no ade_*.c in {HERE / c_dir}: run `derive all` from a checkout first")
    digest = _load("digest").source_digest(HERE / c_dir)
    posix = os.name == "posix"
    out = []
    for precision, defs in (("double", []), ("float", [("ADE_SINGLE_PRECISION", None)])):
        name = f"_ade_{precision}"
        out.append(Extension(
            f"derive.native.{name}",
            sources=[*units, "derive/native/batch.c", "derive/native/module.c"],
            include_dirs=[c_dir.as_posix()],
            define_macros=[("ADE_MODULE", name), ("ADE_SOURCE_SHA256", digest), *defs],
            extra_compile_args=["-std=c99", "-O2"] if posix else [],
            libraries=["m"] if posix else [],
            py_limited_api=True,
        ))
    return out


class BuildExtPerModule(build_ext):
    """build_ext with a temporary folder per module: both modules compile the same source files with
    different macros, and a shared folder would let one module's objects stand in for the other's."""

    def finalize_options(self) -> None:
        super().finalize_options()
        self.parallel = None  # build_temp is switched per module below: one module at a time

    def build_extension(self, ext: Extension) -> None:
        base = self.build_temp
        self.build_temp = os.path.join(base, ext.name)
        try:
            super().build_extension(ext)
        finally:
            self.build_temp = base


class BuildPyWithResources(build_py):
    """build_py that also copies templates/ and generated/ (minus build products) into
    derive/_resources/ of the build. Editable installs skip it: they read the checkout."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        target = Path(self.build_lib) / "derive" / "_resources"
        shutil.rmtree(target, ignore_errors=True)
        for name in resources.SHIPPED:
            shutil.copytree(HERE / name, target / name, ignore=shutil.ignore_patterns(*resources.BUILD_PRODUCTS))


setup(
    ext_modules=_extensions(),
    cmdclass={"build_py": BuildPyWithResources, "build_ext": BuildExtPerModule},
    options={"bdist_wheel": {"py_limited_api": STABLE_ABI}},
)
