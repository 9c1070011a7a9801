"""The package as installed: the C library compiled in at install time is the committed generated C and
computes what the NumPy model computes; templates and generated files are found without the checkout.

In the checkout (editable install) these run against the in-place build; the CI wheel step
(.ci/wheel_check) runs them again against a wheel installed outside the checkout, with
ADE_EXPECT_INSTALLED=1, so that they cannot pass by importing the checkout instead.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

import derive
from derive.native import compiled, resources
from derive.native.digest import source_digest

from conftest import random_q

#: The committed generated C of the checkout these tests came from (not of the package under test).
COMMITTED_C = Path(__file__).resolve().parents[1] / "generated" / "c"
PRECISIONS = ("double", "float")
TOL = {"double": 1e-12, "float": 2e-5}


def test_runs_from_expected_place() -> None:
    """Installed (ADE_EXPECT_INSTALLED=1): nothing is read from a checkout. Else: the checkout's files."""
    if os.environ.get("ADE_EXPECT_INSTALLED") == "1":
        assert resources.repo_root() is None, f"derive imported from a checkout: {derive.__file__}"
        assert resources.templates_dir() == resources.PACKAGED / "templates"
    else:
        assert resources.repo_root() == Path(derive.__file__).resolve().parents[1]
        assert resources.generated_dir() == resources.repo_root() / "generated"


@pytest.mark.parametrize("precision", PRECISIONS)
def test_compiled_module_is_the_committed_code(precision: str) -> None:
    """The sha256 compiled into the module equals the committed generated/c's (and the one it reads)."""
    assert compiled.available(precision), f"{compiled.MODULES[precision]} missing: reinstall (pip install -e .)"
    built = compiled.source_sha256(precision)
    assert built == source_digest(COMMITTED_C), (
        "the compiled-in C library is not the committed generated/c: reinstall (pip install -e . / make install)")
    assert built == compiled.current_sha256()
    assert compiled.module(precision).PRECISION == precision


@pytest.mark.parametrize("precision", PRECISIONS)
def test_compiled_module_matches_numpy_model(precision: str, arm: str) -> None:
    """ade_where / ade_jacobian / ade_gravity of the compiled-in library against derive.where /
    jacobian / gravity_torque (NumPy from the SymPy derivation) on random in-limit q."""
    lib = compiled.load(precision)
    q = random_q(arm, 50, seed=11)
    t, st = lib.where(q, arm)
    assert np.all(st == 0)
    np.testing.assert_allclose(t, derive.where(q, arm=arm), atol=TOL[precision], rtol=0)
    j, st = lib.jacobian(q, arm)
    assert np.all(st == 0)
    np.testing.assert_allclose(j, derive.jacobian(q, arm=arm), atol=TOL[precision], rtol=0)
    tau, st = lib.gravity(q, arm, 0.2)
    assert np.all(st == 0)
    np.testing.assert_allclose(tau, derive.gravity_torque(q, arm=arm, payload_kg=0.2),
                               atol=50 * TOL[precision], rtol=0)


def test_compiled_ik_reaches_targets(arm: str) -> None:
    """ade_ik of the compiled-in library on reachable targets: every row OK, the NumPy FK of its answer
    within the C tolerance of the target, and inside the limits."""
    lib = compiled.load("double")
    model = derive.load_model(arm)
    q_true = random_q(arm, 40, seed=5)
    targets = derive.where(q_true, arm=arm)[:, :3, 3]
    seeds = random_q(arm, 40, seed=6)
    q, err, st = lib.ik(targets, seeds, arm)
    assert np.all(st == 0), st
    reached = derive.where(q, arm=arm)[:, :3, 3]
    assert np.max(np.linalg.norm(reached - targets, axis=1)) < 1e-8
    assert np.all((q >= model.q_min) & (q <= model.q_max))


def test_stale_module_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    """Sources changed since the build: load() refuses the module, library() compiles them instead."""
    monkeypatch.setattr(compiled, "current_sha256", lambda: "0" * 64)
    compiled.load.cache_clear()
    try:
        with pytest.raises(RuntimeError, match="reinstall"):
            compiled.load("double")
        if shutil.which(os.environ.get("CC", "cc")) or shutil.which("gcc") or shutil.which("clang"):
            from derive.native.cbridge import CLib

            assert isinstance(compiled.library("double"), CLib)
    finally:
        compiled.load.cache_clear()


def _isolated_resources(site: Path):
    """derive/native/resources.py copied into a fake site-packages and loaded from there."""
    native = site / "derive" / "native"
    native.mkdir(parents=True)
    shutil.copy(Path(resources.__file__), native / "resources.py")
    spec = importlib.util.spec_from_file_location("_resources_copy", native / "resources.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_installed_layout_reads_package_data(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """In site-packages (no pyproject.toml beside derive/), a stray site-packages/templates of another
    distribution is not taken for the checkout; the package's _resources are; `derive all` defaults
    to ./generated of the current directory."""
    site = tmp_path / "site-packages"
    (site / "templates").mkdir(parents=True)
    (site / "generated").mkdir()
    res = _isolated_resources(site)
    assert res.repo_root() is None
    with pytest.raises(FileNotFoundError, match="broken install"):
        res.templates_dir()
    (site / "derive" / "_resources" / "templates").mkdir(parents=True)
    assert res.templates_dir() == site / "derive" / "_resources" / "templates"
    monkeypatch.chdir(tmp_path)
    assert res.default_out() == tmp_path / "generated"


def test_build_products_are_not_resources(tmp_path: Path) -> None:
    root = tmp_path / "generated"
    for rel, product in (("c/ade_arm.c", False), ("c/libade_arm.a", True), ("c/.ade_build_flags", True),
                         ("c/build/x.c", True), ("urdf/ade_left.urdf", False)):
        assert resources.is_build_product(root / rel, root) == product, rel
