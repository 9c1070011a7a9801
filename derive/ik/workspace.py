"""Exact workspace bounds: min and max distance (m) of the tool origin from the base origin.

The distance r(q) = |0p_T(q)| (tool origin in the base frame, m) is taken from the symbolic WHERE of
the arm (derive.symbolic.kinematics.where, model numbers substituted) and optimised within the joint limits
(rad) two independent ways:
- CasADi/IPOPT (casadi.nlpsol) on r^2 from several starting points, box-constrained to the limits;
- dense sampling on a regular grid over theta2..theta4 (theta1 is a rotation about z0, which passes
  through the base origin, so it cannot change the distance: :func:`invariance` tests that claim
  numerically rather than assuming it).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Callable

import casadi as ca
import numpy as np
import sympy as sp

from derive.model.parse import ArmModel
from derive.symbolic.arms import resolve
from derive.symbolic import kinematics as kin
from derive.symbolic.symbols import Q, parameter_values

#: Default grid steps (rad) for theta2, theta3, theta4 in :func:`grid_bounds`.
GRID_STEPS = (np.radians(10.0), np.radians(1.0), np.radians(0.5))


@dataclass(frozen=True)
class Extremum:
    """One bound: ``distance`` (m) reached at joint vector ``q`` (rad)."""

    distance: float
    q: tuple[float, float, float, float]


@lru_cache(maxsize=None)
def squared_distance_expr(arm: str | ArmModel = "left") -> sp.Expr:
    """r^2(q) = |0p_T|^2 (m^2), model numbers substituted."""
    arm = resolve(arm)
    p = kin.where(arm)[:3, 3].xreplace(parameter_values(resolve(arm)))
    return sp.expand(sum((c**2 for c in p), sp.Integer(0)))


@lru_cache(maxsize=None)
def distance_function(arm: str | ArmModel = "left") -> Callable[..., np.ndarray]:
    """NumPy r(theta1, theta2, theta3, theta4) (m), broadcasting over array arguments."""
    p = kin.where(arm)[:3, 3].xreplace(parameter_values(resolve(arm)))
    f = sp.lambdify(Q, list(p), modules="numpy", cse=True)

    def r(*q: np.ndarray) -> np.ndarray:
        x, y, z = (np.asarray(c, dtype=float) for c in f(*q))
        return np.sqrt(x * x + y * y + z * z)

    return r


def invariance(arm: str | ArmModel = "left", n: int = 200, seed: int = 0) -> dict[str, float]:
    """Largest change of r (m) when theta1 alone, or theta2 alone, is redrawn within its limits,
    over ``n`` random in-limit joint vectors: {"theta1": ..., "theta2": ...}."""
    m = resolve(arm)
    rng = np.random.default_rng(seed)
    lo, hi = np.array(m.q_min), np.array(m.q_max)
    q = rng.uniform(lo, hi, size=(n, 4))
    r = distance_function(arm)
    base = r(*q.T)
    out = {}
    for k in (0, 1):
        q2 = q.copy()
        q2[:, k] = rng.uniform(lo[k], hi[k], size=n)
        out[f"theta{k + 1}"] = float(np.max(np.abs(r(*q2.T) - base)))
    return out


@lru_cache(maxsize=None)
def _solvers(arm: str) -> tuple[ca.Function, ca.Function]:
    x = ca.SX.sym("q", 4)
    f = sp.lambdify(Q, squared_distance_expr(arm), modules=[{"sin": ca.sin, "cos": ca.cos}])
    r2 = f(x[0], x[1], x[2], x[3])
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-12}
    lo = ca.nlpsol("ws_min", "ipopt", {"x": x, "f": r2}, opts)
    hi = ca.nlpsol("ws_max", "ipopt", {"x": x, "f": -r2}, opts)
    return lo, hi


def _starts(arm: str, n: int, seed: int) -> np.ndarray:
    m = resolve(arm)
    lo, hi = np.array(m.q_min), np.array(m.q_max)
    rng = np.random.default_rng(seed)
    return np.vstack([(lo + hi) / 2, rng.uniform(lo, hi, size=(n - 1, 4))])


def optimize_bounds(arm: str | ArmModel = "left", starts: int = 6, seed: int = 1) -> dict[str, Extremum]:
    """{"min", "max"}: IPOPT optima of r over the joint box, best over ``starts`` starting points."""
    m = resolve(arm)
    solvers = dict(zip(("min", "max"), _solvers(arm)))
    out = {}
    for name, solver in solvers.items():
        best: tuple[float, np.ndarray] | None = None
        for x0 in _starts(arm, starts, seed):
            sol = solver(x0=x0, lbx=list(m.q_min), ubx=list(m.q_max))
            q = np.clip(np.array(sol["x"]).ravel(), m.q_min, m.q_max)
            d = float(distance_function(arm)(*q))
            if best is None or (d < best[0] if name == "min" else d > best[0]):
                best = (d, q)
        assert best is not None
        out[name] = Extremum(best[0], tuple(float(v) for v in best[1]))  # type: ignore[arg-type]
    return out


def grid_axes(arm: str | ArmModel = "left", steps: tuple[float, float, float] = GRID_STEPS) -> list[np.ndarray]:
    """Regular grids (rad) over theta2, theta3, theta4, each including both limits."""
    m = resolve(arm)
    axes = []
    for k, h in zip((1, 2, 3), steps):
        n = int(np.ceil((m.q_max[k] - m.q_min[k]) / h)) + 1
        axes.append(np.linspace(m.q_min[k], m.q_max[k], n))
    return axes


def grid_bounds(arm: str | ArmModel = "left", steps: tuple[float, float, float] = GRID_STEPS) -> dict[str, Extremum]:
    """{"min", "max"}: extrema of r over the grid of :func:`grid_axes` (theta1 = 0)."""
    a2, a3, a4 = grid_axes(arm, steps)
    t2, t3, t4 = np.meshgrid(a2, a3, a4, indexing="ij")
    r = distance_function(arm)(0.0, t2, t3, t4)
    out = {}
    for name, idx in (("min", np.argmin(r)), ("max", np.argmax(r))):
        i = np.unravel_index(idx, r.shape)
        out[name] = Extremum(float(r[i]), (0.0, float(a2[i[0]]), float(a3[i[1]]), float(a4[i[2]])))
    return out


def grid_tolerance(arm: str | ArmModel = "left", steps: tuple[float, float, float] = GRID_STEPS) -> float:
    """How far (m) a grid extremum can be from the true one: r is Lipschitz in each joint with a
    constant at most the reach L = d2 + d3 + |a3| + |d4| + |tool origin| (a joint turning by h moves
    the tool by at most L h), and every point is within half a step of a grid node per axis."""
    m = resolve(arm)
    reach = sum(abs(m.distances[k]) for k in ("d2", "d3", "a3", "d4")) + float(np.linalg.norm(m.frames["tool"].origin))
    return float(reach * sum(h / 2 for h in steps))


def workspace_bounds(arm: str | ArmModel = "left") -> dict[str, object]:
    """Exact bounds (IPOPT) with the grid cross-check and the invariance test, as plain data."""
    opt, grid = optimize_bounds(arm), grid_bounds(arm)
    return {"optimum": opt, "grid": grid, "grid_tolerance": grid_tolerance(arm), "invariance": invariance(arm)}


def save_plot(path: Path, arm: str | ArmModel = "left", n: int = 20000, seed: int = 0) -> Path:
    """Save a PNG of the tool-origin point cloud over the joint limits (cf. the document's figure 4:
    top and side views, base frame, m) and the distance histogram with the exact bounds marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from derive.numeric.api import where

    m = resolve(arm)
    q = np.random.default_rng(seed).uniform(m.q_min, m.q_max, (n, 4))
    p = where(q, arm)[:, :3, 3]
    opt = optimize_bounds(arm)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.6))
    for a, (i, j), title in zip(ax[:2], ((0, 1), (0, 2)), ("top view (x0, y0)", "side view (x0, z0)")):
        a.scatter(p[:, i], p[:, j], s=0.3, alpha=0.3)
        a.set_aspect("equal")
        a.set_title(f"{resolve(arm).arm} arm, {title}")
        a.set_xlabel("xyz"[i] + "0 (m)")
        a.set_ylabel("xyz"[j] + "0 (m)")
    ax[2].hist(np.linalg.norm(p, axis=1), bins=80)
    for name, e in opt.items():
        ax[2].axvline(e.distance, color="k", ls="--", label=f"exact {name} {e.distance:.4f} m")
    ax[2].set_xlabel("|tool origin| (m)")
    ax[2].legend()
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
