"""The generated C library compiled into the package at install time: nothing needs a compiler at run
time. setup.py builds every generated/c/ade_*.c unit with the batch shim into two extension modules,
``derive.native._ade_double`` and ``derive.native._ade_float`` (ADE_SINGLE_PRECISION); each states
the sha256 of the sources it was built from (``SOURCE_SHA256``, derive.native.digest).

    lib = compiled.load("double")          # a derive.native.clib.Library over the installed module
    q, err, status = lib.ik(targets, seeds, "left")
    lib = compiled.library("double")       # the installed module if it is current, else a run-time build

In a checkout whose generated/c changed since the last install, the compiled module is stale:
:func:`load` refuses it, :func:`library` falls back to compiling generated/c now (derive.native.cbridge).
"""

from __future__ import annotations

import importlib
from functools import lru_cache
from types import ModuleType

from derive.native.clib import Library, check_precision
from derive.native.digest import source_digest
from derive.native.resources import generated_dir

MODULES = {"double": "derive.native._ade_double", "float": "derive.native._ade_float"}


def module(precision: str = "double") -> ModuleType:
    """The extension module of ``precision``; ImportError naming the fix when the package was installed
    without it."""
    check_precision(precision)
    try:
        return importlib.import_module(MODULES[precision])
    except ImportError as exc:
        raise ImportError(f"{MODULES[precision]} is not built: install the package (pip install . or "
                          f"pip install -e .) with a C compiler present ({exc})") from exc


def available(precision: str = "double") -> bool:
    """True when the compiled module of ``precision`` is installed."""
    try:
        module(precision)
    except ImportError:
        return False
    return True


def source_sha256(precision: str = "double") -> str:
    """The sha256 of the generated C sources the installed module was compiled from."""
    return str(module(precision).SOURCE_SHA256)


def current_sha256() -> str:
    """The sha256 of the generated C sources this package reads now (checkout or packaged copy)."""
    return source_digest(generated_dir() / "c")


def is_current(precision: str = "double") -> bool:
    """True when the installed module was compiled from the generated C this package reads now."""
    return available(precision) and source_sha256(precision) == current_sha256()


@lru_cache(maxsize=None)
def load(precision: str = "double") -> Library:
    """The installed module of ``precision`` as a Library (cached). RuntimeError when it is stale."""
    mod = module(precision)
    if mod.SOURCE_SHA256 != current_sha256():
        raise RuntimeError(f"{mod.__name__} was compiled from other sources than {generated_dir() / 'c'} "
                           "(regenerated since the install?): reinstall the package")
    return Library(mod.__file__, precision)


def library(precision: str = "double") -> Library:
    """The installed module when it is current, else the library compiled now from generated/c."""
    if is_current(precision):
        return load(precision)
    from derive.native import cbridge

    return cbridge.load(precision)
