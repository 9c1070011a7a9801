"""The verification report: ids, computed statuses (perturb the transcription in memory and watch the
status flip), reproducibility of generated/verification.*, and the errata table."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derive.verify import document as docmod
from derive import verify

REPO = Path(__file__).resolve().parent.parent

# The verification ids of docs/verification.md, typed here independently of derive.verify.SPEC_IDS.
EXTRA_IDS = ["mass.gripper_block", "mass.finger_frames", "mass.inertia_reference", "regressor.base_parameters",
             "sensors.torque_sign"]
SPEC_IDS = [
    "fk.T01", "fk.T12", "fk.T23", "fk.T34", "fk.T24", "fk.T14", "fk.T04.expanded", "fk.T04.compact", "fk.T04.zero",
    "where.T04", "where.rotation", "where.px", "where.py", "where.pz", "jacobian.formula",
    "pointing.solution1", "pointing.solution2", "ik.simplified", "workspace.xmin", "workspace.xmax",
    "gravity.formula", "gravity.table.model", "gravity.table.measured",
]


@pytest.fixture(scope="module")
def items() -> dict[str, dict]:
    return {it["id"]: it for it in verify.verify_all()}


def fresh() -> dict:
    return docmod.load_document()


def test_every_spec_id_present_with_a_status(items):
    assert [i for i in items if i in SPEC_IDS] == SPEC_IDS
    assert set(items) == set(SPEC_IDS) | set(EXTRA_IDS)
    for it in items.values():
        assert it["status"] in ("match", "mismatch", "approximate"), it["id"]
        assert set(it) == {"id", "section", "status", "document", "derived", "detail"}
        assert it["section"] and it["detail"] and "correct" in it["derived"]


def _negate(text: str) -> str:
    return "1" if text.strip() == "0" else f"-({text})"


@pytest.mark.parametrize("item_id", ["fk.T01", "fk.T12", "fk.T23", "fk.T34", "fk.T14", "fk.T04.compact",
                                     "fk.T04.zero", "where.rotation"])
def test_flipping_one_entry_of_a_matching_matrix_gives_mismatch(items, item_id):
    if items[item_id]["status"] != "match":
        pytest.skip(f"{item_id} does not match as transcribed")
    doc = fresh()
    rows = doc[item_id]["rows"]
    r, c = (1, 0) if item_id != "fk.T04.zero" else (0, 3)
    rows[r][c] = _negate(rows[r][c])
    out = verify.check(item_id, doc)
    assert out["status"] == "mismatch"
    assert out["derived"]["differing_entries"]["rows"] == [[r + 1, c + 1]]


def test_flipping_the_unsimplified_form_alone_gives_mismatch():
    doc = fresh()
    doc["fk.T23"]["rows_unsimplified"][0][0] = "cos(theta3)"  # printed cos(180 deg + theta3)
    out = verify.check("fk.T23", doc)
    assert out["status"] == "mismatch"
    assert out["derived"]["differing_entries"] == {"rows": [], "rows_unsimplified": [[1, 1]]}


@pytest.mark.parametrize("item_id", ["fk.T24", "fk.T04.expanded", "where.T04"])
def test_correcting_the_differing_entries_makes_a_mismatch_match(items, item_id):
    it = items[item_id]
    if it["status"] != "mismatch":
        pytest.skip(f"{item_id} matches as transcribed")
    doc = fresh()
    assert any(it["derived"]["differing_entries"].values())
    for label, entries in it["derived"]["differing_entries"].items():
        for r, c in entries:
            doc[item_id][label][r - 1][c - 1] = it["derived"][label][r - 1][c - 1]
    assert verify.check(item_id, doc)["status"] == "match"


@pytest.mark.parametrize("item_id", ["where.px", "where.py", "where.pz"])
def test_where_position_status_follows_the_expression(items, item_id):
    doc = fresh()
    doc[item_id]["expr"] = items[item_id]["derived"]["expr"]
    assert verify.check(item_id, doc)["status"] == "match"
    doc[item_id]["expr"] = items[item_id]["derived"]["expr"] + " + d2*C4"
    assert verify.check(item_id, doc)["status"] == "mismatch"


def test_jacobian_sign_flip_in_the_column_formula_gives_mismatch(items):
    doc = fresh()
    doc["jacobian.formula"]["column"] = ["TZ_i", "-S(Tp_i)*TZ_i"]
    out = verify.check("jacobian.formula", doc)
    assert out["status"] == "mismatch"
    assert all(r >= 4 for r, _ in out["derived"]["differing_entries"])  # only the linear rows


def test_jacobian_skew_matrix_typo_gives_mismatch():
    doc = fresh()
    doc["jacobian.formula"]["skew_rows"][0][1] = "pz"
    assert verify.check("jacobian.formula", doc)["status"] == "mismatch"


def test_pointing_corrected_formula_matches_and_printed_fails_somewhere(items):
    for sid in ("pointing.solution1", "pointing.solution2"):
        hyp = items[sid]["derived"]["hypotheses"]
        fixed = [h for h in hyp.values() if h["fraction_ok"] == 1.0]
        if items[sid]["status"] == "match":
            continue
        assert items[sid]["derived"]["document_formula"]["fraction_ok"] < 1.0
        assert fixed, sid
        doc = fresh()
        doc[sid]["pan"], doc[sid]["tilt"] = fixed[0]["pan"], fixed[0]["tilt"]
        assert verify.check(sid, doc)["status"] == "match"


def test_pointing_error_is_zero_for_the_toolkit_pointing():
    import derive

    rng = np.random.default_rng(3)
    targets = np.vstack(list(verify.pointing_targets(rng, 50).values()))
    for solution in (1, 2):
        err = verify.pointing_error(derive.point(targets, "left", solution), targets)
        assert np.max(err) < 1e-6


def test_ik_wrong_formula_gives_mismatch(items):
    doc = fresh()
    doc["ik.simplified"]["theta2pp"] = "acos((l**2 + d3**2 - dy**2)/(2*l*d3)) + 0.5"
    out = verify.check("ik.simplified", doc)
    assert out["status"] == "mismatch"
    assert out["derived"]["printed_pairing"]["max_m"] > out["derived"]["tolerance_m"]


def test_ik_derived_route_does_not_depend_on_the_transcription(items):
    """The derived route (derive.symbolic.pointing.simplified_ik) is the toolkit's: a wrong printed formula changes
    the printed route's figures, not the derived route's."""
    doc = fresh()
    doc["ik.simplified"]["theta2pp"] = "acos((l**2 + d3**2 - dy**2)/(2*l*d3)) + 0.5"
    out = verify.check("ik.simplified", doc)
    before = items["ik.simplified"]["derived"]
    own = ("median_m", "p95_m", "max_m", "solved_targets", "non_finite_targets")
    new_route, old_route = out["derived"]["derived_route_simplified_ik"], before["derived_route_simplified_ik"]
    assert {k: new_route[k] for k in own} == {k: old_route[k] for k in own}
    assert out["derived"]["printed_pairing"] != before["printed_pairing"]
    assert old_route["max_difference_to_printed_m"] < 1e-9 < new_route["max_difference_to_printed_m"]
    assert "they agree" in items["ik.simplified"]["detail"] and "they DISAGREE" in out["detail"]


def test_ik_derived_route_counts_cover_the_targets(items):
    d = items["ik.simplified"]["derived"]
    route = d["derived_route_simplified_ik"]
    assert route["solved_targets"] + route["non_finite_targets"] == d["targets"]
    # NaN exactly where the printed route had to clip an acos argument
    assert route["non_finite_are_the_clipped"] and route["non_finite_targets"] == d["acos_clipped"]


def test_ik_derived_route_is_nan_out_of_reach_and_exact_on_reach():
    """Out of reach of the simplified two-link arm (l > d3 + dy) simplified_ik gives NaN; at the tool
    position of a q with theta3 = 0 in the simplified model (a3 = d4 = dz = 0) it finds a q whose
    simplified-model tool position is the target."""
    from derive.symbolic import kinematics as kin
    from derive.symbolic import pointing as pnt
    from derive.numeric.api import compile_matrix
    from derive.symbolic.symbols import DISTANCES, FRAME_ORIGIN, Q
    from derive.verify import ik_items

    far = np.array([[0.05, 0.9, 0.0]])
    assert all(np.isnan(e[0]) for e in ik_items.derived_route_errors(far).values())
    neglect = {DISTANCES["a3"]: 0, DISTANCES["d4"]: 0, FRAME_ORIGIN["tool"][2]: 0}
    simple = compile_matrix(kin.where("left").xreplace(neglect), Q, "left")
    q = np.array([[0.3, 0.6, 0.0, 0.9]])
    target = simple(*q.T)[:, :3, 3]
    q_ik = compile_matrix(sp.Matrix(pnt.simplified_ik("left")[1]), pnt.TARGET, "left")(*target.T)[..., 0]
    assert np.allclose(simple(*q_ik.T)[:, :3, 3], target, atol=1e-9)
    assert np.isfinite(ik_items.derived_route_errors(target)[1][0])


def test_ik_tolerance_is_the_neglected_offsets():
    from derive.symbolic.arms import load_model

    m = load_model("left")
    assert verify.ik_tolerance() == pytest.approx(m.distances["a3"] + m.distances["d4"] + m.frames["tool"].origin[2])


@pytest.mark.parametrize("item_id", ["workspace.xmin", "workspace.xmax"])
def test_workspace_status_follows_the_printed_value(items, item_id):
    exact = items[item_id]["derived"]["distance_m"]
    doc = fresh()
    doc[item_id]["value"] = exact + 0.02
    assert verify.check(item_id, doc)["status"] == "mismatch"
    doc[item_id]["value"] = exact + 0.002
    assert verify.check(item_id, doc)["status"] == "approximate"
    doc[item_id]["value"] = exact
    assert verify.check(item_id, doc)["status"] == "match"


def test_gravity_formula_perturbations_give_mismatch(items):
    assert items["gravity.formula"]["status"] == "match"
    for field, value in (("g0", ["0", "0", "g"]), ("sum_lower", "i + 1"), ("torque_component", "y")):
        doc = fresh()
        doc["gravity.formula"][field] = value
        assert verify.check("gravity.formula", doc)["status"] == "mismatch", field


def test_gravity_model_table_matches_when_it_holds_our_torques(items):
    doc = fresh()
    ours = items["gravity.table.model"]["derived"]["M_minus_tau_Nm"]
    for row, m in zip(doc["gravity.table.model"]["rows"], ours):
        row[4:] = m
    out = verify.check("gravity.table.model", doc)
    assert out["status"] == "match"
    assert out["derived"]["best_variant"]["total_rms"] < 1e-6


def test_gravity_model_table_sign_fit_recovers_a_flipped_axis(items):
    doc = fresh()
    ours = items["gravity.table.model"]["derived"]["M_minus_tau_Nm"]
    for row, m in zip(doc["gravity.table.model"]["rows"], ours):
        row[4:] = [m[0], m[1], -m[2], m[3]]
    out = verify.check("gravity.table.model", doc)
    assert out["status"] == "mismatch"  # the printed sign convention is violated on axis 3
    best = out["derived"]["best_variant"]
    assert best["axis_signs"][2] == -best["axis_signs"][1]
    assert best["total_rms"] < 1e-6


def test_measured_table_sign_error_is_flagged(items):
    doc = fresh()
    cell = doc["gravity.table.measured"]["rows_nm"][1][5]
    doc["gravity.table.measured"]["rows_nm"][1][5] = -cell
    out = verify.check("gravity.table.measured", doc)
    assert out["status"] == "mismatch"
    assert [(f["row"], f["axis"], f["note"]) for f in out["derived"]["flagged_cells"]] == [(2, "M2z", "sign error")]


def test_measured_table_unknown_cells_are_excluded(items):
    it = items["gravity.table.measured"]
    n_unknown = sum(v == "???" for r in fresh()["gravity.table.measured"]["rows"] for v in r)
    assert it["derived"]["unknown_cells_excluded"] == n_unknown
    assert [a["cells_used"] for a in it["derived"]["axes"]][0] == 5 - n_unknown


def test_gripper_block_wrong_mass_gives_mismatch():
    doc = fresh()
    doc["mass.gripper_block"]["mass"] = 0.41
    assert verify.check("mass.gripper_block", doc)["status"] == "mismatch"


def _finger_com_in_tool_frame() -> list[float]:
    """The two fingers' combined COM (model.toml frames at theta_G = 0), expressed in the tool frame (m),
    computed here from the model data directly."""
    from derive.symbolic.arms import load_model

    m = load_model("left")
    total, acc = 0.0, np.zeros(3)
    for name in ("finger_upper", "finger_lower"):
        body, frame = m.bodies[name], m.frames[name]
        acc += body.mass * (np.array(frame.rotation) @ np.array(body.com) + np.array(frame.origin))
        total += body.mass
    tool = m.frames["tool"]
    return (np.array(tool.rotation).T @ (acc / total - np.array(tool.origin))).tolist()


def _forearm_compatible_com_in_tool_frame() -> list[float]:
    """The block COM (tool frame, m) for which forearm + block has exactly forearm_with_gripper's COM."""
    from derive.symbolic.arms import load_model

    m = load_model("left")
    b, tool = m.bodies, m.frames["tool"]
    c4 = (b["forearm_with_gripper"].mass * np.array(b["forearm_with_gripper"].com)
          - b["forearm"].mass * np.array(b["forearm"].com)) / b["gripper_block"].mass
    return (np.array(tool.rotation).T @ (c4 - np.array(tool.origin))).tolist()


def test_gripper_block_status_follows_the_forearm_recombination(items):
    assert items["mass.gripper_block"]["status"] != "mismatch"
    doc = fresh()
    doc["mass.gripper_block"]["com"] = _forearm_compatible_com_in_tool_frame()
    assert verify.check("mass.gripper_block", doc)["status"] == "match"
    doc["mass.gripper_block"]["com"][0] += 0.01  # 1 cm along x_T = y_4: forearm COM off by ~2.3 mm
    assert verify.check("mass.gripper_block", doc)["status"] == "mismatch"


def test_finger_frames_status_follows_the_block_com(items):
    """Put the block where the fingers' combined COM is: finger_frames matches, and the block then
    breaks the forearm recombination (gripper_block mismatch) — the two claims are independent."""
    doc = fresh()
    doc["mass.gripper_block"]["com"] = _finger_com_in_tool_frame()
    assert verify.check("mass.finger_frames", doc)["status"] == "match"
    if items["mass.finger_frames"]["derived"]["distance_mm"] > 4.0:
        assert verify.check("mass.gripper_block", doc)["status"] == "mismatch"


def test_finger_frames_states_its_assumption_and_searches_orientations(items):
    it = items["mass.finger_frames"]
    assert "ASSUMPTION" in it["detail"]
    search = it["derived"]["finger_orientation_search"]
    assert search["pairs"] == 24 * 24
    assert search["best_distance_m"] * 1e3 <= it["derived"]["distance_mm"] + 1e-9  # model.toml's pair is one of them


def test_finger_frames_distance_is_the_independent_recombination(items):
    from derive.symbolic.arms import load_model

    tool = load_model("left").frames["tool"]
    block_t = np.array(fresh()["mass.gripper_block"]["com"], dtype=float)
    fingers_t = np.array(_finger_com_in_tool_frame())
    distance = np.linalg.norm(np.array(tool.rotation) @ (fingers_t - block_t))
    assert items["mass.finger_frames"]["derived"]["distance_mm"] == pytest.approx(distance * 1e3, rel=1e-7)


def test_finger_frames_inch_residual_follows_the_block_com(items):
    """Move the block 3/16 inch further along z_4 (= y_T): the reported z residual grows by 3/16 inch."""
    from fractions import Fraction

    before = Fraction(items["mass.finger_frames"]["derived"]["dz_shift"]["nearest_sixteenth_inch"])
    doc = fresh()
    doc["mass.gripper_block"]["com"][1] += 3 * 0.0254 / 16
    after = verify.check("mass.finger_frames", doc)["derived"]["dz_shift"]
    assert Fraction(after["nearest_sixteenth_inch"]) == before + Fraction(3, 16)


def test_inch_fraction():
    from fractions import Fraction

    from derive.verify.mass_items import inch_fraction

    assert inch_fraction(0.00635) == (Fraction(1, 4), pytest.approx(0.0, abs=1e-15))
    frac, off = inch_fraction(3 * 0.0254 / 16 + 2e-5)
    assert frac == Fraction(3, 16) and off == pytest.approx(2e-5)


def test_numeric_and_symbolic_second_opinion_agree_on_a_known_difference():
    q1 = sp.Symbol("theta1", real=True)
    a = sp.Matrix([[sp.cos(q1) ** 2 + sp.sin(q1) ** 2, sp.sin(2 * q1)]])
    b = sp.Matrix([[1, 2 * sp.sin(q1) * sp.cos(q1) + 1e-3]])
    out = verify.compare_matrices(a, b, np.random.default_rng(0))
    assert out == {"symbolic": [(1, 2)], "numeric": [(1, 2)], "agree": True}


def test_generated_reports_are_fresh(tmp_path):
    verify.write_reports(tmp_path)
    for name in ("verification.json", "verification.md"):
        committed = REPO / "generated" / name
        assert committed.exists(), f"generated/{name} missing: run `derive all`"
        assert (tmp_path / name).read_bytes() == committed.read_bytes(), f"generated/{name} is stale"


def test_json_is_ordered_and_summary_counts(tmp_path, items):
    verify.write_reports(tmp_path)
    data = json.loads((tmp_path / "verification.json").read_text(encoding="utf-8"))
    assert [d["id"] for d in data] == SPEC_IDS + EXTRA_IDS
    line = verify.summary_line(tmp_path)
    counts = {s: sum(d["status"] == s for d in data) for s in ("match", "mismatch", "approximate")}
    assert line == (f"verification: {len(data)} items — {counts['match']} match, {counts['mismatch']} mismatch, "
                    f"{counts['approximate']} approximate")


def test_errata_lists_exactly_the_mismatches_and_approximations_the_rest(items):
    described = [it for it, _ in verify.with_causes(list(items.values()))]
    errata, approx = verify.errata_markdown(described), verify.approximations_markdown(described)
    for it in described:
        assert (f"| `{it['id']}` |" in errata) == (it["status"] == "mismatch"), it["id"]
        assert (f"| `{it['id']}` |" in approx) == (it["status"] == "approximate"), it["id"]
        assert it["cause"].endswith(".") and "\n" not in it["cause"], it["id"]


# ---- the cause search (derive.verify.explain): plant a known edit, the search must find exactly it ----------
def _t04_entry(r: int, c: int):
    from derive.symbolic import kinematics as kin

    return kin.fk("left")[r, c]


def test_explain_finds_a_planted_index_typo():
    from derive.symbolic.symbols import Q
    from derive.verify.explain import smallest_edits

    correct = sp.expand(_t04_entry(0, 0))  # C1 C2 C3 C4 - C1 S2 S4 - S1 S3 C4
    term = next(t for t in sp.Add.make_args(correct) if t.has(sp.sin(Q[0])))
    printed = correct - term + term.xreplace({sp.sin(Q[2]): sp.sin(Q[1])})  # S3 -> S2 in that one term
    found = smallest_edits(printed, correct, np.random.default_rng(1))
    assert found and all(len(x.edits) == 1 for x in found)
    assert any(e.kind == "substitute" and e.before == sp.sin(Q[1]) and e.after == sp.sin(Q[2])
               for x in found for e in x.edits)


def test_explain_finds_a_planted_sign_and_a_lost_term_and_nothing_for_equal():
    from derive.verify.explain import smallest_edits

    correct = sp.expand(_t04_entry(0, 2))  # -C1 C2 S3 - S1 C3
    first, second = sp.Add.make_args(correct)
    sign = smallest_edits(correct - 2 * first, correct, np.random.default_rng(2))
    assert sign and sign[0].edits[0].kind == "sign"
    lost = smallest_edits(correct - second, correct, np.random.default_rng(3))
    assert lost and lost[0].edits[0].kind == "add" and sp.simplify(lost[0].edits[0].after - second) == 0
    two = smallest_edits(-(correct - second), correct, np.random.default_rng(4))
    assert two and len(two[0].edits) == 2
    unrelated = smallest_edits(sp.Symbol("d2") * 7 + 3, correct, np.random.default_rng(5))
    assert unrelated == []


def test_t04_expanded_cause_names_the_typo_the_issue_reports(items):
    """Entry (1,1) of the printed expanded 0_4T: S1*S2*C4 where S1*S3*C4 belongs (found by the search)."""
    described = dict((it["id"], it) for it, _ in verify.with_causes([items["fk.T04.expanded"]]))
    assert "entry (1,1): -C4·S1·S2 should be -C4·S1·S3" in described["fk.T04.expanded"]["cause"]


def test_workspace_xmin_is_a_correct_approximation_unless_the_print_changes(items):
    it = items["workspace.xmin"]
    assert it["status"] == "approximate" and it["derived"]["document_closed_form_rounds_to_printed"]
    doc = fresh()
    doc["workspace.xmin"]["value"] = 0.420
    out = verify.check("workspace.xmin", doc)
    assert out["status"] == "mismatch" and not out["derived"]["document_closed_form_rounds_to_printed"]


def test_sensor_signs_are_reported_as_a_hypothesis_with_both_residuals(items):
    it = items["gravity.table.measured"]
    assert "HYPOTHESIS" in it["detail"]
    conv = np.array([[np.nan if v is None else v for v in r] for r in it["derived"]["converted_Nm"]])
    ours = np.array(it["derived"]["our_M_Nm"])
    for k, a in enumerate(it["derived"]["axes"]):
        ok = np.isfinite(conv[:, k])
        assert a["rms_if_sign_plus"] == pytest.approx(np.sqrt(np.mean((conv[ok, k] - ours[ok, k]) ** 2)), rel=1e-6)
        assert a["rms_if_sign_minus"] == pytest.approx(np.sqrt(np.mean((conv[ok, k] + ours[ok, k]) ** 2)), rel=1e-6)


def test_verification_md_has_a_cause_and_no_json(tmp_path):
    verify.write_reports(tmp_path)
    md = (tmp_path / "verification.md").read_text(encoding="utf-8")
    assert "```json" not in md
    sections = md.split("\n## `")[1:]
    assert len(sections) == len(SPEC_IDS) + len(EXTRA_IDS)
    for sec in sections:
        assert "**Cause.** " in sec and "**Numbers.**" in sec, sec[:60]
    assert "printed $`" in md and "\\cdot" in md  # typeset with sympy.latex


def test_bad_item_id_raises():
    with pytest.raises(ValueError, match="unknown verification item"):
        verify.check("fk.T99")
    with pytest.raises(ValueError, match="no item"):
        verify.check("fk.T01", {})


def test_tool_in_frames_equals_the_inverse_transform_product():
    """The Jacobian check builds i_T T from the link chain; it must equal (0_iT)^-1 0_TT (numerically)."""
    from derive.symbolic import kinematics as kin
    from derive.numeric.api import compile_matrix
    from derive.symbolic.symbols import Q
    from derive.verify.common import inverse_transform

    q = np.random.default_rng(5).uniform(-np.pi, np.pi, size=(10, 4))
    t0t = kin.where("left")
    for t0i, t_it in zip(kin.base_transforms("left"), verify.tool_in_frames()):
        direct = compile_matrix(inverse_transform(t0i) * t0t, Q, "left")(*q.T)
        chain = compile_matrix(t_it, Q, "left")(*q.T)
        assert np.allclose(direct, chain, atol=1e-12)
