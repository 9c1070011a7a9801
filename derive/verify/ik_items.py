"""Item ik.simplified: the printed simplified IK (a3 = d4 = dz = 0, theta3 = 0) on the full model.

Targets are tool positions (base frame, m) of random in-limit q; the printed theta2/theta4 formulas
are evaluated with pan/tilt' from the toolkit's atan2 pointing (solution 1) and l = |target - O_2|,
and the error is the distance (m) between the full-model WHERE at the returned q and the target.
Tolerance: |a3| + |d4| + |dz| (each neglected offset moves the tool by at most its length). Left arm.

Two routes are reported: the printed formulas (acos arguments clipped to [-1, 1], so every target gets
a q) and the toolkit's implementation derive.symbolic.pointing.simplified_ik (the "derived" route: no clipping,
NaN where the simplified two-link arm d3 / dy cannot reach, i.e. l outside [|d3 - dy|, d3 + dy]).
"""

from __future__ import annotations

from typing import Any, Callable, Mapping

import numpy as np
import sympy as sp

from derive.verify import document as docmod
from derive.symbolic import pointing as pnt
from derive.numeric.api import compile_matrix
from derive.symbolic.symbols import parameter_values
from derive.verify.common import Doc, below, left_model, make_item
from derive.verify.pointing_items import t02

Branch = tuple[int, int]  # (theta2 solution, theta4 solution) of the document, 1 or 2 each


def _ik_functions(it: Mapping[str, Any]) -> dict[Branch, Callable[..., np.ndarray]]:
    """{(theta2 solution, theta4 solution): f(theta2p, l) -> (theta2, theta4)} from the printed formulas;
    acos arguments are clipped to [-1, 1] (targets the simplified model cannot reach exactly)."""
    names = ("theta2p", "theta2pp", "theta4p", "l")
    t2p, t2pp, t4p, l = (sp.Symbol(n, real=True) for n in names)
    sub = {t2pp: docmod.parse(it["theta2pp"]), t4p: docmod.parse(it["theta4p"])}
    values = parameter_values(left_model())
    acos = {"acos": lambda x: np.arccos(np.clip(x, -1.0, 1.0))}
    out = {}
    for a in (1, 2):
        for b in (1, 2):
            th2 = docmod.parse(it[f"theta2_solution{a}"]).subs(sub).xreplace(values)
            th4 = docmod.parse(it[f"theta4_solution{b}"]).subs(sub).xreplace(values)
            out[(a, b)] = sp.lambdify((t2p, l), [th2, th4], modules=[acos, "numpy"])
    return out


def _acos_clipped(it: Mapping[str, Any], l: np.ndarray) -> np.ndarray:
    """Mask of the targets where an acos argument (either of the two printed cosines) is outside [-1, 1]."""
    values = parameter_values(left_model())
    lsym = sp.Symbol("l", real=True)
    mask = np.zeros(l.shape, dtype=bool)
    for key in ("cos_theta2pp", "cos_theta4p"):
        c = sp.lambdify(lsym, docmod.parse(it[key]).xreplace(values), "numpy")(l)
        mask |= np.abs(c) > 1
    return mask


def ik_tolerance() -> float:
    """Bound (m) on the error of the simplified IK: each neglected offset (a3, d4, dz) moves the tool
    by at most its length, so |a3| + |d4| + |dz|."""
    m = left_model()
    return abs(m.distances["a3"]) + abs(m.distances["d4"]) + abs(m.frames["tool"].origin[2])


def ik_targets(rng: np.random.Generator, n: int) -> tuple[np.ndarray, int]:
    """(targets (M, 3) m = tool positions of n random in-limit q, number excluded near the z0 axis)."""
    from derive.numeric.api import point, where

    m = left_model()
    q = rng.uniform(m.q_min, m.q_max, size=(n, 4))
    targets = where(q, left_model())[:, :3, 3]
    keep = np.hypot(targets[:, 0], targets[:, 1]) > 1.001 * abs(m.distances["d2"])
    return targets[keep], int((~keep).sum())


def ik_errors(it: Mapping[str, Any], rng: np.random.Generator, n: int = 1000) -> dict[str, Any]:
    """Position error (m) of the full-model WHERE at the simplified IK's q, for targets = tool positions
    of random in-limit q; per (theta2 solution, theta4 solution) pairing."""
    from derive.numeric.api import point, where

    m = left_model()
    targets, excluded = ik_targets(rng, n)
    pan_tilt = point(targets, left_model(), 1)
    zero = 0 * pan_tilt[:, 0]
    o2 = t02()(pan_tilt[:, 0], zero, zero, zero)[:, :3, 3]  # the document: 0_2T at theta2 = 0
    o2_tilt = t02()(pan_tilt[:, 0], pan_tilt[:, 1], zero, zero)[:, :3, 3]
    l = np.linalg.norm(targets - o2, axis=1)
    theta3 = float(docmod.parse(it["theta3"]))
    errs, inlim = {}, {}
    for key, f in _ik_functions(it).items():
        th2, th4 = (np.broadcast_to(np.asarray(v, float), l.shape) for v in f(pan_tilt[:, 1], l))
        qk = np.column_stack([pan_tilt[:, 0], th2, np.full_like(l, theta3), th4])
        errs[key] = np.linalg.norm(where(qk, left_model())[:, :3, 3] - targets, axis=1)
        inlim[key] = np.all((qk >= np.array(m.q_min) - 1e-12) & (qk <= np.array(m.q_max) + 1e-12), axis=1)
    clipped = _acos_clipped(it, l)
    return {"errors": errs, "in_limits": inlim, "targets": len(targets), "excluded_near_axis": excluded,
            "acos_clipped": int(clipped.sum()), "clipped_mask": clipped, "points": targets,
            "o2_theta2_dependence_m": float(np.max(np.linalg.norm(o2_tilt - o2, axis=1)))}


def _stats(e: np.ndarray) -> dict[str, float]:
    return {"median_m": float(np.median(e)), "p95_m": float(np.percentile(e, 95)), "max_m": float(np.max(e))}


#: Two branches whose full-model errors differ by less than this (m) tie: which one is "better" would be
#: decided by round-off (e.g. where the clipped acos makes both branches the same q).
TIE_M = 1e-9


def _pairings(res: dict[str, Any]) -> dict[str, Any]:
    """Statistics of the printed pairing (1,1)/(2,2) and the swapped one (1,2)/(2,1), better branch per
    target, and the fraction of targets whose better (resp. either) branch is within the joint limits.
    The better branch has the smaller error; on a tie (errors within TIE_M) it is the in-limit one."""
    e, lim = res["errors"], res["in_limits"]
    printed = np.minimum(e[(1, 1)], e[(2, 2)])   # the document's pairing: solution 1 and solution 2
    swapped = np.minimum(e[(1, 2)], e[(2, 1)])   # the other sign pairing
    tie = np.abs(e[(1, 1)] - e[(2, 2)]) <= TIE_M
    better_in_limits = np.where(tie, lim[(1, 1)] | lim[(2, 2)],
                                np.where(e[(1, 1)] < e[(2, 2)], lim[(1, 1)], lim[(2, 2)]))
    st, sw = _stats(printed), _stats(swapped)
    return {"printed": st, "swapped": sw, "better": "printed" if st["median_m"] <= sw["median_m"] else "swapped",
            "printed_errors": printed, "in_limits": float(np.mean(better_in_limits)),
            "either": float(np.mean(lim[(1, 1)] | lim[(2, 2)])), "ties": int(tie.sum())}


def derived_route_errors(targets: np.ndarray) -> dict[int, np.ndarray]:
    """{solution: full-model position error (m)} of derive.symbolic.pointing.simplified_ik at ``targets`` (m, base
    frame); NaN where it returns a non-finite q (acos of an argument outside [-1, 1])."""
    from derive.numeric.api import point, where

    out = {}
    for solution, q_expr in pnt.simplified_ik(left_model()).items():
        with np.errstate(invalid="ignore"):
            q = compile_matrix(sp.Matrix(q_expr), pnt.TARGET, left_model())(*targets.T)[..., 0]
        ok = np.all(np.isfinite(q), axis=1)
        err = np.full(len(targets), np.nan)
        err[ok] = np.linalg.norm(where(q[ok], left_model())[:, :3, 3] - targets[ok], axis=1)
        out[solution] = err
    return out


def rigid_offset() -> float:
    """sqrt(a3^2 + (d4 - dz)^2) (m): the neglected a3 (along x_3) and -d4, +dz (both along the elbow axis
    z_4, perpendicular to x_3) form one vector fixed in frame 3, added to the simplified chain, so where
    the simplified arm reaches the target the full model misses it by exactly this length."""
    m = left_model()
    return float(np.hypot(m.distances["a3"], m.distances["d4"] - m.frames["tool"].origin[2]))


def _derived_route(res: dict[str, Any], printed_better: np.ndarray) -> dict[str, Any]:
    """The derived route's statistics on the targets it solves, and how it relates to the printed route."""
    e = derived_route_errors(res["points"])
    better = np.fmin(e[1], e[2])
    ok = np.isfinite(better)
    rigid = rigid_offset()
    return {**_stats(better[ok]), "solved_targets": int(ok.sum()), "non_finite_targets": int((~ok).sum()),
            "non_finite_are_the_clipped": bool(np.array_equal(~ok, res["clipped_mask"])),
            "max_difference_to_printed_m": float(np.max(np.abs(better[ok] - printed_better[ok]))),
            "printed_on_clipped": _stats(printed_better[~ok]) if (~ok).any() else None,
            "rigid_offset_m": rigid, "max_deviation_from_rigid_offset_m": float(np.max(np.abs(better[ok] - rigid)))}


def _ik_detail(p: dict[str, Any], res: dict[str, Any], d: dict[str, Any], tol: float) -> str:
    st, sw = p["printed"], p["swapped"]
    return (f"max full-model position error {st['max_m'] * 1e3:.1f} mm "
            f"{'<=' if st['max_m'] <= tol else '>'} tolerance {tol * 1e3:.1f} mm (median {st['median_m'] * 1e3:.1f} mm"
            f"; derived route derive.symbolic.pointing.simplified_ik: median {d['median_m'] * 1e3:.3f} mm, max "
            f"{d['max_m'] * 1e3:.3f} mm on the {d['solved_targets']} targets it solves, NaN on {d['non_finite_targets']}); "
            f"full-model position error at the returned q (better of the two elbow branches, pointing corrected to "
            f"atan2) over {res['targets']} tool positions of random in-limit q: median {st['median_m'] * 1e3:.1f} mm, "
            f"95% {st['p95_m'] * 1e3:.1f} mm, max {st['max_m'] * 1e3:.1f} mm; tolerance |a3|+|d4|+|dz| = "
            f"{tol * 1e3:.1f} mm; signs ('attention aux signes'): the printed pairing (theta2 = theta2' -/+ theta2'' "
            f"with theta4 = +/-(180 - theta4')) has median {st['median_m'] * 1e3:.1f} mm, the swapped pairing "
            f"{sw['median_m'] * 1e3:.1f} mm, so the {p['better']} pairing is the right one; acos clipped for "
            f"{res['acos_clipped']} targets; the two branches' errors tie (within {TIE_M:g} m) at {p['ties']} of "
            f"{res['targets']} targets; the better branch's q (the in-limit one on a tie) is within the joint limits "
            f"for {p['in_limits']:.0%} of targets (either branch: {p['either']:.0%}); " + _routes_clause(d, res))


def _routes_clause(d: dict[str, Any], res: dict[str, Any]) -> str:
    """Why the printed-formula route and derive.symbolic.pointing.simplified_ik give different statistics."""
    agree = d["max_difference_to_printed_m"] <= 1e-9
    rigid = d["max_deviation_from_rigid_offset_m"] <= 1e-9
    clipped = d["printed_on_clipped"]
    return ("printed formulas vs derive.symbolic.pointing.simplified_ik: same formulas and pairing, both with pan and tilt' "
            "from pointing solution 1 and l = |target - O_2| (the document's 0_2T at theta2 = 0 gives the same O_2: "
            f"|O_2(tilt') - O_2(0)| {below(res['o2_theta2_dependence_m'], 1e-12, 'm')}); on the {d['solved_targets']} targets the "
            f"simplified arm (d3, dy) reaches they {'agree' if agree else 'DISAGREE'} (max difference "
            f"{below(d['max_difference_to_printed_m'], 1e-12, 'm')}) and the error is "
            + (f"the constant sqrt(a3^2 + (d4 - dz)^2) = {d['rigid_offset_m'] * 1e3:.3f} mm (the neglected offsets are one "
               "vector fixed in frame 3: a3 along x_3, -d4 + dz along z_4)" if rigid else
               f"NOT the constant sqrt(a3^2 + (d4 - dz)^2) = {d['rigid_offset_m'] * 1e3:.3f} mm "
               f"(deviation up to {d['max_deviation_from_rigid_offset_m'] * 1e3:.3f} mm)")
            + f"; the other {d['non_finite_targets']} targets have l outside [|d3 - dy|, d3 + dy] "
            + ("(exactly the clipped ones)" if d["non_finite_are_the_clipped"] else "(NOT exactly the clipped ones)")
            + ": simplified_ik does not clip the acos arguments and returns NaN there, while the clipped printed "
            + (f"formulas give {clipped['median_m'] * 1e3:.1f} mm median, {clipped['max_m'] * 1e3:.1f} mm max: "
               "that is the whole difference between the two figures" if clipped else "formulas have no such targets"))


def _ik_correct(better: str) -> str:
    correct = ("theta2 = tilt' -/+ theta2'', theta4 = +/-(pi - theta4') as printed" if better == "printed" else
               "theta2 = tilt' -/+ theta2'' paired with theta4 = -/+(pi - theta4') (signs of theta4 swapped)")
    return correct + "; pan/tilt' from the atan2 pointing (derive.symbolic.pointing); exact IK: derive.solve_ik"


def check_ik(doc: Doc, rng: np.random.Generator) -> dict:
    """approximate iff the printed pairing's max error is within ik_tolerance(), else mismatch."""
    it = docmod.item(doc, "ik.simplified")
    tol = ik_tolerance()  # stated before computing
    res = ik_errors(it, rng)
    p = _pairings(res)
    d = _derived_route(res, p["printed_errors"])
    status = "approximate" if p["printed"]["max_m"] <= tol else "mismatch"
    derived = {"correct": _ik_correct(p["better"]), "tolerance_m": tol, "printed_pairing": p["printed"],
               "swapped_pairing": p["swapped"],
               "per_branch": {f"theta2_sol{a}_theta4_sol{b}": _stats(v) for (a, b), v in res["errors"].items()},
               "in_limits_better_branch": p["in_limits"], "in_limits_either_branch": p["either"],
               "branch_ties": p["ties"],
               "targets": res["targets"], "excluded_near_axis": res["excluded_near_axis"],
               "acos_clipped": res["acos_clipped"], "derived_route_simplified_ik": d}
    document = {k: it[k] for k in ("theta2_solution1", "theta2_solution2", "theta2pp", "theta4_solution1",
                                   "theta4_solution2", "theta4p", "theta3", "neglected")}
    return make_item("ik.simplified", it, status, document, derived, _ik_detail(p, res, d, tol))
