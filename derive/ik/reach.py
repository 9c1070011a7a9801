"""The reach shell: the least and the greatest distance (m) of the tool origin from the base origin
over the joint limits, for the message of an unreachable IK target.

The bounds are those of :func:`derive.ik.workspace.optimize_bounds` (IPOPT from several starts, about
1.5 s with its SymPy and CasADi set-up). For the shipped model they are the committed values below,
which tests/test_workspace.py checks against that computation (and against the model file's digest,
so a change of the shipped model fails the test until they are updated); an unreachable answer then
costs nothing more. Another model computes them once per process, on its first unreachable target.
Importing this module imports neither SymPy nor CasADi.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from derive.model.parse import ArmModel
from derive.numeric import generated
from derive.symbolic.arms import resolve

#: optimize_bounds of the shipped model (both arms: the right arm is the left one's mirror image, and
#: a mirror keeps distances), and the sha256 of the model data they were computed from.
SHIPPED_SHA256 = "61b2821a3999e6abcb9506d4d99c3c561fe2b8553d27afa49975aa5cd472b551"
SHIPPED_MIN_M = 0.40665140832192614
SHIPPED_MAX_M = 0.6030744151506291


@dataclass(frozen=True)
class ReachShell:
    """Distances (m) of the tool origin from the base origin: ``min_m`` to ``max_m`` over the limits."""

    min_m: float
    max_m: float

    def where(self, distance_m: float) -> str:
        """Where a target at ``distance_m`` from the base origin lies, in words."""
        shell = f"{self.min_m:.3f} to {self.max_m:.3f} m"
        if distance_m > self.max_m:
            return f"the target is {distance_m:.4f} m from the base origin, beyond the reach shell ({shell})"
        if distance_m < self.min_m:
            return f"the target is {distance_m:.4f} m from the base origin, inside the reach shell's hole ({shell})"
        return (f"the target is {distance_m:.4f} m from the base origin, within the reach shell ({shell}): "
                "out of reach for the joint limits, not for its distance")


def reach_shell(arm: str | ArmModel = "left") -> ReachShell:
    """The reach shell of ``arm`` (an arm name or a model): committed for the shipped model, else
    computed by derive.ik.workspace.optimize_bounds (once per model and process)."""
    model = resolve(arm)
    if model.data_hash == SHIPPED_SHA256 and generated.is_shipped(model):
        return ReachShell(SHIPPED_MIN_M, SHIPPED_MAX_M)
    return _computed(model)


@lru_cache(maxsize=None)
def _computed(model: ArmModel) -> ReachShell:
    from derive.ik.workspace import optimize_bounds

    b = optimize_bounds(model)
    return ReachShell(b["min"].distance, b["max"].distance)


def distance_m(target: object) -> float:
    """|target| (m): the distance of a point (base frame) from the base origin."""
    return float(np.linalg.norm(np.asarray(target, dtype=float)))
