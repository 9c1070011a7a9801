"""Every number of the shipped model file against a second transcription of the document.

tests/data/document_tables.txt holds the document's printed tables typed again, in the document's own
layout (French, decimal commas, degrees, pi fractions), independently of derive/model/data/model.toml.
This test parses that file with its own small reader (nothing of derive.model) and requires:
- every number (and DH length expression, body frame) of model.toml to equal its twin, or to be one of
  the numbers the document does not print, each listed with its reason in the twin's NON IMPRIME
  section;
- every twin to be in the model file.
A number mistyped, or changed, in the model file alone (a mass 1 % off) fails here, whatever the rest of
the toolkit derives from it consistently.
"""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path
from typing import Any, Iterator

import pytest

REPO = Path(__file__).resolve().parent.parent
TWIN = Path(__file__).resolve().parent / "data" / "document_tables.txt"
MODEL = REPO / "derive" / "model" / "data" / "model.toml"

#: the document's body sections -> the model's body names
BODIES = {"PARTIE FIXE DE L'EPAULE": "shoulder_fixed", "PREMIER ELEMENT MOBILE DE L'EPAULE (PAN)": "pan",
          "DEUXIEME ELEMENT MOBILE DE L'EPAULE (TILT)": "tilt", "HAUT DU BRAS (ROLL)": "roll",
          "AVANT BRAS": "forearm", "AVANT BRAS (AVEC LA PINCE)": "forearm_with_gripper",
          "PINCE BAS": "finger_lower", "PINCE HAUT": "finger_upper", "PINCE HAUT (REPERE OUTIL)": "gripper_block"}
#: "Repère de référence : repère X" -> the model's frame names
FRAMES = {"1 à theta1 = 0, équivalent au repère 0": "0", "1": "1", "2": "2", "3": "3", "4": "4",
          "GD": "finger_lower", "GU": "finger_upper", "T": "tool"}
#: the distance sections of the fixed frames -> the model's frame names
FRAME_DISTANCES = {"DISTANCE ENTRE LE REPERE 4 ET LE REPERE DE LA PINCE DU HAUT": "finger_upper",
                   "DISTANCE ENTRE LE REPERE 4 ET LE REPERE DE LA PINCE DU BAS": "finger_lower",
                   "DISTANCE ENTRE LE REPERE 4 ET LE REPERE OUTIL": "tool"}
JOINTS = {"theta1": 0, "theta2": 1, "theta3": 2, "theta4": 3, "thetaGU": 0, "thetaGD": 1}


def french(text: str) -> float:
    """A printed number: decimal comma, a minus sign possibly separated by a space."""
    return float(text.replace(" ", "").replace(",", "."))


def angle(text: str) -> float:
    """A printed angle in rad: degrees ("-90°", "180"), or a fraction of pi ("-pi/2", "pi/10")."""
    t = text.strip().replace(" ", "")
    m = re.fullmatch(r"(-?)pi/(\d+)", t)
    if m:
        return (-1 if m.group(1) else 1) * math.pi / int(m.group(2))
    return math.radians(french(t.rstrip("°")))


def sections(text: str) -> dict[str, list[str]]:
    """{title without its page: lines} of the twin (comments and blank lines dropped)."""
    out: dict[str, list[str]] = {}
    title = None
    for line in text.splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        if line.startswith("== "):
            title = re.sub(r",\s*p\.\s*[\d-]+$", "", line[3:].strip())
            out[title] = []
        else:
            out[title].append(line)  # type: ignore[index]
    return out


def twin_values() -> tuple[dict[str, Any], list[str]]:
    """({model-file path: the twin's value}, [paths the document does not print])."""
    s = sections(TWIN.read_text(encoding="utf-8"))
    want: dict[str, Any] = {}
    for arm, table in (("left", "TABEAU 1 (BRAS GAUCHE)"), ("right", "TABEAU 2 (BRAS DROIT)")):
        rows = s[f"PARAMETRES DE DENAVIT-HARTENBERG, {table}"][1:]
        for i, row in enumerate(rows):
            _, alpha, a, d, theta = row.split("\t")
            base = f"arms.{arm}.dh[{i}]"
            want[f"{base}.alpha"] = angle(alpha)
            want[f"{base}.a"], want[f"{base}.d"] = a, d
            m = re.fullmatch(r"(?:(\d+)°?\s*\+\s*)?theta\d", theta)
            want[f"{base}.theta_offset"] = angle(m.group(1)) if m.group(1) else 0.0
    for line in s["LIMITATIONS DES AXES"]:
        m = re.fullmatch(r"(\S+) <= (theta\w+) <= (\S+)", line)
        if m:
            lo, name, hi = m.groups()
            k = JOINTS[name]
            for table in (["gripper"] if name.startswith("thetaG") else ["arms.left", "arms.right"]):
                want[f"{table}.q_min[{k}]"], want[f"{table}.q_max[{k}]"] = angle(lo), angle(hi)
        elif line.startswith("sens inverse:"):
            signs = {"left": [1.0] * 4, "right": [1.0] * 4}
            for name, arm in re.findall(r"(theta\d) \(bras (gauche|droit)\)", line):
                signs["left" if arm == "gauche" else "right"][JOINTS[name]] = -1.0
            for arm, v in signs.items():
                want |= {f"sensors.position_sign.{arm}[{k}]": x for k, x in enumerate(v)}
    where = [row.split("\t") for row in s["FONCTION WHERE"]]
    want |= {f"frames.tool.rotation[{r}][{c}]": float(where[r][c]) for r in range(3) for c in range(3)}
    rates = [french(re.search(r"= ([\d.,]+) Nm", l).group(1)) for l in s["VALEURS CALCULEES VS VALEURS MESUREES"]]
    want |= {f"sensors.torque_nm_per_unit[{k}]": rates[k // 2] for k in range(4)}
    for title, body in BODIES.items():
        lines = s[title]
        base = f"bodies.{body}"
        want[f"{base}.frame"] = FRAMES[re.fullmatch(r"Repère de référence : repère (.+)", lines[0]).group(1)]
        want[f"{base}.mass"] = french(re.fullmatch(r"Masse = (.+) kg", lines[1]).group(1))
        for k, axis in enumerate("XYZ"):
            want[f"{base}.com[{k}]"] = french(re.fullmatch(rf"{axis} = (.+) m", lines[2 + k]).group(1))
        for key, value in re.findall(r"(i[xyz]{2}) = (-? ?[\d,]+)", " ".join(lines[5:])):
            want[f"{base}.inertia.{key}"] = french(value)
    for title in ("DISTANCE ENTRE LE REPERE 1 ET LE REPERE 2", "DISTANCE ENTRE LE REPERE 2 ET LE REPERE 3",
                  "DISTANCE ENTRE LE REPERE 3 ET LE REPERE 4"):
        for line in s[title]:
            name, value = re.fullmatch(r"(\w+) = (.+) m", line).groups()
            want[f"distances.{name}"] = french(value)
    for title, frame in FRAME_DISTANCES.items():
        for k, line in enumerate(s[title]):
            want[f"frames.{frame}.origin[{k}]"] = french(re.fullmatch(r"d[xyz] = (.+) m", line).group(1))
    exempt = [line.split(":", 1)[0].strip() for line in s["NON IMPRIME (NOT PRINTED)"]]
    return want, exempt


def leaves(obj: Any, path: str = "") -> Iterator[tuple[str, Any]]:
    """(dotted path, value) of every number and string of a TOML mapping."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from leaves(v, f"{path}.{k}" if path else k)
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from leaves(v, f"{path}[{i}]")
    else:
        yield path, obj


def model_leaves() -> dict[str, Any]:
    """The model file's leaves that are data: numbers, DH expressions, body frames (not the schema tag,
    the gravity link names or the inertia reading's keywords, which are structure, checked by the parser)."""
    raw = tomllib.loads(MODEL.read_text(encoding="utf-8"))
    keep = {}
    for path, v in leaves(raw):
        if isinstance(v, bool) or path == "schema" or path.startswith(("gravity.links", "inertia.")):
            continue
        if isinstance(v, str) and not re.search(r"\.dh\[\d\]\.[ad]$|^bodies\.\w+\.frame$", path):
            continue
        keep[path] = v
    return keep


def _exempt(path: str, exempt: list[str]) -> bool:
    return any(path == e or path.startswith(e + ".") or path.startswith(e + "[") for e in exempt)


def test_the_twin_covers_the_document_tables():
    """The reader finds what it should (a reader that finds nothing would pass everything)."""
    want, exempt = twin_values()
    assert sum(p.startswith("bodies.") for p in want) == 9 * (1 + 1 + 3 + 6)
    assert sum(".dh[" in p for p in want) == 2 * 4 * 4 and sum("q_m" in p for p in want) == 2 * 2 * 4 + 4
    assert len(exempt) >= 5


def test_every_model_number_has_its_twin():
    want, exempt = twin_values()
    have = model_leaves()
    unaccounted = sorted(p for p in have if p not in want and not _exempt(p, exempt))
    assert not unaccounted, f"model.toml values without a twin in {TWIN.name} (nor listed as not printed): {unaccounted}"
    missing = sorted(p for p in want if p not in have)
    assert not missing, f"twins with no entry in model.toml: {missing}"


@pytest.mark.parametrize("path", sorted(twin_values()[0]))
def test_model_number_equals_the_document(path):
    want = twin_values()[0][path]
    have = model_leaves()[path]
    if isinstance(want, str):
        assert have == want, f"{path}: model.toml has {have!r}, the document {want!r}"
    else:
        assert have == pytest.approx(want, rel=1e-15, abs=1e-15), f"{path}: model.toml has {have!r}, the document {want!r}"
