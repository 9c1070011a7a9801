"""Model files: the DH length grammar, the validation rules of docs/model-file.md, a model file other
than the shipped one through load_model(path) and the numeric API, and no code execution from file
text (model.toml or document.toml)."""

from __future__ import annotations

import ast
import copy
import re
import math
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import derive
from derive.symbolic import inertia
from derive.model.expr import parse_length
from derive.model.parse import DATA_FILE, DISTANCE_NAMES, parse_blob, parse_model_data
from derive.symbolic.dh import length_sympy
from derive.symbolic.symbols import DISTANCES

PACKAGE = Path(__file__).resolve().parents[1] / "derive"
SHIPPED = DATA_FILE.read_text(encoding="utf-8")
D = {"d2": 0.09471141, "d3": 0.31623, "a3": 0.0127, "d4": 0.031115}


def _escape(field: str) -> str:
    return field.replace("[", r"\[").replace("]", r"\]").replace(".", r"\.")


@pytest.fixture()
def raw():
    return tomllib.loads(SHIPPED)


def _write(tmp_path: Path, text: str, name: str = "model.toml") -> Path:
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


# ----------------------------------------------------------------------------- the grammar
@pytest.mark.parametrize("text, expected", [
    ("0", 0.0),
    ("d2", D["d2"]),
    ("-d3", -D["d3"]),
    ("a3 - 2*d4/(d2 + 1)", D["a3"] - 2 * D["d4"] / (D["d2"] + 1)),
    ("1e-3 * d2", 1e-3 * D["d2"]),
    ("-(d3 - -d4) * .5", -(D["d3"] + D["d4"]) * 0.5),
    ("d2 - d3 - d4", (D["d2"] - D["d3"]) - D["d4"]),    # left-associative
    ("d2 / d3 / d4", (D["d2"] / D["d3"]) / D["d4"]),
])
def test_grammar_evaluates_like_arithmetic(text, expected):
    """Plain-float evaluation equals the arithmetic written out here, and the SymPy conversion of the
    symbolic layer equals SymPy's own reading of the same (trusted) string."""
    e = parse_length(text, DISTANCE_NAMES, "f")
    assert e.evaluate(D) == pytest.approx(expected, rel=1e-15, abs=1e-18)
    reference = sp.sympify(text, locals=dict(DISTANCES))
    assert sp.simplify(length_sympy(e) - reference) == 0


@pytest.mark.parametrize("text", [
    "__import__('pathlib').Path('X').touch() or d2",
    "d2**2", "d2 ^ 2", "abs(d2)", "d2.real", "d9", "d2 +", "(d2", "d2)", "", "  ", "d2 d3", "1.2.3", "+d2",
    "d2; d3", "lambda: 0", "[d2]", "'d2'", "1j", "d2 if 1 else d3", "(" * 40 + "d2" + ")" * 40, "d2" + " + d2" * 60,
])
def test_grammar_refuses(text):
    with pytest.raises(ValueError, match=r"^model data: arms\.left\.dh\[2\]\.d: "):
        parse_length(text, DISTANCE_NAMES, "arms.left.dh[2].d")


def test_grammar_refuses_non_strings():
    with pytest.raises(ValueError, match=r"arms\.left\.dh\[0\]\.a: expected an expression string"):
        parse_length(0.5, DISTANCE_NAMES, "arms.left.dh[0].a")


def test_exploit_string_is_refused_and_creates_nothing(tmp_path, monkeypatch):
    """The issue's exploit, in a model file: refused naming the field, and no file appears."""
    monkeypatch.chdir(tmp_path)
    marker = tmp_path / "X"
    text = SHIPPED.replace('d = "d2"', f"d = \"__import__('pathlib').Path({str(marker)!r}).touch() or d2\"", 1)
    assert text != SHIPPED
    path = _write(tmp_path, text)
    with pytest.raises(ValueError, match=r"model data: arms\.left\.dh\[1\]\.d: "):
        derive.load_model("left", path)
    assert not marker.exists() and not (tmp_path / "X").exists()


# ----------------------------------------------------------------------------- validation
def _as_com_tensors(mutate):
    """``mutate``, in a file whose [inertia] table says the printed tensors are about the COM and hold
    the tensor's own entries: the printed numbers are then the tensor the parser checks."""
    def both(raw):
        raw["inertia"] = {"reference": "com", "products": "tensor"}
        mutate(raw)
    return both


def _set(path: tuple, value):
    def mutate(r):
        t = r
        for k in path[:-1]:
            t = t[k]
        t[path[-1]] = value
    return mutate


def _pop(path: tuple):
    def mutate(r):
        t = r
        for k in path[:-1]:
            t = t[k]
        del t[path[-1]]
    return mutate


INERTIA_NOT_PD = {"ixx": 0.01, "ixy": 0.02, "ixz": 0.0, "iyy": 0.01, "iyz": 0.0, "izz": 0.01}     # eigenvalue -0.01
INERTIA_TRIANGLE = {"ixx": 0.001, "ixy": 0.0, "ixz": 0.0, "iyy": 0.001, "iyz": 0.0, "izz": 0.003}  # PD, Ixx+Iyy < Izz
# Positive definite, diagonal triangle inequality holds, but the principal moments (about 0.0006, 0.0017, 0.0035)
# break it: only the second-moment check (tr(I)/2 E - I >= 0) sees it.
INERTIA_PRINCIPAL = {"ixx": 0.0017, "ixy": 0.0, "ixz": 0.0, "iyy": 0.0024, "iyz": 0.0014, "izz": 0.0017}

BAD_DATA = [
    # the list
    (_set(("arms", "left", "q_max", 0), -1.5707963267948966), "arms.left.q_min[0]", "below the upper limit"),
    (_set(("gripper", "q_min", 1), 0.3141592653589793), "gripper.q_min[1]", "below the upper limit"),
    (_set(("arms", "right", "q_max", 2), 5.0), "arms.right.q_max[2]", "wider than 2 pi"),
    (_as_com_tensors(_set(("bodies", "roll", "inertia"), INERTIA_NOT_PD)), "bodies.roll.inertia", "not positive definite"),
    (_as_com_tensors(_set(("bodies", "tilt", "inertia"), INERTIA_TRIANGLE)), "bodies.tilt.inertia", "triangle inequality"),
    (_as_com_tensors(_set(("bodies", "pan", "inertia"), INERTIA_PRINCIPAL)), "bodies.pan.inertia", "principal moments"),
    (_set(("gravity", "g"), 0.0), "gravity.g", "outside the accepted range"),
    (_set(("gravity", "g"), -9.81), "gravity.g", "outside the accepted range"),
    (_pop(("schema",)), "schema", "missing field"),
    (_set(("schema",), "ade-arm-model/2"), "schema", "unknown schema"),
    (_set(("schema",), 1), "schema", "unknown schema"),
    (_set(("distances", "d3"), 1e300), "distances.d3", "outside the accepted range"),
    # unknown or misspelt keys, at every table level
    (_set(("shema",), "x"), "shema", "unknown key"),
    (_set(("distances", "d5"), 0.1), "distances.d5", "unknown key"),
    (_set(("arms", "middle"), {}), "arms.middle", "unknown key"),
    (_set(("arms", "left", "q_mx"), [0, 0, 0, 0]), "arms.left.q_mx", "did you mean 'q_max'"),
    (_set(("arms", "left", "dh", 2, "theta_ofset"), 0.0), "arms.left.dh[2].theta_ofset", "unknown key"),
    (_set(("gripper", "speed"), 1.0), "gripper.speed", "unknown key"),
    (_set(("frames", "camera"), {"origin": [0, 0, 0], "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}), "frames.camera", "unknown key"),
    (_set(("frames", "tool", "orgin"), [0, 0, 0]), "frames.tool.orgin", "did you mean 'origin'"),
    (_set(("bodies", "elbow"), {}), "bodies.elbow", "unknown key"),
    (_set(("bodies", "roll", "mas"), 1.0), "bodies.roll.mas", "did you mean 'mass'"),
    (_set(("bodies", "roll", "inertia", "ixy2"), 0.0), "bodies.roll.inertia.ixy2", "unknown key"),
    (_set(("gravity", "gg"), 9.81), "gravity.gg", "unknown key"),
    (_set(("sensors", "position_sign", "center"), [1, 1, 1, 1]), "sensors.position_sign.center", "unknown key"),
    (_set(("sensors", "torque_unit"), 1.0), "sensors.torque_unit", "unknown key"),
    # range checks, before any derivation can fail somewhere else
    (_set(("bodies", "pan", "mass"), 1e6), "bodies.pan.mass", "outside the accepted range"),
    (_set(("bodies", "pan", "mass"), 0.0), "bodies.pan.mass", "outside the accepted range"),
    (_set(("bodies", "tilt", "com", 2), 50.0), "bodies.tilt.com[2]", "outside the accepted range"),
    (_set(("frames", "tool", "origin", 1), -11.0), "frames.tool.origin[1]", "outside the accepted range"),
    (_set(("arms", "left", "dh", 2, "d"), "-d3*1000"), "arms.left.dh[2].d", "outside the accepted range"),
    (_set(("arms", "left", "dh", 3, "a"), "a3/(d3 - d3)"), "arms.left.dh[3].a", "division by zero"),
    (_set(("arms", "right", "dh", 1, "alpha"), 10.0), "arms.right.dh[1].alpha", "outside the accepted range"),
    (_set(("arms", "left", "q_min", 3), -7.0), "arms.left.q_min[3]", "outside the accepted range"),
    (_set(("gravity", "g"), 1e4), "gravity.g", "outside the accepted range"),
    (_set(("bodies", "forearm", "inertia", "ixx"), 1e6), "bodies.forearm.inertia", ""),
    (_set(("sensors", "position_sign", "left", 1), 0.5), "sensors.position_sign.left[1]", "1 or -1"),
    (_set(("sensors", "torque_nm_per_unit", 0), -0.00086029), "sensors.torque_nm_per_unit[0]", "positive"),
    (_set(("sensors", "torque_nm_per_unit", 0), 1e200), "sensors.torque_nm_per_unit[0]", "outside the accepted range"),
    (_set(("sensors", "torque_nm_per_unit", 3), 1e-310), "sensors.torque_nm_per_unit[3]", "outside the accepted range"),
    (_set(("sensors", "torque_offset_units", "left", 0), 1e308), "sensors.torque_offset_units.left[0]", "beyond the accepted"),
    (_set(("sensors", "torque_offset_units", "right", 2), -2e6), "sensors.torque_offset_units.right[2]", "1.09e\\+03 N\\*m"),
    # a TOML integer beyond the double range (Python reads it exactly; float() overflows)
    (_set(("bodies", "pan", "mass"), 10**400), "bodies.pan.mass", "an integer of about 401 digits"),
    (_set(("distances", "d2"), -10**309), "distances.d2", "beyond the range of a double"),
    # shapes and types
    (_set(("distances",), [1, 2]), "distances", "expected a table"),
    (_set(("bodies", "roll", "frame"), "5"), "bodies.roll.frame", "unknown frame"),
    (_set(("gravity", "links"), "pan"), "gravity.links", "expected 4 body names"),
    (_set(("arms", "left", "dh", 0, "a"), 0), "arms.left.dh[0].a", "expected an expression string"),
    (_set(("bodies", "roll", "mass"), True), "bodies.roll.mass", "expected a number"),
    # the inertia reading is required: a default would read a user's tensors wrongly without a word
    (_pop(("inertia",)), "inertia", "missing field"),
    (_pop(("inertia", "products")), "inertia.products", "missing field"),
    (_set(("inertia", "reference"), "centre"), "inertia.reference", "expected one of"),
    # actuator limits
    (_pop(("actuators", "placeholder")), "actuators.placeholder", "missing field"),
    (_set(("actuators", "placeholder"), "yes"), "actuators.placeholder", "true or false"),
    (_set(("actuators", "effort_nm", 1), 0.0), "actuators.effort_nm[1]", "> 0"),
    (_set(("actuators", "velocity_rad_s", 3), -2.0), "actuators.velocity_rad_s[3]", "> 0"),
    (_set(("actuators", "jerk_rad_s3"), [1.0, 2.0]), "actuators.jerk_rad_s3", ""),
    (_set(("actuators", "acceleration_rad_s2", 0), float("inf")), "actuators.acceleration_rad_s2[0]", ""),
    (_set(("actuators", "effort_nm", 0), 3e4), "actuators.effort_nm[0]", "<= 10000"),
    (_set(("actuators", "torque_nm"), [1.0] * 4), "actuators.torque_nm", "unknown key"),
]


@pytest.mark.parametrize("mutate, field, problem", BAD_DATA, ids=[f"{c[1]}:{c[2] or 'any'}" for c in BAD_DATA])
def test_bad_model_data_names_the_field(raw, mutate, field, problem):
    bad = copy.deepcopy(raw)
    mutate(bad)
    with pytest.raises(ValueError, match=rf"^model data: {_escape(field)}: .*{problem}"):
        parse_model_data(bad)


def test_inertia_cases_are_what_they_claim():
    """The three bad tensors above, checked by eigenvalues here (NumPy, another route than the
    minors of derive.model.checks): not PD; PD with Ixx + Iyy < Izz; and PD with the diagonal
    inequality holding but the principal moments breaking it."""
    def mat(i):
        return np.array([[i["ixx"], i["ixy"], i["ixz"]], [i["ixy"], i["iyy"], i["iyz"]], [i["ixz"], i["iyz"], i["izz"]]])
    assert np.linalg.eigvalsh(mat(INERTIA_NOT_PD)).min() < 0
    assert np.linalg.eigvalsh(mat(INERTIA_TRIANGLE)).min() > 0
    p = INERTIA_PRINCIPAL
    assert p["ixx"] + p["iyy"] >= p["izz"] and p["iyy"] + p["izz"] >= p["ixx"] and p["izz"] + p["ixx"] >= p["iyy"]
    e = np.sort(np.linalg.eigvalsh(mat(p)))
    assert e.min() > 0 and e[0] + e[1] < e[2]


def test_every_shipped_inertia_passes_the_eigenvalue_route():
    """The shipped bodies meet the physical conditions, checked with eigenvalues (the parser uses minors)."""
    model = derive.load_model("left")
    for body in model.bodies.values():
        e = np.sort(np.linalg.eigvalsh(inertia.about_com(body, inertia.declared(model))))
        assert e[0] > 0 and e[0] + e[1] >= e[2], body.name


def test_file_level_errors(tmp_path):
    with pytest.raises(ValueError, match=r"^model data: \(file\): invalid TOML"):
        derive.load_model("left", _write(tmp_path, SHIPPED + "\n[distances\n"))
    with pytest.raises(ValueError, match=r"^model data: \(file\): not UTF-8"):
        parse_blob(b"schema = \"\xff\"\n")
    with pytest.raises(OSError):
        derive.load_model("left", tmp_path / "missing.toml")
    with pytest.raises(ValueError, match=r"^model data: \(file\): invalid TOML: Exceeds the limit"):
        parse_blob(SHIPPED.replace("mass = 1.19220892", "mass = 1" + "0" * 5000, 1).encode())


def test_a_byte_order_mark_is_accepted(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + SHIPPED.encode("utf-8"))
    import dataclasses

    same = lambda m: dataclasses.replace(m, data_hash="")  # noqa: E731  (the hash is of the file's bytes)
    assert same(derive.load_model("right", path)) == same(derive.load_model("right"))


def test_load_model_file_names_the_file(tmp_path):
    from derive.symbolic.arms import load_model_file

    for name, content, words in (("missing.toml", None, "no such model file"), ("dir.toml", "/", "not a file"),
                                 ("empty.toml", "", "empty model file"),
                                 ("bad.toml", SHIPPED.replace("d2 = 0.09471141", "d2 = inf"), "model data: distances.d2: non-finite")):
        path = tmp_path / name
        if content == "/":
            path.mkdir()
        elif content is not None:
            path.write_text(content, encoding="utf-8")
        with pytest.raises(ValueError, match=rf"^{re.escape(str(path))}: {words}"):
            load_model_file("left", path)


def test_data_layer_does_not_import_sympy_or_numpy():
    """derive/model needs neither: by its import statements, and at run time in a fresh interpreter
    where the package facade (which imports everything) is bypassed."""
    for p in (PACKAGE / "model").rglob("*.py"):
        tree = ast.parse(p.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            assert not any(n.split(".")[0] in ("sympy", "numpy") for n in names), p.name
    code = (
        "import sys, types; pkg = types.ModuleType('derive'); pkg.__path__ = [sys.argv[1]]; sys.modules['derive'] = pkg\n"
        "from derive.model.parse import parsed_file; p = parsed_file()\n"
        "assert p['distances']['d3'] == 0.31623\n"
        "print(sorted(m for m in ('sympy', 'numpy') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code, str(PACKAGE)], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


# ----------------------------------------------------------------------------- another model file
def _dh_plain(model, q):
    """Tool frame in the base frame by the plain DH product (NumPy), from the model's numbers."""
    t = np.eye(4)
    for row, qi in zip(model.dh, q):
        a, d = row.a.evaluate(model.distances), row.d.evaluate(model.distances)
        ca, sa, ct, st = math.cos(row.alpha), math.sin(row.alpha), math.cos(row.theta_offset + qi), math.sin(row.theta_offset + qi)
        t = t @ np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])
    tool = np.eye(4)
    tool[:3, :3], tool[:3, 3] = model.frames["tool"].rotation, model.frames["tool"].origin
    return t @ tool


def test_same_bytes_same_model_and_a_changed_file_is_reread(tmp_path):
    path = _write(tmp_path, SHIPPED)
    assert derive.load_model("right", path) == derive.load_model("right")
    path.write_text(SHIPPED.replace("d3 = 0.31623 ", "d3 = 0.32623 "), encoding="utf-8")
    assert derive.load_model("left", path).distances["d3"] == 0.32623


def test_a_model_object_flows_through_the_numeric_api(tmp_path):
    """derive.where/fk with a path-loaded model use its numbers (vs the plain DH product), for both
    arms, and a second, equal model object reuses the compiled functions (per_model cache)."""
    from derive.numeric import api

    path = _write(tmp_path, SHIPPED.replace("d3 = 0.31623 ", "d3 = 0.31723 "))
    q = np.random.default_rng(3).uniform(-1.0, 1.0, (5, 4))
    for arm in ("left", "right"):
        model = derive.load_model(arm, path)
        assert model.distances["d3"] == 0.31723
        got = derive.where(q, arm=model)
        np.testing.assert_allclose(got, [_dh_plain(model, qi) for qi in q], atol=1e-12)
        assert np.abs(got[:, :3, 3] - derive.where(q, arm=arm)[:, :3, 3]).max() > 5e-4  # not the shipped arm
    import dataclasses

    model = derive.load_model("left", path)
    twin = dataclasses.replace(model)
    assert twin is not model and twin == model and hash(twin) == hash(model)
    derive.fk(q, arm=model)
    before = api._compiled.cache_info()
    derive.fk(q, arm=twin)
    after = api._compiled.cache_info()
    assert after.hits == before.hits + 1 and after.misses == before.misses


def test_zero_argument_extra_unit_is_refused_for_another_model(tmp_path):
    from derive.emit import codegen

    models = codegen.models_at(_write(tmp_path, SHIPPED.replace("d3 = 0.31623 ", "d3 = 0.31723 ")))
    with pytest.raises(ValueError, match="unit ade_x.c cannot be emitted for another model"):
        codegen._unit_context("ade_x.c", lambda: {}, models)
    assert codegen._unit_context("ade_x.c", lambda m: {"d3": m["left"].distances["d3"]}, models) == {"d3": 0.31723}
    assert codegen._unit_context("ade_x.c", lambda: {"ok": 1}, codegen.shipped_models()) == {"ok": 1}


# ----------------------------------------------------------------------------- document.toml
@pytest.mark.parametrize("text", [
    "__import__('pathlib').Path('X').touch() or C1",
    "().__class__.__base__.__subclasses__()",
    "C1.__class__", "lambda: 0", "[C1][0]", "'C1'", "__builtins__", "C1 if C2 else C3", "exec('x')", "cos(theta1); d2",
])
def test_document_expressions_cannot_run_code(text, tmp_path, monkeypatch):
    from derive.verify import document

    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError):
        document.parse(text)
    assert list(tmp_path.iterdir()) == []


def test_document_like_file_with_exploit_is_refused(tmp_path, monkeypatch):
    """An exploit string in a copy of document.toml: the verification refuses it and creates nothing."""
    from derive import verify
    from derive.verify import document

    monkeypatch.chdir(tmp_path)
    marker = tmp_path / "X"
    doc = tomllib.loads(document.DOCUMENT_FILE.read_text(encoding="utf-8"))["items"]
    doc = copy.deepcopy(doc)
    doc["fk.T01"]["rows"][0][0] = f"__import__('pathlib').Path({str(marker)!r}).touch() or C1"
    with pytest.raises(ValueError, match="not allowed"):
        verify.check("fk.T01", doc)
    assert not marker.exists()


@pytest.mark.parametrize("text", [
    "C1*S2 - d3*cos(theta3 + pi/2)", "atan2(ya, xa) + acos(l/(2*d3))", "sqrt(xa**2 + ya**2) - 0.5e-3",
    "Eq(px, dx*C1 - 2)", "-(S1 + C4)**2/3",
])
def test_document_parse_equals_sympify(text):
    """The guarded parser reads trusted strings exactly as sympify did."""
    from derive.verify import document

    names = {n: sp.Symbol(n, real=True) for n in ("px", "l")}
    assert document.parse(text) == sp.sympify(text, locals={**document._NS, **names})


# ----------------------------------------------------------------------------- derive all for another model
D3_NEW = 0.31723  # the shipped d3 = 0.31623 m, plus 1 mm


@pytest.fixture(scope="module")
def other_model(tmp_path_factory):
    """generate_all for a copy of model.toml with d3 one millimetre longer, into a fresh folder."""
    from derive.emit.generate import generate_all

    root = tmp_path_factory.mktemp("other")
    path = _write(root, SHIPPED.replace("d3 = 0.31623 ", f"d3 = {D3_NEW!r} "), "other.toml")
    repo = PACKAGE.parent
    # every committed output (a byte-code cache beside generated/python is Python's, not an output)
    watched = [repo / "README.md", *sorted(p for p in (repo / "generated").rglob("*.*") if "__pycache__" not in p.parts)]
    before = {p: p.read_bytes() for p in watched}
    written = generate_all(root / "out", model_path=path)
    changed = [str(p) for p in watched if p.read_bytes() != before[p]]
    return {"path": path, "out": root / "out", "written": written, "changed": changed}


def test_generate_all_for_another_model_leaves_the_repository_alone(other_model):
    assert other_model["changed"] == []
    names = {p.relative_to(other_model["out"]).as_posix() for paths in other_model["written"].values() for p in paths}
    assert {"verification.json", "verification.md", "c/ade_arm.c", "c/ade_arm.h", "urdf/ade_left.urdf", "urdf/ade_right.urdf"} <= names


def test_the_report_of_another_model_names_it_and_does_not_call_its_mismatches_errata(other_model):
    """The report names the model file; its mismatches are this model's against the document, each with
    its status in the shipped model's report; the README's errata wording is the shipped model's only."""
    import hashlib
    import json

    from derive.native.resources import generated_dir
    from derive.verify import summary_line

    out, digest = other_model["out"], hashlib.sha256(other_model["path"].read_bytes()).hexdigest()
    items = json.loads((out / "verification.json").read_text(encoding="utf-8"))
    shipped = {it["id"]: it["status"] for it in json.loads((generated_dir() / "verification.json").read_text(encoding="utf-8"))}
    assert all(it["model"] == {"file": "other.toml", "sha256": digest} for it in items)
    assert {it["id"]: it["shipped_status"] for it in items} == shipped
    md = (out / "verification.md").read_text(encoding="utf-8")
    assert f"Model: the model file `other.toml` (sha256 `{digest}`), **not the shipped model data**" in md
    assert "It differs from the shipped model file in: `distances.d3`." in md
    assert "## Errata" not in md and "## Mismatches of this model with the document's printed values" in md
    assert "| id | status with the shipped model | cause |" in md
    differing = [it["id"] for it in items if it["status"] != it["shipped_status"]]
    for i in differing:
        assert f"- `{i}`: {shipped[i]} with the shipped model, " in md
    line = summary_line(out)
    assert line.endswith(f"(model other.toml, not the shipped model: {len(differing)} status(es) differ from the "
                         "shipped model's report" + (": " + ", ".join(differing) if differing else "") + ")")


def test_the_shipped_report_names_the_shipped_model_and_keeps_its_errata():
    import hashlib

    from derive.native.resources import generated_dir

    md = (generated_dir() / "verification.md").read_text(encoding="utf-8")
    digest = hashlib.sha256(DATA_FILE.read_bytes()).hexdigest()
    assert f"Model: the shipped model data, `derive/model/data/model.toml` (sha256 `{digest}`)." in md
    assert "## Errata (mismatches)" in md and "shipped_status" not in (generated_dir() / "verification.json").read_text()


def test_a_calibration_moves_forearm_with_gripper_and_the_block_item_says_so(tmp_path):
    """After identify, mass.gripper_block compares the calibrated forearm_with_gripper COM (moved by the fit)
    with the printed forearm + block: a mismatch of that model, which the item names, not of the document."""
    from derive.cli import main
    from derive.native.resources import examples_dir
    from derive.verify import check, using_model

    out = tmp_path / "calibrated.toml"
    assert main(["identify", str(examples_dir() / "document_readings.csv"), "--allow-outside-limits", "--out", str(out)]) == 0
    shipped = check("mass.gripper_block")
    assert shipped["status"] == "approximate" and "uses printed data only" in shipped["detail"]
    with using_model(derive.load_model("left", out)):
        item = check("mass.gripper_block")
    assert item["status"] == "mismatch"
    assert "this model's forearm_with_gripper, whose mass or COM differs from the printed value: the distance measures " \
           "this model against the printed block and forearm, not the document against itself" in item["detail"]


def test_generated_c_and_urdf_carry_the_new_value(other_model):
    import hashlib
    import re
    import xml.etree.ElementTree as ET

    out, digest = other_model["out"], hashlib.sha256(other_model["path"].read_bytes()).hexdigest()
    c = (out / "c" / "ade_arm.c").read_text(encoding="utf-8")
    for arm in ("LEFT", "RIGHT"):
        m = re.search(rf"#define ADE_{arm}_D3 \(ADE_R\(([^)]*)\)\)", c)
        assert m and float(m.group(1)) == D3_NEW
    header = (out / "c" / "ade_arm.h").read_text(encoding="utf-8")
    assert f"Model data (model file other.toml) sha256: {digest}" in header
    for arm in ("left", "right"):
        text = (out / "urdf" / f"ade_{arm}.urdf").read_text(encoding="utf-8")
        assert digest in text
        roll = ET.fromstring(text).find(f"joint[@name='{arm}_roll_joint']/origin")
        # row 3 of both DH tables: alpha = +90 deg, a = 0, d = -d3, so the joint-3 origin in frame 2 is
        # RotX(90 deg) applied to (0, 0, -d3) = (0, d3, 0)
        np.testing.assert_allclose([float(v) for v in roll.get("xyz").split()], [0.0, D3_NEW, 0.0], atol=1e-15)


def test_compiled_c_of_another_model_agrees_with_its_python_model(other_model):
    from derive.native.cbridge import CLib

    lib = CLib(source_dir=other_model["out"] / "c")
    rng = np.random.default_rng(11)
    for arm in ("left", "right"):
        model = derive.load_model(arm, other_model["path"])
        q = rng.uniform(model.q_min, model.q_max, (64, 4))
        t, status = lib.where(q, arm)
        assert (status == 0).all()
        want = derive.where(q, arm=model)
        np.testing.assert_allclose(t, want, atol=1e-12)
        assert np.abs(t[:, :3, 3] - derive.where(q, arm=arm)[:, :3, 3]).max() > 5e-4
        tau, status = lib.gravity(q, arm, 0.2)
        assert (status == 0).all()
        np.testing.assert_allclose(tau, derive.gravity_torque(q, arm=model, payload_kg=0.2), atol=1e-12)


def test_generate_all_refuses_a_bad_file_before_writing(tmp_path):
    from derive.emit.generate import generate_all

    path = _write(tmp_path, SHIPPED.replace("d3 = 0.31623 ", "d3 = 1e300 "))
    with pytest.raises(ValueError, match=r"^model data: distances\.d3: "):
        generate_all(tmp_path / "out", model_path=path)
    assert not (tmp_path / "out").exists()


def test_symbolic_derivations_are_shared_by_structure_not_numbers(tmp_path):
    """Other numbers, same structure: the same SymPy expression object (derived once). Another length
    formula: another expression. The derivation never sees the caller's numbers (NaN twin)."""
    from derive.symbolic import kinematics as kin
    from derive.symbolic.arms import structural_twin

    shipped = derive.load_model("left")
    calibrated = derive.load_model("left", _write(tmp_path, SHIPPED.replace("d3 = 0.31623 ", "d3 = 0.31723 "), "a.toml"))
    assert calibrated != shipped and calibrated.structure == shipped.structure
    assert kin.where(calibrated) is kin.where(shipped)
    other = derive.load_model("left", _write(tmp_path, SHIPPED.replace('d = "-d3",', 'd = "-d3 - d4",', 1), "b.toml"))
    assert other.structure != shipped.structure
    assert sp.simplify(kin.fk(other)[2, 3] - kin.fk(shipped)[2, 3]) != 0
    twin = structural_twin(calibrated)
    assert all(math.isnan(v) for v in twin.distances.values()) and math.isnan(twin.bodies["roll"].mass)
    assert twin.structure == calibrated.structure


def test_right_arm_that_is_no_mirror_names_the_table(tmp_path):
    path = _write(tmp_path, SHIPPED.replace('d = "-d2"', 'd = "-d2 - a3"', 1))
    assert derive.load_model("left", path).distances["d2"] == D["d2"]
    with pytest.raises(ValueError, match=r"arms\.right\.dh"):
        derive.load_model("right", path)


def test_a_file_without_actuators_gets_the_placeholders_marked_as_such(raw):
    """[actuators] is optional: without it the limits are the placeholders, flagged as placeholders."""
    from derive.model.parse import ACTUATOR_PLACEHOLDERS

    bare = copy.deepcopy(raw)
    del bare["actuators"]
    acts = parse_model_data(bare)["actuators"]
    assert acts["placeholder"] is True
    assert {k: acts[k] for k in ACTUATOR_PLACEHOLDERS} == ACTUATOR_PLACEHOLDERS


def test_load_model_file_loads_the_arm_it_is_asked_for(tmp_path):
    """A good file: load_model_file gives the same arm as load_model of the same file (the right arm
    is the mirror, so a swapped arm shows in its name and its mirrored DH table)."""
    from derive.symbolic.arms import load_model_file

    path = tmp_path / "copy.toml"
    path.write_text(SHIPPED, encoding="utf-8")
    for arm in ("left", "right"):
        got, want = load_model_file(arm, path), derive.load_model(arm, path)
        assert got.arm == arm and got == want
    assert load_model_file("left", path) != load_model_file("right", path)
