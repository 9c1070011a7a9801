"""Curated mutants of the hand-written C and the templates, judged as an outside audit would.

mutmut mutates Python only; the library's behaviour lives in C (templates/c/ik_search.c and
ade_sincos.c, copied verbatim into ade_arm.c; derive/native/*.c, the extension's shims) and in the
Jinja templates (templates/c/*.j2, templates/urdf, templates/mujoco). Each mutant below is one
plausible bug there: a flipped sign, a wrong constant, a dropped term, a loosened tolerance, a
skipped branch. For each one, in a temporary copy of the checkout (tests/mutation/sandbox.py; the
checkout is never written): apply it, regenerate what the file feeds (derive.emit.generate's
generators: templates/c -> c; templates/urdf -> urdf and ros; templates/mujoco -> mujoco), rebuild
the compiled modules when the C changed, run the tests selected for the file
(tests/mutation/selection.toml) without the staleness tests, record killed / survived, restore.

    .venv/bin/python tests/mutation/curated.py            # every mutant (make mutate)
    .venv/bin/python tests/mutation/curated.py --sample   # the CI sample (tests/test_mutation_sample.py)
    .venv/bin/python tests/mutation/curated.py ik-wrap-sign sc-quadrant-sign   # by id
    .venv/bin/python tests/mutation/curated.py --list

A mutant that fails to regenerate or compile counts as ``build`` (caught, but not by behaviour).
Exit status 0 when every judged mutant was killed by behaviour or is listed in EQUIVALENT, else 1.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from tests.mutation.sandbox import Sandbox, load_selection, stop_on_sigterm, selected_tests  # noqa: E402


@dataclass(frozen=True)
class Mutant:
    """One source mutation: in ``path``, the single occurrence of ``old`` becomes ``new``."""
    id: str
    path: str
    old: str
    new: str
    kind: str  # sign, constant, dropped, tolerance, branch


IKS = "templates/c/ik_search.c"
SC = "templates/c/ade_sincos.c"
ARM = "templates/c/ade_arm.c.j2"
DYN = "templates/c/ade_dynamics.c.j2"
SEN = "templates/c/ade_sensors.c.j2"
TRJ = "templates/c/ade_traj.c.j2"
CTL = "templates/c/ade_ctrl.c.j2"
BAT = "derive/native/batch.c"
URDF = "templates/urdf/ade_arm.urdf.j2"
MJCF = "templates/mujoco/ade_arm.xml.j2"

MUTANTS: tuple[Mutant, ...] = (
    # ---- the IK search (hand-written, in ade_arm.c) ----
    Mutant("ik-wrap-sign", IKS, "const ade_real y = x < lo ? x + ADE_TWO_PI : x - ADE_TWO_PI;",
           "const ade_real y = x < lo ? x - ADE_TWO_PI : x + ADE_TWO_PI;", "sign"),
    Mutant("ik-excess-dropped", IKS, "    if (x < lo) {\n        return lo - x;", "    if (x < lo) {\n        return ADE_R(0.0);",
           "dropped"),
    Mutant("ik-offset-sign", IKS, "const ade_real uy = c1 * c->target[1] - s1 * c->target[0] - k[3];",
           "const ade_real uy = c1 * c->target[1] - s1 * c->target[0] + k[3];", "sign"),
    Mutant("ik-feas-eps", IKS, "#define ADE_IK_FEAS_EPS ADE_R(1e-7)", "#define ADE_IK_FEAS_EPS ADE_R(1e-2)", "tolerance"),
    Mutant("ik-accept-tol", IKS, "#define ADE_IK_ACCEPT_M (ADE_IK_TOL_M - ADE_IK_ERR_ROUND)",
           "#define ADE_IK_ACCEPT_M (ADE_R(10.0) * ADE_IK_TOL_M)", "tolerance"),
    Mutant("ik-dense-skipped", IKS, "if (ik_least(best, ADE_IK_BIG, 0u) < 0) { /* no in-limit point",
           "if (0) { /* no in-limit point", "branch"),
    Mutant("ik-newton-steps", IKS, "#define IK_NEWTON 4 ", "#define IK_NEWTON 1 ", "constant"),
    Mutant("ik-track-no-pull", IKS, "const ade_real d = pull ? c->seed[j] - q[j] : ADE_R(0.0);",
           "const ade_real d = pull > 1 ? c->seed[j] - q[j] : ADE_R(0.0);", "dropped"),
    Mutant("ik-clamp-swap", IKS, "return x < ik_lo[j] ? ik_lo[j] : (x > ik_hi[j] ? ik_hi[j] : x);",
           "return x < ik_lo[j] ? ik_lo[j] : (x > ik_hi[j] ? ik_lo[j] : x);", "constant"),
    Mutant("ik-error-z-dropped", IKS, "return ADE_SQRT(e0 * e0 + e1 * e1 + e2 * e2);", "return ADE_SQRT(e0 * e0 + e1 * e1);",
           "dropped"),
    Mutant("ik-pan-cost-dropped", IKS, "ade_real s = (t1 - c->seed[0]) * (t1 - c->seed[0]);", "ade_real s = ADE_R(0.0);",
           "dropped"),
    Mutant("ik-atan2-quadrant", IKS, "r = x < ADE_R(0.0) ? ADE_PI - r : r;", "r = x < ADE_R(0.0) ? ADE_PI + r : r;", "sign"),
    Mutant("ik-frozen-skipped", IKS, "if ((q[j] <= ik_lo[j] && g < ADE_R(0.0)) || (q[j] >= ik_hi[j] && g > ADE_R(0.0))) {",
           "if (0) {", "branch"),
    # the tracking start's certificate (ik_certify): each check weakened (tests/test_c_ik_certify.py)
    Mutant("ik-cert-theta4-sign", IKS, "w = ADE_R(1.0) - ADE_IK_HALF * d2 * d2;", "w = ADE_R(1.0) + ADE_IK_HALF * d2 * d2;",
           "sign"),
    Mutant("ik-cert-theta3-sign", IKS, "ADE_FABS(a3) <= ADE_R(1.0) - ADE_IK_HALF * ds * ds;",
           "ADE_FABS(a3) <= ADE_R(1.0) + ADE_IK_HALF * ds * ds;", "sign"),
    Mutant("ik-cert-theta3-slope-dropped", IKS, "ds = d2 + d2 * (cross", "ds = d2 + ADE_R(0.0) * (cross", "dropped"),
    Mutant("ik-cert-radius", IKS, "const ade_real d2 = ADE_R(2.0) * ADE_SQRT(c0);", "const ade_real d2 = ADE_SQRT(c0);",
           "constant"),
    Mutant("ik-cert-convex-loosened", IKS, "return ratio == ADE_R(0.0);", "return ratio <= ADE_R(1.0);", "tolerance"),
    # ---- the sine/cosine kernel (hand-written, in ade_arm.c and ade_dynamics.c) ----
    Mutant("sc-coefficient", SC, "#define ADE_SC_S5 ADE_R(0.008333333333333333)    /* +1/5! */",
           "#define ADE_SC_S5 ADE_R(0.00833333)    /* +1/5! */", "constant"),
    Mutant("sc-quadrant-sign", SC, "        out.c = -t;", "        out.c = t;", "sign"),
    Mutant("sc-wrap-lo-dropped", SC, "x = (x - k * ADE_TWO_PI_HI) - k * ADE_TWO_PI_LO;", "x = (x - k * ADE_TWO_PI_HI);",
           "dropped"),
    Mutant("sc-range-loosened", SC, "#define ADE_SC_MAX ADE_R(524288.0)", "#define ADE_SC_MAX ADE_R(1.0e9)", "tolerance"),
    # ---- the kinematics unit's template ----
    Mutant("arm-jac-cross-sign", ARM, "J[4 + i] = zz * dx - zx * dz;", "J[4 + i] = zx * dz - zz * dx;", "sign"),
    Mutant("arm-limits-loosened", ARM, "if (q[i] < lo[i] || q[i] > hi[i]) {", "if (q[i] < lo[i] || q[i] > hi[i] + ADE_R(1e-6)) {",
           "tolerance"),
    Mutant("arm-gravity-mirror-skipped", ARM, "        mirror_q(out); /* tau = s * tau_left(s q) */", "        (void)out;",
           "branch"),
    Mutant("arm-point-axis-band", ARM, "> ADE_LEFT_D2 * ADE_LEFT_D2)) {", "> ADE_R(0.0))) {", "tolerance"),
    Mutant("arm-jtool-linear-sign", ARM, "J[12 + 4 * r + j] = v;", "J[12 + 4 * r + j] = -v;", "sign"),
    Mutant("arm-last-row", ARM, "T[15] = ADE_R(1.0);", "T[15] = ADE_R(0.0);", "constant"),
    # ---- the dynamics unit's template ----
    Mutant("dyn-symmetry-dropped", DYN, "M[{{ 4 * r + c }}] = M[{{ 4 * c + r }}];", "M[{{ 4 * r + c }}] = ADE_R(0.0);",
           "dropped"),
    Mutant("dyn-cholesky-sign", DYN, "d -= M[4 * j + k] * M[4 * j + k];", "d += M[4 * j + k] * M[4 * j + k];", "sign"),
    Mutant("dyn-backsub-sign", DYN, "b[i] -= M[4 * k + i] * b[k];", "b[i] += M[4 * k + i] * b[k];", "sign"),
    Mutant("dyn-forward-bias-sign", DYN, "x[i] = tau[i] - h[i];", "x[i] = tau[i] + h[i];", "sign"),
    Mutant("dyn-mirror-skipped", DYN, "    if (arm == ADE_RIGHT) {\n{% for i in dyn.qneg %}",
           "    if (0) {\n{% for i in dyn.qneg %}", "branch"),
    # ---- the sensors unit's template ----
    Mutant("sen-position-offset-sign", SEN, "tmp[i] = (q[i] - SENSOR_DATA[arm].position_offset[i])",
           "tmp[i] = (q[i] + SENSOR_DATA[arm].position_offset[i])", "sign"),
    Mutant("sen-torque-offset-sign", SEN, "/ SENSOR_DATA[arm].torque_gain[i] + SENSOR_DATA[arm].torque_offset[i];",
           "/ SENSOR_DATA[arm].torque_gain[i] - SENSOR_DATA[arm].torque_offset[i];", "sign"),
    # ---- the trajectory unit's template ----
    Mutant("traj-sync-tol", TRJ, "#define TR_SYNC_TOL ADE_R(1e-9)", "#define TR_SYNC_TOL ADE_R(1e-2)", "tolerance"),
    Mutant("traj-direction-fixed", TRJ, "s = vt >= vdir ? ADE_R(1.0) : ADE_R(-1.0);", "s = ADE_R(1.0);", "branch"),
    Mutant("traj-push-sign", TRJ, "const R tr = (c->L.A - c->a0) / c->L.J;", "const R tr = (c->L.A + c->a0) / c->L.J;",
           "sign"),
    # ---- the controller unit's template ----
    Mutant("ctrl-antiwindup-skipped", CTL, "if (st->fault != (int)ADE_OK || !valid || (flags & ADE_CTRL_F_SATURATED)) {",
           "if (st->fault != (int)ADE_OK || !valid) {", "branch"),
    Mutant("ctrl-damping-sign", CTL, "cfg->kd[i] * (qd_ref[i] - qd[i])", "cfg->kd[i] * (qd[i] - qd_ref[i])", "sign"),
    Mutant("ctrl-gain-constant", CTL, "cfg->kp[i] = ADE_R(3.0) * w * w * scale;", "cfg->kp[i] = ADE_R(2.0) * w * w * scale;",
           "constant"),
    Mutant("ctrl-margin-upper-dropped", CTL,
           "if (q[i] < Q_LO[arm][i] - cfg->sensor_margin_rad || q[i] > Q_HI[arm][i] + cfg->sensor_margin_rad) {",
           "if (q[i] < Q_LO[arm][i] - cfg->sensor_margin_rad) {", "dropped"),
    # ---- the extension's batch shim (hand-written) ----
    Mutant("batch-ik-error-slot", BAT, "q + 4 * i, err + i); } }", "q + 4 * i, err); } }", "constant"),
    Mutant("batch-sim-ref-index", BAT, "r = k < s->nrefs ? k : s->nrefs - 1;", "r = k < s->nrefs ? k : 0;", "constant"),
    # ---- the URDF and MJCF templates ----
    Mutant("urdf-axis-sign", URDF, '<axis xyz="0 0 1"/>', '<axis xyz="0 0 -1"/>', "sign"),
    Mutant("urdf-inertial-rpy", URDF, '<origin xyz="{{ link.inertial.xyz }}" rpy="0 0 0"/>',
           '<origin xyz="{{ link.inertial.xyz }}" rpy="0 0 0.5"/>', "constant"),
    Mutant("urdf-limit-effort-velocity", URDF, 'effort="{{ joint.effort }}" velocity="{{ joint.velocity }}"',
           'effort="{{ joint.velocity }}" velocity="{{ joint.effort }}"', "constant"),
    Mutant("mjcf-axis-sign", MJCF, '<joint type="hinge" axis="0 0 1"', '<joint type="hinge" axis="0 0 -1"', "sign"),
    Mutant("mjcf-gear", MJCF, '<motor gear="1"/>', '<motor gear="-1"/>', "sign"),
    Mutant("mjcf-range-dropped", MJCF, 'range="{{ b.joint.range }}"/>', '/>', "dropped"),
)

#: The CI sample (tests/test_mutation_sample.py): one mutant per kind of source, each quick to judge.
#: (One of each of ik_search.c, ade_sincos.c, ade_arm.c.j2, ade_dynamics.c.j2, the URDF and the MJCF template,
#: chosen among the quickest to kill in the full run: 11 to 40 s each on the loaded 2-core machine.)
SAMPLE = ("ik-clamp-swap", "sc-quadrant-sign", "arm-last-row", "dyn-symmetry-dropped", "urdf-limit-effort-velocity",
          "mjcf-gear")

#: Survivors shown equivalent (docs/testing.md, "Mutation testing", gives each one's reason): id -> reason.
EQUIVALENT: dict[str, str] = {
    "sc-range-loosened": "the fast path up to 1e9 rad stays within the 1e-6 rad that docs/kernels.md states beyond "
                         "2^19 rad (Cody-Waite error about k ulp(pi/2) <= 1.2e-7 there); the promise is unchanged",
    "ik-cert-convex-loosened": "measured, not proved: it certifies in addition only starts whose last Gauss-Newton step "
                               "was more than half the one before after 8 steps; on the weakly convex set of "
                               "tests/test_c_ik_certify.py those have a = 1.5 to 1.7 (more convex than the 1/2 margin, "
                               "the tangential iteration overshooting), every start accepted within 8 steps has a >= 0.8",
    "traj-sync-tol": "double: every synchronised profile the families build already ends within 1e-9 of the duration, "
                     "and the root-search tolerance is min(ftol, TR_SYNC_TOL ...) = ftol; test_traj_c's unsynced "
                     "share (tol 1e-8) stays 0",
}


def by_id(ids: list[str]) -> list[Mutant]:
    known = {m.id: m for m in MUTANTS}
    missing = [i for i in ids if i not in known]
    if missing:
        raise SystemExit(f"curated.py: unknown mutant(s): {', '.join(missing)} (see --list)")
    return [known[i] for i in ids]


def judge_all(mutants: list[Mutant], log=print) -> dict[str, dict]:
    """Judge each mutant in one sandbox; {id: {"status", "seconds", "detail", "path", "kind"}}."""
    selection = load_selection()
    deselect = list(selection["staleness"]["deselect"])
    results: dict[str, dict] = {}
    with Sandbox() as sb:
        for m in mutants:
            out = sb.judge(m.path, m.old, m.new, selected_tests(m.path, selection), deselect)
            results[m.id] = {"status": out.status, "seconds": round(out.seconds, 1), "detail": out.detail,
                             "path": m.path, "kind": m.kind}
            log(f"{out.status:9s} {out.seconds:6.1f} s  {m.id:28s} {m.path}  {out.detail[:110]}")
    return results


def layer_of(path: str) -> str:
    if path.startswith("templates/c/") and path.endswith(".c"):
        return "C, hand-written (templates/c/*.c)"
    if path.startswith("derive/native/"):
        return "C, hand-written (derive/native/*.c)"
    if path.startswith("templates/c/"):
        return "C templates (templates/c/*.j2)"
    return "URDF/MJCF templates"


def summary(results: dict[str, dict]) -> list[str]:
    """Per-layer scores: killed by behaviour / judged (build failures and errors shown apart)."""
    layers: dict[str, list[dict]] = {}
    for r in results.values():
        layers.setdefault(layer_of(r["path"]), []).append(r)
    lines = []
    total = killed = 0
    for name, rs in sorted(layers.items()):
        k = sum(r["status"] == "killed" for r in rs)
        other = sum(r["status"] in ("build", "error") for r in rs)
        total += len(rs)
        killed += k
        lines.append(f"  {name:40s} {k:3d}/{len(rs):<3d} killed by behaviour ({100 * k / len(rs):5.1f} %)"
                     + (f", {other} build/error" if other else ""))
    if total:
        lines.append(f"  {'all curated':40s} {killed:3d}/{total:<3d} killed by behaviour ({100 * killed / total:5.1f} %)")
    return lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ids", nargs="*", help="mutant ids (default: all)")
    ap.add_argument("--sample", action="store_true", help="only the CI sample")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--json", type=Path, help="write the results here")
    args = ap.parse_args(argv)
    stop_on_sigterm()
    if args.list:
        for m in MUTANTS:
            print(f"{m.id:28s} {m.kind:9s} {m.path}{'  [sample]' if m.id in SAMPLE else ''}")
        return 0
    mutants = by_id(list(SAMPLE)) if args.sample else (by_id(args.ids) if args.ids else list(MUTANTS))
    start = time.monotonic()
    results = judge_all(mutants)
    print(f"curated mutants: {len(results)} judged in {time.monotonic() - start:.0f} s")
    for line in summary(results):
        print(line)
    survivors = [i for i, r in results.items() if r["status"] != "killed"]
    unexplained = [i for i in survivors if i not in EQUIVALENT]
    for i in survivors:
        print(f"  not killed: {i} ({results[i]['status']})" + (f": equivalent, {EQUIVALENT[i]}" if i in EQUIVALENT else ""))
    if args.json:
        args.json.write_text(json.dumps(results, indent=1, sort_keys=True) + "\n", encoding="utf-8")
    return 1 if unexplained else 0


if __name__ == "__main__":
    sys.exit(main())
