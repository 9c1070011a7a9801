"""`derive sim SCENARIO`: run a scenario, print its figures (text or JSON), write the plot and the record.

Exit status: 0 the run completed with no fault and no joint beyond its limits; 1 it completed but the
controller reported a fault or a joint left its limits (the answer is negative); 2 bad input (one line
``derive: error: ...``), MuJoCo missing included (the message names the ``sim`` extra)."""

from __future__ import annotations

import argparse
import importlib.util
import math
from pathlib import Path

MIN_CYCLES, MAX_CYCLES = 10, 100_000
EXTRA_HINT = "derive sim needs MuJoCo: install the sim extra (pip install 'derive-ade[sim]')"


def require_mujoco() -> None:
    """ValueError naming the extra when MuJoCo cannot be imported."""
    try:
        found = importlib.util.find_spec("mujoco") is not None
    except (ImportError, ValueError):
        found = False
    if found:
        try:
            import mujoco  # noqa: F401
        except ImportError as exc:
            raise ValueError(f"{EXTRA_HINT} ({exc})") from exc
        return
    raise ValueError(EXTRA_HINT)


def gains(args: argparse.Namespace) -> dict[str, list[float] | None]:
    """--kp/--kd/--ki as 4 values each (or None), checked: one or four, finite, >= 0."""
    out: dict[str, list[float] | None] = {}
    for name in ("kp", "kd", "ki"):
        v = getattr(args, name)
        if v is None:
            out[name] = None
            continue
        if len(v) not in (1, 4):
            raise ValueError(f"--{name}: give one value (every joint) or four, got {len(v)}")
        if not all(math.isfinite(x) for x in v):
            raise ValueError(f"--{name}: gains must be finite numbers, got {v}")
        if any(x < 0 for x in v):
            raise ValueError(f"--{name}: gains must be >= 0, got {v}")
        out[name] = list(v) * 4 if len(v) == 1 else list(v)
    return out


def check_stability(mode: str, kp: list[float], kd: list[float], ki: list[float], period_s: float) -> None:
    """Computed torque makes each joint's error obey e''' + kd e'' + kp e' + ki e = 0 (the integral term's
    derivative; without integral action e'' + kd e' + kp e = 0): ValueError when that is not stable, or when a
    pole is faster than a fifth of the loop rate (|s| period > 0.2: the 1 kHz loop would not follow it)."""
    import numpy as np

    if mode != "computed-torque":
        return
    for j in range(4):
        coeffs = [1.0, kd[j], kp[j], ki[j]] if ki[j] > 0 else [1.0, kd[j], kp[j]]
        roots = np.roots(coeffs)
        if not np.all(roots.real < 0):
            raise ValueError(f"gains of joint {j + 1} (kp {kp[j]:g}, kd {kd[j]:g}, ki {ki[j]:g}): the computed-torque "
                             "error dynamics are not stable (need kp > 0, kd > 0 and kd * kp > ki)")
        if np.abs(roots).max() * period_s > 0.2:
            raise ValueError(f"gains of joint {j + 1} (kp {kp[j]:g}, kd {kd[j]:g}, ki {ki[j]:g}): a pole at "
                             f"{np.abs(roots).max():.0f} rad/s is too fast for the {1 / period_s:.0f} Hz loop "
                             f"(at most {0.2 / period_s:.0f} rad/s)")


def run(args: argparse.Namespace) -> int:
    from derive.numeric.inputs import MAX_PAYLOAD_KG, output_file

    require_mujoco()
    if args.model is not None:
        from derive.model.parse import ARMS
        from derive.symbolic.arms import load_model

        if not Path(args.model).is_file():
            raise ValueError(f"{args.model}: no such model file" if not Path(args.model).exists() else f"{args.model}: not a file")
        for arm in ARMS:  # validated before anything is generated or run
            load_model(arm, args.model)
    plot_path = None if args.plot is None else output_file(args.plot, (args.model,), "--plot")
    record_path = None if args.record is None else output_file(args.record, (args.model,), "--record")
    if plot_path is not None and record_path is not None and Path(args.plot).resolve() == Path(args.record).resolve():
        raise ValueError("--plot and --record name the same file")
    if args.payload is not None and not 0.0 <= args.payload <= MAX_PAYLOAD_KG:
        raise ValueError(f"--payload must be a mass in [0, {MAX_PAYLOAD_KG:g}] kg, got {args.payload!r}")
    if args.fw_opt is not None and not args.pil:
        raise ValueError("--fw-opt applies to --pil runs only")
    if args.fw_link is not None and not args.pil:
        raise ValueError("--fw-link applies to --pil runs only")
    if args.cycles is not None and not MIN_CYCLES <= args.cycles <= MAX_CYCLES:
        raise ValueError(f"--cycles must be in [{MIN_CYCLES}, {MAX_CYCLES}], got {args.cycles}")
    if args.pil and args.precision == "double":
        raise ValueError("--pil runs the float firmware: --precision double does not apply")
    if args.pil and args.model is not None:
        raise ValueError("--pil runs the firmware of the shipped model (generated/c): --model does not apply")
    precision = args.precision or ("float" if args.pil else "double")
    g = gains(args)
    if args.pil:
        from derive.sim import pil

        pil.require()
    from derive.sim import report
    from derive.sim.run import Settings, _library, arms_of, simulate

    settings = Settings(payload_kg=args.payload, mode=args.mode, gains=g, feedforward=not args.no_feedforward,
                        precision=precision, model_path=args.model, cycles=args.cycles,
                        pil=None if not args.pil else f"-{args.fw_opt or 'Os'}", pil_link=args.fw_link or "eth")
    if any(v is not None for v in g.values()):
        lib = _library(precision, args.model)
        cfg = lib.default_config(arms_of(args.scenario, args.arm)[0], args.mode)
        final = {k: (g[k] if g[k] is not None else list(getattr(cfg, k))) for k in ("kp", "kd", "ki")}
        if args.scenario == "hold" and g["ki"] is None:
            final["ki"] = [0.0] * 4
        check_stability(args.mode, final["kp"], final["kd"], final["ki"], cfg.period_s)
    result = simulate(args.scenario, args.arm, settings)
    if args.json:
        print(report.to_json(result, timing=not args.no_timing), end="")
    else:
        _print_text(result, timing=not args.no_timing)
    if plot_path is not None:
        report.plot(result, plot_path)
    if record_path is not None:
        report.write_record(result, record_path)
    bad = any(f["faults"] or f["limit_violations"] for f in result.figures.values())
    return 1 if bad else 0


def _print_text(result, timing: bool) -> None:  # type: ignore[no-untyped-def]
    n = len(result.trace.t)
    print(f"derive sim {result.scenario}: {', '.join(result.arms)} arm(s), {n} cycles of "
          f"{1e3 * (result.trace.t[1] - result.trace.t[0]):g} ms, payload {result.payload_kg:g} kg, "
          f"{result.settings.mode}, {result.settings.precision}")
    for label, res in (("", result), ("feed-forward off: ", result.without_feedforward)):
        if res is None:
            continue
        for a, f in res.figures.items():
            line = (f"  {label}{a}: joint error max {1e3 * f['max_joint_error_rad']:.4g} mrad, steady state "
                    f"{1e3 * f['steady_state_joint_error_rad']:.4g} mrad; tool error max {1e3 * f['max_tool_error_m']:.4g} mm; "
                    f"torque max {', '.join(f'{v:.3g}' for v in f['max_torque_nm'])} N*m; "
                    f"{f['limit_violations']} limit violations, {f['faults']} faults")
            if "recovery_s" in f:
                rec = "never" if f["recovery_s"] is None else f"{f['recovery_s']:g} s"
                line += f"; back within 1 mrad after the step: {rec}"
            print(line)
    if result.pil is not None:
        s = result.pil.summary()
        print(f"  firmware in the loop: Cortex-M4F (QEMU mps2-an386, -icount), {s['opt']}, over "
              f"{'Ethernet' if s['link'] == 'eth' else 'UART0'}, image .text {s['image']['text']} B, "
              f".data {s['image']['data']} B, .bss {s['image']['bss']} B")
        for a, v in s["arms"].items():
            c, st = v["instructions_per_cycle"], v["instructions_ade_ctrl_step"]
            rejected = sum(n for k, n in v["frames"].items() if k != "ok")
            print(f"    {a}: instructions per cycle mean {c['mean']:,}, max {c['max']:,} (ade_ctrl_step {st['mean']:,}, "
                  f"{st['max']:,}); stack {v['stack_bytes']} B; {v['frames']['ok']} frames accepted, {rejected} not")
    if "mirror_error_rad" in result.extra:
        print(f"  right arm vs the mirrored left: {result.extra['mirror_error_rad']:.3g} rad at most")
    if timing:
        print(f"  {n * (result.trace.t[1] - result.trace.t[0]):g} s simulated in {result.trace.wall_s:.3f} s "
              f"({n * (result.trace.t[1] - result.trace.t[0]) / result.trace.wall_s:.0f}x real time)")
