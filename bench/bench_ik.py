"""Benchmark of position IK on 1,000 reachable targets (not a test).

Targets: the tool origin at joint vectors drawn uniformly within the limits (fixed seed); seeds:
other uniform in-limit joint vectors (fixed seed). Every solver gets the same target and seed, and
every result is judged the same way, with derive's NumPy model: success = position error <= 1e-8 m
and q within the joint limits. Solvers, all in one run, interleaved target by target (each target is
given to every solver in turn, the order rotating), so that a loaded machine slows all alike:

- derive.solve_ik(target, q0=seed, solver="ipopt")      closed-form C seed + one IPOPT solve
- derive.solve_ik(target, q0=seed, solver="sqpmethod")  closed-form C seed + one SQP (qrqp) solve
- the multistart alone (the previous solve_ik: q0 + 4 analytic starts, all solved; fallbacks)
- C ade_ik, the compiled module (derive.native.compiled), one target per call
- Robotics Toolbox for Python ikine_LM (position mask, tol = 5e-17 = |e|^2/2 at |e| = 1e-8 m,
  joint_limits=True), robot built from our DH table and tool frame
- ikpy inverse_kinematics (position only), chain built from our DH table and tool frame

Both libraries' models are checked against derive.where at random q before timing.
Times are wall-clock per target (median and 95th percentile) measured in this run. The objective
1/2 |q - seed|^2 of each derive route is compared with the multistart's on every target ("objective
<= multistart + 1e-6").

    .venv/bin/python bench/bench_ik.py [--n 1000] [--arm left] [--ikpy] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import time
from typing import Callable

import numpy as np

import derive
from derive.ik import position as ik

TOL = 1e-8


def _dh_numbers(arm: str) -> list[tuple[float, float, float, float]]:
    """(alpha, a, theta_offset, d) per joint, floats, from the model's DH table."""
    m = derive.load_model(arm)
    return [(r.alpha, r.a.evaluate(m.distances), r.theta_offset, r.d.evaluate(m.distances)) for r in m.dh]


def _tool(arm: str) -> np.ndarray:
    f = derive.load_model(arm).frames["tool"]
    t = np.eye(4)
    t[:3, :3] = np.array(f.rotation)
    t[:3, 3] = f.origin
    return t


def rtb_robot(arm: str):  # type: ignore[no-untyped-def]
    import roboticstoolbox as rtb
    from spatialmath import SE3

    m = derive.load_model(arm)
    links = [rtb.RevoluteMDH(alpha=al, a=a, offset=off, d=d, qlim=[lo, hi])
             for (al, a, off, d), lo, hi in zip(_dh_numbers(arm), m.q_min, m.q_max)]
    return rtb.DHRobot(links, name=f"ade_{arm}", tool=SE3(_tool(arm), check=False))


def _rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def ikpy_chain(arm: str):  # type: ignore[no-untyped-def]
    """Modified DH as URDF-style links: origin = RotX(alpha) TransX(a) TransZ(d) RotZ(theta_offset)
    (RotZ commutes with TransZ), then the joint turns about the local z; a fixed tool link last."""
    from ikpy.chain import Chain
    from ikpy.link import OriginLink, URDFLink
    from scipy.spatial.transform import Rotation

    m = derive.load_model(arm)
    links = [OriginLink()]
    for i, ((al, a, off, d), lo, hi) in enumerate(zip(_dh_numbers(arm), m.q_min, m.q_max)):
        rpy = Rotation.from_matrix(_rot_x(al) @ _rot_z(off)).as_euler("xyz")
        links.append(URDFLink(name=f"joint{i + 1}", origin_translation=_rot_x(al) @ np.array([a, 0.0, d]),
                              origin_orientation=rpy, rotation=[0, 0, 1], bounds=(lo, hi)))
    tool = _tool(arm)
    links.append(URDFLink(name="tool", origin_translation=tool[:3, 3],
                          origin_orientation=Rotation.from_matrix(tool[:3, :3]).as_euler("xyz"), joint_type="fixed"))
    return Chain(links, active_links_mask=[False, True, True, True, True, False], name=f"ade_{arm}")


def _check_model(name: str, fk: Callable[[np.ndarray], np.ndarray], arm: str) -> None:
    m = derive.load_model(arm)
    q = np.random.default_rng(7).uniform(m.q_min, m.q_max, (20, 4))
    diff = max(np.abs(fk(qi) - derive.where(qi, arm)).max() for qi in q)
    if diff > 1e-12:
        raise SystemExit(f"{name}: model differs from derive.where by {diff:.2e}")
    print(f"{name}: model matches derive.where (max |dT| = {diff:.1e})")


def _judge(name: str, q: np.ndarray, times: np.ndarray, targets: np.ndarray, seeds: np.ndarray, arm: str,
           own_success: np.ndarray | None = None) -> dict:
    m = derive.load_model(arm)
    finite = np.all(np.isfinite(q), axis=1)
    qf = np.where(finite[:, None], q, 0.0)
    err = np.where(finite, np.linalg.norm(derive.where(qf, arm)[:, :3, 3] - targets, axis=1), np.inf)
    inside = finite & np.all((qf >= np.array(m.q_min) - 1e-12) & (qf <= np.array(m.q_max) + 1e-12), axis=1)
    ok = (err <= TOL) & inside
    row = {
        "solver": name,
        "success_rate": float(ok.mean()),
        "success_rate_0.1mm": float(((err <= 1e-4) & inside).mean()),
        "in_limits_rate": float(inside.mean()),
        "time_median_ms": float(np.median(times) * 1e3),
        "time_p95_ms": float(np.percentile(times, 95) * 1e3),
        "err_median_m": float(np.median(err)),
        "err_p95_m": float(np.percentile(err, 95)),
        "dist_to_seed_median_rad": float(np.median(np.linalg.norm(qf - seeds, axis=1)[ok])) if ok.any() else float("nan"),
    }
    if own_success is not None:
        row["own_success_flag_rate"] = float(np.mean(own_success))
    return row


Solver = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, bool | None]]


def derive_solver(solver: str) -> Solver:
    def run(t: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, bool | None]:
        return ik.solve_ik(t, _ARM[0], q0=s, solver=solver).q, None
    return run


def multistart() -> Solver:
    def run(t: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, bool | None]:
        return ik._solve_one(t, derive.load_model(_ARM[0]), s, ik.POSITION_TOL, seed=None).q, None
    return run


def c_solver() -> Solver | None:
    from derive.native import compiled

    if not compiled.available("double"):
        print("C ade_ik: skipped (the compiled module is not installed)")
        return None
    lib = compiled.library("double")

    def run(t: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, bool | None]:
        q, _, status = lib.ik(t[None], s[None], _ARM[0])
        return q[0], bool(status[0] == 0)
    return run


def rtb_solver() -> Solver | None:
    try:
        robot = rtb_robot(_ARM[0])
        from spatialmath import SE3
    except ImportError as exc:
        print(f"roboticstoolbox: skipped ({exc}); pip install roboticstoolbox-python")
        return None
    _check_model("roboticstoolbox", lambda q: robot.fkine(q).A, _ARM[0])

    def run(t: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, bool | None]:
        sol = robot.ikine_LM(SE3(*t), q0=s, mask=[1, 1, 1, 0, 0, 0], tol=5e-17, joint_limits=True, seed=0)
        return np.asarray(sol.q, dtype=float), bool(sol.success)
    return run


def ikpy_solver() -> Solver | None:
    try:
        chain = ikpy_chain(_ARM[0])
    except ImportError as exc:
        print(f"ikpy: skipped ({exc}); pip install ikpy")
        return None
    _check_model("ikpy", lambda q: chain.forward_kinematics(np.r_[0.0, q, 0.0]), _ARM[0])

    def run(t: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, bool | None]:
        full = chain.inverse_kinematics(target_position=t, initial_position=np.r_[0.0, s, 0.0])
        return np.asarray(full[1:5], dtype=float), None
    return run


_ARM = ["left"]


def interleaved(solvers: dict[str, Solver], targets: np.ndarray, seeds: np.ndarray) -> dict[str, tuple]:  # type: ignore[type-arg]
    """Every solver on every (target, seed), target by target, the solver order rotating: name -> (q (N, 4),
    wall time (N,) s, own success flags (N,) or None)."""
    names = list(solvers)
    for name in names:  # build problems / load libraries before timing
        solvers[name](targets[0], seeds[0])
    out = {n: ([], [], []) for n in names}
    for i, (t, s) in enumerate(zip(targets, seeds)):
        for k in range(len(names)):
            name = names[(i + k) % len(names)]
            start = time.perf_counter()
            q, own = solvers[name](t, s)
            out[name][1].append(time.perf_counter() - start)
            out[name][0].append(q)
            out[name][2].append(own)
    return {n: (np.array(q), np.array(ts), None if own[0] is None else np.array(own)) for n, (q, ts, own) in out.items()}


def objective_vs(q: np.ndarray, ref: np.ndarray, seeds: np.ndarray) -> float:
    """Fraction of targets where 1/2 |q - seed|^2 <= the reference's + 1e-6 (rad^2)."""
    f = 0.5 * np.sum((q - seeds) ** 2, axis=1)
    g = 0.5 * np.sum((ref - seeds) ** 2, axis=1)
    return float(np.mean(f <= g + 1e-6))


def table(rows: list[dict]) -> str:
    head = ("| solver | success (err <= 1e-8 m, in limits) | success at 1e-4 m | median time (ms) | p95 time (ms) "
            "| median time / first row | median err (m) | p95 err (m) | median norm(q - seed) (rad) | own success flag "
            "| objective <= multistart + 1e-6 |")
    lines = [head, "|" + " --- |" * 11]
    ref = rows[0]["time_median_ms"]
    for r in rows:
        own = f"{r['own_success_flag_rate']:.1%}" if "own_success_flag_rate" in r else "-"
        lines.append(f"| {r['solver']} | {r['success_rate']:.1%} | {r['success_rate_0.1mm']:.1%} "
                     f"| {r['time_median_ms']:.3f} | {r['time_p95_ms']:.3f} | {r['time_median_ms'] / ref:.3g} "
                     f"| {r['err_median_m']:.1e} | {r['err_p95_m']:.1e} | {r['dist_to_seed_median_rad']:.3f} | {own} "
                     f"| {r['objective_le_multistart']:.1%} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--n", type=int, default=1000)
    parser.add_argument("--arm", default="left", choices=("left", "right"))
    parser.add_argument("--ikpy", action="store_true", help="also run ikpy (slow)")
    parser.add_argument("--json", help="also write the rows to this JSON file")
    args = parser.parse_args()
    _ARM[0] = args.arm
    m = derive.load_model(args.arm)
    targets = derive.where(np.random.default_rng(2012).uniform(m.q_min, m.q_max, (args.n, 4)), args.arm)[:, :3, 3]
    seeds = np.random.default_rng(122).uniform(m.q_min, m.q_max, (args.n, 4))
    solvers: dict[str, Solver | None] = {
        "derive.solve_ik, solver=ipopt (C seed + 1 solve)": derive_solver("ipopt"),
        "derive.solve_ik, solver=sqpmethod (C seed + 1 solve)": derive_solver("sqpmethod"),
        "multistart (the previous solve_ik)": multistart(),
        "C ade_ik (compiled module), per call": c_solver(),
        "roboticstoolbox ikine_LM (q0 = seed)": rtb_solver(),
    }
    if args.ikpy:
        solvers["ikpy inverse_kinematics (seed)"] = ikpy_solver()
    runs = interleaved({k: v for k, v in solvers.items() if v is not None}, targets, seeds)
    ref = runs["multistart (the previous solve_ik)"][0]
    rows = []
    for name, (q, t, own) in runs.items():
        row = _judge(name, q, t, targets, seeds, args.arm, own)
        row["objective_le_multistart"] = objective_vs(q, ref, seeds)
        rows.append(row)
    print(f"\n{args.n} reachable targets, {args.arm} arm (targets seed 2012, IK seeds seed 122), interleaved\n")
    print(table(rows))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=2, sort_keys=True)


if __name__ == "__main__":
    main()
