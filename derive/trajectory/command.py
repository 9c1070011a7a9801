"""``derive move``: a timed joint trajectory to a joint goal (--to-q) or along a straight tool line to
a point (--to-point); docs/cli.md. Registered by derive.cli (add_parser); the work runs in
:func:`run`. Exit status: 0 written, 1 the point cannot be reached along the line (stdout says
where), 2 an input error; nothing is written unless the status is 0."""

from __future__ import annotations

import argparse
import csv
import io
import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from derive.model.parse import ARMS

EXIT_OK, EXIT_NEGATIVE = 0, 1


def _number(text: str) -> float:
    """argparse type of every numeric value: a finite number in plain decimal or scientific notation."""
    from derive.numeric.inputs import parse_number

    try:
        return parse_number(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def add_parser(subparsers: Any, epilog: str = "") -> None:
    """Register ``move`` on an argparse subparsers object."""
    text = "timed jerk-limited joint trajectory to a joint goal, or along a straight tool line to a point"
    p = subparsers.add_parser("move", help=text, description=text, epilog=epilog,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    goal = p.add_mutually_exclusive_group(required=True)
    goal.add_argument("--to-q", nargs=4, type=_number, metavar=("Q1", "Q2", "Q3", "Q4"),
                      help="joint goal (rad, or deg with --deg): a jerk-limited, time-synchronised joint move")
    goal.add_argument("--to-point", nargs=3, type=_number, metavar=("X", "Y", "Z"),
                      help="tool-origin target, base frame, m: a straight line, time-optimal under the velocity, "
                           "acceleration and torque limits")
    p.add_argument("--from-q", nargs=4, type=_number, metavar=("Q1", "Q2", "Q3", "Q4"), default=[0.0] * 4,
                   help="start, at rest (rad, or deg with --deg; default 0 0 0 0)")
    p.add_argument("--arm", choices=ARMS, default="left", help="arm (default: left)")
    p.add_argument("--model", metavar="FILE", help="model file (TOML) instead of the shipped one")
    p.add_argument("--deg", action="store_true", help="angles in degrees, in and out (default: radians)")
    p.add_argument("--dt", type=_number, default=0.001, help="sample period, s (default 0.001)")
    out = p.add_mutually_exclusive_group()
    out.add_argument("--csv", metavar="FILE", help="write the samples to FILE: t, q1..q4, qd1..qd4, qdd1..qdd4, tau1..tau4")
    out.add_argument("--json", action="store_true", help="print duration, peaks, limits and the samples as JSON")
    p.add_argument("--plot", metavar="FILE.png", help="plot q, qd, qdd and tau against the limits into FILE.png")
    for name in ("velocity", "acceleration", "jerk"):
        p.add_argument(f"--{name}-scale", type=_number, default=1.0, metavar="S",
                       help=f"fraction (0, 1] of the model's {name} limits to plan with (default 1)")
    p.add_argument("--effort-scale", type=_number, default=1.0, metavar="S",
                   help="with --to-point: fraction (0, 1] of the model's torque limits to time the line with (default 1)")
    p.add_argument("--payload", type=_number, default=0.0, metavar="KG", help="point payload at the tool origin, kg (default 0)")
    p.set_defaults(func=run)


def _output_path(name: str) -> Path:
    """An output file whose folder exists and is writable (checked before computing)."""
    path = Path(name)
    folder = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise ValueError(f"{name}: is a directory, expected a file name")
    if not folder.is_dir():
        raise ValueError(f"{name}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{name}: folder {folder} is not writable")
    return path


def _model(args: argparse.Namespace) -> Any:
    if args.model is None:
        return args.arm
    from derive.symbolic.arms import load_model

    path = Path(args.model)
    if not path.is_file():
        raise ValueError(f"{args.model}: no such model file")
    return load_model(args.arm, path=path)


def run(args: argparse.Namespace) -> int:
    from derive.trajectory import PathError, joint_move, line_move

    csv_path = _output_path(args.csv) if args.csv else None
    plot_path = _output_path(args.plot) if args.plot else None
    if plot_path is not None and plot_path.suffix.lower() != ".png":
        raise ValueError(f"{args.plot}: the plot is a PNG file (FILE.png)")
    unit = np.radians if args.deg else np.asarray
    start = np.asarray(unit(np.asarray(args.from_q, dtype=float)))
    model = _model(args)
    from derive.symbolic.arms import resolve
    from derive.trajectory.joint import check_goal

    check_goal(start, resolve(model), "--from-q")
    from derive.trajectory.joint import model_limits

    model_limits(resolve(model), args.velocity_scale, args.acceleration_scale, args.jerk_scale, args.effort_scale)
    scales = {"velocity_scale": args.velocity_scale, "acceleration_scale": args.acceleration_scale}
    try:
        if args.to_q is not None:
            traj = joint_move(np.asarray(unit(np.asarray(args.to_q, dtype=float))), q0=start, arm=model, dt=args.dt,
                              jerk_scale=args.jerk_scale, payload_kg=args.payload, **scales)
        else:
            traj = line_move(args.to_point, q0=start, arm=model, dt=args.dt, payload_kg=args.payload,
                             effort_scale=args.effort_scale, **scales)
    except PathError as exc:  # the negative answer: where the line fails, on stdout; nothing written
        if args.json:
            print(json.dumps({"reachable": False, "s": exc.s, "point": exc.point.tolist(), "reason": str(exc)},
                             sort_keys=True))
        else:
            print(f"NOT reachable along the line: {exc}")
        return EXIT_NEGATIVE
    rows = _rows(traj, args.deg)
    text = None
    if csv_path is not None:
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(_header(args.deg))
        writer.writerows([f"{x + 0.0:.9g}" for x in row] for row in rows)  # + 0.0: no "-0"
        text = buf.getvalue()
    figure = _plot(traj, args.deg) if plot_path is not None else None
    # everything computed: write
    if text is not None:
        csv_path.write_text(text, encoding="utf-8")
    if figure is not None:
        figure.savefig(plot_path, dpi=100)
    if args.json:
        d = traj.to_dict()
        if args.deg:
            for k in ("q", "qd", "qdd"):
                d[k] = np.degrees(np.asarray(d[k])).tolist()
            for k in ("velocity", "acceleration", "jerk"):
                for group in ("peaks", "limits"):
                    if k in d[group]:
                        d[group][k] = np.degrees(np.asarray(d[group][k])).tolist()
        d["angle_unit"] = "deg" if args.deg else "rad"
        print(json.dumps(d, sort_keys=True))
    else:
        _summary(traj, args.deg)
        if csv_path is not None:
            print(f"samples: {csv_path} ({len(rows)} rows)")
        if plot_path is not None:
            print(f"plot: {plot_path}")
    return EXIT_OK


def _header(deg: bool) -> list[str]:
    u = "deg" if deg else "rad"
    return (["t_s"] + [f"q{i}_{u}" for i in range(1, 5)] + [f"qd{i}_{u}_s" for i in range(1, 5)]
            + [f"qdd{i}_{u}_s2" for i in range(1, 5)] + [f"tau{i}_nm" for i in range(1, 5)])


def _rows(traj: Any, deg: bool) -> np.ndarray:
    k = np.degrees if deg else np.asarray
    return np.column_stack([traj.t, k(traj.q), k(traj.qd), k(traj.qdd), traj.tau])


_UNITS = {"velocity": "/s", "acceleration": "/s^2", "jerk": "/s^3"}


def _summary(traj: Any, deg: bool) -> None:
    u = "deg" if deg else "rad"
    what = "joint move (Ruckig: jerk-limited, time-synchronised)" if traj.kind == "joint" else \
        "straight tool line (IK tracking, TOPP-RA: time-optimal under velocity, acceleration, torque limits)"
    print(f"{what}, {traj.arm} arm: duration {traj.duration:.4f} s, {len(traj.t)} samples")
    peaks = traj.peaks()
    for name, peak in peaks.items():
        lim = traj.limits[name]
        scale = np.degrees if (deg and name != "effort") else np.asarray
        unit = "N*m" if name == "effort" else f"{u}{_UNITS[name]}"
        cells = ", ".join(f"{p:.4g}/{lm:.4g} ({100 * p / lm:.0f} %)" for p, lm in zip(scale(peak), scale(lim)))
        print(f"  peak |{name}| / limit, {unit}: {cells}")


def _plot(traj: Any, deg: bool):  # type: ignore[no-untyped-def]
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    k = np.degrees if deg else (lambda x: x)
    u = "deg" if deg else "rad"
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    series = [("q", k(traj.q), None, u), ("qd", k(traj.qd), k(traj.limits["velocity"]), f"{u}/s"),
              ("qdd", k(traj.qdd), k(traj.limits["acceleration"]), f"{u}/s^2"),
              ("tau", traj.tau, traj.limits["effort"], "N*m")]
    for ax, (name, y, lim, unit) in zip(axes, series):
        for i in range(4):
            line, = ax.plot(traj.t, y[:, i], label=f"joint {i + 1}")
            if lim is not None:
                ax.axhline(lim[i], color=line.get_color(), ls=":", lw=0.8)
                ax.axhline(-lim[i], color=line.get_color(), ls=":", lw=0.8)
        ax.set_ylabel(f"{name} ({unit})")
    axes[0].legend(ncol=4, fontsize="small")
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(f"derive move, {traj.arm} arm ({traj.kind}, {traj.engine}): dotted = limits")
    fig.tight_layout()
    return fig
