"""Command-line interface: `derive all` (derive, verify, regenerate generated/) and the tool subcommands.

This module parses and dispatches; each command is a short function built on the shared helpers
below (reading targets/poses with file:line messages, angle units, output). Exit codes and the
one-line error format are documented in the parser epilog and in docs/cli.md.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import time
from pathlib import Path
from typing import Any, Iterable, NoReturn

from derive.version import __version__

EXIT_OK, EXIT_NEGATIVE, EXIT_USAGE, EXIT_INTERNAL = 0, 1, 2, 3
#: Exit status when stdout is closed early (`derive ik --file t.txt | head`): 128 + SIGPIPE, the
#: status a shell reports for a program ended by SIGPIPE.
EXIT_PIPE = 141

EPILOG = """\
exit status:
  0  answered (reached, attainable, pointed, or a plain evaluation)
  1  the answer is negative: a target unreachable, a pose not attainable, a pointing not achieved
     (the closest configuration is still printed)
  2  usage or input error, printed as one line "derive: error: ..." on stderr (no traceback)
  3  internal error (a bug: please report the traceback)
  141  stdout closed early (e.g. piped to head): stopped quietly, as on SIGPIPE
angles are in radians unless --deg is given (then in degrees, in and out); lengths in m, masses in kg.
see docs/cli.md for every command and option."""


class InputError(ValueError):
    """A usage or input error the CLI reports on one line (exit 2)."""


# ---- shared helpers: models, angles, files ---------------------------------------------------------

def _model(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """The arm for this command: ``--arm`` of the shipped model, or of ``--model FILE`` (every problem
    of the file is an input error naming it)."""
    if getattr(args, "model", None) is None:
        return args.arm
    from derive.symbolic.arms import load_model_file

    return load_model_file(args.arm, args.model)


def _angles_in(values: Iterable[float] | None, args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """Angles given on the command line as a float array in rad (they are in deg with --deg)."""
    import numpy as np

    if values is None:
        return None
    a = np.asarray(list(values), dtype=float)
    return np.radians(a) if args.deg else a


def _angles_out(q: object, args: argparse.Namespace) -> list[float]:
    """Angles (rad) in the output unit: deg with --deg, else rad."""
    import numpy as np

    a = np.ravel(np.asarray(q, dtype=float))
    return (np.degrees(a) if args.deg else a).tolist()


def _unit(args: argparse.Namespace) -> str:
    return "deg" if args.deg else "rad"


def _fmt(v: object, digits: int = 9) -> str:
    import numpy as np

    return "[" + ", ".join(f"{x: .{digits}f}" for x in np.ravel(np.asarray(v, dtype=float))) + "]"


def _fmt_angles(q: object, args: argparse.Namespace) -> str:
    """``q`` (rad) as "[...] rad" or, with --deg, "[...] deg"."""
    return f"{_fmt(_angles_out(q, args), 4 if args.deg else 9)} {_unit(args)}"


def dumps_json(obj: object, indent: int | None = 2) -> str:
    """Strict JSON text (sorted keys): a NaN or an infinity is never written, since JSON has none and
    readers refuse it. The commands write null where a value is undetermined; a non-finite float
    reaching this point is a bug (exit status 3), never an input error."""
    try:
        return json.dumps(obj, indent=indent, sort_keys=True, allow_nan=False)
    except ValueError as exc:
        raise RuntimeError(f"a non-finite number reached the JSON output: {exc}") from None


def _print_json(obj: object, indent: int | None = 2) -> None:
    print(dumps_json(obj, indent=indent))


def _with_angles(d: dict[str, Any], keys: tuple[str, ...], args: argparse.Namespace) -> dict[str, Any]:
    """A result dict with the joint-angle fields ``keys`` in the output unit and "angle_unit" added."""
    out = dict(d, angle_unit=_unit(args))
    for k in keys:
        out[k] = _angles_out(d[k], args)
    return out


def _read_text(name: str) -> str:
    """The text of the input file ``name`` (UTF-8, a byte-order mark dropped); a missing, unreadable
    or non-UTF-8 file or a directory is an input error naming it."""
    from derive.numeric.inputs import read_text_file

    return read_text_file(name)


def parse_rows(text: str, name: str, width: int, delimiter: str | None = None) -> list[list[float]]:
    """Rows of ``width`` numbers, one per line of ``text`` (blank lines and '#' comments skipped).
    Errors name the file and the 1-based line: "targets.txt:3: expected 3 numbers, got 2"."""
    return parse_numbered_rows(text, name, width, delimiter)[0]


def parse_numbered_rows(text: str, name: str, width: int,
                        delimiter: str | None = None) -> tuple[list[list[float]], list[int]]:
    """:func:`parse_rows` and the 1-based line of each row."""
    rows, lines = [], []
    for lineno, line in enumerate(text.splitlines(), start=1):
        line = line.split("#", 1)[0].strip(" \t")
        if not line:
            continue
        fields = [f.strip(" \t") for f in line.split(delimiter)] if delimiter else line.split()
        if len(fields) != width:
            raise InputError(f"{name}:{lineno}: expected {width} numbers, got {len(fields)}")
        rows.append([_number(f, name, lineno) for f in fields])
        lines.append(lineno)
    if not rows:
        raise InputError(f"{name}: no data (the file is empty or only comments)")
    return rows, lines


def _number(field: str, name: str, lineno: int) -> float:
    """One finite number of line ``lineno`` of file ``name``."""
    from derive.numeric.inputs import finite_number

    return finite_number(field, f"{name}:{lineno}")


def read_pose_file(name: str) -> list[list[float]]:
    """A 4x4 pose from a JSON file (a 4x4 list, or {"T": 4x4}) or a whitespace text file of 4 rows."""
    text = _read_text(name)
    if text.lstrip()[:1] not in ("{", "["):
        rows = parse_rows(text, name, 4)
        if len(rows) != 4:
            raise InputError(f"{name}: expected 4 rows of 4 numbers, got {len(rows)} rows")
        return rows
    try:
        data = json.loads(text, parse_constant=lambda word: _json_constant(word, name))
    except json.JSONDecodeError as exc:
        raise InputError(f"{name}: invalid JSON at line {exc.lineno} column {exc.colno}: {exc.msg}") from None
    except RecursionError:
        raise InputError(f"{name}: invalid JSON: nested too deeply (expected a 4x4 list)") from None
    except ValueError as exc:  # e.g. an integer of more digits than Python converts
        raise InputError(f"{name}: invalid JSON: {str(exc).split(';')[0]}") from None
    if isinstance(data, dict):
        if set(data) != {"T"}:
            raise InputError(f"{name}: expected a 4x4 list or {{\"T\": 4x4}}, got an object with keys {sorted(data)}")
        data = data["T"]
    return data


def _json_constant(word: str, name: str) -> NoReturn:
    """JSON has no NaN or Infinity (Python's reader accepts them): refused, naming the file."""
    raise InputError(f"{name}: not a finite number: {word} (JSON numbers are finite)")


def check_output_file(name: str, inputs: tuple[str | None, ...] = ()) -> Path:
    """An output file path whose folder exists and is writable, and that is none of the ``inputs``
    files (checked before any computing)."""
    from derive.numeric.inputs import output_file

    return output_file(name, inputs)


def check_output_dir(name: str) -> Path:
    """An output folder, created if needed, that is writable (checked before any computing)."""
    path = Path(name)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{name}: cannot create the output folder ({exc.strerror or exc})") from None
    if not os.access(path, os.W_OK):
        raise InputError(f"{name}: the output folder is not writable")
    return path


def _warn(message: str) -> None:
    print(f"derive: warning: {message}", file=sys.stderr)


def _limit_warnings(pan_tilt: object, model: object, label: str) -> None:
    """Warn (stderr) for a pan or tilt (rad) beyond its joint limit."""
    import numpy as np

    from derive.symbolic.arms import resolve

    m = resolve(model)
    for i, (name, v) in enumerate(zip(("pan", "tilt"), np.ravel(pan_tilt))):
        if not m.q_min[i] <= v <= m.q_max[i]:
            _warn(f"{label}: {name} = {np.degrees(v):.1f} deg is beyond the joint limit "
                  f"[{np.degrees(m.q_min[i]):.0f}, {np.degrees(m.q_max[i]):.0f}] deg")


# ---- commands ---------------------------------------------------------------------------------------

def _cmd_all(args: argparse.Namespace) -> int:
    from derive.emit.generate import generate_all, sync_readme
    from derive.native.resources import default_out, repo_root
    from derive.verify import summary_line

    if args.model is not None:
        _model(args)  # the file exists and parses, before anything is written (the output folder too)
    out = check_output_dir(args.out if args.out else str(default_out()))
    start = time.perf_counter()
    written = generate_all(out, model_path=None if args.model is None else Path(args.model))
    for name, paths in written.items():
        print(f"{name:>14}: {len(paths)} file(s)")
    print(summary_line(out))
    root = repo_root()
    in_repo = root is not None and out.resolve() == (root / "generated").resolve()
    if args.model is None and in_repo:
        if sync_readme(root / "generated"):
            print("        README/docs: generated blocks updated")
        if not args.no_notebooks:
            from derive.emit.generate import write_notebooks

            print(f"{'notebooks':>14}: {len(write_notebooks())} executed")
    print(f"derive all: done in {time.perf_counter() - start:.1f} s")
    return EXIT_OK


def _cmd_export(args: argparse.Namespace) -> int:
    from derive.emit.export import export

    if args.model is not None:
        _model(args)  # the file exists and parses, before anything is written
    out = check_output_dir(args.dir)
    for name, paths in export(out, model_path=args.model).items():
        print(f"{name:>10}: {len(paths)} file(s)")
    print(f"derive export: {out}")
    return EXIT_OK


def _cmd_matrix(args: argparse.Namespace) -> int:
    """fk / where / jacobian / gravity at one joint vector."""
    from derive.numeric import api

    model, q = _model(args), _angles_in((args.q1, args.q2, args.q3, args.q4), args)
    if args.command == "gravity":
        value, label = api.gravity_torque(q, model, payload_kg=args.payload), "holding torque tau = dV/dq, N*m"
    elif args.command == "jacobian":
        value, label = api.jacobian(q, model, frame=args.frame), f"6x4 Jacobian ({args.frame} frame), per rad/s"
    else:
        value, label = getattr(api, args.command)(q, model), f"{args.command}: 4x4 transform, base frame, m"
    if args.json:
        _print_json({"command": args.command, "arm": args.arm, "q": _angles_out(q, args),
                     "angle_unit": _unit(args), "value": value.tolist()})
        return EXIT_OK
    print(f"{label} at q = {_fmt_angles(q, args)} ({args.arm} arm)")
    for row in (value[None, :] if value.ndim == 1 else value):
        print("  " + _fmt(row))
    return EXIT_OK


def _ik_targets(args: argparse.Namespace) -> list[list[float]]:
    from derive.numeric.inputs import MAX_TARGET_M

    if args.file and args.xyz:
        raise InputError("give the target as X Y Z or --file, not both")
    if args.file:
        rows, lines = parse_numbered_rows(_read_text(args.file), args.file, 3, args.delimiter)
        for row, line in zip(rows, lines):
            if max(abs(v) for v in row) > MAX_TARGET_M:
                raise InputError(f"{args.file}:{line}: target {row} has a coordinate beyond {MAX_TARGET_M:g} m: "
                                 "far outside any reach, refused before solving")
        return rows
    if len(args.xyz) != 3:
        raise InputError(f"give the target as X Y Z (m) or --file with one X Y Z per line, got {len(args.xyz)} number(s)")
    return [args.xyz]


def _ik_line(r, args: argparse.Namespace) -> str:  # type: ignore[no-untyped-def]
    """One line per result: target, state, q, error."""
    state = "reached" if r.success else "UNREACHABLE (closest configuration)"
    return (f"target {_fmt(r.target, 6)} m: {state}: q = {_fmt_angles(r.q, args)}, position error "
            f"{r.position_error_m:.3e} m, start {r.start}, {r.iterations} iterations, {r.solve_time_s * 1e3:.1f} ms")


def _ik_results(targets: list[list[float]], model: object, args: argparse.Namespace) -> Iterable:  # type: ignore[type-arg]
    """The IK results of ``targets``: with --file and no --polish, the compiled closed-form search alone
    (one batch call, shipped model); else solve_ik (closed-form seed + one NLP solve, multistart fallback)."""
    from derive.ik.position import closed_form_ik, iter_solve_ik

    q0 = _angles_in(args.q0, args)
    if args.file is not None and not args.polish:
        fast = closed_form_ik(targets, model, q0=q0)
        if fast is not None:
            return fast
    return iter_solve_ik(targets, model, q0=q0)  # inputs checked first


def _cmd_ik(args: argparse.Namespace) -> int:
    targets, model = _ik_targets(args), _model(args)
    ok, batch = True, args.file is not None
    for i, r in enumerate(_ik_results(targets, model, args)):
        ok &= r.success
        if args.json:
            d = _with_angles(r.to_dict(), ("q", "q_ref"), args)
            # a batch is one JSON list written one target per line: "[{...}", ",{...}", ..., "]"
            print(("," if i else "[") + dumps_json(d, indent=None) if batch else dumps_json(d))
        else:
            print(_ik_line(r, args))
        sys.stdout.flush()  # each line as soon as its target is solved
    if args.json and batch:
        print("]")
    return EXIT_OK if ok else EXIT_NEGATIVE


def _read_pose(args: argparse.Namespace) -> object:
    if args.file and args.pose:
        raise InputError("give the pose as 16 numbers or --file, not both")
    if args.file:
        return read_pose_file(args.file)
    if len(args.pose) != 16:
        raise InputError(f"give the pose as 16 numbers (row-major 4x4) or --file (JSON 4x4, or {{\"T\": 4x4}}), "
                         f"got {len(args.pose)} number(s)")
    return args.pose


def _cmd_solve(args: argparse.Namespace) -> int:
    from derive.ik.solve_pose import solve

    pose = _read_pose(args)
    r = solve(pose, _model(args), weights=(args.w_position, args.w_orientation), q0=_angles_in(args.q0, args))
    if args.json:
        _print_json(_with_angles(r.to_dict(), ("q",), args))
    else:
        print(f"SOLVE ({r.arm} arm): {'attainable' if r.attainable else 'NOT attainable: best compromise'}")
        print(f"  q = {_fmt_angles(r.q, args)}")
        print(f"  position residual {r.position_error_m:.3e} m, orientation residual {r.orientation_error_rad:.3e} rad, "
              f"cost {r.cost:.3e} (w_p = {r.weights[0]}, w_R = {r.weights[1]})")
    return EXIT_OK if r.attainable else EXIT_NEGATIVE


def _check_off_pan_axis(xyz: list[float], model: object) -> None:
    import math

    from derive.symbolic.arms import resolve

    delta = abs(resolve(model).distances["d2"])
    if math.hypot(xyz[0], xyz[1]) <= delta:
        raise InputError(f"target {xyz} is within |d2| = {delta} m of the pan axis z0: "
                         "pan/tilt pointing is undefined on the pan axis")


def _cmd_point(args: argparse.Namespace) -> int:
    args.xyz = [args.x, args.y, args.z]
    model = _model(args)
    _check_off_pan_axis(args.xyz, model)
    return _point_tool(args, model) if args.tool else _point_document(args, model)


def _point_document(args: argparse.Namespace, model: object) -> int:
    from derive.numeric.api import point

    pt = {s: point(args.xyz, model, s) for s in (1, 2)}
    for s, v in pt.items():
        _limit_warnings(v, model, f"solution {s}")
    if args.json:
        _print_json({"arm": args.arm, "axis": "y_2", "form": "atan2 (corrected)", "target": list(args.xyz),
                     "angle_unit": _unit(args), "solutions": {str(s): _angles_out(v, args) for s, v in pt.items()}})
        return EXIT_OK
    print("document's pointing of the y_2 axis, in its corrected atan2 form (the printed atan form "
          "misses in two quadrants: erratum pointing.solution1/2, generated/verification.md):")
    for s, v in pt.items():
        print(f"  solution {s}: pan, tilt = {_fmt_angles(v, args)}")
    return EXIT_OK


def _point_tool(args: argparse.Namespace, model: object) -> int:
    import numpy as np

    from derive.ik.tool_pointing import point_tool

    roll = np.radians(args.roll_deg) if args.roll is None else _angles_in([args.roll], args)[0]
    elbow = np.radians(args.elbow_deg) if args.elbow is None else _angles_in([args.elbow], args)[0]
    r = point_tool(args.xyz, model, roll=roll, elbow=elbow)
    if args.json:
        _print_json(_with_angles(r.to_dict(), ("q",), args))
    else:
        print(f"tool pointing (x_T axis, {r.arm} arm): {'pointed' if r.success else 'NOT pointed: closest'}")
        print(f"  q = {_fmt_angles(r.q, args)} (start {r.start})")
        print(f"  angular error {r.angular_error_rad:.3e} rad (document pan/tilt on the full model: "
              f"{r.document_error_rad:.3e} rad)")
    return EXIT_OK if r.success else EXIT_NEGATIVE


def _cmd_workspace(args: argparse.Namespace) -> int:
    from derive.ik.workspace import grid_bounds, grid_tolerance, invariance, optimize_bounds, save_plot

    plot = check_output_file(args.plot, (args.model,)) if args.plot else None  # before the computation
    model = _model(args)
    bounds, grid = optimize_bounds(model), grid_bounds(model)
    lo, hi = bounds["min"], bounds["max"]
    if args.json:
        _print_json({"arm": args.arm, "thickness_m": hi.distance - lo.distance, "angle_unit": _unit(args),
                     **{k: {"distance_m": e.distance, "q": _angles_out(e.q, args), "grid_distance_m": grid[k].distance}
                        for k, e in bounds.items()}})
    else:
        for name, e in bounds.items():
            print(f"{name}: |tool origin| = {e.distance:.6f} m at q = {_fmt_angles(e.q, args)} "
                  f"(dense grid: {grid[name].distance:.6f} m, grid bound {grid_tolerance(model):.1e} m)")
        print(f"thickness (max - min): {hi.distance - lo.distance:.4f} m (the document: 0.406 m / 0.603 m)")
        for joint, change in invariance(model).items():
            print(f"largest change of the distance when {joint} alone moves: {change:.1e} m")
    if plot is not None:
        print(f"plot: {save_plot(plot, model, n=args.samples)}")
    return EXIT_OK


# ---- parser -----------------------------------------------------------------------------------------

class _Parser(argparse.ArgumentParser):
    """argparse with the one-line error format of every other input error, and negative numbers in
    any notation read as values: argparse's own test takes "-0.3" for a number but "-2.17e-1" for an
    unknown option. No option of derive starts with "-" and a digit, so every such word is a value
    (and the number type then refuses what is not a plain finite number, "-9_0" or "-nan" included)."""

    NEGATIVE_VALUE = re.compile(r"^-(?:\.?\d|(?i:inf|nan))")

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = self.NEGATIVE_VALUE

    def error(self, message: str) -> NoReturn:
        where = "" if self.prog == "derive" else f"{self.prog.removeprefix('derive ')}: "
        self.exit(EXIT_USAGE, f"derive: error: {where}{message} (see {self.prog} --help)\n")


def number(text: str) -> float:
    """argparse type of every numeric value: a finite number in plain decimal or scientific notation
    (derive.numeric.inputs.parse_number)."""
    from derive.numeric.inputs import parse_number

    try:
        return parse_number(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def positive_int(text: str, hi: int | None = None) -> int:
    """argparse type of a count: an integer 1 <= v (<= hi), written in plain digits."""
    from derive.numeric.inputs import parse_integer

    try:
        v = parse_integer(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"must be a positive integer: {exc}") from None
    if v <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {v}")
    if hi is not None and v > hi:
        raise argparse.ArgumentTypeError(f"must be at most {hi}, got {v}")
    return v


#: Most points of the workspace plot's cloud (a scatter of more shows nothing more and takes minutes).
MAX_SAMPLES = 1_000_000


def _samples(text: str) -> int:
    return positive_int(text, MAX_SAMPLES)


def _common(p: argparse.ArgumentParser, angles: bool = True) -> None:
    """--arm, --model, --json (and --deg) shared by every command that uses the model."""
    p.add_argument("--arm", choices=("left", "right"), default="left", help="arm (default: left)")
    p.add_argument("--model", metavar="FILE", help="model file (TOML, like derive/model/data/model.toml) instead of the shipped one")
    p.add_argument("--json", action="store_true", help="JSON output")
    if angles:
        p.add_argument("--deg", action="store_true", help="angles in degrees, in and out (default: radians)")


def _positionals(p: argparse.ArgumentParser, names: tuple[str, ...], text: str) -> None:
    """One float positional per name (argparse cannot name the items of nargs=N positionals)."""
    for i, name in enumerate(names, start=1):
        p.add_argument(name, type=number, metavar=name.upper(), help=text.format(i if name[0] == "q" else name))


def _add_eval_commands(sub: argparse._SubParsersAction) -> None:
    helps = {"fk": "0_4T: frame 4 in the base frame at joint angles Q1..Q4",
             "where": "Craig's WHERE: the tool frame in the base frame at Q1..Q4",
             "jacobian": "6x4 Jacobian of the tool origin at Q1..Q4",
             "gravity": "holding torque tau = dV/dq (N*m) at Q1..Q4, with a payload at the tool origin"}
    for name, text in helps.items():
        p = sub.add_parser(name, help=text, description=text, epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
        _positionals(p, ("q1", "q2", "q3", "q4"), "joint angle theta{} (rad, or deg with --deg)")
        _common(p)
        if name == "gravity":
            p.add_argument("--payload", type=number, default=0.0, metavar="KG", help="point payload at the tool origin, kg (default 0)")
        if name == "jacobian":
            p.add_argument("--frame", choices=("base", "tool"), default="base",
                           help="base: rows (v, w) in the base frame; tool: the document's rows (w, v) in the tool frame")
        p.set_defaults(func=_cmd_matrix)


def _sub(sub: argparse._SubParsersAction, name: str, text: str) -> argparse.ArgumentParser:
    return sub.add_parser(name, help=text, description=text, epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)


def _add_tool_commands(sub: argparse._SubParsersAction) -> None:
    p = _sub(sub, "ik", "position IK of the tool origin: derive ik X Y Z, or --file with one X Y Z per line")
    p.add_argument("xyz", nargs="*", type=number, metavar="X Y Z", help="target X Y Z, base frame, m (or --file)")
    _common(p)
    p.add_argument("--q0", nargs=4, type=number, metavar=("Q1", "Q2", "Q3", "Q4"), help="preferred posture / warm start")
    p.add_argument("--file", help="batch: text file of targets, one X Y Z (m) per line; one output line per target, as solved")
    p.add_argument("--delimiter", default=None, help="column delimiter of --file (default: whitespace)")
    p.add_argument("--polish", action="store_true", help="with --file: refine each closed-form solution by one "
                   "CasADi NLP solve (as for a single target) instead of the compiled search alone")
    p.set_defaults(func=_cmd_ik)
    p = _sub(sub, "solve", "Craig's SOLVE: joints best matching a 4x4 tool pose (16 numbers or --file)")
    p.add_argument("pose", nargs="*", type=number, metavar="T", help="16 numbers: the 4x4 tool pose, row-major, base frame, m")
    p.add_argument("--file", help="JSON file holding a 4x4 list (or {\"T\": ...}), or a whitespace 4x4 text file")
    _common(p)
    p.add_argument("--q0", nargs=4, type=number, metavar=("Q1", "Q2", "Q3", "Q4"), help="extra warm start")
    p.add_argument("--w-position", type=number, default=1.0, help="w_p, 1/m^2 (default 1)")
    p.add_argument("--w-orientation", type=number, default=0.01, help="w_R (default 0.01)")
    p.set_defaults(func=_cmd_solve)
    p = _sub(sub, "point", "pan/tilt aiming at X Y Z: the document's y_2 pointing (corrected atan2 form), or --tool (x_T axis)")
    _positionals(p, ("x", "y", "z"), "target coordinate {}, base frame, m")
    _common(p)
    p.add_argument("--tool", action="store_true", help="point the tool's x_T axis on the full model (IPOPT)")
    p.add_argument("--roll", type=number, help="theta3 held fixed with --tool (rad, or deg with --deg; default 0)")
    p.add_argument("--elbow", type=number, help="theta4 held fixed with --tool (rad, or deg with --deg; default 0)")
    p.add_argument("--roll-deg", type=number, default=0.0, help=argparse.SUPPRESS)  # kept for old scripts
    p.add_argument("--elbow-deg", type=number, default=0.0, help=argparse.SUPPRESS)
    p.set_defaults(func=_cmd_point)
    p = _sub(sub, "workspace", "exact min/max distance of the tool origin from the base origin (+ a plot)")
    _common(p)
    p.add_argument("--plot", default="workspace.png", help="PNG to write (default workspace.png; '' for none)")
    p.add_argument("--samples", type=_samples, default=20000, help=f"points in the plotted cloud (1 to {MAX_SAMPLES})")
    p.set_defaults(func=_cmd_workspace)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="derive", description=__doc__.splitlines()[0], epilog=EPILOG,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"derive {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p = _sub(sub, "all", "derive the model, verify it against the document, regenerate generated/")
    p.add_argument("--out", default=None, help="output folder (default: generated/ of the source checkout "
                   "when run from one, else ./generated of the current directory)")
    p.add_argument("--model", metavar="FILE", help="model file instead of the shipped one (use with --out)")
    p.add_argument("--no-notebooks", action="store_true",
                   help="do not execute notebooks/*.py into notebooks/*.ipynb (they run only for the repository's generated/)")
    p.set_defaults(func=_cmd_all, arm="left")
    p = _sub(sub, "export", "write the C library, URDF, ROS 2 package, model file and example readings into DIR")
    p.add_argument("dir", metavar="DIR", help="output folder (created if needed)")
    p.add_argument("--model", metavar="FILE", help="model file instead of the shipped one")
    p.set_defaults(func=_cmd_export, arm="left")
    _add_eval_commands(sub)
    _add_tool_commands(sub)
    from derive.calibrate.parser import add_parser as add_identify  # derive identify

    add_identify(sub, epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    from derive.sim.parser import add_parser as add_sim  # derive sim

    add_sim(sub, epilog=EPILOG)
    return parser


def _fail(message: str) -> int:
    print(f"derive: error: {message}", file=sys.stderr)
    return EXIT_USAGE


def main(argv: list[str] | None = None) -> int:
    """Run one command; returns the exit status (EPILOG), also for --help, --version and usage errors."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse has printed the help, the version or the one-line error
        return exc.code if isinstance(exc.code, int) else (EXIT_OK if exc.code is None else EXIT_USAGE)
    try:
        status = int(args.func(args))
        sys.stdout.flush()  # a closed pipe shows here, inside the handler, not at interpreter exit
        return status
    except BrokenPipeError:
        # Python's recommended SIGPIPE handling: point stdout at devnull so the flush at exit is quiet.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_PIPE
    except ValueError as exc:  # InputError and every validation of the library
        return _fail(str(exc))
    except NotImplementedError as exc:  # an option this build does not support yet
        return _fail(f"not supported: {exc}")
    except OSError as exc:  # an unreadable or unwritable path met while working
        return _fail(f"{exc.filename or ''}: {exc.strerror or exc}".lstrip(": "))
    except Exception:  # a bug, not an input error: keep the traceback, but not exit 1 ("negative")
        import traceback

        traceback.print_exc()
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
