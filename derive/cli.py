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


#: Decimals of an angle printed in degrees (1e-10 deg = 1.7e-12 rad): the degrees of a round input
#: come back round (``-60`` is echoed as -60.0, not -59.99999999999999, the rad -> deg round-off).
DEG_DECIMALS = 10


def _angles_out(q: object, args: argparse.Namespace) -> list[float]:
    """Angles (rad) in the output unit: deg with --deg (to DEG_DECIMALS), else rad; never -0.0."""
    import numpy as np

    a = np.ravel(np.asarray(q, dtype=float))
    return ((np.round(np.degrees(a), DEG_DECIMALS) if args.deg else a) + 0.0).tolist()


def _values(v: object) -> list:  # type: ignore[type-arg]
    """An array as nested lists for JSON, a negative zero written as 0.0."""
    import numpy as np

    return (np.asarray(v, dtype=float) + 0.0).tolist()  # type: ignore[no-any-return]


def _unit(args: argparse.Namespace) -> str:
    return "deg" if args.deg else "rad"


def _fmt(v: object, digits: int = 9) -> str:
    """Numbers with ``digits`` decimals, one sign column; what rounds to zero prints as 0, never -0."""
    import numpy as np

    return "[" + ", ".join(f"{round(float(x), digits) + 0.0: .{digits}f}" for x in np.ravel(np.asarray(v, dtype=float))) + "]"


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
    """The text of the input file ``name`` (UTF-8, a byte-order mark dropped), "-" for standard input;
    a missing, unreadable or non-UTF-8 file or a directory is an input error naming it."""
    from derive.numeric.inputs import read_text_file

    if name == "-":
        from derive.numeric.inputs import decode_text

        try:
            data = sys.stdin.buffer.read()
        except (AttributeError, OSError, ValueError) as exc:  # no standard input, or a closed one
            raise InputError(f"{_label(name)}: cannot read standard input ({exc})") from None
        return decode_text(data, _label(name))
    return read_text_file(name)


def _label(name: str) -> str:
    """An input file's name in messages ("<stdin>" for "-")."""
    return "<stdin>" if name == "-" else name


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


def read_pose_file(name: str, arm: str | None = None) -> list[list[float]]:
    """A 4x4 pose from a JSON file (a 4x4 list, {"T": 4x4}, or what `derive where --json` writes) or a
    whitespace text file of 4 rows. ``arm``: the arm of the solve; a `derive where --json` output of
    the other arm is refused."""
    text, name = _read_text(name), _label(name)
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
        if data.get("command") in ("where", "fk") and "value" in data:
            return _where_output(data, name, arm)
        if set(data) != {"T"}:
            raise InputError(f"{name}: expected a 4x4 list, {{\"T\": 4x4}} or the output of derive where --json, "
                             f"got an object with keys {sorted(data)}")
        data = data["T"]
    return data


def _where_output(data: dict[str, Any], name: str, arm: str | None) -> list[list[float]]:
    """The tool pose of a `derive where --json` output (its "value"); `derive fk --json` (frame 4, not
    the tool frame) and a pose of the other arm are refused."""
    if data["command"] == "fk":
        raise InputError(f"{name}: this is the output of derive fk (frame 4); SOLVE needs the tool frame: "
                         "derive where --json writes it")
    if arm is not None and data.get("arm") not in (None, arm):
        raise InputError(f"{name}: the pose is of the {data.get('arm')} arm (derive where --arm {data.get('arm')}); "
                         f"this solve is for the {arm} arm: add --arm {data.get('arm')}")
    return data["value"]  # type: ignore[no-any-return]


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


#: Warnings held until the command ends (:func:`main`): printed after its answer, or, when an input
#: error ends it, joined to that one error line (the contract: an error is exactly one line).
_HINTS: list[str] = []
#: Slack (rad) of the limit test of :func:`_degrees_hint` (a limit typed in full digits is inside).
_LIMIT_SLACK_RAD = 1e-9


def _degrees_hint(values: object, model: object, args: argparse.Namespace, label: str,
                  joints: tuple[int, ...] = (0, 1, 2, 3)) -> None:
    """Warn (stderr, when the command ends) when joint angles given without --deg are outside the
    joint limits of ``joints`` (0-based) read as rad, but all inside them read as degrees: a
    forgotten --deg."""
    import numpy as np

    from derive.symbolic.arms import resolve

    if values is None or getattr(args, "deg", True):
        return
    v = np.ravel(np.asarray(values, dtype=float))
    m = resolve(model)
    lo, hi = np.array(m.q_min)[list(joints)] - _LIMIT_SLACK_RAD, np.array(m.q_max)[list(joints)] + _LIMIT_SLACK_RAD
    outside = (v < lo) | (v > hi)
    as_deg = np.radians(v)
    if not outside.any() or ((as_deg < lo) | (as_deg > hi)).any():
        return
    k = int(np.argmax(outside))
    given = f"{v[0]:g}" if v.size == 1 else "[" + ", ".join(f"{x:g}" for x in v) + "]"
    j = joints[k]
    _HINTS.append(f"{label} = {given} read in rad: q{j + 1} = {v[k]:g} rad is outside its joint limits "
                  f"[{m.q_min[j]:.4g}, {m.q_max[j]:.4g}] rad; read in degrees, every angle is within the limits: "
                  "add --deg if these are degrees")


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

def _stage(name: str, run: Any) -> Any:
    """Run one stage of `derive all`, shown as it goes: its name first, then what it wrote and its time."""
    print(f"  {name:<13}", end="", flush=True)
    start = time.perf_counter()
    paths = run()
    took = time.perf_counter() - start
    print(f"{len(paths)} file(s) in {took:.1f} s" if name != "model" else f"both arms loaded and checked in {took:.1f} s",
          flush=True)
    return paths


def _skipped(name: str, why: str) -> None:
    print(f"  {name:<13}skipped: {why}", flush=True)


def _cmd_all(args: argparse.Namespace) -> int:
    from derive.emit.generate import generate_all, sync_readme
    from derive.native.resources import default_out, repo_root
    from derive.verify import summary_line

    if args.model is not None:
        _model(args)  # the file exists and parses, before anything is written (the output folder too)
    out = check_output_dir(args.out if args.out else str(default_out()))
    start = time.perf_counter()
    print(f"derive all: {_model_label(args.model)} -> {out}", flush=True)
    generate_all(out, model_path=None if args.model is None else Path(args.model), progress=_stage)
    root = repo_root()
    in_repo = root is not None and out.resolve() == (root / "generated").resolve()
    if args.model is not None:
        readme = notebooks = f"they are of the shipped model (this run: --model {args.model})"
    elif root is None:
        readme = notebooks = "not a source checkout (README, docs/ and notebooks/ are a checkout's)"
    elif not in_repo:
        readme = f"synced only with the checkout's own generated/ (this run: --out {args.out})"
        notebooks = f"executed only for the checkout's own generated/ (this run: --out {args.out})"
    else:
        readme = notebooks = ""
    if readme:
        _skipped("README/docs", readme)
    else:
        changed = sync_readme(root / "generated")  # type: ignore[operator]
        print(f"  {'README/docs':<13}generated blocks {'updated' if changed else 'unchanged'}", flush=True)
    if args.no_notebooks:
        _skipped("notebooks", "not executed (--no-notebooks)")
    elif notebooks:
        _skipped("notebooks", notebooks)
    else:
        _notebooks()
    print(summary_line(out))
    print(f"derive all: done in {time.perf_counter() - start:.1f} s")
    return EXIT_OK


def _model_label(model: str | None) -> str:
    """"the shipped model (path, sha256 ...)" or "model file FILE (sha256 ...)"."""
    import hashlib

    from derive.model.parse import DATA_FILE

    path = DATA_FILE if model is None else Path(model)
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:12]
    return (f"the shipped model ({DATA_FILE.name}, sha256 {digest}...)" if model is None
            else f"model file {model} (sha256 {digest}...)")


def _notebooks() -> None:
    """Execute the notebooks whose inputs changed, one line each as it goes."""
    try:
        import jupytext  # noqa: F401
        import nbclient  # noqa: F401
    except ImportError:
        _skipped("notebooks", "not executed: the notebooks extra is not installed (pip install -e '.[notebooks]')")
        return
    from derive.emit.generate import write_notebooks

    print(f"  {'notebooks':<13}executing those whose inputs changed:", flush=True)
    counts = [0, 0]

    def shown(target: Path, executed: bool, seconds: float) -> None:
        counts[executed] += 1
        print(f"    {target.name:<24}{f'executed in {seconds:.1f} s' if executed else 'unchanged (inputs as when executed)'}",
              flush=True)

    write_notebooks(progress=shown)
    print(f"  {'notebooks':<13}{counts[1]} executed, {counts[0]} unchanged", flush=True)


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
    _degrees_hint(q, model, args, "Q1..Q4")
    if args.command == "gravity":
        value, label = api.gravity_torque(q, model, payload_kg=args.payload), "holding torque tau = dV/dq, N*m"
    elif args.command == "jacobian":
        value, label = api.jacobian(q, model, frame=args.frame), f"6x4 Jacobian ({args.frame} frame), per rad/s"
    else:
        value, label = getattr(api, args.command)(q, model), f"{args.command}: 4x4 transform, base frame, m"
    if args.json:
        _print_json({"command": args.command, "arm": args.arm, "q": _angles_out(q, args),
                     "angle_unit": _unit(args), "value": _values(value)})
        return EXIT_OK
    print(f"{label} at q = {_fmt_angles(q, args)} ({args.arm} arm)")
    for row in (value[None, :] if value.ndim == 1 else value):
        print("  " + _fmt(row))
    return EXIT_OK


#: The dynamics commands: name -> (the API function's name, its inputs besides q, what it prints).
DYNAMICS = {
    "inverse-dynamics": ("inverse_dynamics", ("qd", "qdd"),
                         "joint torques tau = M(q) qdd + C(q, qd) qd + g(q), N*m (motor torque: at rest, "
                         "the holding torque of derive gravity)"),
    "mass-matrix": ("mass_matrix", (), "joint-space mass matrix M(q), 4x4, kg*m^2 (N*m per rad/s^2)"),
    "bias": ("bias", ("qd",), "bias torques h = C(q, qd) qd + g(q), N*m (Coriolis, centrifugal and gravity)"),
    "forward-dynamics": ("forward_dynamics", ("qd", "tau"),
                         "joint accelerations qdd = M(q)^-1 (tau - h(q, qd)), rad/s^2 (deg/s^2 with --deg)"),
}
#: Each dynamics input: (help text, its unit in rad and with --deg, its angle power: 1 for a rate of
#: an angle, which --deg converts, 0 for a torque).
_DYNAMICS_INPUTS = {
    "qd": ("joint velocities dtheta1..dtheta4/dt", ("rad/s", "deg/s"), 1),
    "qdd": ("joint accelerations d2theta1..d2theta4/dt2", ("rad/s^2", "deg/s^2"), 1),
    "tau": ("joint torques the motors apply (the sign of derive gravity's holding torque)", ("N*m", "N*m"), 0),
}


def _cmd_dynamics(args: argparse.Namespace) -> int:
    """inverse-dynamics / mass-matrix / bias / forward-dynamics at one state."""
    import numpy as np

    from derive.numeric import dynamics

    fn_name, needs, label = DYNAMICS[args.command]
    model, q = _model(args), _angles_in((args.q1, args.q2, args.q3, args.q4), args)
    _degrees_hint(q, model, args, "Q1..Q4")
    given = {n: np.asarray(getattr(args, n), dtype=float) for n in needs}
    rad = {n: (np.radians(v) if args.deg and _DYNAMICS_INPUTS[n][2] else v) for n, v in given.items()}
    value = getattr(dynamics, fn_name)(q, *rad.values(), arm=model, payload_kg=args.payload)
    if args.command == "forward-dynamics":
        value = np.asarray(_angles_out(value, args))  # rad/s^2, or deg/s^2 with --deg
    deg = int(bool(args.deg))
    units = {"q": _unit(args), **{n: _DYNAMICS_INPUTS[n][1][deg] for n in needs},
             "value": {"inverse-dynamics": "N*m", "mass-matrix": "kg*m^2", "bias": "N*m",
                       "forward-dynamics": ("rad/s^2", "deg/s^2")[deg]}[args.command]}
    if args.json:
        _print_json({"command": args.command, "arm": args.arm, "payload_kg": args.payload, "angle_unit": _unit(args),
                     "units": units, "q": _angles_out(q, args),
                     **{n: _values(given[n]) for n in needs}, "value": _values(value)})
        return EXIT_OK
    print(f"{args.command} ({args.arm} arm, payload {args.payload:g} kg): {label}")
    print(f"  q = {_fmt_angles(q, args)}")
    for n in needs:
        print(f"  {n} = {_fmt(given[n], 4 if args.deg else 9)} {units[n]}")
    if value.ndim == 2:
        for row in value:
            print("  " + _fmt(row))
    else:
        name = {"inverse-dynamics": "tau", "bias": "h", "forward-dynamics": "qdd"}[args.command]
        print(f"  {name} = {_fmt(value)} {units['value']}")
    return EXIT_OK


def _ik_targets(args: argparse.Namespace) -> list[list[float]]:
    from derive.numeric.inputs import MAX_TARGET_M

    if args.file and args.xyz:
        raise InputError("give the target as X Y Z or --file, not both")
    if args.file:
        rows, lines = parse_numbered_rows(_read_text(args.file), _label(args.file), 3, args.delimiter)
        for row, line in zip(rows, lines):
            if max(abs(v) for v in row) > MAX_TARGET_M:
                raise InputError(f"{_label(args.file)}:{line}: target {row} has a coordinate beyond {MAX_TARGET_M:g} m: "
                                 "far outside any reach, refused before solving")
        return rows
    if len(args.xyz) != 3:
        raise InputError(f"give the target as X Y Z (m) or --file with one X Y Z per line, got {len(args.xyz)} number(s)")
    return [args.xyz]


def _ik_line(r, args: argparse.Namespace, model: object) -> str:  # type: ignore[no-untyped-def]
    """One line per result: target, state, q, error; for an unreachable target, where it lies
    against the reach shell of the model."""
    state = "reached" if r.success else "UNREACHABLE (closest configuration)"
    line = (f"target {_fmt(r.target, 6)} m: {state}: q = {_fmt_angles(r.q, args)}, position error "
            f"{r.position_error_m:.3e} m, start {r.start}, {r.iterations} iterations, {r.solve_time_s * 1e3:.1f} ms")
    if not r.success:
        from derive.ik.reach import distance_m, reach_shell

        line += f"; {reach_shell(model).where(distance_m(r.target))}"
    return line


def _ik_dict(r, args: argparse.Namespace, model: object) -> dict[str, Any]:  # type: ignore[no-untyped-def]
    """The JSON record of one result; an unreachable one also has the target's distance from the base
    origin and the reach shell of the model (m)."""
    d = _with_angles(r.to_dict(), ("q", "q_ref"), args)
    if not r.success:
        from derive.ik.reach import distance_m, reach_shell

        shell = reach_shell(model)
        d.update(target_distance_m=distance_m(r.target), reach_shell_m={"min": shell.min_m, "max": shell.max_m})
    return d


def _ik_results(targets: list[list[float]], model: object, args: argparse.Namespace) -> Iterable:  # type: ignore[type-arg]
    """The IK results of ``targets``: with --file and no --polish, the compiled closed-form search alone
    (one batch call, shipped model); else solve_ik (closed-form seed + one NLP solve, multistart fallback)."""
    from derive.ik.position import closed_form_ik, iter_solve_ik

    q0 = _angles_in(args.q0, args)
    _degrees_hint(q0, model, args, "--q0")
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
            d = _ik_dict(r, args, model)
            # a batch is one JSON list written one target per line: "[{...}", ",{...}", ..., "]"
            print(("," if i else "[") + dumps_json(d, indent=None) if batch else dumps_json(d))
        else:
            print(_ik_line(r, args, model))
        sys.stdout.flush()  # each line as soon as its target is solved
    if args.json and batch:
        print("]")
    return EXIT_OK if ok else EXIT_NEGATIVE


def _read_pose(args: argparse.Namespace) -> object:
    if args.file and args.pose:
        raise InputError("give the pose as 16 numbers or --file, not both")
    if args.file:
        return read_pose_file(args.file, args.arm)
    if len(args.pose) != 16:
        raise InputError(f"give the pose as 16 numbers (row-major 4x4) or --file (JSON 4x4, or {{\"T\": 4x4}}), "
                         f"got {len(args.pose)} number(s)")
    return args.pose


def _cmd_solve(args: argparse.Namespace) -> int:
    from derive.ik.solve_pose import solve

    pose, model = _read_pose(args), _model(args)
    q0 = _angles_in(args.q0, args)
    _degrees_hint(q0, model, args, "--q0")
    r = solve(pose, model, weights=(args.w_position, args.w_orientation), q0=q0)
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
          f"misses in two quadrants: erratum pointing.solution1/2 of {_shipped_report()}):")
    for s, v in pt.items():
        print(f"  solution {s}: pan, tilt = {_fmt_angles(v, args)}")
    return EXIT_OK


def _shipped_report() -> str:
    """The verification report of the shipped model as this installation has it (the checkout's
    generated/, or the installed package's copy), relative to the working directory when under it."""
    from derive.native.resources import generated_dir

    path = generated_dir() / "verification.md"
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _point_tool(args: argparse.Namespace, model: object) -> int:
    import numpy as np

    from derive.ik.tool_pointing import point_tool

    roll = np.radians(args.roll_deg) if args.roll is None else _angles_in([args.roll], args)[0]
    elbow = np.radians(args.elbow_deg) if args.elbow is None else _angles_in([args.elbow], args)[0]
    for name, value, joint in (("--roll", args.roll, 2), ("--elbow", args.elbow, 3)):
        if value is not None:
            _degrees_hint([value], model, args, name, joints=(joint,))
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
        unknown = self._unknown_options(getattr(self, "_argv", []))
        if unknown and not message.startswith("unrecognized argument"):
            # an error that follows from a mistyped option (`ik --fiel t.txt`: t.txt then reads as a
            # coordinate): the typo is the error to report
            message = _unrecognized(unknown, self)
        self.exit(EXIT_USAGE, f"derive: error: {where}{message} (see {self.prog} --help)\n")

    def parse_known_args(self, args: Any = None, namespace: Any = None) -> tuple[argparse.Namespace, list[str]]:  # type: ignore[override]
        self._argv = list(sys.argv[1:] if args is None else args)
        return super().parse_known_args(self._argv, namespace)

    def _unknown_options(self, argv: list[str]) -> list[str]:
        """The words of ``argv`` that look like options of this parser but are none (nor an abbreviation
        of one); for the top-level parser, only those before the command."""
        known = list(self._option_string_actions)
        has_commands = any(isinstance(a, argparse._SubParsersAction) for a in self._actions)
        out = []
        for word in argv:
            if word == "--" or (has_commands and not word.startswith("-")):
                break
            name = word.split("=", 1)[0]
            if word.startswith("-") and not self.NEGATIVE_VALUE.match(word) and name not in known \
                    and not (name.startswith("--") and any(k.startswith(name) for k in known)):
                out.append(word)
        return out

    # ---- typos: the nearest command, choice or option is suggested (difflib), still on one line

    def parse_args(self, args: Any = None, namespace: Any = None) -> argparse.Namespace:  # type: ignore[override]
        argv = list(sys.argv[1:] if args is None else args)
        self._check_leading_options(argv)
        ns, extras = self.parse_known_args(argv, namespace)
        if extras:
            sub = self._subparser(ns)
            (sub or self).error(_unrecognized(extras, sub or self))
        return ns

    def _check_leading_options(self, argv: list[str]) -> None:
        """An unknown option before the command (``derive --verison``): argparse would only say that
        the command is missing."""
        unknown = self._unknown_options(argv)
        if unknown:
            self.error(_unrecognized(unknown[:1], self))

    def _subparser(self, ns: argparse.Namespace) -> argparse.ArgumentParser | None:
        for action in self._actions:
            if isinstance(action, argparse._SubParsersAction):
                return action.choices.get(getattr(ns, action.dest, None) or "")  # type: ignore[no-any-return]
        return None

    def _check_value(self, action: argparse.Action, value: Any) -> None:
        if action.choices is not None and value not in action.choices and isinstance(value, str):
            names = [str(c) for c in action.choices]
            hint = _hint(value, names)
            if isinstance(action, argparse._SubParsersAction):
                raise argparse.ArgumentError(None, f"unknown command {value!r}{hint} (commands: {', '.join(names)})")
            raise argparse.ArgumentError(action, f"invalid choice: {value!r}{hint} (choose from {', '.join(names)})")
        super()._check_value(action, value)


def _nearest(word: str, candidates: Iterable[str]) -> str | None:
    """The nearest of ``candidates`` to ``word`` (difflib), or None."""
    import difflib

    close = difflib.get_close_matches(word, list(candidates), n=1, cutoff=0.6)
    return close[0] if close else None


def _hint(word: str, candidates: Iterable[str]) -> str:
    near = _nearest(word, candidates)
    return f", did you mean {near!r}?" if near else ""


def _unrecognized(extras: list[str], parser: argparse.ArgumentParser) -> str:
    """The message for arguments ``parser`` does not know, with the nearest of its options for each
    unknown option that has one: "unrecognized argument: --jsn; did you mean --json?"."""
    options = [s for a in parser._actions if a.help != argparse.SUPPRESS for s in a.option_strings if s.startswith("--")]
    unknown = [w for w in extras if w.startswith("-") and not _Parser.NEGATIVE_VALUE.match(w)]
    near = {w: _nearest(w.split("=", 1)[0], options) for w in unknown}
    near = {w: n for w, n in near.items() if n}
    text = f"unrecognized argument{'s' if len(extras) > 1 else ''}: {' '.join(extras)}"
    if len(near) == 1 and len(unknown) == 1:
        return f"{text}; did you mean {next(iter(near.values()))}?"
    if near:
        return f"{text}; did you mean " + ", ".join(f"{n} (for {w})" for w, n in near.items()) + "?"
    return text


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
        p.add_argument("--deg", action="store_true", help="angles in degrees, in and out, and their rates in deg/s, "
                       "deg/s^2 (default: radians)")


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


def _add_dynamics_commands(sub: argparse._SubParsersAction) -> None:
    for name, (_, needs, text) in DYNAMICS.items():
        p = sub.add_parser(name, help=text, description=f"{text}, at joint angles Q1..Q4", epilog=EPILOG,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        _positionals(p, ("q1", "q2", "q3", "q4"), "joint angle theta{} (rad, or deg with --deg)")
        for n in needs:
            what, (unit, unit_deg), angle = _DYNAMICS_INPUTS[n]
            units = f"{unit}, or {unit_deg} with --deg" if angle else unit
            p.add_argument(f"--{n}", nargs=4, type=number, required=True, metavar=tuple(f"{n.upper()}{i}" for i in range(1, 5)),
                           help=f"{what} ({units}); required")
        _common(p)
        p.add_argument("--payload", type=number, default=0.0, metavar="KG", help="point payload at the tool origin, kg (default 0)")
        p.set_defaults(func=_cmd_dynamics)


def _sub(sub: argparse._SubParsersAction, name: str, text: str) -> argparse.ArgumentParser:
    return sub.add_parser(name, help=text, description=text, epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)


def _add_tool_commands(sub: argparse._SubParsersAction) -> None:
    p = _sub(sub, "ik", "position IK of the tool origin: derive ik X Y Z, or --file with one X Y Z per line")
    p.add_argument("xyz", nargs="*", type=number, metavar="X Y Z", help="target X Y Z, base frame, m (or --file)")
    _common(p)
    p.add_argument("--q0", nargs=4, type=number, metavar=("Q1", "Q2", "Q3", "Q4"), help="preferred posture / warm start")
    p.add_argument("--file", help="batch: text file of targets, one X Y Z (m) per line ('-': standard input); "
                   "one output line per target, as solved")
    p.add_argument("--delimiter", default=None, help="column delimiter of --file (default: whitespace)")
    p.add_argument("--polish", action="store_true", help="with --file: refine each closed-form solution by one "
                   "CasADi NLP solve (as for a single target) instead of the compiled search alone")
    p.set_defaults(func=_cmd_ik)
    p = _sub(sub, "solve", "Craig's SOLVE: joints best matching a 4x4 tool pose (16 numbers or --file)")
    p.add_argument("pose", nargs="*", type=number, metavar="T", help="16 numbers: the 4x4 tool pose, row-major, base frame, m")
    p.add_argument("--file", help="JSON file holding a 4x4 list, {\"T\": ...} or the output of derive where --json, "
                   "or a whitespace 4x4 text file; '-' reads standard input")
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
    _add_dynamics_commands(sub)
    _add_tool_commands(sub)
    from derive.calibrate.parser import add_parser as add_identify  # derive identify

    add_identify(sub, epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_move(sub)
    from derive.sim.parser import add_parser as add_sim  # derive sim

    add_sim(sub, epilog=EPILOG)
    from derive.view.parser import add_parser as add_view  # derive view

    add_view(sub, epilog=EPILOG)
    return parser


def _add_move(sub: argparse._SubParsersAction) -> None:
    """derive move (derive.trajectory.command)."""
    from derive.trajectory.command import add_parser as add_move

    add_move(sub, EPILOG)


def _fail(message: str) -> int:
    print(f"derive: error: {message}", file=sys.stderr)
    return EXIT_USAGE


def main(argv: list[str] | None = None) -> int:
    """Run one command; returns the exit status (EPILOG), also for --help, --version and usage errors."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse has printed the help, the version or the one-line error
        return exc.code if isinstance(exc.code, int) else (EXIT_OK if exc.code is None else EXIT_USAGE)
    _HINTS.clear()
    try:
        status = int(args.func(args))
        sys.stdout.flush()  # a closed pipe shows here, inside the handler, not at interpreter exit
        for hint in _HINTS:
            _warn(hint)
        return status
    except BrokenPipeError:
        # Python's recommended SIGPIPE handling: point stdout at devnull so the flush at exit is quiet.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_PIPE
    except ValueError as exc:  # InputError and every validation of the library
        return _fail(str(exc) + "".join(f" (note: {h})" for h in _HINTS))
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
