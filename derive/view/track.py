"""The IK target's follower: where the arm goes when its target moves, through the compiled ade_ik.

ade_ik returns the in-limit configuration closest to its seed (sum of squared joint differences); seeded
at the arm's current pose, successive targets of a drag give a continuous motion (docs/c-ik.md: the
tracking start). Unreachable target: ade_ik's closest in-limit configuration and its distance, which the
view holds and shows. Base frame of the arm, m; joint angles in rad (the document's theta).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np


@dataclass(frozen=True)
class Follow:
    """One answer of :func:`follow`: q (4,) rad, the tool's distance to the target (m), the C status name
    ("ADE_OK": within ADE_IK_TOL_M, "ADE_E_UNREACHABLE": the closest in-limit pose)."""

    q: np.ndarray
    error_m: float
    status: str

    @property
    def reached(self) -> bool:
        return self.status == "ADE_OK"


@lru_cache(maxsize=None)
def library():  # type: ignore[no-untyped-def]
    """The compiled C library in double (the installed module, else a build of generated/c now)."""
    from derive.native import compiled

    return compiled.library("double")


def tolerance_m() -> float:
    """ADE_IK_TOL_M of the double build (1e-9 m), read from the generated header, not re-typed."""
    import re

    from derive.native.resources import generated_dir

    text = (generated_dir() / "c" / "ade_arm.h").read_text(encoding="utf-8")
    found = re.findall(r"#define ADE_IK_TOL_M ([0-9.eE+-]+)\s*$", text, flags=re.M)
    return float(found[-1])


def knows(model: object) -> bool:
    """True when the compiled ade_ik is of ``model`` (the shipped model: the C knows only the model it
    was generated from, derive.numeric.generated)."""
    from derive.numeric import generated

    return generated.function(model, "where") is not None


def follow(arm: str, target_m: object, q_now: object) -> Follow:
    """The pose for ``target_m`` (3,) in the arm's base frame (m), seeded at ``q_now`` (4,) rad.
    ValueError for a non-finite target or pose."""
    from derive.native.clib import STATUS

    t = np.asarray(target_m, dtype=float).reshape(1, 3)
    s = np.asarray(q_now, dtype=float).reshape(1, 4)
    if not (np.isfinite(t).all() and np.isfinite(s).all()):
        raise ValueError(f"IK target and pose must be finite, got {t.ravel()} and {s.ravel()}")
    q, err, status = library().ik(t, s, arm)
    name = STATUS[int(status[0])]
    if name not in ("ADE_OK", "ADE_E_UNREACHABLE"):
        raise ValueError(f"ade_ik: {name} for target {t.ravel()}")
    return Follow(q=q[0].copy(), error_m=float(err[0]), status=name)


def where(arm: str, q: object) -> np.ndarray:
    """ade_where of the compiled library: the tool frame in the base frame (4, 4), m."""
    T, status = library().where(np.asarray(q, dtype=float).reshape(1, 4), arm)
    if int(status[0]) != 0:
        raise ValueError(f"ade_where: status {int(status[0])} for q {q}")
    return T[0].reshape(4, 4)
