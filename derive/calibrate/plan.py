"""Planning a measurement campaign: N in-limit poses that make every base parameter and every torque
offset identifiable, chosen greedily for D-optimality (largest log det of the information matrix).

Candidates: a grid over joints 2-4 kept LIMIT_MARGIN_DEG inside the limits. Joint 1 stays at 0: its
axis is vertical (gravity along -z0), so it changes no static torque. Columns are scaled by the
fit's prior scales (derive.calibrate.fit.prior_scale) so that kg and kg*m compare.
"""

from __future__ import annotations

import numpy as np

from derive.model.parse import ArmModel
from derive.symbolic.arms import resolve
from derive.symbolic.regressor import base_values
from derive.calibrate.fit import design, normalized_condition, prior_scale

LIMIT_MARGIN_DEG = 10.0
GRID_STEP_DEG = 10.0
#: Gains (log det) within this of the best tie. Poses related by a symmetry of the arm (theta3 -> -theta3,
#: say) give equal information: the first such candidate in grid order is taken, so that round-off, which
#: differs between machines, never picks the plan.
GAIN_TIE = 1e-9
#: Most poses one plan proposes: far more than a static campaign needs (the conditioning stops
#: improving after a few dozen), and the greedy search stays under about a minute.
MAX_PLAN_POSES = 1000


def candidate_poses(model: ArmModel, margin_deg: float = LIMIT_MARGIN_DEG, step_deg: float = GRID_STEP_DEG) -> np.ndarray:
    """In-limit grid poses (rad), (M, 4), each joint at least ``margin_deg`` from its limits."""
    axes = []
    for lo, hi in zip(model.q_min[1:], model.q_max[1:]):
        a, b = np.degrees(lo) + margin_deg, np.degrees(hi) - margin_deg
        axes.append(np.radians(np.arange(a, b + 1e-9, step_deg)))
    g = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    return np.column_stack([np.zeros(len(g)), g])


def plan_poses(arm: str | ArmModel, n: int) -> np.ndarray:
    """``n`` distinct poses (rad), (n, 4), chosen greedily to maximise log det of the scaled
    information matrix of (beta, offsets); of equal gains (within GAIN_TIE) the first candidate of the
    grid. Raises ValueError if n cannot identify every unknown."""
    model = resolve(arm)
    cand = candidate_poses(model)
    s = prior_scale(base_values(model))
    if n * 4 < len(s):
        raise ValueError(f"--plan {n}: at least {int(np.ceil(len(s) / 4))} poses are needed for {len(s)} unknowns")
    if n > min(MAX_PLAN_POSES, len(cand)):
        raise ValueError(f"--plan {n}: at most {min(MAX_PLAN_POSES, len(cand))} poses per plan "
                         f"({len(cand)} distinct candidate poses on the {GRID_STEP_DEG:g} deg grid)")
    a, cells = design(model, cand, np.ones((len(cand), 4), bool))
    blocks = (a * s).reshape(len(cand), 4, -1)
    info = 1e-9 * np.eye(len(s))
    chosen: list[int] = []
    for _ in range(n):
        gain = np.linalg.slogdet(info + np.einsum("kri,krj->kij", blocks, blocks))[1]
        gain[chosen] = -np.inf  # distinct poses
        best = int(np.flatnonzero(gain >= gain.max() - GAIN_TIE)[0])
        chosen.append(best)
        info = info + blocks[best].T @ blocks[best]
    return cand[chosen]


def conditioning(arm: str | ArmModel, q: np.ndarray, mask: np.ndarray | None = None) -> dict[str, float | int | None]:
    """Rank and condition number (unit-norm columns) of the design of (beta, offsets) at poses q."""
    model = resolve(arm)
    q = np.atleast_2d(q)
    a, _ = design(model, q, np.ones(q.shape, bool) if mask is None else mask)
    cond = normalized_condition(a)
    return {"poses": len(q), "readings": int(a.shape[0]), "unknowns": int(a.shape[1]),
            "rank": int(np.linalg.matrix_rank(a)), "condition_number": None if not np.isfinite(cond) else cond}
