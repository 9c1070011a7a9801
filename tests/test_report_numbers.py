"""The report's figures: a resolution far above round-off, bounds for round-off, no NaN, ties that round-off
cannot decide (the rules of docs/verification.md, "The numbers in the report")."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from derive.verify import common
from derive.verify import ik_items

REPO = Path(__file__).resolve().parent.parent


def test_num_has_a_resolution_of_round_off_and_significant_digits():
    assert common.num(-2.3182587446028874e-07) == common.num(-2.3182587446126833e-07)  # round-off apart
    assert common.num(-2.3182587446028874e-07) == -2.31826e-07  # 1e-12 absolute, not 9 digits of noise
    assert common.num(0.40952242) == 0.40952242  # transcribed numbers keep their digits
    assert common.num(1234.5678901234) == 1234.56789  # 9 significant digits
    assert common.num(0.0263942615733, common.FIT_DIGITS) == 0.0263943
    assert common.num(-3e-13) == 0.0 and math.copysign(1.0, common.num(-3e-13)) == 1.0  # no -0


def test_num_never_writes_nan_or_infinity():
    assert common.num(float("nan")) is None
    with pytest.raises(ValueError, match="infinite"):
        common.num(float("inf"))
    assert common.clean({"a": [np.float64("nan"), 1.0]}) == {"a": [None, 1.0]}


def test_below_prints_a_bound_or_the_value():
    assert common.below(3.3e-16, 1e-12, "m") == "< 1e-12 m"
    assert common.below(2.0e-9, 1e-12, "m") == "2.0e-09 m"  # not round-off: the value is shown


def test_committed_report_is_strict_json_at_the_stated_resolution():
    text = (REPO / "generated" / "verification.json").read_text(encoding="utf-8")
    items = json.loads(text, parse_constant=lambda c: pytest.fail(f"verification.json contains {c}"))

    def floats(o):
        if isinstance(o, dict):
            yield from (x for v in o.values() for x in floats(v))
        elif isinstance(o, list):
            yield from (x for v in o for x in floats(v))
        elif isinstance(o, float):
            yield o

    values = [x for it in items for x in floats(it)]
    assert values and all(x == common.num(x) for x in values)  # every figure already at the resolution


def test_elbow_branches_that_tie_count_the_in_limit_one():
    """Equal errors (within TIE_M) are a tie, whichever branch round-off makes smaller: the better branch
    is then the in-limit one; a real difference picks the smaller error."""
    e = 0.0263942615733
    res = {"errors": {(1, 1): np.array([e, e, e]), (2, 2): np.array([e + 1e-15, e - 1e-15, e + 1e-3]),
                      (1, 2): np.ones(3), (2, 1): np.ones(3)},
           "in_limits": {(1, 1): np.array([False, False, True]), (2, 2): np.array([True, True, False])}}
    p = ik_items._pairings(res)
    assert p["ties"] == 2 and p["in_limits"] == 1.0  # ties -> in-limit branch; the 3rd picks (1, 1), in limits
    res["errors"][(2, 2)][2] = e - 1e-3  # now (2, 2) is really better and outside the limits
    assert ik_items._pairings(res)["in_limits"] == pytest.approx(2 / 3)


def test_workspace_extremes_leave_the_free_joints_undetermined():
    items = {it["id"]: it for it in json.loads((REPO / "generated" / "verification.json").read_text(encoding="utf-8"))}
    for item_id in ("workspace.xmin", "workspace.xmax"):
        d = items[item_id]["derived"]
        for key in ("q_rad", "q_deg", "grid_q_rad"):
            assert d[key][:2] == [None, None] and all(isinstance(v, float) for v in d[key][2:]), (item_id, key)
