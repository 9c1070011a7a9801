"""Command-line interface: `derive all` (derive, verify, regenerate generated/) and tool subcommands."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

REPO_GENERATED = Path(__file__).resolve().parent.parent / "generated"


def _cmd_all(args: argparse.Namespace) -> int:
    from derive.emit.generate import generate_all

    start = time.perf_counter()
    written = generate_all(Path(args.out))
    for name, paths in written.items():
        print(f"{name:>14}: {len(paths)} file(s)")
    from derive.verify import summary_line

    print(summary_line(Path(args.out)))
    if Path(args.out).resolve() == REPO_GENERATED:
        from derive.emit.generate import sync_readme

        if sync_readme(REPO_GENERATED):
            print("        README/docs: generated blocks updated")
        if not args.no_notebooks:
            from derive.emit.generate import write_notebooks

            print(f"{'notebooks':>14}: {len(write_notebooks())} executed")
    print(f"derive all: done in {time.perf_counter() - start:.1f} s")
    return 0


def _cmd_workspace(args: argparse.Namespace) -> int:
    from derive.ik.workspace import grid_bounds, grid_tolerance, invariance, optimize_bounds, save_plot

    bounds, grid = optimize_bounds(args.arm), grid_bounds(args.arm)
    lo, hi = bounds["min"], bounds["max"]
    if args.json:
        _print_json({"arm": args.arm, "thickness_m": hi.distance - lo.distance,
                     **{k: {"distance_m": e.distance, "q_rad": list(e.q), "grid_distance_m": grid[k].distance}
                        for k, e in bounds.items()}})
    else:
        for name, e in bounds.items():
            print(f"{name}: |tool origin| = {e.distance:.6f} m at q = {_deg(e.q)} deg "
                  f"(dense grid: {grid[name].distance:.6f} m, grid bound {grid_tolerance(args.arm):.1e} m)")
        print(f"thickness (max - min): {hi.distance - lo.distance:.4f} m (the document: 0.406 m / 0.603 m)")
        for joint, change in invariance(args.arm).items():
            print(f"largest change of the distance when {joint} alone moves: {change:.1e} m")
    if args.plot:
        print(f"plot: {save_plot(Path(args.plot), args.arm, n=args.samples)}")
    return 0


def _fmt(v: object) -> str:
    import numpy as np

    return "[" + ", ".join(f"{x: .9f}" for x in np.ravel(v)) + "]"


def _deg(q: object) -> str:
    import numpy as np

    return "[" + ", ".join(f"{x: .4f}" for x in np.degrees(np.ravel(q))) + "]"


def _print_json(obj: object) -> None:
    import json

    print(json.dumps(obj, indent=2, sort_keys=True))


def _ik_line(r) -> str:  # type: ignore[no-untyped-def]
    state = "reached" if r.success else "UNREACHABLE (closest configuration)"
    return (f"{state}: q = {_fmt(r.q)} rad = {_deg(r.q)} deg\n"
            f"  position error {r.position_error_m:.3e} m, start {r.start}, {r.iterations} iterations, "
            f"{r.solve_time_s * 1e3:.1f} ms")


def _cmd_ik(args: argparse.Namespace) -> int:
    import numpy as np

    from derive.ik.position import solve_ik, solve_ik_batch

    if args.file:
        targets = np.loadtxt(args.file, delimiter=args.delimiter, ndmin=2)
        results = solve_ik_batch(targets, args.arm, q0=args.q0, progress=not args.json)
    else:
        if args.xyz is None or len(args.xyz) != 3:
            raise ValueError("give the target as X Y Z (m) or --file with one X Y Z per line")
        results = [solve_ik(args.xyz, args.arm, q0=args.q0)]
    if args.json:
        out = [r.to_dict() for r in results]
        _print_json(out[0] if not args.file else out)
    else:
        for r in results:
            print(f"target {_fmt(r.target)} m ({r.arm} arm)")
            print(_ik_line(r))
    return 0 if all(r.success for r in results) else 1


def _read_pose(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    import json

    import numpy as np

    if args.file:
        text = Path(args.file).read_text(encoding="utf-8")
        try:
            data = json.loads(text)
        except json.JSONDecodeError:
            data = np.loadtxt(args.file).tolist()
        data = data.get("T", data) if isinstance(data, dict) else data
        return np.asarray(data, dtype=float)
    if args.pose is None or len(args.pose) != 16:
        raise ValueError("give the pose as 16 numbers (row-major 4x4) or --file (JSON 4x4, or {\"T\": 4x4})")
    return np.asarray(args.pose, dtype=float).reshape(4, 4)


def _cmd_solve(args: argparse.Namespace) -> int:
    from derive.ik.solve_pose import solve

    r = solve(_read_pose(args), args.arm, weights=(args.w_position, args.w_orientation), q0=args.q0)
    if args.json:
        _print_json(r.to_dict())
    else:
        print(f"SOLVE ({r.arm} arm): {'attainable' if r.attainable else 'NOT attainable: best compromise'}")
        print(f"  q = {_fmt(r.q)} rad = {_deg(r.q)} deg")
        print(f"  position residual {r.position_error_m:.3e} m, orientation residual {r.orientation_error_rad:.3e} rad, "
              f"cost {r.cost:.3e} (w_p = {r.weights[0]}, w_R = {r.weights[1]})")
    return 0 if r.attainable else 1


def _cmd_point(args: argparse.Namespace) -> int:
    import numpy as np

    from derive.numeric.api import point
    from derive.ik.tool_pointing import point_tool

    if not args.tool:
        pt = {s: point(args.xyz, args.arm, s) for s in (1, 2)}
        if args.json:
            _print_json({"arm": args.arm, "axis": "y_2", "target": list(args.xyz),
                         "solutions": {str(s): v.tolist() for s, v in pt.items()}})
        else:
            for s, v in pt.items():
                print(f"document pointing (y_2 axis) solution {s}: pan, tilt = {_fmt(v)} rad = {_deg(v)} deg")
        return 0
    r = point_tool(args.xyz, args.arm, roll=np.radians(args.roll_deg), elbow=np.radians(args.elbow_deg))
    if args.json:
        _print_json(r.to_dict())
    else:
        print(f"tool pointing (x_T axis, {r.arm} arm): {'pointed' if r.success else 'NOT pointed: closest'}")
        print(f"  q = {_fmt(r.q)} rad = {_deg(r.q)} deg (start {r.start})")
        print(f"  angular error {r.angular_error_rad:.3e} rad (document pan/tilt on the full model: "
              f"{r.document_error_rad:.3e} rad)")
    return 0 if r.success else 1


def _add_tool_commands(sub: argparse._SubParsersAction) -> None:
    arm = {"choices": ("left", "right"), "default": "left", "help": "arm (default: left)"}
    p = sub.add_parser("ik", help="position IK of the tool origin (IPOPT): derive ik X Y Z [--arm right] [--q0 ...]")
    p.add_argument("xyz", nargs="*", type=float, metavar="X Y Z", help="target, base frame, m")
    p.add_argument("--arm", **arm)
    p.add_argument("--q0", nargs=4, type=float, metavar="Q", help="preferred posture / warm start, rad")
    p.add_argument("--file", help="batch: text file of targets, one X Y Z (m) per line (progress bar)")
    p.add_argument("--delimiter", default=None, help="column delimiter of --file (default: whitespace)")
    p.add_argument("--json", action="store_true", help="JSON output")
    p.set_defaults(func=_cmd_ik)
    p = sub.add_parser("solve", help="Craig's SOLVE: joints best matching a 4x4 tool pose (16 numbers or --file)")
    p.add_argument("pose", nargs="*", type=float, help="16 numbers: the 4x4 tool pose, row-major, base frame, m")
    p.add_argument("--file", help="JSON file holding a 4x4 list (or {\"T\": ...}), or a whitespace 4x4 text file")
    p.add_argument("--arm", **arm)
    p.add_argument("--q0", nargs=4, type=float, metavar="Q", help="extra warm start, rad")
    p.add_argument("--w-position", type=float, default=1.0, help="w_p, 1/m^2 (default 1)")
    p.add_argument("--w-orientation", type=float, default=0.01, help="w_R (default 0.01)")
    p.add_argument("--json", action="store_true", help="JSON output")
    p.set_defaults(func=_cmd_solve)
    p = sub.add_parser("point", help="pan/tilt aiming at X Y Z: the document's y_2 pointing, or --tool (x_T axis)")
    p.add_argument("xyz", nargs=3, type=float, metavar="X Y Z", help="target, base frame, m")
    p.add_argument("--arm", **arm)
    p.add_argument("--tool", action="store_true", help="point the tool's x_T axis on the full model (IPOPT)")
    p.add_argument("--roll-deg", type=float, default=0.0, help="theta3 held fixed with --tool, deg (default 0)")
    p.add_argument("--elbow-deg", type=float, default=0.0, help="theta4 held fixed with --tool, deg (default 0)")
    p.add_argument("--json", action="store_true", help="JSON output")
    p.set_defaults(func=_cmd_point)
    p = sub.add_parser("workspace", help="exact min/max distance of the tool origin from the base origin (+ a plot)")
    p.add_argument("--arm", **arm)
    p.add_argument("--plot", default="workspace.png", help="PNG to write (default workspace.png; '' for none)")
    p.add_argument("--samples", type=int, default=20000, help="points in the plotted cloud")
    p.add_argument("--json", action="store_true", help="JSON output")
    p.set_defaults(func=_cmd_workspace)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="derive", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p_all = sub.add_parser("all", help="derive the model, verify it against the document, regenerate generated/")
    p_all.add_argument("--out", default=str(REPO_GENERATED), help="output folder (default: the repository's generated/)")
    p_all.add_argument("--no-notebooks", action="store_true",
                       help="do not execute notebooks/*.py into notebooks/*.ipynb (they run only for the repository's generated/)")
    p_all.set_defaults(func=_cmd_all)
    _add_tool_commands(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as exc:
        print(f"derive: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
