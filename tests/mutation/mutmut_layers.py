"""mutmut over the package's Python layers, each with its own test selection and time budget.

For each layer (derive/symbolic, derive/ik, derive/calibrate, derive/emit; derive/model, derive/verify,
derive/numeric on request) this runs mutmut 3.8 in a temporary copy of the checkout
(tests/mutation/sandbox.py; the checkout and its mutants/ folder are never written):

1. writes a [tool.mutmut] section for the layer into the copy's pyproject.toml: mutate only the layer's
   files; run only the layer's tests (tests/mutation/selection.toml), staleness tests deselected;
   the plugin tests/mutation/fresh_routes.py clears the package's caches in every mutant's run (and,
   for derive/symbolic, makes derive.numeric take the SymPy route, as after a regeneration);
2. ``mutmut run`` on a glob that matches no mutant: generates every mutant and records which tests
   reach which function (mutmut's own per-function selection, inside the layer's tests);
3. draws a fixed-seed sample of the layer's mutants (``--per-layer``; all with 0) and runs them,
   stopped at the layer's budget (``--minutes``); the mutants not reached are reported as not run;
4. reads mutmut's results and prints the layer's score: killed / (killed + survived + timeout as kills).

    .venv/bin/python tests/mutation/mutmut_layers.py                        # the four layers, defaults
    .venv/bin/python tests/mutation/mutmut_layers.py ik --per-layer 0 --minutes 60
    .venv/bin/python tests/mutation/mutmut_layers.py --json out.json

A mutant that no selected test reaches is "no tests" (a survivor for the score: no test sees it).
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from tests.mutation.sandbox import Sandbox, load_selection, stop_on_sigterm, selected_tests  # noqa: E402

LAYERS = {"symbolic": "derive/symbolic", "ik": "derive/ik", "calibrate": "derive/calibrate", "emit": "derive/emit",
          "model": "derive/model", "verify": "derive/verify", "numeric": "derive/numeric"}
DEFAULT_LAYERS = ("symbolic", "ik", "calibrate", "emit")
#: Not mutated: glue whose behaviour is the CLI's (tests/test_cli*.py cover it) or documentation
#: machinery, not the layer's computation; each is named in docs/testing.md.
DO_NOT_MUTATE = ["derive/*/__init__.py", "derive/emit/notebooks.py", "derive/emit/readme.py", "derive/emit/figure.py",
                 "derive/emit/export.py", "derive/calibrate/command.py", "derive/calibrate/parser.py",
                 "derive/emit/generate.py", "derive/emit/codegen.py", "derive/emit/cprinter.py",
                 "derive/emit/c_dynamics.py", "derive/emit/c_sensors.py", "derive/emit/c_traj.py",
                 "derive/emit/c_ctrl.py", "derive/emit/numpy_code.py"]
#: Top-level files and folders the tests read besides derive/ and tests/.
ALSO_COPY = ["templates", "generated", "examples", "notebooks", "docs", "README.md", "CHANGELOG.md", "setup.py",
             "Makefile", "MANIFEST.in", "bench", ".ci"]
KILLED = {"killed", "timeout", "segfault", "caught by type check"}


def toml_list(values: list[str]) -> str:
    return "[" + ", ".join(json.dumps(v) for v in values) + "]"


def write_config(sb: Sandbox, layer: str) -> None:
    """The copy's pyproject.toml gets the layer's [tool.mutmut] section."""
    selection = load_selection()
    path = LAYERS[layer]
    tests = selected_tests(path + "/", selection)
    args = ["-p", "tests.mutation.fresh_routes", "-o", "addopts=", "-p", "no:cacheprovider", "-p", "no:xdist"]
    for d in selection["staleness"]["deselect"]:
        args += ["--deselect", d]
    section = "\n".join([
        "", "[tool.mutmut]",
        'source_paths = ["derive"]',
        f"only_mutate = {toml_list([path + '/*'])}",
        f"do_not_mutate = {toml_list(DO_NOT_MUTATE)}",
        f"also_copy = {toml_list(ALSO_COPY)}",
        f"pytest_add_cli_args = {toml_list(args)}",
        f"pytest_add_cli_args_test_selection = {toml_list(tests)}",
        'process_isolation = "fork"',
        "use_git_change_detection = false",
        "timeout_multiplier = 15.0",
        "",
    ])
    with open(sb.work / "pyproject.toml", "a", encoding="utf-8") as f:
        f.write(section)


def mutmut(sb: Sandbox, args: list[str], deadline: float, env: dict[str, str]) -> int | None:
    """``mutmut <args>`` in the copy; stopped (its process group) at ``deadline``; None if stopped."""
    exe = Path(sys.executable).with_name("mutmut")
    proc = subprocess.Popen([str(exe), *args], cwd=sb.work, env=env, stdin=subprocess.DEVNULL,
                            stdout=open(sb.work / "mutmut.log", "a"), stderr=subprocess.STDOUT, start_new_session=True)
    try:
        while proc.poll() is None:
            if time.monotonic() > deadline:
                os.killpg(proc.pid, signal.SIGINT)
                try:
                    proc.wait(60)
                except subprocess.TimeoutExpired:
                    os.killpg(proc.pid, signal.SIGKILL)
                    proc.wait()
                return None
            time.sleep(1)
        return proc.returncode
    except BaseException:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        raise


def results(sb: Sandbox) -> dict[str, int | None]:
    """mutant name -> mutmut's exit code (None: not run), from mutants/**/*.meta."""
    out: dict[str, int | None] = {}
    for meta in (sb.work / "mutants").rglob("*.meta"):
        data = json.loads(meta.read_text(encoding="utf-8"))
        out.update(data.get("exit_code_by_key", {}))
    return out


def status(code: int | None) -> str:
    from mutmut.stats import status_by_exit_code
    return status_by_exit_code[code]


def run_layer(layer: str, per_layer: int, minutes: float, seed: int, only: list[str] | None = None, log=print) -> dict:
    start = time.monotonic()
    deadline = start + 60 * minutes
    with Sandbox() as sb:
        write_config(sb, layer)
        env = {**sb.env, "ADE_MUTATION_SYMPY_ROUTE": "1" if layer == "symbolic" else "0"}
        env.pop("PYTHONPATH")  # mutmut puts mutants/ first and removes the copy itself from the path
        # mutmut generates the mutants and runs its stats pass, then stops on the filter matching
        # nothing (an assertion, exit 1): that is the intended end of this step
        rc = mutmut(sb, ["run", "no_such_mutant_*"], deadline, env)
        names = sorted(results(sb))
        if rc is None or not names or not (sb.work / "mutants" / "mutmut-stats.json").is_file():
            tail = (sb.work / "mutmut.log").read_text(errors="replace")[-1500:]
            return {"layer": layer, "error": f"mutmut setup {'stopped at the budget' if rc is None else f'exit {rc}'}",
                    "log": tail, "generated": len(names)}
        if only:
            chosen = sorted(n for n in only if n in set(names))
        elif per_layer <= 0 or per_layer >= len(names):
            chosen = names
        else:
            chosen = sorted(random.Random(seed).sample(names, per_layer))
        if not chosen:
            return {"layer": layer, "generated": len(names), "chosen": 0, "stopped_at_budget": False,
                    "seconds": round(time.monotonic() - start), "status": {}, "survivor_diffs": {}}
        log(f"{layer}: {len(names)} mutants generated, {len(chosen)} chosen, setup {time.monotonic() - start:.0f} s")
        rc = mutmut(sb, ["run", *chosen], deadline, env)
        res = results(sb)
        judged = {n: status(res.get(n)) for n in chosen}
        summary = {"layer": layer, "generated": len(names), "chosen": len(chosen),
                   "stopped_at_budget": rc is None, "seconds": round(time.monotonic() - start),
                   "status": judged}
        surv = [n for n, s in judged.items() if s not in KILLED and s != "not checked"]
        diffs = {}
        for n in surv:
            show = subprocess.run([str(Path(sys.executable).with_name("mutmut")), "show", n], cwd=sb.work, env=env,
                                  capture_output=True, text=True, timeout=120)
            diffs[n] = show.stdout[-1200:]
        summary["survivor_diffs"] = diffs
        return summary


def score_line(s: dict) -> str:
    if "error" in s:
        return f"  {LAYERS[s['layer']]:18s} not scored: {s['error']}"
    counts: dict[str, int] = {}
    for st in s["status"].values():
        counts[st] = counts.get(st, 0) + 1
    run = sum(v for k, v in counts.items() if k != "not checked")
    killed = sum(v for k, v in counts.items() if k in KILLED)
    pct = 100 * killed / run if run else float("nan")
    rest = ", ".join(f"{v} {k}" for k, v in sorted(counts.items()) if k not in KILLED)
    return (f"  {LAYERS[s['layer']]:18s} {killed:4d}/{run:<4d} killed ({pct:5.1f} %) of {s['chosen']} sampled from "
            f"{s['generated']} mutants in {s['seconds']} s" + (f"; {rest}" if rest else ""))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("layers", nargs="*", help=f"of {', '.join(LAYERS)} (default: {' '.join(DEFAULT_LAYERS)})")
    ap.add_argument("--per-layer", type=int, default=40, help="mutants sampled per layer (0: all)")
    ap.add_argument("--minutes", type=float, default=15.0, help="wall-clock budget per layer")
    ap.add_argument("--seed", type=int, default=25)
    ap.add_argument("--only", nargs="+", metavar="NAME", help="judge these mutmut mutant names (e.g. the survivors "
                    "of an earlier run) instead of a sample")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args(argv)
    stop_on_sigterm()
    layers = args.layers or list(DEFAULT_LAYERS)
    unknown = [x for x in layers if x not in LAYERS]
    if unknown:
        ap.error(f"unknown layer(s): {', '.join(unknown)}")
    summaries = []
    for layer in layers:
        only = [n for n in args.only if n.startswith(LAYERS[layer].replace("/", ".") + ".")] if args.only else None
        if args.only and not only:
            continue
        s = run_layer(layer, args.per_layer, args.minutes, args.seed, only)
        summaries.append(s)
        print(score_line(s), flush=True)
        for n, st in sorted(s.get("status", {}).items()):
            if st not in KILLED:
                print(f"      {st:12s} {n}")
        if args.json:
            args.json.write_text(json.dumps(summaries, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    print("mutmut per layer:")
    for s in summaries:
        print(score_line(s))
    return 0


if __name__ == "__main__":
    sys.exit(main())
