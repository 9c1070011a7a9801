"""A fixed sample of the curated mutants (tests/mutation/curated.py SAMPLE) must each be killed.

Each mutant is applied in a temporary copy of the checkout, generated/ regenerated and the compiled
modules rebuilt there, and its selected tests (tests/mutation/selection.toml, staleness tests
deselected) run on it: one of them must fail. So a test weakened until it no longer sees a clamp to the
wrong limit in the IK search, a sign in the sine kernel, a wrong homogeneous row, a dropped symmetry
of the mass matrix, swapped URDF limits or a reversed MJCF motor fails here at once. The checkout is never written. `make mutate` runs every curated
mutant and mutmut (docs/testing.md, "Mutation testing").
"""

from __future__ import annotations

import pytest

from tests.mutation.curated import SAMPLE, by_id
from tests.mutation.sandbox import Sandbox, load_selection, selected_tests

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("mutant", by_id(list(SAMPLE)), ids=lambda m: m.id)
def test_sampled_mutant_is_killed_by_behaviour(mutant) -> None:
    selection = load_selection()
    with Sandbox() as sb:
        out = sb.judge(mutant.path, mutant.old, mutant.new, selected_tests(mutant.path, selection),
                       list(selection["staleness"]["deselect"]))
        assert out.status == "killed", f"{mutant.id} in {mutant.path}: {out.status} ({out.detail})"
        # the copy is back to the checkout's state: the mutant left nothing behind
        assert (sb.work / mutant.path).read_bytes() == (sb.pristine / mutant.path).read_bytes()
