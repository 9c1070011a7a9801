"""`derive view`: check the inputs, build the scene, serve it until Ctrl-C (or, with --check, stop at once).

Exit status: 0 served (or checked); 2 bad input, one line ``derive: error: ...``: an unknown arm, a bad
--q (not 4 finite numbers, or beyond a joint limit), a port in use, an unreadable model or record file,
viser missing (the message names the ``view`` extra)."""

from __future__ import annotations

import argparse
import importlib.util
import socket
import sys
import time

EXTRA_HINT = "derive view needs viser: install the view extra (pip install 'derive-ade[view]')"
#: Modules of the view extra (viser and the URDF reader its ViserUrdf uses).
EXTRA_MODULES = ("viser", "yourdfpy")


def require_viser() -> None:
    """ValueError naming the extra when viser or yourdfpy cannot be imported."""
    for name in EXTRA_MODULES:
        try:
            found = importlib.util.find_spec(name) is not None
        except (ImportError, ValueError):
            found = False
        if not found:
            raise ValueError(f"{EXTRA_HINT} ({name} is not installed)")
        try:
            __import__(name)
        except ImportError as exc:
            raise ValueError(f"{EXTRA_HINT} ({exc})") from exc


def check_port(host: str, port: int) -> None:
    """ValueError when ``port`` cannot be bound on ``host`` (in use, or not allowed); port 0 is any free
    port. viser would silently take the next free port: a user asked for this one."""
    if port == 0:
        return
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except socket.gaierror as exc:
        raise ValueError(f"--host {host}: not an address of this machine ({exc.strerror})") from None
    family, _, _, _, addr = infos[0]
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as viser's server: a listener still refuses
        try:
            s.bind(addr)
        except OSError as exc:
            raise ValueError(f"--port {port}: cannot listen on {host}:{port} ({exc.strerror or exc}): "
                             "the port is in use? give another with --port N") from None


def arms_of(arm: str) -> tuple[str, ...]:
    if arm not in ("left", "right", "both"):
        raise ValueError(f"unknown arm {arm!r}: expected left, right or both")
    return ("left", "right") if arm == "both" else (arm,)


def initial_q(args: argparse.Namespace, models: list):  # type: ignore[no-untyped-def,type-arg]
    """--q in rad (4,), checked within every shown arm's joint limits; zeros when not given."""
    import numpy as np

    if args.q is None:
        return np.zeros(4)
    q = np.radians(args.q) if args.deg else np.asarray(args.q, dtype=float)
    unit = "deg" if args.deg else "rad"
    for m in models:
        for j in range(4):
            if not m.q_min[j] - 1e-12 <= q[j] <= m.q_max[j] + 1e-12:
                lo, hi = (np.degrees([m.q_min[j], m.q_max[j]]) if args.deg else (m.q_min[j], m.q_max[j]))
                as_deg = np.radians(args.q)
                fits = not args.deg and bool(np.all((as_deg >= m.q_min) & (as_deg <= m.q_max)))
                raise ValueError(f"--q: q{j + 1} = {args.q[j]:g} {unit} is beyond the {m.arm} arm's joint limits "
                                 f"[{lo:.4g}, {hi:.4g}] {unit}" + (" (degrees? add --deg)" if fits else ""))
    return np.clip(q, np.max([m.q_min for m in models], axis=0), np.min([m.q_max for m in models], axis=0))


def load_inputs(args: argparse.Namespace):  # type: ignore[no-untyped-def]
    """(models, q0, record, workspace bounds) from the arguments; every problem a ValueError."""
    from derive.symbolic.arms import load_model, load_model_file

    arms = arms_of(args.arm)
    models = [load_model_file(a, args.model) if args.model is not None else load_model(a) for a in arms]
    q0 = initial_q(args, models)
    record = None
    if args.play is not None:
        from derive.view.record import load

        record = load(args.play)
        missing = [a for a in arms if a not in record.q_rad]
        if missing:
            raise ValueError(f"{args.play}: holds the {', '.join(sorted(record.q_rad))} arm(s), not the "
                             f"{', '.join(missing)} shown: use --arm {'both' if len(record.q_rad) == 2 else next(iter(record.q_rad))}")
    bounds = None
    if args.workspace:
        from derive.ik.workspace import optimize_bounds

        bounds = {}
        for m in models:
            b = optimize_bounds(m)
            bounds[m.arm] = (b["min"].distance, b["max"].distance)
    return models, q0, record, bounds


def run(args: argparse.Namespace) -> int:
    require_viser()
    models, q0, record, bounds = load_inputs(args)
    check_port(args.host, args.port)
    server, view = serve(models, q0, record, bounds, args.host, args.port)
    try:
        url = f"http://{args.host}:{server.get_port()}"
        print(f"derive view: {', '.join(m.arm for m in models)} arm(s) at {url}")
        for arm, panel in view.arms.items():
            p = panel.scene.tool_pose()[:3, 3]
            ik = "IK target on" if panel.ik else "no IK target (the compiled ade_ik knows only the shipped model)"
            print(f"  {arm}: q = [{', '.join(f'{v:.6g}' for v in panel.scene.q)}] rad, tool at "
                  f"[{', '.join(f'{v:.6f}' for v in p)}] m (base frame); {ik}")
        if record is not None:
            print(f"  playback: {args.play}, {len(record.t_s)} samples over {record.duration_s:g} s")
        if bounds:
            print("  workspace shell: " + "; ".join(f"{a} {lo:.4f} to {hi:.4f} m" for a, (lo, hi) in bounds.items()))
        if args.check:
            print("derive view: --check: the scene is built and served; stopping")
            return 0
        print("Ctrl-C stops the server", flush=True)
        try:
            while True:
                time.sleep(3600)
        except KeyboardInterrupt:
            return 0
    finally:
        stop(server)


def stop(server) -> None:  # type: ignore[no-untyped-def]
    """Stop the viser server (quietly: viser prints a line when its thread ends)."""
    import contextlib
    import io

    with contextlib.redirect_stdout(io.StringIO()):
        server.stop()


def serve(models: list, q0: object, record: object = None, bounds: object = None, host: str = "127.0.0.1",  # type: ignore[type-arg]
          port: int = 0):  # type: ignore[no-untyped-def]
    """Start a viser server on ``host``:``port`` with the view of ``models`` at ``q0``; (server, View).
    ValueError (the server stopped) when viser did not get that port (taken meanwhile)."""
    import contextlib
    import io

    import viser

    from derive.view.app import View

    with contextlib.redirect_stdout(io.StringIO()):  # viser's banner: the command prints its own line
        server = viser.ViserServer(host=host, port=port, verbose=False)
    if port != 0 and server.get_port() != port:
        stop(server)
        raise ValueError(f"--port {port}: in use (taken while starting): give another with --port N")
    try:
        view = View(server, models, q0, record, bounds)  # type: ignore[arg-type]
    except BaseException:
        stop(server)
        raise
    return server, view


if __name__ == "__main__":  # pragma: no cover
    sys.exit("run it as: derive view")
