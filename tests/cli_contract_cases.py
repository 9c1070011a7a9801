"""The table of bad inputs of the `derive` command line, and how an outcome is classified.

docs/cli.md states the contract: exit status 0 answered, 1 a negative answer (the closest answer
still printed), 2 a usage or input error printed as exactly one line ``derive: error: ...`` on
stderr, never a traceback. On a refusal nothing is written and no input file changes; no output
ever prints NaN or Infinity. Each case below is one command line with the files it needs (made in
a fresh folder, the working directory of the run) and the status it must end with.

Used by tests/test_cli_contract.py (every case, in process) and bench/cli_contract.py (every case
in its own process with a timeout, then the table of outcomes)::

    .venv/bin/python bench/cli_contract.py
"""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys
import time
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

REPO = Path(__file__).resolve().parents[1]
MODEL_TEXT = (REPO / "derive" / "model" / "data" / "model.toml").read_text(encoding="utf-8")
HEADER = "arm,q1_deg,q2_deg,q3_deg,q4_deg,m1_raw,m2_raw,m3_raw,m4_raw"
#: 8 poses of `derive identify --plan 8` and readings of the shipped model (0.05 N*m noise).
CAMPAIGN_ROWS = [
    "left,0,90,0,-3,20,18219,425,4990",
    "left,0,-80,0,-13,53,-17763,-399,-5056",
    "left,0,140,-80,7,21,11212,-1080,164",
    "left,0,40,80,-13,-43,11508,100,-295",
    "left,0,-80,-80,67,2,-15800,5705,445",
    "left,0,50,-60,67,0,13858,-3851,3890",
    "left,0,170,80,17,-158,2878,484,-1335",
    "left,0,-70,80,-33,12,-16676,1234,-1762",
]
GOOD_CSV = "\n".join([HEADER, *CAMPAIGN_ROWS]) + "\n"
Q = ["0.1", "-0.2", "0.3", "0.4"]
#: The dynamics commands and the state inputs (besides the joint angles) each requires.
DYNAMICS = {"inverse-dynamics": ("qd", "qdd"), "mass-matrix": (), "bias": ("qd",), "forward-dynamics": ("qd", "tau")}
REACHABLE = ["0.2", "0.3", "-0.3"]
IDENTITY = ["1", "0", "0", "0", "0", "1", "0", "0", "0", "0", "1", "0", "0", "0", "0", "1"]
#: A pose of the tool that the arm reaches (WHERE at q = 0).
POSE_Q0 = "[[0.0, 0.0, 1.0, -0.0127], [0.0, 1.0, 0.0, 0.07157341], [-1.0, 0.0, 0.0, -0.5848864], [0, 0, 0, 1]]"
#: What `derive where 0 0 0 0 --json` writes (the pose POSE_Q0).
WHERE_JSON = ('{"angle_unit": "rad", "arm": "left", "command": "where", "q": [0.0, 0.0, 0.0, 0.0], "value": '
              + POSE_Q0 + "}")
#: Seconds one bad input may take in its own process (start-up included) before it counts as a timeout.
TIMEOUT_S = 60.0

_NONFINITE = re.compile(r"(?<![A-Za-z_'\"])(nan|inf|infinity)(?![A-Za-z_'\"])", re.IGNORECASE)


@dataclass(frozen=True)
class Case:
    """One command line (``{d}`` in an argument is the run's folder), the files it needs (name ->
    text or bytes; a name ending in "/" is a folder), the expected status, and the paths it must not
    create (on a refusal nothing is written)."""

    name: str
    argv: tuple[str, ...]
    files: dict[str, str | bytes] = field(default_factory=dict)
    expect: int = 2
    not_written: tuple[str, ...] = ()
    note: str = ""

    @property
    def command(self) -> str:
        return next((a for a in self.argv if not a.startswith("-")), "(none)")


def _model(old: str, new: str) -> str:
    assert old in MODEL_TEXT, old
    return MODEL_TEXT.replace(old, new, 1)


#: Model files, each one flaw (None: the path does not exist; "/": a folder).
BAD_MODELS: dict[str, str | bytes | None] = {
    "missing": None,
    "folder": "/",
    "empty": "",
    "invalid TOML": "schema = \n",
    "not UTF-8": MODEL_TEXT.replace("# ", "# \xe9 ", 1).encode("latin-1"),
    "400-digit mass": _model("mass = 1.19220892", "mass = 1" + "0" * 400),
    "5000-digit mass": _model("mass = 1.19220892", "mass = 1" + "0" * 5000),
    "NaN mass": _model("mass = 1.19220892", "mass = nan"),
    "inf length": _model("d2 = 0.09471141", "d2 = inf"),
    "negative mass": _model("mass = 1.19220892", "mass = -1.0"),
    "huge length": _model("d3 = 0.31623", "d3 = 1e308"),
    "torque scale 1e200": _model("torque_nm_per_unit = [0.00086029,", "torque_nm_per_unit = [1e200,"),
    "torque offset 1e308": _model("torque_offset_units.left = [0.0,", "torque_offset_units.left = [1e308,"),
    "unknown key": _model("d2 = 0.09471141", "d2 = 0.09471141\nd5 = 0.1"),
    "wrong schema": _model('schema = "ade-arm-model/1"', 'schema = "ade-arm-model/9"'),
    "DH 1/0": _model('a = "a3", d = "-d4"', 'a = "a3", d = "1/0"'),
    "DH full-width digit": _model('a = "a3", d = "-d4"', 'a = "a3", d = "\uff10.03"'),
    "lower limit above upper": _model("q_min = [-1.5707963267948966, -1.5707963267948966, -1.5707963267948966, -0.7504915783575616]",
                                      "q_min = [1.6, -1.5707963267948966, -1.5707963267948966, -0.7504915783575616]"),
}


def _model_cases(prefix: tuple[str, ...], commands: str, names: list[str] | None = None,
                 not_written: tuple[str, ...] = ()) -> list[Case]:
    out = []
    for label, content in BAD_MODELS.items():
        if names is not None and label not in names:
            continue
        files: dict[str, str | bytes] = {}
        path = "m.toml"
        if content == "/":
            files["m.toml/"] = ""
        elif content is not None:
            files[path] = content
        out.append(Case(f"{commands} --model: {label}", (*prefix, "--model", path), files, not_written=not_written))
    return out


#: Bad numbers, as a command-line argument (all refused with status 2).
BAD_NUMBERS = {
    "text": "abc", "empty": "", "NaN": "nan", "-NaN": "-nan", "inf": "inf", "-inf": "-inf",
    "Infinity": "Infinity", "overflow 1e999": "1e999", "underscore -9_0": "-9_0", "full-width digits": "\uff19\uff10",
    "Arabic-Indic digit": "\u0663", "hex 0x10": "0x10", "decimal comma 1,5": "1,5", "two dots": "1.2.3",
}
#: Numbers a user writes that must be accepted (status 0).
GOOD_NUMBERS = {"scientific -2.17e-1": "-2.17e-1", "plain -0.3": "-0.3", "capital E -1E-1": "-1E-1",
                "leading dot -.5": "-.5", "plus sign +0.1": "+0.1", "trailing dot 1.": "1."}


def _csv(*rows: str, header: str = HEADER) -> str:
    return "\n".join([header, *rows]) + "\n"


def cases() -> list[Case]:
    """Every case of the table (about 250)."""
    c: list[Case] = []
    add = c.append
    # ---- the top level
    add(Case("no command", ()))
    add(Case("unknown command", ("nosuch",)))
    add(Case("unknown option", ("--bogus",)))
    # ---- fk / where / jacobian / gravity
    for cmd in ("fk", "where", "jacobian", "gravity"):
        add(Case(f"{cmd}: 3 angles", (cmd, *Q[:3])))
        add(Case(f"{cmd}: 5 angles", (cmd, *Q, "0.5")))
        add(Case(f"{cmd}: unknown arm", (cmd, *Q, "--arm", "middle")))
        for label, bad in BAD_NUMBERS.items():
            add(Case(f"{cmd}: angle {label}", (cmd, bad, *Q[1:])))
        for label, good in GOOD_NUMBERS.items():
            add(Case(f"{cmd}: angle {label}", (cmd, good, *Q[1:]), expect=0))
        add(Case(f"{cmd}: --deg angle -2.5e1", (cmd, "-2.5e1", *Q[1:], "--deg"), expect=0))
    c += _model_cases(("fk", *Q), "fk")
    for cmd in ("where", "jacobian", "gravity"):
        c += _model_cases((cmd, *Q), cmd, ["400-digit mass", "NaN mass", "missing"])
    for label, bad in {"negative": "-1", "1e308": "1e308", "NaN": "nan", "text": "abc", "-9_0": "-9_0"}.items():
        add(Case(f"gravity: --payload {label}", ("gravity", *Q, "--payload", bad)))
    add(Case("gravity: --payload -1e-3", ("gravity", *Q, "--payload", "-1e-3")))
    add(Case("jacobian: --frame bogus", ("jacobian", *Q, "--frame", "bogus")))
    # ---- inverse-dynamics / mass-matrix / bias / forward-dynamics
    for cmd, needs in DYNAMICS.items():
        state = [w for n in needs for w in (f"--{n}", *Q)]
        add(Case(f"{cmd}: 3 angles", (cmd, *Q[:3], *state)))
        add(Case(f"{cmd}: unknown arm", (cmd, *Q, *state, "--arm", "middle")))
        for label in ("text", "NaN", "-inf", "underscore -9_0", "full-width digits", "overflow 1e999"):
            add(Case(f"{cmd}: angle {label}", (cmd, BAD_NUMBERS[label], *Q[1:], *state)))
        for label, good in {"scientific -2.17e-1": "-2.17e-1", "leading dot -.5": "-.5"}.items():
            add(Case(f"{cmd}: angle {label}", (cmd, good, *Q[1:], *state), expect=0))
        add(Case(f"{cmd}: --deg, payload 0.2", (cmd, "10", "-60", "20", "45", "--deg", *state, "--payload", "0.2"), expect=0))
        for label, bad in {"negative": "-1", "1e308": "1e308", "NaN": "nan"}.items():
            add(Case(f"{cmd}: --payload {label}", (cmd, *Q, *state, "--payload", bad)))
        for n in needs:
            others = [w for m in needs if m != n for w in (f"--{m}", *Q)]
            add(Case(f"{cmd}: no --{n}", (cmd, *Q, *others)))
            add(Case(f"{cmd}: --{n} of 3 numbers", (cmd, *Q, *others, f"--{n}", *Q[:3])))
            for label in ("text", "NaN", "inf", "underscore -9_0", "overflow 1e999"):
                add(Case(f"{cmd}: --{n} {label}", (cmd, *Q, *others, f"--{n}", BAD_NUMBERS[label], *Q[1:])))
            add(Case(f"{cmd}: --{n} 1e308 (beyond the bound)", (cmd, *Q, *others, f"--{n}", "1e308", *Q[1:])))
            add(Case(f"{cmd}: --{n} -1e-1 (scientific)", (cmd, *Q, *others, f"--{n}", "-1e-1", *Q[1:]), expect=0))
        c += _model_cases((cmd, *Q, *state), cmd, ["400-digit mass", "NaN mass", "missing"])
    # ---- typos: the nearest command, option or choice is suggested, on the one error line
    add(Case("typo: command 'wher'", ("wher", *Q)))
    add(Case("typo: option --jsn", ("fk", *Q, "--jsn")))
    add(Case("typo: option --payloda with a value", ("gravity", *Q, "--payloda", "0.2")))
    add(Case("typo: two options", ("fk", *Q, "--jsn", "--dge")))
    add(Case("typo: option before the command", ("--verison",)))
    add(Case("typo: choice --arm lef", ("fk", *Q, "--arm", "lef")))
    add(Case("typo: identify --allow-outside-limts", ("identify", "r.csv", "--allow-outside-limts"), {"r.csv": GOOD_CSV}))
    # ---- degrees without --deg: a warning, not an error
    add(Case("fk: degrees without --deg (warning)", ("fk", "10", "-60", "20", "45"), expect=0))
    add(Case("point --tool: --elbow 30 without --deg, beyond the limit", ("point", "0.3", "0.2", "-0.1", "--tool", "--elbow", "30")))
    add(Case("gravity: degrees without --deg and a bad --payload", ("gravity", "10", "-60", "20", "45", "--payload", "-1")))
    # ---- ik
    add(Case("ik: no target", ("ik",)))
    add(Case("ik: 2 numbers", ("ik", "0.2", "0.3")))
    add(Case("ik: 4 numbers", ("ik", *REACHABLE, "0.1")))
    for label, bad in BAD_NUMBERS.items():
        add(Case(f"ik: coordinate {label}", ("ik", "0.2", bad, "-0.3")))
    for label, target in {"scientific -2.17e-1": ("0.2", "0.3", "-2.17e-1"), "capital E -3E-1": ("0.2", "0.3", "-3E-1"),
                          "leading dot -.3": ("0.2", "0.3", "-.3"), "plus sign +0.2": ("+0.2", "0.3", "-0.3"),
                          "trailing zeros 0.200": ("0.200", "0.3", "-0.3"), "exponent 2e-1": ("2e-1", "3E-1", "-3.0e-1")}.items():
        add(Case(f"ik: coordinate {label}", ("ik", *target), expect=0))
    add(Case("ik: target beyond 1000 m", ("ik", "1e308", "0", "0")))
    add(Case("ik: unreachable target (negative answer)", ("ik", "2", "0", "0"), expect=1))
    add(Case("ik: --q0 of 3 numbers", ("ik", *REACHABLE, "--q0", "0", "0", "0")))
    add(Case("ik: --q0 NaN", ("ik", *REACHABLE, "--q0", "nan", "0", "0", "0")))
    add(Case("ik: --q0 -9_0", ("ik", *REACHABLE, "--q0", "-9_0", "0", "0", "0")))
    add(Case("ik: --q0 -2e-1 (scientific)", ("ik", *REACHABLE, "--q0", "-2e-1", "0", "0", "0"), expect=0))
    add(Case("ik: --file missing", ("ik", "--file", "nofile.txt")))
    add(Case("ik: --file a folder", ("ik", "--file", "t/"), {"t/": ""}))
    add(Case("ik: --file empty", ("ik", "--file", "t.txt"), {"t.txt": ""}))
    add(Case("ik: --file only comments", ("ik", "--file", "t.txt"), {"t.txt": "# x y z\n\n"}))
    add(Case("ik: --file not UTF-8", ("ik", "--file", "t.txt"), {"t.txt": "0.2 0.3 -0.3 # \xe9\n".encode("latin-1")}))
    add(Case("ik: --file UTF-8 BOM", ("ik", "--file", "t.txt"), {"t.txt": "\ufeff0.2 0.3 -0.3\n"}, expect=0))
    add(Case("ik: --file 2 columns", ("ik", "--file", "t.txt"), {"t.txt": "0.2 0.3\n"}))
    add(Case("ik: --file NaN", ("ik", "--file", "t.txt"), {"t.txt": "0.2 nan -0.3\n"}))
    add(Case("ik: --file -9_0", ("ik", "--file", "t.txt"), {"t.txt": "0.2 -9_0 -0.3\n"}))
    add(Case("ik: --file full-width digit", ("ik", "--file", "t.txt"), {"t.txt": "0.2 \uff10.3 -0.3\n"}))
    add(Case("ik: --file target beyond 1000 m", ("ik", "--file", "t.txt"), {"t.txt": "0.2 0.3 -0.3\n\n1e308 0 0\n"}))
    add(Case("ik: --file a 200000-character cell", ("ik", "--file", "t.txt"), {"t.txt": "0.2 0.3 " + "1" * 200000 + "\n"}))
    add(Case("ik: --file NUL bytes", ("ik", "--file", "t.txt"), {"t.txt": "0.2 0.3\x00 -0.3\n"}))
    add(Case("ik: --file with --delimiter , but spaces", ("ik", "--file", "t.txt", "--delimiter", ","), {"t.txt": "0.2 0.3 -0.3\n"}))
    add(Case("ik: --file and X Y Z", ("ik", *REACHABLE, "--file", "t.txt"), {"t.txt": "0.2 0.3 -0.3\n"}))
    add(Case("ik: --file a path through a file", ("ik", "--file", "t.txt/x"), {"t.txt": "0.2 0.3 -0.3\n"}))
    add(Case("ik: --file unreachable target (negative answer)", ("ik", "--file", "t.txt"), {"t.txt": "0.2 0.3 -0.3\n2 0 0\n"}, expect=1))
    c += _model_cases(("ik", *REACHABLE), "ik")
    # ---- solve
    add(Case("solve: 15 numbers", ("solve", *IDENTITY[:15])))
    add(Case("solve: 17 numbers", ("solve", *IDENTITY, "1")))
    for label in ("text", "NaN", "inf", "underscore -9_0", "full-width digits", "overflow 1e999"):
        add(Case(f"solve: entry {label}", ("solve", BAD_NUMBERS[label], *IDENTITY[1:])))
    add(Case("solve: not a rotation", ("solve", "2", *IDENTITY[1:])))
    add(Case("solve: last row not 0 0 0 1", ("solve", *IDENTITY[:15], "2")))
    add(Case("solve: translation beyond 1000 m", ("solve", *IDENTITY[:3], "1e308", *IDENTITY[4:])))
    add(Case("solve: --file missing", ("solve", "--file", "p.json")))
    add(Case("solve: --file a folder", ("solve", "--file", "p/"), {"p/": ""}))
    add(Case("solve: --file empty", ("solve", "--file", "p.json"), {"p.json": ""}))
    add(Case("solve: --file broken JSON", ("solve", "--file", "p.json"), {"p.json": '{"T": [[1, 0'}))
    add(Case("solve: --file JSON NaN", ("solve", "--file", "p.json"), {"p.json": POSE_Q0.replace("0.07157341", "NaN")}))
    add(Case("solve: --file JSON Infinity", ("solve", "--file", "p.json"), {"p.json": POSE_Q0.replace("0.07157341", "-Infinity")}))
    add(Case("solve: --file JSON 1e999", ("solve", "--file", "p.json"), {"p.json": POSE_Q0.replace("0.07157341", "1e999")}))
    add(Case("solve: --file JSON 5000-digit integer", ("solve", "--file", "p.json"), {"p.json": POSE_Q0.replace("0.07157341", "1" * 5000)}))
    add(Case("solve: --file JSON nested 100000 deep", ("solve", "--file", "p.json"), {"p.json": "[" * 100000 + "]" * 100000}))
    add(Case("solve: --file JSON strings", ("solve", "--file", "p.json"), {"p.json": POSE_Q0.replace("0.07157341", '"0.26"')}))
    add(Case("solve: --file JSON wrong key", ("solve", "--file", "p.json"), {"p.json": '{"pose": ' + POSE_Q0 + "}"}))
    add(Case("solve: --file JSON a number", ("solve", "--file", "p.json"), {"p.json": "3"}))
    add(Case("solve: --file JSON 3x4", ("solve", "--file", "p.json"), {"p.json": POSE_Q0.rsplit(", [0, 0, 0, 1]", 1)[0] + "]"}))
    add(Case("solve: --file text of 3 rows", ("solve", "--file", "p.txt"), {"p.txt": "1 0 0 0\n0 1 0 0\n0 0 1 0\n"}))
    add(Case("solve: --file text -9_0", ("solve", "--file", "p.txt"), {"p.txt": "1 0 0 -9_0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"}))
    add(Case("solve: --file not UTF-8", ("solve", "--file", "p.json"), {"p.json": (POSE_Q0 + " \xe9").encode("latin-1")}))
    add(Case("solve: --file UTF-8 BOM", ("solve", "--file", "p.json"), {"p.json": "\ufeff" + POSE_Q0}, expect=0))
    add(Case("solve: --file and 16 numbers", ("solve", *IDENTITY, "--file", "p.json"), {"p.json": POSE_Q0}))
    for label, bad in {"negative": "-1", "NaN": "nan", "1e308": "1e308", "text": "abc"}.items():
        add(Case(f"solve: --w-position {label}", ("solve", "--file", "p.json", "--w-position", bad), {"p.json": POSE_Q0}))
        add(Case(f"solve: --w-orientation {label}", ("solve", "--file", "p.json", "--w-orientation", bad), {"p.json": POSE_Q0}))
    add(Case("solve: --q0 NaN", ("solve", "--file", "p.json", "--q0", "nan", "0", "0", "0"), {"p.json": POSE_Q0}))
    add(Case("solve: unattainable pose (negative answer)", ("solve", *IDENTITY), expect=1))
    add(Case("solve: --file derive where --json output", ("solve", "--file", "w.json"), {"w.json": WHERE_JSON}, expect=0))
    add(Case("solve: --file derive where --json of the other arm", ("solve", "--file", "w.json"),
             {"w.json": WHERE_JSON.replace('"arm": "left"', '"arm": "right"')}))
    add(Case("solve: --file derive fk --json output", ("solve", "--file", "w.json"),
             {"w.json": WHERE_JSON.replace('"command": "where"', '"command": "fk"')}))
    add(Case("solve: --file derive where --json, value 3x4", ("solve", "--file", "w.json"),
             {"w.json": WHERE_JSON.replace(", [0, 0, 0, 1]]", "]")}))
    add(Case("solve: --file derive where --json, value text", ("solve", "--file", "w.json"),
             {"w.json": WHERE_JSON.replace("-0.0127", '"x"')}))
    add(Case("solve: --file - without standard input", ("solve", "--file", "-")))
    add(Case("ik: --file - without standard input", ("ik", "--file", "-")))
    c += _model_cases(("solve", "--file", "p.json"), "solve", ["400-digit mass", "invalid TOML"])
    for x in c[-2:]:
        x.files["p.json"] = POSE_Q0
    # ---- point
    add(Case("point: 2 numbers", ("point", "0.3", "0.2")))
    for label in ("text", "NaN", "-inf", "overflow 1e999", "underscore -9_0", "full-width digits"):
        add(Case(f"point: coordinate {label}", ("point", "0.3", BAD_NUMBERS[label], "-0.1")))
    add(Case("point: coordinate -2.17e-1", ("point", "0.3", "-2.17e-1", "-0.1"), expect=0))
    add(Case("point: on the pan axis", ("point", "0", "0", "1")))
    add(Case("point: target beyond 1000 m", ("point", "1e308", "0", "0")))
    add(Case("point --tool: target beyond 1000 m", ("point", "1e308", "0", "0", "--tool")))
    for opt in ("--roll", "--elbow"):
        for label, bad in {"NaN": "nan", "text": "abc", "1e308": "1e308", "-9_0": "-9_0"}.items():
            add(Case(f"point --tool: {opt} {label}", ("point", "0.3", "0.2", "-0.1", "--tool", opt, bad)))
    c += _model_cases(("point", "0.3", "0.2", "-0.1"), "point", ["400-digit mass", "not UTF-8"])
    # ---- workspace
    for label, bad in {"0": "0", "-5": "-5", "text": "abc", "1.5": "1.5", "1e3": "1e3", "1_000": "1_000",
                       "10^12": "1000000000000", "full-width": "\uff15"}.items():
        add(Case(f"workspace: --samples {label}", ("workspace", "--samples", bad), not_written=("workspace.png",)))
    add(Case("workspace: --plot in a missing folder", ("workspace", "--plot", "no/ws.png")))
    add(Case("workspace: --plot a folder", ("workspace", "--plot", "p/"), {"p/": ""}))
    add(Case("workspace: --plot the --model file", ("workspace", "--plot", "m.toml", "--model", "m.toml"), {"m.toml": MODEL_TEXT}))
    c += _model_cases(("workspace", "--plot", "ws.png"), "workspace", ["400-digit mass", "torque scale 1e200", "folder"],
                      not_written=("ws.png",))
    # ---- move
    mv = ("--csv", "m.csv")
    add(Case("move: no goal", ("move", *mv), not_written=("m.csv",)))
    add(Case("move: --to-q and --to-point", ("move", "--to-q", *Q, "--to-point", *REACHABLE, *mv), not_written=("m.csv",)))
    for label in ("text", "NaN", "inf", "underscore -9_0", "overflow 1e999", "full-width digits"):
        add(Case(f"move: --to-q {label}", ("move", "--to-q", BAD_NUMBERS[label], "0", "0", "0", *mv), not_written=("m.csv",)))
        add(Case(f"move: --to-point {label}", ("move", "--to-point", BAD_NUMBERS[label], "0", "-0.5", *mv), not_written=("m.csv",)))
    add(Case("move: goal beyond the joint limits", ("move", "--to-q", "0", "0", "0", "3", *mv), not_written=("m.csv",)))
    add(Case("move: --from-q beyond the joint limits", ("move", "--to-q", *Q, "--from-q", "0", "0", "0", "3", *mv),
             not_written=("m.csv",)))
    for opt in ("--velocity-scale", "--acceleration-scale", "--jerk-scale", "--effort-scale"):
        for label, bad in {"zero": "0", "negative": "-0.5", "above 1": "1.5", "NaN": "nan"}.items():
            add(Case(f"move: {opt} {label}", ("move", "--to-q", *Q, opt, bad, *mv), not_written=("m.csv",)))
    for label, bad in {"zero": "0", "negative": "-0.001", "NaN": "nan"}.items():
        add(Case(f"move: --dt {label}", ("move", "--to-q", *Q, "--dt", bad, *mv), not_written=("m.csv",)))
    add(Case("move: --payload negative", ("move", "--to-q", *Q, "--payload", "-1", *mv), not_written=("m.csv",)))
    add(Case("move: --csv in a missing folder", ("move", "--to-q", *Q, "--csv", "no/m.csv")))
    add(Case("move: --csv a folder", ("move", "--to-q", *Q, "--csv", "p/"), {"p/": ""}))
    add(Case("move: --plot not a PNG", ("move", "--to-q", *Q, "--plot", "m.jpg", *mv), not_written=("m.csv", "m.jpg")))
    add(Case("move: --csv and --json", ("move", "--to-q", *Q, "--json", *mv), not_written=("m.csv",)))
    add(Case("move: a line out of the workspace", ("move", "--to-point", "0.6", "0", "0", *mv), expect=1, not_written=("m.csv",)))
    add(Case("move: a joint move", ("move", "--to-q", *Q), expect=0))
    c += _model_cases(("move", "--to-q", *Q, *mv), "move", ["missing", "folder", "400-digit mass", "NaN mass"],
                      not_written=("m.csv",))
    # ---- all
    add(Case("all: --out is a file", ("all", "--out", "f.txt"), {"f.txt": "x"}))
    add(Case("all: --out under a file", ("all", "--out", "f.txt/gen"), {"f.txt": "x"}))
    c += [Case(x.name, x.argv + ("--out", "gen"), x.files, not_written=("gen",))
          for x in _model_cases(("all",), "all", ["missing", "400-digit mass", "torque offset 1e308", "invalid TOML"])]
    # ---- export
    add(Case("export: no DIR", ("export",)))
    add(Case("export: DIR is a file", ("export", "f.txt"), {"f.txt": "x"}))
    add(Case("export: DIR under a file", ("export", "f.txt/ade"), {"f.txt": "x"}))
    add(Case("export: two DIRs", ("export", "a", "b"), not_written=("a", "b")))
    c += _model_cases(("export", "ade"), "export", ["missing", "folder", "400-digit mass", "not UTF-8", "invalid TOML"],
                      not_written=("ade",))
    # ---- identify
    idc = "identify"
    csv = {"r.csv": GOOD_CSV}
    add(Case("identify: no CSV", (idc,)))
    add(Case("identify: CSV missing", (idc, "nofile.csv")))
    add(Case("identify: CSV a folder", (idc, "r/"), {"r/": ""}))
    add(Case("identify: CSV empty", (idc, "r.csv"), {"r.csv": ""}))
    add(Case("identify: CSV header only", (idc, "r.csv"), {"r.csv": HEADER + "\n"}))
    add(Case("identify: CSV bad header", (idc, "r.csv"), {"r.csv": GOOD_CSV.replace("m4_raw", "m5_raw")}))
    add(Case("identify: CSV not UTF-8", (idc, "r.csv"), {"r.csv": (GOOD_CSV + "# \xe9\n").encode("latin-1")}))
    add(Case("identify: CSV UTF-8 BOM", (idc, "r.csv"), {"r.csv": "\ufeff" + GOOD_CSV}, expect=0))
    add(Case("identify: CSV a 200000-character cell", (idc, "r.csv"), {"r.csv": _csv(*CAMPAIGN_ROWS, "left,0,0,0,0,1,2,3," + "4" * 200000)}))
    add(Case("identify: CSV NUL byte", (idc, "r.csv"), {"r.csv": _csv(*CAMPAIGN_ROWS, "left,0,0,0,0,1,2\x00,3,4")}))
    add(Case("identify: CSV unterminated quote", (idc, "r.csv"), {"r.csv": _csv(*CAMPAIGN_ROWS, 'left,0,0,0,0,1,2,3,"4')}))
    add(Case("identify: CSV 8 cells", (idc, "r.csv"), {"r.csv": _csv(*CAMPAIGN_ROWS, "left,0,0,0,0,1,2,3")}))
    add(Case("identify: CSV unknown arm", (idc, "r.csv"), {"r.csv": _csv(*CAMPAIGN_ROWS, "middle,0,0,0,0,1,2,3,4")}))
    add(Case("identify: CSV both arms, no --arm", (idc, "r.csv"), {"r.csv": _csv(*CAMPAIGN_ROWS, "right,0,0,0,0,1,2,3,4")}))
    add(Case("identify: --arm right, no right rows", (idc, "r.csv", "--arm", "right"), csv))
    for label, bad in {**BAD_NUMBERS, "1e308 reading": "1e308", "-1e300 reading": "-1e300"}.items():
        if label in ("empty",):
            continue
        add(Case(f"identify: CSV reading {label}", (idc, "r.csv", "--out", "o.toml"),
                 {"r.csv": _csv(*CAMPAIGN_ROWS[:-1], CAMPAIGN_ROWS[-1].rsplit(",", 1)[0] + "," + bad)}, not_written=("o.toml",)))
    for label, bad in {"text": "abc", "NaN": "nan", "empty": "", "-9_0": "-9_0", "full-width": "\uff19\uff10"}.items():
        add(Case(f"identify: CSV angle {label}", (idc, "r.csv"), {"r.csv": _csv(*CAMPAIGN_ROWS, f"left,0,{bad},0,0,1,2,3,4")}))
    add(Case("identify: angle outside the limits", (idc, "r.csv"), {"r.csv": _csv(*CAMPAIGN_ROWS, "left,0,0,0,-80,1,2,3,4")}))
    add(Case("identify: --allow-outside-limits, 1e308 deg", (idc, "r.csv", "--allow-outside-limits", "--out", "o.toml"),
             {"r.csv": _csv(*CAMPAIGN_ROWS, "left,0,1e308,0,0,1,2,3,4")}, not_written=("o.toml",)))
    add(Case("identify: --allow-outside-limits, 400 deg", (idc, "r.csv", "--allow-outside-limits"),
             {"r.csv": _csv(*CAMPAIGN_ROWS, "left,0,400,0,0,1,2,3,4")}))
    add(Case("identify: one reading (under-determined)", (idc, "r.csv", "--out", "o.toml"),
             {"r.csv": _csv("left,0,-45,10,20,,,,4")}, not_written=("o.toml",)))
    add(Case("identify: one pose (under-determined)", (idc, "r.csv", "--out", "o.toml"),
             {"r.csv": _csv(CAMPAIGN_ROWS[0])}, not_written=("o.toml",)))
    add(Case("identify: no torque reading at all", (idc, "r.csv"), {"r.csv": _csv("left,0,-45,10,20,,,,", "left,0,-40,10,20,,,,")}))
    add(Case("identify: one pose 20 times (reports what it can)", (idc, "r.csv", "--json"),
             {"r.csv": _csv(*[CAMPAIGN_ROWS[1]] * 20)}, expect=0))
    add(Case("identify: 3 poses (reports what it can)", (idc, "r.csv", "--json"), {"r.csv": _csv(*CAMPAIGN_ROWS[:3])}, expect=0))
    add(Case("identify: 3 noise-free poses (reports what it can)", (idc, "r.csv", "--json"),
             {"r.csv": _csv("left,0,0,0,0,0.0,875.1838295688079,0.0,-31.61555653654692",
                            "left,0,-90,0,0,0.0,-18177.13972935541,-455.19509116036795,-5118.008983007766",
                            "left,0,-90,-90,0,0.0,-18177.13972935541,1158.921976901778,-3.153235604581803e-13")}, expect=0))
    add(Case("identify: --out is the CSV", (idc, "r.csv", "--out", "r.csv"), csv))
    add(Case("identify: --out is the CSV by another path", (idc, "r.csv", "--out", "./sub/../r.csv"), {**csv, "sub/": ""}))
    add(Case("identify: --out is the --model", (idc, "r.csv", "--model", "m.toml", "--out", "m.toml"), {**csv, "m.toml": MODEL_TEXT}))
    add(Case("identify: --out in a missing folder", (idc, "r.csv", "--out", "no/o.toml"), csv))
    add(Case("identify: --out a folder", (idc, "r.csv", "--out", "o/"), {**csv, "o/": ""}))
    add(Case("identify: --out /dev/stdout", (idc, "r.csv", "--out", "/dev/stdout"), csv, expect=0))
    add(Case("identify: CSV separated by semicolons", (idc, "r.csv"), {"r.csv": GOOD_CSV.replace(",", ";")}))
    c += [Case(x.name, (idc, "r.csv", *x.argv[1:], "--out", "o.toml"), {**csv, **x.files}, not_written=("o.toml",))
          for x in _model_cases((idc,), "identify")]
    for label, bad in {"0": "0", "-1": "-1", "text": "abc", "1.5": "1.5", "1e9": "1e9", "10^9": "1000000000",
                       "too few (2)": "2", "1_0": "1_0", "full-width": "\uff18"}.items():
        add(Case(f"identify: --plan {label}", (idc, "--plan", bad)))
    c += _model_cases((idc, "--plan", "8"), "identify --plan", ["400-digit mass", "missing", "torque scale 1e200"])
    # ---- sim
    add(Case("sim: no SCENARIO", ("sim",)))
    add(Case("sim: unknown scenario", ("sim", "walk")))
    add(Case("sim: two scenarios", ("sim", "hold", "line")))
    add(Case("sim: --arm middle", ("sim", "hold", "--arm", "middle")))
    add(Case("sim: --mode unknown", ("sim", "hold", "--mode", "lqr")))
    add(Case("sim: --precision half", ("sim", "hold", "--precision", "half")))
    for label, bad in BAD_NUMBERS.items():
        add(Case(f"sim: --payload {label}", ("sim", "hold", "--payload", bad)))
    add(Case("sim: --payload negative", ("sim", "hold", "--payload", "-0.1")))
    add(Case("sim: --payload 1e6 kg", ("sim", "hold", "--payload", "1e6")))
    for label, bad in {"NaN": "nan", "inf": "inf", "text": "abc", "negative": "-1"}.items():
        add(Case(f"sim: --kp {label}", ("sim", "line", "--kp", bad), not_written=("r.json",)))
    add(Case("sim: --kd two values", ("sim", "line", "--kd", "1", "2")))
    add(Case("sim: --ki five values", ("sim", "line", "--ki", "1", "2", "3", "4", "5")))
    add(Case("sim: unstable gains", ("sim", "line", "--kp", "10", "--kd", "0.1", "--ki", "500", "--record", "r.json"),
             not_written=("r.json",)))
    add(Case("sim: gains too fast for 1 kHz", ("sim", "line", "--kd", "5000")))
    add(Case("sim: --plot a folder", ("sim", "hold", "--plot", "o/"), {"o/": ""}))
    add(Case("sim: --plot in a missing folder", ("sim", "hold", "--plot", "no/p.png")))
    add(Case("sim: --record in a missing folder", ("sim", "hold", "--record", "no/r.json")))
    add(Case("sim: --record is the --model", ("sim", "hold", "--model", "m.toml", "--record", "m.toml"), {"m.toml": MODEL_TEXT}))
    add(Case("sim: --plot and --record the same file", ("sim", "hold", "--plot", "x", "--record", "x"), not_written=("x",)))
    c += _model_cases(("sim", "hold", "--record", "r.json"), "sim", ["missing", "folder", "400-digit mass", "not UTF-8",
                                                                       "invalid TOML", "NaN mass"], not_written=("r.json",))
    add(Case("sim: --pil with --precision double", ("sim", "hold", "--pil", "--precision", "double")))
    add(Case("sim: --pil with --model", ("sim", "hold", "--pil", "--model", "m.toml"), {"m.toml": MODEL_TEXT}))
    add(Case("sim: --fw-opt without --pil", ("sim", "hold", "--fw-opt", "O2")))
    add(Case("sim: --fw-opt O3", ("sim", "hold", "--pil", "--fw-opt", "O3")))
    add(Case("sim: --fw-link without --pil", ("sim", "hold", "--fw-link", "uart")))
    add(Case("sim: --fw-link can", ("sim", "hold", "--pil", "--fw-link", "can")))
    add(Case("sim: --pil with a value", ("sim", "hold", "--pil=yes")))
    for label, bad in (("0", "0"), ("9", "9"), ("1e6", "1000001"), ("not a number", "ten"), ("a fraction", "10.5")):
        add(Case(f"sim: --cycles {label}", ("sim", "hold", "--cycles", bad)))
    add(Case("sim: --pil, bad --payload before the emulator starts", ("sim", "hold", "--pil", "--payload", "-1")))
    add(Case("sim: line, JSON without timing", ("sim", "line", "--json", "--no-timing"), expect=0))
    add(Case("sim: hold, payload +0.1", ("sim", "hold", "--payload", "+0.1"), expect=0))
    # ---- view (--check: build the scene, serve it on the port, stop; --port 0: any free port)
    rec = '{"format": "ade-sim-record/1", "t_s": [0, 0.001], "arms": {"right": {"q_rad": [[0, 0, 0, 0], [0, 0.1, 0, 0]]}}}'
    add(Case("view: --arm middle", ("view", "--check", "--port", "0", "--arm", "middle")))
    add(Case("view: --q three values", ("view", "--check", "--port", "0", "--q", "0", "0", "0")))
    for label, bad in (("NaN", "nan"), ("inf", "inf"), ("1e999", "1e999"), ("a word", "pi")):
        add(Case(f"view: --q {label}", ("view", "--check", "--port", "0", "--q", bad, "0", "0", "0")))
    add(Case("view: --q beyond a limit", ("view", "--check", "--port", "0", "--q", "0", "0", "0", "1.5")))
    add(Case("view: --q beyond a limit in deg", ("view", "--check", "--port", "0", "--deg", "--q", "0", "0", "0", "90")))
    for label, bad in (("negative", "-1"), ("65536", "65536"), ("a word", "http"), ("1e3", "1e3")):
        add(Case(f"view: --port {label}", ("view", "--check", "--port", bad)))
    add(Case("view: --host unknown", ("view", "--check", "--port", "1234", "--host", "no-such-host.invalid")))
    add(Case("view: --play missing", ("view", "--check", "--port", "0", "--play", "run.json")))
    add(Case("view: --play a folder", ("view", "--check", "--port", "0", "--play", "o/"), {"o/": ""}))
    add(Case("view: --play invalid JSON", ("view", "--check", "--port", "0", "--play", "r.json"), {"r.json": "{"}))
    add(Case("view: --play not a record", ("view", "--check", "--port", "0", "--play", "r.json"), {"r.json": "[1, 2]"}))
    add(Case("view: --play q_rad of 3 columns", ("view", "--check", "--port", "0", "--arm", "right", "--play", "r.json"),
             {"r.json": rec.replace("[0, 0.1, 0, 0]", "[0, 0.1, 0]")}))
    add(Case("view: --play t_s decreasing", ("view", "--check", "--port", "0", "--arm", "right", "--play", "r.json"),
             {"r.json": rec.replace("[0, 0.001]", "[0.001, 0]")}))
    add(Case("view: --play NaN angle", ("view", "--check", "--port", "0", "--arm", "right", "--play", "r.json"),
             {"r.json": rec.replace("0.1", "NaN")}))
    add(Case("view: --play of the other arm", ("view", "--check", "--port", "0", "--arm", "left", "--play", "r.json"),
             {"r.json": rec}))
    c += _model_cases(("view", "--check", "--port", "0"), "view", ["missing", "folder", "400-digit mass", "not UTF-8",
                                                                  "invalid TOML", "NaN mass", "lower limit above upper"])
    add(Case("view: --check, right arm, a record", ("view", "--check", "--port", "0", "--arm", "right", "--play", "r.json"),
             {"r.json": rec}, expect=0))
    add(Case("view: --check, both arms, --q in deg", ("view", "--check", "--port", "0", "--deg", "--q", "10", "20", "30", "40"),
             expect=0))
    names = [x.name for x in c]
    assert len(names) == len(set(names)), [n for n in names if names.count(n) > 1]
    return c


# ---- running one case -------------------------------------------------------------------------------

@dataclass
class Outcome:
    status: int | None  # None: timed out
    stdout: str
    stderr: str
    seconds: float
    written: list[str]   # paths of case.not_written that exist after the run
    changed: list[str]   # input files whose bytes changed


def make_files(case: Case, folder: Path) -> dict[Path, bytes]:
    """Create the case's files in ``folder``; their bytes (folders excluded)."""
    made = {}
    for name, content in case.files.items():
        p = folder / name
        if name.endswith("/"):
            p.mkdir(parents=True, exist_ok=True)
            continue
        p.parent.mkdir(parents=True, exist_ok=True)
        data = content.encode("utf-8") if isinstance(content, str) else content
        p.write_bytes(data)
        made[p] = data
    return made


def _after(case: Case, folder: Path, made: dict[Path, bytes]) -> tuple[list[str], list[str]]:
    written = [n for n in case.not_written if (folder / n).exists()]
    changed = [str(p.relative_to(folder)) for p, b in made.items() if not p.is_file() or p.read_bytes() != b]
    return written, changed


def argv_in(case: Case, folder: Path) -> list[str]:
    return [a.replace("{d}", str(folder)) for a in case.argv]


def run_in_process(case: Case, folder: Path, capture: Callable[[], tuple[str, str]] | None = None) -> Outcome:
    """Run ``derive <argv>`` in this process with ``folder`` as working directory. ``capture`` reads
    what was written to the file descriptors 1 and 2 (pytest's capfd.readouterr); without it, Python's
    sys.stdout/sys.stderr are captured. Python warnings count as stderr lines (as in a real run)."""
    import warnings

    from derive.cli import main

    made = make_files(case, folder)
    cwd = os.getcwd()
    out, err = io.StringIO(), io.StringIO()
    start = time.perf_counter()
    os.chdir(folder)
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            if capture is None:
                with redirect_stdout(out), redirect_stderr(err):
                    status = _main_status(main, argv_in(case, folder))
            else:
                capture()
                status = _main_status(main, argv_in(case, folder))
    finally:
        os.chdir(cwd)
    seconds = time.perf_counter() - start
    if capture is None:
        stdout, stderr = out.getvalue(), err.getvalue()
    else:
        stdout, stderr = capture()
    stderr += "".join(f"{w.filename}:{w.lineno}: {w.category.__name__}: {w.message}\n" for w in caught)
    return Outcome(status, stdout, stderr, seconds, *_after(case, folder, made))


def _main_status(main: Callable[[list[str]], int], argv: list[str]) -> int:
    try:
        return int(main(argv))
    except SystemExit as exc:  # argparse: usage errors
        return int(exc.code) if isinstance(exc.code, int) else 2


def run_subprocess(case: Case, folder: Path, timeout: float = TIMEOUT_S) -> Outcome:
    """Run ``python -m derive.cli <argv>`` in its own process, working directory ``folder``."""
    made = make_files(case, folder)
    env = dict(os.environ, PYTHONPATH=str(REPO), PYTHONWARNINGS="default")
    start = time.perf_counter()
    try:
        p = subprocess.run([sys.executable, "-m", "derive.cli", *argv_in(case, folder)], cwd=folder, env=env,
                           capture_output=True, timeout=timeout, stdin=subprocess.DEVNULL)
        status, stdout, stderr = p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace")
    except subprocess.TimeoutExpired as exc:
        status = None
        stdout = (exc.stdout or b"").decode("utf-8", "replace")
        stderr = (exc.stderr or b"").decode("utf-8", "replace")
    return Outcome(status, stdout, stderr, time.perf_counter() - start, *_after(case, folder, made))


# ---- classifying --------------------------------------------------------------------------------------

#: Outcome classes, in the order of the table.
CLASSES = ("to the contract", "refused, not to the letter", "traceback", "silent wrong answer", "timeout",
           "wrongly refused")


def nonfinite_printed(text: str) -> list[str]:
    """NaN/inf/Infinity tokens printed as values (not inside quotes, which echo the user's input)."""
    return [m.group(0) for m in _NONFINITE.finditer(text)]


def classify(case: Case, o: Outcome) -> tuple[str, str]:
    """(class, why) of an outcome; "to the contract" is the only fully correct one."""
    if o.status is None:
        return "timeout", f"no answer in {o.seconds:.0f} s"
    if "Traceback (most recent call last)" in o.stderr or o.status == 3:
        return "traceback", o.stderr.strip().splitlines()[-1] if o.stderr.strip() else f"status {o.status}"
    bad_values = nonfinite_printed(o.stdout)
    if o.written or o.changed:
        return "silent wrong answer", f"wrote {o.written} / changed {o.changed} (status {o.status})"
    if bad_values:
        return "silent wrong answer", f"printed {bad_values[:3]} (status {o.status})"
    if case.expect == 0:
        if o.status == 0 and all(line.startswith("derive: warning: ") for line in o.stderr.splitlines()):
            return "to the contract", ""
        return ("wrongly refused" if o.status else "refused, not to the letter"), o.stderr.strip()[:200]
    if o.status == 0:
        return "silent wrong answer", "status 0 for a bad input"
    lines = o.stderr.splitlines()
    if case.expect == 2:
        exact = o.status == 2 and len(lines) == 1 and lines[0].startswith("derive: error: ") and o.stderr.endswith("\n")
    else:  # a negative answer: status 1, the closest answer on stdout, no error line
        exact = o.status == 1 and o.stdout.strip() != "" and "derive: error:" not in o.stderr
    if exact:
        return "to the contract", ""
    return "refused, not to the letter", f"status {o.status}: {o.stderr.strip()[:200]!r}"


def table(results: list[tuple[Case, str, str]]) -> str:
    """The Markdown table of outcomes: bad inputs (expected status 1 or 2) and valid inputs apart."""
    bad = [r for r in results if r[0].expect != 0]
    good = [r for r in results if r[0].expect == 0]
    count = lambda rows, k: sum(1 for r in rows if r[1] == k)  # noqa: E731
    refused = sum(1 for r in bad if r[1] in ("to the contract", "refused, not to the letter"))
    lines = [f"| result | count (of {len(bad)} bad inputs) |", "| --- | --- |",
             f"| refused cleanly | {refused} |",
             f"| exactly to the contract (exit 2 with one line `derive: error: ...`, or exit 1 with the closest answer) "
             f"| {count(bad, 'to the contract')} of those |",
             f"| traceback | {count(bad, 'traceback')} |",
             f"| silent wrong answer | {count(bad, 'silent wrong answer')} |",
             f"| timeout (no answer in {TIMEOUT_S:.0f} s) | {count(bad, 'timeout')} |",
             "",
             f"valid inputs (numbers as users write them, BOM, campaigns that determine only part of the model): "
             f"{count(good, 'to the contract')} of {len(good)} answered with status 0, no NaN, nothing on stderr "
             "but `derive: warning:` lines"]
    return "\n".join(lines)
