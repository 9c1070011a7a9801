"""The sagittal mirror between the left and the right arm, derived from their two DH tables.

The document measured mass properties on the left arm only. The right arm is the mirror image of
the left through the robot's sagittal plane. We find, by computation, the reflection M of the base
frame (which axis flips) and the joint sign map s such that every DH frame origin of the right arm
at s*q is the mirror of the left arm's at q, then the constant axis flips D_i = R'_i^T M R_i of each
link frame. Points fixed in link i map by D_i; inertias by D_i I D_i.

Two routes to the same map: :func:`numeric_map` (the candidate search and the flips at sample joint
angles, NumPy only: what completing a model on the query path uses, so loading the right arm needs no
SymPy) and :func:`derive_map` (the same search, then the survivor proved symbolically on the kinematic
chains: what ``derive all`` and the tests use, derive.symbolic.arms.mirror_map).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, replace
from types import MappingProxyType

from typing import TYPE_CHECKING

import numpy as np

from derive.model.parse import ArmModel, Body, FixedFrame

if TYPE_CHECKING:
    import sympy as sp

_AXES = "xyz"


@dataclass(frozen=True)
class MirrorMap:
    """right(s * q) = M left(q) M-frame-wise. ``plane_normal``: the base axis M negates;
    ``joint_signs``: s; ``frame_flips[i]``: diagonal of D_i for frames 0..4."""

    plane_normal: str
    joint_signs: tuple[int, int, int, int]
    frame_flips: tuple[tuple[int, int, int], ...]


def _chains(left: ArmModel, right: ArmModel, signs: tuple[int, ...]) -> tuple[list[sp.Matrix], list[sp.Matrix]]:
    import sympy as sp  # the symbolic proof only (kept off the query path)

    from derive.symbolic.dh import dh_chain
    from derive.symbolic.symbols import Q

    def accumulate(ts: list[sp.Matrix]) -> list[sp.Matrix]:
        out, acc = [sp.eye(4)], sp.eye(4)
        for t in ts:
            acc = acc * t
            out.append(acc)
        return out

    return accumulate(dh_chain(left.dh)), accumulate(dh_chain(right.dh, tuple(s * q for s, q in zip(signs, Q))))


def _dh_floats(model: ArmModel) -> list[tuple[float, float, float, float]]:
    """``model``'s DH rows as floats (alpha, a, d, theta_offset), distances substituted."""
    return [(r.alpha, r.a.evaluate(model.distances), r.d.evaluate(model.distances), r.theta_offset) for r in model.dh]


def _numeric_chain(dh: list[tuple[float, float, float, float]], q: np.ndarray) -> list[np.ndarray]:
    """Frames 0..4 of a float DH table at joint angles ``q``, base frame: the numeric twin of
    derive.symbolic.dh.link_transform, for the fast candidate search only (the survivor is proved
    symbolically on the kinematics chains)."""
    out, acc = [np.eye(4)], np.eye(4)
    for (alpha, a, d, offset), qi in zip(dh, q):
        ca, sa = np.cos(alpha), np.sin(alpha)
        ct, st = np.cos(offset + qi), np.sin(offset + qi)
        acc = acc @ np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])
        out.append(acc)
    return out


def _numeric_residual(left: list, right: list, m: np.ndarray) -> float:
    """Worst violation, over joint samples, of: right origin at s*q = M left origin at q, and R'^T M R
    the same at every q (a constant axis map). ``left``/``right``: per sample, the frames 0..4 of the
    left arm at q and of the right arm at s*q (_numeric_chain)."""
    worst, flips = 0.0, None
    for chain_l, chain_r in zip(left, right):
        now = []
        for nl, nr in zip(chain_l, chain_r):
            worst = max(worst, float(np.abs(nr[:3, 3] - m @ nl[:3, 3]).max()))
            now.append(nr[:3, :3].T @ m @ nl[:3, :3])
        if flips is not None:
            worst = max(worst, max(float(np.abs(a - b).max()) for a, b in zip(now, flips)))
        if worst >= 1e-12:
            return worst  # rejected: the other samples cannot bring it back
        flips = now
    return worst


def _search(left: ArmModel, right: ArmModel) -> tuple[int, tuple[int, ...]]:
    """The unique (reflection axis index, joint signs) that passes the numeric check; ValueError otherwise."""
    qs = np.random.default_rng(0).uniform(-np.pi, np.pi, (3, 4))
    dh_left, dh_right = _dh_floats(left), _dh_floats(right)
    chains_left = [_numeric_chain(dh_left, q) for q in qs]
    found = []
    for signs in itertools.product((1, -1), repeat=4):
        chains_right = [_numeric_chain(dh_right, np.array(signs) * q) for q in qs]
        for axis in range(3):
            m = np.eye(3)
            m[axis, axis] = -1
            if _numeric_residual(chains_left, chains_right, m) < 1e-12:
                found.append((axis, signs))
    if len(found) != 1:
        raise ValueError(f"mirror: expected exactly one reflection/joint-sign map, found {len(found)}: "
                         "the right arm's DH table (arms.right.dh) must be the sagittal mirror image of the left's")
    return found[0]


def numeric_map(left: ArmModel, right: ArmModel) -> MirrorMap:
    """The mirror map by the numeric search alone: the flips D_i = R'_i^T M R_i at a sample joint vector,
    rounded to the +-1 diagonal that the search checked constant (to 1e-12) over other samples."""
    axis, signs = _search(left, right)
    m = np.eye(3)
    m[axis, axis] = -1
    q = np.random.default_rng(1).uniform(-np.pi, np.pi, 4)
    flips = []
    for nl, nr in zip(_numeric_chain(_dh_floats(left), q), _numeric_chain(_dh_floats(right), np.array(signs) * q)):
        d = nr[:3, :3].T @ m @ nl[:3, :3]
        diag = np.round(np.diag(d))
        if not np.allclose(d, np.diag(diag), atol=1e-9):
            raise ValueError(f"mirror: axis map R'^T M R is not a constant diagonal: {d}")
        flips.append(tuple(int(v) for v in diag))
    return MirrorMap(_AXES[axis], signs, tuple(flips))  # type: ignore[arg-type]


def derive_map(left: ArmModel, right: ArmModel) -> MirrorMap:
    """Search every (reflection axis, joint signs) numerically; prove the unique survivor symbolically."""
    import sympy as sp  # the symbolic proof only (kept off the query path)

    from derive.symbolic.algebra import canonical, is_zero

    axis, signs = _search(left, right)
    lt, rt = _chains(left, right, signs)
    m_sym = sp.eye(3)
    m_sym[axis, axis] = -1
    flips = []
    for tl, tr in zip(lt, rt):
        if not all(is_zero(e) for e in tr[:3, 3] - m_sym * tl[:3, 3]):
            raise ValueError("mirror: frame origins agree numerically but not symbolically")
        d = (tr[:3, :3].T * m_sym * tl[:3, :3]).applyfunc(canonical)
        if d.free_symbols or d != sp.diag(*d.diagonal()):
            raise ValueError(f"mirror: axis map R'^T M R is not a constant diagonal: {d}")
        flips.append(tuple(int(v) for v in d.diagonal()))
    return MirrorMap(_AXES[axis], signs, tuple(flips))


def _fixed_frame_flip(frame: FixedFrame, d4: np.ndarray) -> np.ndarray:
    """D_X for a frame fixed to link 4, keeping its rotation R_4X: R_4X^T D_4 R_4X (a diagonal,
    as R_4X is a signed permutation). The mirrored frame keeps right-handedness by negating the
    one axis parallel to the link-4 axis that D_4 flips."""
    r = np.array(frame.rotation)
    d = r.T @ d4 @ r
    if not np.allclose(d, np.diag(np.diag(d))):
        raise ValueError("mirror: fixed frame is not axis-aligned with frame 4; cannot pick its mirrored axes")
    return d


def mirror_model(left: ArmModel, right: ArmModel) -> ArmModel:
    """``right`` (DH table, limits) completed with the mirror of the left arm's frames and bodies, by the
    numeric map (:func:`numeric_map`; :func:`derive_map` proves the same map symbolically)."""
    mm = numeric_map(left, right)
    flips = {str(i): np.diag(f) for i, f in enumerate(mm.frame_flips)}
    frames = {}
    for name, frame in left.frames.items():
        frames[name] = FixedFrame(tuple(float(v) for v in flips["4"] @ np.array(frame.origin)), frame.rotation)  # type: ignore[arg-type]
        flips[name] = _fixed_frame_flip(frame, flips["4"])
    bodies = {}
    for name, body in left.bodies.items():
        d = flips[body.frame]
        bodies[name] = Body(
            name=name,
            frame=body.frame,
            mass=body.mass,
            com=tuple(float(v) for v in d @ np.array(body.com)),  # type: ignore[arg-type]
            inertia=tuple(tuple(float(v) for v in row) for row in d @ np.array(body.inertia) @ d),  # type: ignore[arg-type]
        )
    return replace(right, frames=MappingProxyType(frames), bodies=MappingProxyType(bodies))
