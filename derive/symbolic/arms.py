"""Both arms' complete models: the left arm as read from the model file, the right arm completed by
the sagittal mirror of the left arm's frames and mass properties (derive.symbolic.mirror).

This is the one place an arm name becomes a model; every later stage takes the model object.
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache, wraps
from pathlib import Path
from types import MappingProxyType
from typing import Any, Callable, TypeVar

from derive.model.parse import ARMS, DATA_FILE, ArmModel, FixedFrame, arm_model, check_arm, parse_blob
from derive.symbolic.mirror import MirrorMap, derive_map, mirror_model

F = TypeVar("F", bound=Callable[..., Any])


@lru_cache(maxsize=32)
def _from_blob(arm: str, blob: bytes) -> ArmModel:
    """One arm of the model file whose bytes are ``blob`` (cached by content, so an edited file is
    re-read and re-mirrored, an unchanged one is not)."""
    p = parse_blob(blob)
    left = arm_model("left", p, p["frames"], p["bodies"])
    if arm == "left":
        return left
    return mirror_model(left, arm_model("right", p, p["frames"], p["bodies"]))


@lru_cache(maxsize=None)
def _shipped(arm: str) -> ArmModel:
    """The shipped model data's arm, read once per process."""
    return _from_blob(arm, DATA_FILE.read_bytes())


def load_model(arm: str = "left", path: str | Path | None = None) -> ArmModel:
    """Load one arm from the model file ``path`` (default: the shipped model data).

    The file is read on every call with a ``path`` and parsed again only when its bytes changed.
    The right arm's fixed frames and bodies are the sagittal mirror of the left's. Bad data raise
    ``ValueError("model data: <field>: ...")`` (docs/model-file.md); a missing file raises OSError.
    """
    check_arm(arm)
    if path is None:
        return _shipped(arm)
    return _from_blob(arm, Path(path).read_bytes())


def load_model_file(arm: str, name: str | Path) -> ArmModel:
    """:func:`load_model` of the model file ``name`` for a command line: every problem is one
    ValueError that starts with the file's name ("calibrated.toml: model data: bodies.tilt.mass: ...",
    "calibrated.toml: no such model file")."""
    check_arm(arm)
    path = Path(name)
    if not path.exists():
        raise ValueError(f"{name}: no such model file")
    if not path.is_file():
        raise ValueError(f"{name}: not a file (a directory?), expected a model file (TOML)")
    try:
        blob = path.read_bytes()
    except OSError as exc:
        raise ValueError(f"{name}: cannot read the model file ({exc.strerror or exc})") from None
    if not blob.strip():
        raise ValueError(f"{name}: empty model file (expected TOML, see docs/model-file.md)")
    try:
        return _from_blob(arm, blob)
    except ValueError as exc:
        raise ValueError(f"{name}: {exc}") from None


def resolve(arm: str | ArmModel) -> ArmModel:
    """The model for ``arm``: an arm name of the shipped data (``"left"``/``"right"``) or a model object.
    Cheap: a type check and, for a name, a cached lookup."""
    if isinstance(arm, ArmModel):
        return arm
    if isinstance(arm, str) and arm in ARMS:
        return _shipped(arm)
    raise ValueError(f"arm must be one of {ARMS} or an ArmModel, got {arm!r}")


def per_model(fn: F) -> F:
    """Cache ``fn(model, *args)`` per model content; callers may pass an arm name or a model object."""
    cached = lru_cache(maxsize=None)(fn)

    @wraps(fn)
    def call(arm: str | ArmModel, *args: Any) -> Any:
        return cached(resolve(arm), *args)

    call.cache_clear = cached.cache_clear  # type: ignore[attr-defined]
    call.cache_info = cached.cache_info  # type: ignore[attr-defined]
    return call  # type: ignore[return-value]


def structural_twin(model: ArmModel) -> ArmModel:
    """``model`` with every number that is a symbol in the derivation set to NaN: what a
    :func:`per_structure` function is given, so that reading a number there shows up as NaN."""
    nan = float("nan")
    return replace(
        model,
        distances=MappingProxyType({k: nan for k in model.distances}),
        q_min=(nan,) * 4, q_max=(nan,) * 4, gripper_min=(nan,) * 2, gripper_max=(nan,) * 2,
        frames=MappingProxyType({n: FixedFrame((nan, nan, nan), f.rotation) for n, f in model.frames.items()}),
        bodies=MappingProxyType({n: replace(b, mass=nan, com=(nan, nan, nan), inertia=((nan,) * 3,) * 3)
                                 for n, b in model.bodies.items()}),
        gravity_g=nan, position_sign=(nan,) * 4, torque_nm_per_unit=(nan,) * 4, data_hash="",
    )


def per_structure(fn: F) -> F:
    """Cache ``fn(model, *args)`` per the model's *structure* (ArmModel.structure), for a symbolic
    derivation whose expressions keep every model number as a symbol: a recalibrated model (other
    numbers, same DH layout and frame rotations) reuses the derivation instead of repeating it.
    ``fn`` gets the :func:`structural_twin` (numbers NaN), never the caller's numbers."""
    cache: dict[tuple, Any] = {}

    @wraps(fn)
    def call(arm: str | ArmModel, *args: Any) -> Any:
        model = resolve(arm)
        key = (model.structure, args)
        if key not in cache:
            cache[key] = fn(structural_twin(model), *args)
        return cache[key]

    call.cache_clear = cache.clear  # type: ignore[attr-defined]
    return call  # type: ignore[return-value]


def mirror_map(path: str | Path | None = None) -> MirrorMap:
    """The left -> right mirror derived from the two DH tables of the model file (default: shipped data)."""
    return mirror_map_of(load_model("left", path), load_model("right", path))


@lru_cache(maxsize=None)
def mirror_map_of(left: ArmModel, right: ArmModel) -> MirrorMap:
    """The left -> right mirror of two arm models (cached by content)."""
    return derive_map(left, right)
