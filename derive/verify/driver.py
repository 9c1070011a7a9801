"""Item ids (the verification ids of docs/verification.md, in order, then the extras) and the dispatch from an id to its check.

Each item gets its own random generator, seeded with (SEED, index of the id in ITEM_IDS), so adding
an id at the end changes no other item's numbers.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from derive.verify import document as docmod
from derive.verify import (gravity_items, gravity_tables, ik_items, inertia_items, jacobian_items, kinematics_items,
    mass_items)
from derive.verify import pointing_items, regressor_items, workspace_items
from derive.model.parse import ArmModel
from derive.verify.common import SEED, Doc, using_model

#: The ids of the document items, in the document's order, then the extra items.
SPEC_IDS = (
    "fk.T01", "fk.T12", "fk.T23", "fk.T34", "fk.T24", "fk.T14", "fk.T04.expanded", "fk.T04.compact",
    "fk.T04.zero", "where.T04", "where.rotation", "where.px", "where.py", "where.pz", "jacobian.formula",
    "pointing.solution1", "pointing.solution2", "ik.simplified", "workspace.xmin", "workspace.xmax",
    "gravity.formula", "gravity.table.model", "gravity.table.measured",
)
EXTRA_IDS = ("mass.gripper_block", "mass.finger_frames", "mass.inertia_reference", "regressor.base_parameters",
             "sensors.torque_sign")
ITEM_IDS = SPEC_IDS + EXTRA_IDS

Check = Callable[[str, Doc, np.random.Generator], dict]

#: id -> check(item_id, doc, rng); ids not listed are dispatched by prefix in _check_for.
_BY_ID: dict[str, Check] = {
    "where.T04": lambda i, d, r: kinematics_items.check_where_t04(d, r),
    "where.rotation": lambda i, d, r: kinematics_items.check_where_rotation(d, r),
    "jacobian.formula": lambda i, d, r: jacobian_items.check_jacobian(d, r),
    "ik.simplified": lambda i, d, r: ik_items.check_ik(d, r),
    "gravity.formula": lambda i, d, r: gravity_items.check_gravity_formula(d, r),
    "gravity.table.model": lambda i, d, r: gravity_tables.check_gravity_model_table(d),
    "gravity.table.measured": lambda i, d, r: gravity_tables.check_gravity_measured_table(d),
    "mass.gripper_block": lambda i, d, r: mass_items.check_gripper_block(d),
    "mass.finger_frames": lambda i, d, r: mass_items.check_finger_frames(d),
    "regressor.base_parameters": lambda i, d, r: regressor_items.check_base_parameters(d, r),
    "sensors.torque_sign": lambda i, d, r: regressor_items.check_torque_sign(d),
    "mass.inertia_reference": lambda i, d, r: inertia_items.check_inertia_reference(d),
}
_BY_PREFIX: dict[str, Check] = {
    "fk.": kinematics_items.check_fk,
    "where.p": kinematics_items.check_where_position,
    "pointing.": pointing_items.check_pointing,
    "workspace.": lambda i, d, r: workspace_items.check_workspace(i, d),
}


def _check_for(item_id: str) -> Check:
    if item_id in _BY_ID:
        return _BY_ID[item_id]
    for prefix, fn in _BY_PREFIX.items():
        if item_id.startswith(prefix):
            return fn
    raise ValueError(f"no check implemented for {item_id!r}")


def check(item_id: str, doc: Doc | None = None) -> dict:
    """Verify one item of ``doc`` (default: the transcription file) and return its report item."""
    if item_id not in ITEM_IDS:
        raise ValueError(f"unknown verification item {item_id!r} (known: {', '.join(ITEM_IDS)})")
    doc = docmod.load_document() if doc is None else doc
    rng = np.random.default_rng([SEED, ITEM_IDS.index(item_id)])
    return _check_for(item_id)(item_id, doc, rng)


def verify_all(doc: Doc | None = None, model: ArmModel | None = None) -> list[dict]:
    """All items, in the verification ids of docs/verification.md, in order then the extras, for the
    left-arm ``model`` (default: the shipped model data)."""
    doc = docmod.load_document() if doc is None else doc
    if model is not None:
        with using_model(model):
            return [check(i, doc) for i in ITEM_IDS]
    return [check(i, doc) for i in ITEM_IDS]
