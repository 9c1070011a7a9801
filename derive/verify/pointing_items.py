"""Items pointing.solution1/2: do the printed pan/tilt formulas aim the y_2 axis at the target?

Targets (x_a, y_a, z_a) are in the base frame (m), angles in rad. A formula passes for a target when
the angle between y_2 (at q = (pan, tilt, 0, 0)) and the ray from the frame-2 origin to the target is
below POINTING_TOLERANCE_RAD. Left arm.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any, Callable, Mapping

import numpy as np
import sympy as sp

from derive.model.parse import ArmModel
from derive.verify import document as docmod
from derive.symbolic import kinematics as kin
from derive.symbolic import pointing as pnt
from derive.numeric.api import compile_matrix
from derive.symbolic.symbols import Q
from derive.verify.common import Doc, left_model, make_item

QUADRANTS = {"x>0,y>0": (1, 1), "x<0,y>0": (-1, 1), "x<0,y<0": (-1, -1), "x>0,y<0": (1, -1)}
POINTING_TOLERANCE_RAD = 1e-6

PanTilt = Callable[[np.ndarray], np.ndarray]  # targets (N, 3) m -> (N, 2) rad


def pointing_targets(rng: np.random.Generator, per_quadrant: int = 200) -> dict[str, np.ndarray]:
    """Random targets (m, base frame) per quadrant of (x, y), with d2 < rho < 0.7 m, |z| < 0.6 m."""
    d2 = abs(left_model().distances["d2"])
    out = {}
    for name, (sx, sy) in QUADRANTS.items():
        rho = rng.uniform(1.05 * d2, 0.7, per_quadrant)
        phi = rng.uniform(0.01, np.pi / 2 - 0.01, per_quadrant)
        z = rng.uniform(-0.6, 0.6, per_quadrant)
        out[name] = np.column_stack([sx * rho * np.cos(phi), sy * rho * np.sin(phi), z])
    return out


def t02() -> Callable[..., np.ndarray]:
    """Compiled 0_2T(q) of the left arm, (N, 4, 4) for q columns theta1..theta4 (rad)."""
    return _t02(left_model())


@lru_cache(maxsize=None)
def _t02(model: ArmModel) -> Callable[..., np.ndarray]:
    return compile_matrix(kin.base_transforms(model)[1], Q, model)


def pointing_error(pan_tilt: np.ndarray, targets: np.ndarray) -> np.ndarray:
    """Angle (rad) between the y_2 axis at q = (pan, tilt, 0, 0) and the ray O_2 -> target."""
    n = len(targets)
    t = t02()(pan_tilt[:, 0], pan_tilt[:, 1], np.zeros(n), np.zeros(n))
    ray = targets - t[:, :3, 3]
    cos = np.einsum("ij,ij->i", t[:, :3, 1], ray) / np.linalg.norm(ray, axis=1)
    return np.arccos(np.clip(cos, -1.0, 1.0))


def _pan_tilt_function(pan: sp.Expr, tilt: sp.Expr) -> PanTilt:
    f = compile_matrix(sp.Matrix([pan, tilt]), pnt.TARGET, left_model())
    return lambda tg: f(*tg.T)[..., 0]


def _pointing_stats(fn: PanTilt, targets: dict[str, np.ndarray], tol: float) -> dict:
    """Fraction of targets pointed at (overall and per quadrant), opposite-direction and NaN counts."""
    per, total, ok, opposite, nan = {}, 0, 0, 0, 0
    for name, tg in targets.items():
        with np.errstate(all="ignore"):
            err = pointing_error(fn(tg), tg)
        good = np.isfinite(err) & (err < tol)
        per[name] = float(np.mean(good))
        total, ok = total + len(tg), ok + int(good.sum())
        opposite += int(np.sum(np.isfinite(err) & (err > np.pi - tol)))
        nan += int(np.sum(~np.isfinite(err)))
    return {"fraction_ok": ok / total, "per_quadrant": per, "targets": total,
            "opposite_direction": opposite, "non_finite": nan}


def _atan_to_atan2(e: sp.Expr) -> sp.Expr:
    """atan(a/b) -> atan2(a, b): the quadrant-correct angle of (b, a)."""
    return e.replace(sp.atan, lambda arg: sp.atan2(*sp.fraction(sp.together(arg))))


def _sqrt_denominators(e: sp.Expr) -> sp.Expr:
    """atan2(a, b) with a polynomial (sqrt-free, non-monomial) b -> atan2(a, sqrt(b))."""
    def fix(a: sp.Expr, b: sp.Expr) -> sp.Expr:
        return sp.atan2(a, sp.sqrt(b) if b.is_Add and not b.has(sp.sqrt) else b)
    return e.replace(sp.atan2, fix)


#: Candidate corrections of the printed pointing formulas, each tested by computation.
POINTING_HYPOTHESES: dict[str, Callable[[sp.Expr], sp.Expr]] = {
    "atan(a/b) -> atan2(a, b)": _atan_to_atan2,
    "atan2 and sqrt restored in the tilt denominator": lambda e: _sqrt_denominators(_atan_to_atan2(e)),
}


def _pstr(e: sp.Expr) -> str:
    names = dict(zip(pnt.TARGET, sp.symbols("xa ya za")))
    return str(e.xreplace(names))


def _hypotheses(it: Mapping[str, Any], targets: dict[str, np.ndarray], tol: float) -> dict[str, dict]:
    """Each POINTING_HYPOTHESES correction applied to the printed pan and tilt, with its statistics."""
    hyp = {}
    for name, fix in POINTING_HYPOTHESES.items():
        fixed = [fix(docmod.parse(it[k])) for k in ("pan", "tilt")]
        hyp[name] = {"pan": _pstr(fixed[0]), "tilt": _pstr(fixed[1]),
                     **_pointing_stats(_pan_tilt_function(*fixed), targets, tol)}
    return hyp


def _pointing_correct(ref: tuple[sp.Expr, sp.Expr], hyp: dict[str, dict]) -> str:
    correct = f"pan = {_pstr(ref[0])}, tilt = {_pstr(ref[1])} (derive.symbolic.pointing)"
    fixed_ok = [v for v in hyp.values() if v["fraction_ok"] == 1.0]
    if fixed_ok:
        correct = f"pan = {fixed_ok[0]['pan']}, tilt = {fixed_ok[0]['tilt']}; equivalently {correct}"
    return correct


def _pointing_detail(theirs: dict, ours: dict, hyp: dict[str, dict], solution: int, tol: float) -> str:
    fails = [k for k, v in theirs["per_quadrant"].items() if v < 1.0]
    return (f"points y_2 at the target for {theirs['fraction_ok']:.0%} of targets"
            + (f" (fails for {', '.join(fails)})" if fails else "") + "; "
            f"y_2 passes through the target (angle < {tol} rad) for {theirs['fraction_ok']:.1%} of "
            f"{theirs['targets']} random targets (rho > d2); per quadrant "
            + ", ".join(f"{k}: {v:.0%}" for k, v in theirs["per_quadrant"].items())
            + (f"; fails in {', '.join(fails)}" if fails else "")
            + f"; {theirs['opposite_direction']} targets pointed at in the opposite direction"
            + f"; derive.symbolic.pointing solution {solution}: {ours['fraction_ok']:.1%}; hypotheses: "
            + ", ".join(f"{k}: {v['fraction_ok']:.1%}" for k, v in hyp.items()))


def check_pointing(item_id: str, doc: Doc, rng: np.random.Generator) -> dict:
    """The printed formulas vs derive.symbolic.pointing on random targets; match iff every target is pointed at."""
    it = docmod.item(doc, item_id)
    solution = 1 if item_id.endswith("1") else 2
    tol = POINTING_TOLERANCE_RAD
    targets = pointing_targets(rng)
    theirs = _pointing_stats(_pan_tilt_function(docmod.parse(it["pan"]), docmod.parse(it["tilt"])), targets, tol)
    ref = pnt.pointing(left_model())[solution]
    ours = _pointing_stats(_pan_tilt_function(*ref), targets, tol)
    status = "match" if theirs["fraction_ok"] == 1.0 else "mismatch"
    hyp = _hypotheses(it, targets, tol)
    derived = {"correct": _pointing_correct(ref, hyp), "document_formula": theirs, "derived_formula": ours,
               "tolerance_rad": tol, "hypotheses": hyp}
    detail = _pointing_detail(theirs, ours, hyp, solution, tol)
    return make_item(item_id, it, status, {"pan": it["pan"], "tilt": it["tilt"]}, derived, detail)
