"""pytest plugin of the mutmut runs (``-p tests.mutation.fresh_routes``): what a regeneration would give.

mutmut judges a Python mutant without regenerating generated/ (44 s a mutant). Two things would still
carry the clean code's results into a mutant's test run, and this plugin removes both:

* (with ADE_MUTATION_SYMPY_ROUTE=1, for the layers whose code feeds generated/: derive/symbolic)
  derive.numeric.generated serves the committed generated/python/ade_model.py for the shipped model,
  so a mutant of the SymPy derivation would be compared with the clean derivation's numbers: a
  staleness kill, not a behaviour kill. Here ``generated.function`` returns None, so every caller
  takes the SymPy route, which is what ade_model.py holds after a regeneration (tests/test_generated_python.py
  checks that the two agree).
* mutmut forks each mutant's run from a process that already ran the tests (its stats pass): every
  functools.lru_cache of the package still holds results of the clean code. They are cleared at the
  start of every session, so the mutant's code computes them again.
"""

from __future__ import annotations

import os
import sys


def _clear_package_caches() -> None:
    for name, mod in list(sys.modules.items()):
        if not (name == "derive" or name.startswith("derive.") or ".derive." in name) or mod is None:
            continue
        for value in list(vars(mod).values()):
            clear = getattr(value, "cache_clear", None)
            if callable(clear):
                clear()


def pytest_sessionstart(session) -> None:  # type: ignore[no-untyped-def]
    if os.environ.get("ADE_MUTATION_SYMPY_ROUTE") == "1":
        from derive.numeric import generated

        generated.function = lambda model, name: None  # type: ignore[assignment]
    _clear_package_caches()
