"""Verification of the document's printed equations and tables against our derivation.

Every item is decided by computation, never by a stored verdict:
- matrices and scalars: exact symbolic comparison (derive.symbolic.algebra.is_zero on the difference, in the
  toolkit's symbols, see derive.verify.document) PLUS a numeric second opinion at random points (random q
  and random positive values for every model symbol). If the two disagree the item is a mismatch and
  the detail says so (compare.py);
- numeric claims (pointing, simplified IK, workspace, gravity tables, mass data): computed from the
  model with a tolerance stated in the item before the comparison.
The document's matrices are for the LEFT arm (table 1), so everything here uses arm = "left".
Gravity sign: the document's M_i is the torque gravity applies, M = -tau with tau = dV/dq the
toolkit's holding torque (N*m).

Output items: {"id", "section", "status" (match|mismatch|approximate), "document", "derived", "detail"};
"derived" is a dict that always has "correct" (the correct expression or value, in the document's
notation: C_i/S_i = cos/sin(theta_i), dx/dy/dz = tool offsets in frame 4) and "detail" is one line.

Modules: common (numbers, notation, item records), compare (matrix comparison), kinematics_items
(fk.*, where.*), jacobian_items, pointing_items, ik_items, workspace_items, gravity_items
(gravity.formula), gravity_tables, mass_items, driver (ids, check, verify_all), report (JSON/Markdown).
"""

from __future__ import annotations

from derive.verify.common import ARM, SEED, STATUSES, left_model, num, using_model
from derive.verify.compare import compare_matrices
from derive.verify.driver import EXTRA_IDS, ITEM_IDS, SPEC_IDS, check, verify_all
from derive.verify.gravity_items import document_gravity_formula
from derive.verify.gravity_tables import gravity_variants, holding_torque
from derive.verify.ik_items import ik_errors, ik_tolerance
from derive.verify.jacobian_items import document_jacobian, tool_in_frames, where_jacobian_in_tool
from derive.verify.mass_items import finger_orientation_search
from derive.verify.pointing_items import pointing_error, pointing_targets
from derive.verify.report import (approximations_markdown, errata_markdown, errata_summary, render_markdown, summary_line,
                                  to_json, with_causes, write_reports)
from derive.verify.workspace_items import document_closed_form

__all__ = [
    "ARM", "SEED", "STATUSES", "SPEC_IDS", "EXTRA_IDS", "ITEM_IDS", "check", "verify_all", "num",
    "compare_matrices", "document_gravity_formula", "gravity_variants", "holding_torque", "ik_errors",
    "ik_tolerance", "document_jacobian", "tool_in_frames", "where_jacobian_in_tool", "finger_orientation_search",
    "pointing_error", "pointing_targets", "approximations_markdown", "errata_markdown",
    "errata_summary", "with_causes", "render_markdown", "summary_line", "to_json", "write_reports",
    "document_closed_form", "left_model", "using_model",
]
