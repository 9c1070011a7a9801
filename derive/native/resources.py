"""Where the package finds its templates and the committed generated files, in a checkout and installed.

Run from a source checkout (editable install, or ``python -m derive`` in the repository), the files
are the repository's own ``templates/`` and ``generated/``, so an edit there takes effect at once.
Installed from a wheel, they are the copies the build put into the package, ``derive/_resources/``
(setup.py, ``build_py``); those are read-only inputs: ``derive all`` never writes into the package
(see :func:`default_out`). Standard library only: setup.py loads this module by path before the
package's dependencies exist.
"""

from __future__ import annotations

from fnmatch import fnmatch
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parents[1]
#: The wheel's copy of the repository's templates/ and generated/ (written by setup.py's build_py).
PACKAGED = PACKAGE_DIR / "_resources"
#: The folders shipped into PACKAGED, by their names in the repository.
SHIPPED = ("templates", "generated", "examples")
#: What a local build leaves in them (make -C generated/c, an in-tree CMake build): not resources,
#: never shipped, not compared by the staleness test (fnmatch patterns on a file or folder name).
BUILD_PRODUCTS = ("*.o", "*.a", "*.so", "*.elf", "*.d", "*.map", ".*", "__pycache__", "build", "build-*",
                  "CMakeFiles", "CMakeCache.txt", "cmake_install.cmake")


def is_build_product(path: Path, root: Path) -> bool:
    """True when ``path`` (below ``root``) is, or lies in, a build product (BUILD_PRODUCTS)."""
    return any(fnmatch(part, pat) for part in Path(path).relative_to(root).parts for pat in BUILD_PRODUCTS)


def repo_root() -> Path | None:
    """The source checkout that holds this package, or None when it runs installed.

    A checkout is recognised by its pyproject.toml beside derive/ together with templates/ and
    generated/; a site-packages folder that happens to hold a ``templates`` folder of another
    distribution is not one."""
    root = PACKAGE_DIR.parent
    if (root / "pyproject.toml").is_file() and all((root / name).is_dir() for name in SHIPPED):
        return root
    return None


def _resource(name: str) -> Path:
    """The folder ``name`` (one of SHIPPED): the checkout's first, else the packaged copy."""
    root = repo_root()
    path = (root / name) if root is not None else (PACKAGED / name)
    if not path.is_dir():
        raise FileNotFoundError(f"derive: resource folder {name}/ not found at {path} (broken install? "
                                "reinstall the package, or run from a source checkout)")
    return path


def templates_dir() -> Path:
    """The Jinja2 templates (templates/c, templates/urdf, verification.md.j2)."""
    return _resource("templates")


def generated_dir() -> Path:
    """The committed generated files (generated/c, generated/urdf, verification.*): read them, do not
    write them when installed."""
    return _resource("generated")


def examples_dir() -> Path:
    """The example inputs (examples/document_readings.csv: the document's torque readings)."""
    return _resource("examples")


def default_out() -> Path:
    """Where ``derive all`` writes when no ``--out`` is given: the checkout's generated/ when run from
    source (it regenerates the committed files), else ./generated in the current directory, never
    the installed package."""
    root = repo_root()
    return (root / "generated") if root is not None else Path.cwd() / "generated"
