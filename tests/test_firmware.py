"""The generated C library on a Cortex-M4F: bare-metal firmware under QEMU (mps2-an386), semihosting.

tests/firmware/gen_vectors.py builds the test vectors from the NumPy/SymPy model (random in-limit q,
limit corners, stretched/folded elbow, q beyond +-2 pi, pointing and IK targets, unreachable targets,
exact and just-outside limits); the firmware (tests/firmware/main.c) runs every public function on
every vector in float (-DADE_SINGLE_PRECISION, FPv4-SP hardware float) and double (software double),
at -Os and -O2, and exits non-zero on any mismatch. Here: that exit status, that every vector ran,
an independent host re-check of the IK outputs with derive.where, float-vs-double accuracy, and the
measured stack (libm included) against the budget.
Report with figures: `.venv/bin/python tests/firmware/fwbuild.py run`.
"""

from __future__ import annotations

import pickle
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "firmware"))
import fwtest  # noqa: E402
from fwtest import fwbuild, require_library, require_toolchain  # noqa: E402

BUILDS = [(p, o) for p in fwbuild.PRECISIONS for o in fwbuild.OPTS]
IDS = [f"{p}{o}" for p, o in BUILDS]
STATUS_OK, STATUS_UNREACHABLE = 0, 4  # ade_status values (enum order of ade_arm.h)
# How closely the reported *pos_err_m must equal |where(q_out) - target| recomputed in double on the
# host (m). The position bound itself is the header's ADE_IK_TOL_M, as printed by the firmware.
IK_ERR_AGREE = {"float": 2e-6, "double": 1e-12}


@pytest.fixture(scope="module")
def firmware(tmp_path_factory: pytest.TempPathFactory):
    """(vector tables, {build: FirmwareRun}, [LibBuild]) for the four builds."""
    require_toolchain()
    require_library()
    import gen_vectors

    with fwtest.shared_dir(tmp_path_factory, "ade-firmware") as out:
        cache = out / "result.pickle"
        if cache.exists():  # built by another xdist worker in this session
            return pickle.loads(cache.read_bytes())
        vectors_c, tables = gen_vectors.write(out / "vectors")
        harness = fwbuild.harness_objects(out, vectors_c)
        runs, libs = {}, []
        for p, o in BUILDS:
            libs.append(fwbuild.compile_library(out, p, o))
            runs[(p, o)] = fwbuild.run_firmware(out, libs[-1], harness)
        cache.write_bytes(pickle.dumps((tables, runs, libs)))
        return tables, runs, libs


def _diagnostics(run: fwbuild.FirmwareRun) -> str:
    lines = [ln for ln in run.output.splitlines() if not ln.startswith("IKQ ")]
    return "\n".join(lines[-60:])


@pytest.mark.parametrize("build", BUILDS, ids=IDS)
def test_firmware_passes_under_qemu(firmware, build) -> None:
    _, runs, _ = firmware
    r = runs[build]
    assert r.returncode == 0 and r.summary.get("failures") == "0", (
        f"{build}: exit status {r.returncode}\n{_diagnostics(r)}")
    assert r.summary.get("precision") == build[0]


@pytest.mark.parametrize("build", BUILDS, ids=IDS)
def test_every_vector_ran(firmware, build) -> None:
    """A harness that skipped vectors would pass vacuously: the counts must match the tables."""
    tables, runs, _ = firmware
    c = runs[build].checks
    n_q = len(tables.q)
    assert [c[k]["n"] for k in ("fk", "where", "jacobian", "jacobian_tool", "gravity")] == [n_q] * 5
    assert c["point"]["n"] == len(tables.point)
    assert c["ik"]["n"] + c["ik_unreachable"]["n"] == len(tables.ik)
    assert c["ik_unreachable"]["n"] == sum(1 for v in tables.ik if not v["reachable"]) > 0
    assert c["check_limits"]["n"] == len(tables.limits)
    assert c["errors"]["n"] > 100 and c["probe_finite"]["n"] == 6 * len(tables.probe)
    assert set(runs[build].stack) == set(fwbuild.PUBLIC)


def _limits32(arm: str, precision: str) -> tuple[np.ndarray, np.ndarray]:
    import gen_vectors

    lo, hi = gen_vectors.limits(arm)
    return (gen_vectors.f32(lo), gen_vectors.f32(hi)) if precision == "float" else (lo, hi)


@pytest.mark.parametrize("build", BUILDS, ids=IDS)
def test_ik_outputs_recomputed_on_host(firmware, build) -> None:
    """The q_out printed by the MCU, put through derive.where on the host (an independent route)."""
    import derive
    import gen_vectors

    tables, runs, _ = firmware
    precision = build[0]
    ikq = runs[build].ikq
    ik_tol = runs[build].checks["ik"]["tol"]
    assert 0 < ik_tol <= (2e-5 if precision == "float" else 1e-9)
    assert len(ikq) == len(tables.ik)
    for i, v in enumerate(tables.ik):
        status, q, err = ikq[i]
        if precision == "float":  # printed with %.9g: round back to the float the MCU computed
            q, err = gen_vectors.f32(q), float(gen_vectors.f32(err))
        lo, hi = _limits32(v["arm"], precision)
        assert np.all((lo <= q) & (q <= hi)), f"#{i}: q_out {q} outside the limits"
        d = float(np.linalg.norm(derive.where(np.array(q), v["arm"])[:3, 3] - v["target"]))
        assert abs(d - err) <= IK_ERR_AGREE[precision], f"#{i}: reported pos_err {err}, host distance {d}"
        if v["reachable"]:
            assert status == STATUS_OK and d <= ik_tol, f"#{i}: status {status}, distance {d} m"
        else:
            assert status == STATUS_UNREACHABLE, f"#{i}: unreachable target gave status {status}"
            _, r_max, _, r_min = gen_vectors.reach_extremes(v["arm"])
            pan = np.linspace(-np.pi, np.pi, 721)
            o2 = gen_vectors.frame2_origin(np.stack([pan] + [np.zeros_like(pan)] * 3, axis=1), v["arm"])
            dist = np.linalg.norm(o2 - v["target"], axis=1)
            bound = max(dist.min() - r_max, r_min - dist.max(), 0.0)
            seed_d = float(np.linalg.norm(derive.where(np.array(v["seed"]), v["arm"])[:3, 3] - v["target"]))
            assert bound - 1e-6 <= err <= seed_d + 1e-6, f"#{i}: pos_err {err} not in [{bound}, {seed_d}]"


@pytest.mark.parametrize("opt", fwbuild.OPTS)
def test_float_and_double_builds_differ_as_expected(firmware, opt) -> None:
    """The precision switch really switches on the MCU: the double build is >= 1000x closer to the
    model than the float build on every kinematic check, and the float build's error is that of
    single precision (above 1e-9), not of a build that silently computed in double."""
    _, runs, _ = firmware
    f, d = runs[("float", opt)].checks, runs[("double", opt)].checks
    for name in ("fk", "where", "jacobian", "jacobian_tool", "gravity", "point"):
        assert f[name]["maxerr"] > 1e-9, f"{name}: float error {f[name]['maxerr']} is not single precision"
        assert d[name]["maxerr"] * 1000 <= f[name]["maxerr"], (name, d[name]["maxerr"], f[name]["maxerr"])


def test_report(firmware) -> None:
    """Prints the size/stack/accuracy tables and QEMU times (see them with `pytest -rP -k test_report`)."""
    _, runs, libs = firmware
    by_key = {f"{p}{o}": r for (p, o), r in runs.items()}
    text = "\n\n".join([fwbuild.budget_table(libs, by_key), fwbuild.stack_table(libs, by_key),
                         fwbuild.error_table(by_key),
                         "QEMU wall time: " + ", ".join(f"{k} {r.seconds:.2f} s" for k, r in by_key.items())])
    print(text)
    assert all(f"| {p} {o} |" in text for p, o in BUILDS)


@pytest.mark.parametrize("kind", ["in_range", "any_finite_q"])
@pytest.mark.parametrize("opt", fwbuild.OPTS)
def test_measured_stack_budget_float(firmware, opt, kind) -> None:
    """Stack measured by painting on the MCU, libm and runtime included, net of the harness: the
    deepest public call of the float build <= 512 B, on the in-range vectors and with the probes at
    |q| of 300 to 1e7 rad (which take newlib's slow argument reduction in sinf/cosf)."""
    _, runs, _ = firmware
    r = runs[("float", opt)]
    stack = r.stack_range if kind == "in_range" else r.stack
    worst = max(stack, key=stack.get)
    assert stack[worst] <= fwbuild.STACK_BUDGET, (
        f"float {opt}, {kind}: {worst} uses {stack[worst]} B > {fwbuild.STACK_BUDGET} B (all: {stack})")


# ---- the README's integration routes: CMake add_subdirectory, and the plain Makefile -----------------

def _require(tool: str) -> None:
    import os
    import shutil

    if shutil.which(tool) is None:
        message = f"{tool} is not installed (apt-get install {tool})"
        if os.environ.get("CI", "").strip().lower() == "true":
            pytest.fail("CI=true: " + message, pytrace=False)
        pytest.skip(message)


def test_readme_example_via_cmake_add_subdirectory(tmp_path) -> None:
    """tests/firmware/CMakeLists.txt does add_subdirectory(generated/c) with an arm-none-eabi toolchain
    file, in float; the README's gravity-compensation example runs on the MCU and its torques match
    derive.gravity_torque at the same joint angles."""
    import subprocess

    import derive

    require_toolchain()
    require_library()
    _require("cmake")
    here = fwbuild.HERE
    cfg = ["cmake", "-S", str(here), "-B", str(tmp_path), f"-DCMAKE_TOOLCHAIN_FILE={here / 'arm-none-eabi.cmake'}",
           "-DADE_SINGLE_PRECISION=ON", "-DCMAKE_BUILD_TYPE=MinSizeRel", f"-DADE_C_DIR={fwbuild.LIB_DIR}"]
    for cmd in (cfg, ["cmake", "--build", str(tmp_path)]):
        p = subprocess.run(cmd, capture_output=True, text=True)
        hint = ("\nHINT: a libm of the wrong multilib was linked by full path (find_library in "
                "generated/c/CMakeLists.txt?); link `m` by name so the compiler driver picks it"
                if "VFP register arguments" in p.stdout + p.stderr else "")
        assert p.returncode == 0, f"{' '.join(cmd)}\n{p.stdout[-2000:]}{p.stderr[-2000:]}{hint}"
    rc, text, _ = fwbuild.run_qemu(tmp_path / "example_gravity.elf")
    assert rc == 0 and "0 failed steps" in text, text
    taus = [[float(x) for x in ln.split()[2:6]] for ln in text.splitlines() if ln.startswith("tau =")]
    assert len(taus) == 5
    for tick, tau in enumerate(taus):
        s = 0.01 * tick
        q = [0.2 + s, 0.5 + s, -0.3, 0.8 - s]
        assert np.allclose(tau, derive.gravity_torque(q, "left", 0.2), rtol=0, atol=1e-4), (tick, tau)


def test_generated_makefile_cross_compiles(tmp_path) -> None:
    """The generated plain Makefile, as the README tells a firmware engineer to call it (in a copy)."""
    import shutil
    import subprocess

    require_toolchain()
    require_library()
    _require("make")
    d = tmp_path / "c"
    shutil.copytree(fwbuild.LIB_DIR, d)
    cflags = " ".join(["-Os", *fwbuild.CPU])
    p = subprocess.run(["make", "-C", str(d), "CC=" + fwbuild.CC, "AR=arm-none-eabi-ar", "SINGLE=1",
                        "CFLAGS=" + cflags], capture_output=True, text=True)
    assert p.returncode == 0, p.stdout + p.stderr
    members = subprocess.run(["arm-none-eabi-ar", "t", str(d / "libade_arm.a")], capture_output=True, text=True)
    units = sorted(c.with_suffix(".o").name for c in d.glob("ade_*.c"))
    assert sorted(members.stdout.split()) == units  # every unit of the library, nothing else
    for obj in units:
        undefined = fwbuild._undefined(d / obj)
        assert "sin" not in undefined and "cos" not in undefined and "sqrt" not in undefined, (obj, undefined)
    assert "sinf" in fwbuild._undefined(d / "ade_arm.o")
