"""Both arms' complete models: the left arm as read from the model file, the right arm completed by
the sagittal mirror of the left arm's frames and mass properties (derive.symbolic.mirror).

This is the one place an arm name becomes a model; every later stage takes the model object.
"""

from __future__ import annotations

from functools import lru_cache, wraps
from pathlib import Path
from typing import Any, Callable, TypeVar

from derive.model.parse import ARMS, DATA_FILE, ArmModel, arm_model, check_arm, parsed_file
from derive.symbolic.mirror import MirrorMap, derive_map, mirror_model

F = TypeVar("F", bound=Callable[..., Any])


@lru_cache(maxsize=None)
def _load(arm: str, path: Path) -> ArmModel:
    p = parsed_file(path)
    left = arm_model("left", p, p["frames"], p["bodies"])
    if arm == "left":
        return left
    return mirror_model(left, arm_model("right", p, p["frames"], p["bodies"]))


def load_model(arm: str = "left", path: str | Path | None = None) -> ArmModel:
    """Load one arm from the model file ``path`` (default: the shipped model data).

    The right arm's fixed frames and bodies are the sagittal mirror of the left's. Bad data raise
    ``ValueError("model data: <field>: ...")``.
    """
    check_arm(arm)
    return _load(arm, Path(path).resolve() if path is not None else DATA_FILE)


def resolve(arm: str | ArmModel) -> ArmModel:
    """The model for ``arm``: an arm name of the shipped data (``"left"``/``"right"``) or a model object."""
    if isinstance(arm, ArmModel):
        return arm
    if isinstance(arm, str) and arm in ARMS:
        return load_model(arm)
    raise ValueError(f"arm must be one of {ARMS} or an ArmModel, got {arm!r}")


def per_model(fn: F) -> F:
    """Cache ``fn(model, *args)`` per model content; callers may pass an arm name or a model object."""
    cached = lru_cache(maxsize=None)(fn)

    @wraps(fn)
    def call(arm: str | ArmModel, *args: Any) -> Any:
        return cached(resolve(arm), *args)

    call.cache_clear = cached.cache_clear  # type: ignore[attr-defined]
    return call  # type: ignore[return-value]


@lru_cache(maxsize=None)
def mirror_map(path: Path | None = None) -> MirrorMap:
    """The left -> right mirror derived from the two DH tables of the model file (default: shipped data)."""
    return derive_map(load_model("left", path), load_model("right", path))
