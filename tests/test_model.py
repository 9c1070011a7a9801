"""Model data: loads, validates, and fails loudly naming the field."""

import copy
import tomllib

import pytest

from derive.model.parse import DATA_FILE, parse_model_data

from derive.symbolic.arms import load_model


@pytest.fixture()
def raw():
    return tomllib.loads(DATA_FILE.read_text(encoding="utf-8"))


def test_both_arms_load(arm):
    m = load_model(arm)
    assert len(m.dh) == 4 and m.arm == arm
    assert all(lo < hi for lo, hi in zip(m.q_min, m.q_max))
    assert set(m.frames) == {"tool", "finger_upper", "finger_lower"}


@pytest.mark.parametrize(
    "mutate, field",
    [
        (lambda r: r["distances"].pop("d3"), "d3"),
        (lambda r: r["arms"]["left"].pop("q_max"), "arms.left.q_max"),
        (lambda r: r["arms"]["left"].__setitem__("q_min", [0.0, 0.0, 0.0]), "arms.left.q_min"),
        (lambda r: r["bodies"]["roll"].__setitem__("mass", float("nan")), "bodies.roll.mass"),
        (lambda r: r["bodies"]["tilt"]["com"].__setitem__(1, float("inf")), "bodies.tilt.com[1]"),
        (lambda r: r["arms"]["right"]["q_min"].__setitem__(3, 2.0), "arms.right.q_min[3]"),
        (lambda r: r["arms"]["left"]["dh"][1].__setitem__("d", "d9"), "arms.left.dh[1].d"),
        (lambda r: r["frames"]["tool"].__setitem__("rotation", [[1, 0, 0], [0, 1, 0], [0, 0, -1]]), "frames.tool.rotation"),
        (lambda r: r["gravity"].__setitem__("links", ["pan", "tilt", "roll", "forearm_typo"]), "gravity.links"),
        (lambda r: r["bodies"]["pan"].__setitem__("mass", -1.0), "bodies.pan.mass"),
    ],
)
def test_bad_data_names_the_field(raw, mutate, field):
    bad = copy.deepcopy(raw)
    mutate(bad)
    with pytest.raises(ValueError, match=field.replace("[", r"\[").replace("]", r"\]")):
        parse_model_data(bad)


def test_unmodified_data_parses(raw):
    parse_model_data(raw)


def test_unknown_arm_rejected():
    with pytest.raises(ValueError, match="arm"):
        load_model("middle")


def test_gripper_block_is_both_fingers():
    """The second 'PINCE HAUT' block (tool frame) is both fingers together, by mass."""
    b = load_model("left").bodies
    assert b["gripper_block"].mass == pytest.approx(b["finger_upper"].mass + b["finger_lower"].mass, abs=1e-9)
    assert b["gripper_block"].mass == pytest.approx(b["forearm_with_gripper"].mass - b["forearm"].mass, abs=1e-9)
