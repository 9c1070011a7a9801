"""The committed generated model code (generated/python/ade_model.py, derive.emit.numpy_code) at run time.

    fn = function(model, "where")   # None unless ``model`` is the model the code was generated from
    entries = fn(q, NUMPY)           # or fn(q_sx, casadi): the entries row-major (SHAPES)

The code is used only for a model equal to the shipped one it was generated from (same data sha256 and
equal content); for any other model (another file, a recalibrated copy) :func:`function` returns None
and the caller takes the SymPy route. Nothing here imports SymPy or CasADi.
"""

from __future__ import annotations

import importlib.util
from functools import lru_cache
from types import ModuleType, SimpleNamespace
from typing import Callable

import numpy as np

from derive.model.parse import ArmModel
from derive.native.resources import generated_dir
from derive.symbolic.arms import load_model, resolve

#: The math namespace of the generated code over NumPy arrays.
NUMPY = SimpleNamespace(sin=np.sin, cos=np.cos, tan=np.tan, atan2=np.arctan2, acos=np.arccos, asin=np.arcsin,
                        atan=np.arctan, sqrt=np.sqrt, fmax=np.fmax, fmin=np.fmin, pi=np.pi)
PATH = ("python", "ade_model.py")


@lru_cache(maxsize=None)
def module() -> ModuleType | None:
    """The generated module (loaded once by path from generated/), or None when it is missing."""
    path = generated_dir().joinpath(*PATH)
    if not path.is_file():
        return None
    spec = importlib.util.spec_from_file_location("derive_generated_ade_model", path)
    mod = importlib.util.module_from_spec(spec)  # type: ignore[arg-type]
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod


def is_shipped(model: str | ArmModel) -> bool:
    """True when ``model`` (an arm name or a model) equals the shipped model of its arm (cheap: a hash
    check, then equality)."""
    model = resolve(model)
    shipped = load_model(model.arm)
    return model is shipped or (model.data_hash == shipped.data_hash and model == shipped)


def function(model: str | ArmModel, name: str) -> Callable[..., tuple] | None:  # type: ignore[type-arg]
    """The generated ``name`` ("fk", "where", "jacobian_base", "jacobian_tool", "gravity", "point1",
    "point2", "simplified_ik") of ``model``'s arm, or None when ``model`` is not the model the code was generated from."""
    model = resolve(model)
    mod = module()
    if mod is None or not is_shipped(model) or mod.MODEL_SHA256 != model.data_hash:
        return None
    return mod.FUNCTIONS[(model.arm, name)]  # type: ignore[no-any-return]


def shape(name: str) -> tuple[int, int]:
    """(rows, cols) of the generated function ``name``."""
    return tuple(module().SHAPES[name])  # type: ignore[union-attr,return-value]


def evaluate(fn: Callable[..., tuple], name: str, columns: np.ndarray, *extra: float) -> np.ndarray:  # type: ignore[type-arg]
    """``fn`` over a batch: ``columns`` (k, N) inputs (one row per input coordinate) -> (N, rows, cols);
    constant entries are broadcast."""
    n = columns.shape[1]
    entries = fn(columns, *extra, NUMPY)
    out = np.empty((n, len(entries)))
    for i, e in enumerate(entries):
        out[:, i] = e
    return out.reshape((n, *shape(name)))
