"""The generated trajectory unit (ade_traj.c) against Ruckig, the reference: 10^5 random
state-to-state cases in double (rest to rest and any start state; the model's limits and random
per-joint limits), and in float with the model's limits. Asserted (docs/trajectories.md states
the figures of today's run):

* the duration equals Ruckig's time-synchronised duration;
* no sample passes a velocity, acceleration or jerk limit (each segment's extremes, computed);
* each joint ends at its goal, at rest; the segments join continuously;
* every joint finishes at the duration (synchronised), except for a small share of starts that
  move (the joint then reaches its goal earlier and rests there);
* rest to rest, the samples are Ruckig's own (the same profile) in at least 98 % of the cases;
plus the status contract of ade_traj_plan / ade_traj_sample / ade_traj_limits_of.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

import derive
from derive.native import cbridge
from derive.native.clib import traj_fields

from traj_support import limits_array, plan_checks, random_cases, ruckig_durations

pytest.importorskip("ruckig")

OK, E_ARG, E_NONFINITE, E_LIMITS = 0, 1, 2, 3
SENTINEL = 12345.0
#: (class, limits, cases): 10^5 in double
DOUBLE_SETS = [("rest", "model", 20000), ("rest", "random", 30000), ("general", "model", 20000),
               ("general", "random", 30000)]
FLOAT_SETS = [("rest", "model", 20000), ("general", "model", 20000)]
SEEDS = {("rest", "model"): 11, ("rest", "random"): 12, ("general", "model"): 13, ("general", "random"): 14}
#: the issue's budgets (double) and this unit's float figures, with margin over today's run
BUDGET = {"double": {"duration": 1e-4, "limit": 1e-6, "end": 1e-6, "unsynced": {"rest": 0.0, "general": 3e-3}},
          "float": {"duration": 1e-3, "limit": 1e-5, "end": 1e-4, "unsynced": {"rest": 2e-3, "general": 3e-2}}}


@pytest.fixture(scope="module")
def libs() -> dict[str, cbridge.CLib]:
    return {p: cbridge.CLib(p, fill=SENTINEL) for p in ("double", "float")}


def _plan(lib: cbridge.CLib, case: dict[str, np.ndarray]) -> tuple[dict[str, np.ndarray], np.ndarray]:
    tr, st = lib.traj_plan(limits_array(case), case["q0"], case["qd0"], case["qdd0"], case["q_goal"])
    return traj_fields(tr), st


def _unsynced(fields: dict[str, np.ndarray], case: dict[str, np.ndarray], tol: float) -> float:
    """Share of the moving joints whose profile ends before the duration (by more than tol relative)."""
    dur = fields["duration"].astype(float)[:, None]
    early = dur - fields["t"][..., -1].astype(float) > tol * np.maximum(dur, 1.0)
    moving = (np.abs(case["q_goal"] - case["q0"]) + np.abs(case["qd0"]) + np.abs(case["qdd0"])) > 0
    return float((early & moving).sum() / moving.sum())


@pytest.mark.parametrize("precision,kind,limits,n", [("double", *s) for s in DOUBLE_SETS] + [("float", *s) for s in FLOAT_SETS])
def test_against_ruckig(libs, precision: str, kind: str, limits: str, n: int) -> None:
    case = random_cases(n, kind, seed=SEEDS[kind, limits], limits=limits)
    fields, st = _plan(libs[precision], case)
    assert np.all(st == OK), f"{np.count_nonzero(st)} plans failed: {np.bincount(st)}"
    ref = ruckig_durations(case)
    assert np.all(np.isfinite(ref))
    b = BUDGET[precision]
    err = np.abs(fields["duration"].astype(float) - ref)
    assert err.max() <= b["duration"], f"duration differs from Ruckig's by {err.max():.3g} s"
    checks = plan_checks(fields, case)
    for name in ("vel", "acc", "jerk"):
        assert checks[name].max() <= 1.0 + b["limit"], f"{name} beyond its limit by {checks[name].max() - 1:.3g} (relative)"
    assert checks["end"].max() <= b["end"], f"end position off by {checks['end'].max():.3g} rad"
    assert checks["jump"].max() <= 1e3 * b["end"]
    assert checks["finish"].min() >= 0.0  # every joint ends by the duration
    share = _unsynced(fields, case, 1e-8 if precision == "double" else 2e-4)
    assert share <= b["unsynced"][kind], f"{share:.2%} of the moving joints end before the others"


def test_rest_to_rest_samples_are_ruckigs(libs) -> None:
    """Rest to rest, the synchronised profile is (nearly always) Ruckig's own: lower the cruise
    velocity, same jerk and acceleration plateaus. Compared sample by sample."""
    from ruckig import InputParameter, Ruckig, Trajectory

    case = random_cases(300, "rest", seed=5, limits="random")
    lib = libs["double"]
    tr, st = lib.traj_plan(limits_array(case), case["q0"], case["qd0"], case["qdd0"], case["q_goal"])
    assert np.all(st == OK)
    dur = traj_fields(tr)["duration"]
    times = dur[:, None] * np.linspace(0.0, 1.0, 23)[None, :]
    q, qd, qdd, sst = lib.traj_sample(tr, times)
    assert np.all(sst == OK)
    otg, inp, traj = Ruckig(4), InputParameter(4), Trajectory(4)
    worst = np.zeros(len(dur))
    for i in range(len(dur)):
        inp.current_position, inp.target_position = case["q0"][i], case["q_goal"][i]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = case["vel"][i], case["acc"][i], case["jerk"][i]
        otg.calculate(inp, traj)
        for k, t in enumerate(times[i]):
            p, v, a = traj.at_time(float(t))
            worst[i] = max(worst[i], np.abs(q[i, k] - p).max())
    same = np.mean(worst < 1e-9)  # today 298 of 300: elsewhere Ruckig picks another profile of that duration
    assert same >= 0.98, same


def test_sample_follows_the_segments(libs) -> None:
    """ade_traj_sample evaluates the stored segments; before 0 the start, after the end the goal."""
    case = random_cases(200, "general", seed=9, limits="model")
    for precision, lib in libs.items():
        tr, st = lib.traj_plan(limits_array(case), case["q0"], case["qd0"], case["qdd0"], case["q_goal"])
        f = traj_fields(tr)
        dur = f["duration"].astype(float)
        rng = np.random.default_rng(3)
        times = np.concatenate([np.full((len(dur), 1), -1.0), rng.uniform(0, 1, (len(dur), 30)) * dur[:, None],
                                dur[:, None] + 1.0], axis=1)
        q, qd, qdd, sst = lib.traj_sample(tr, times)
        assert np.all(sst == OK)
        tol = 1e-12 if precision == "double" else 2e-5
        assert np.allclose(q[:, 0], case["q0"], atol=tol) and np.allclose(qd[:, 0], case["qd0"], atol=tol * 10)
        assert np.allclose(q[:, -1], case["q_goal"], atol=1e3 * tol) and np.allclose(qd[:, -1], 0, atol=1e3 * tol)
        # independent evaluation of the segment polynomials
        t = f["t"].astype(float)
        for i in range(0, len(dur), 17):
            for jn in range(4):
                for k, tt in enumerate(times[i, 1:-1], start=1):
                    s = min(max(int(np.searchsorted(t[i, jn], tt, side="right")) - 1, 0), 6)
                    dt = min(tt, t[i, jn, -1]) - t[i, jn, s]
                    p0, v0, a0, j0 = (float(f[n][i, jn, s]) for n in "pvaj")
                    assert abs(q[i, k, jn] - (p0 + dt * (v0 + dt * (a0 / 2 + dt * j0 / 6)))) <= 100 * tol


def test_limits_of_the_model(libs) -> None:
    for arm in ("left", "right"):
        m = derive.load_model(arm)
        got = libs["double"].traj_limits_of(arm)
        want = np.array([m.q_min, m.q_max, m.velocity_max, m.acceleration_max, m.jerk_max])
        assert np.array_equal(got, want)


def _one(lib, limits=None, q0=(0.0,) * 4, qd0=(0.0,) * 4, qdd0=(0.0,) * 4, q_goal=(0.5, 0.2, -0.3, 0.4)):
    lim = lib.traj_limits_of("left") if limits is None else limits
    tr, st = lib.traj_plan(lim, np.array([q0]), np.array([qd0]), np.array([qdd0]), np.array([q_goal]))
    return tr, int(st[0])


def test_plan_statuses(libs) -> None:
    for lib in libs.values():
        lim = lib.traj_limits_of("left")
        assert _one(lib)[1] == OK
        for field in range(3, 5):  # a zero (or negative) velocity/acceleration/jerk limit
            for bad in (0.0, -1.0):
                l2 = lim.copy()
                l2[field, 1] = bad
                tr, st = _one(lib, l2)
                assert st == E_ARG and np.all(tr == SENTINEL)
        l2 = lim.copy()
        l2[2, 0] = 0.0
        assert _one(lib, l2)[1] == E_ARG
        l2 = lim.copy()
        l2[0, 2], l2[1, 2] = 1.0, -1.0  # q_min > q_max
        assert _one(lib, l2)[1] == E_ARG
        for v in (np.nan, np.inf):
            l2 = lim.copy()
            l2[4, 3] = v
            assert _one(lib, l2)[1] == E_NONFINITE
            for name in ("q0", "qd0", "qdd0", "q_goal"):
                x = [0.1, 0.1, 0.1, 0.1]
                x[2] = v
                tr, st = _one(lib, **{name: tuple(x)})
                assert st == E_NONFINITE and np.all(tr == SENTINEL)
        # goal outside the joint range, start state beyond the dynamic limits
        assert _one(lib, q_goal=(0.0, 0.0, 0.0, lim[1, 3] + 1e-3))[1] == E_LIMITS
        assert _one(lib, qd0=(lim[2, 0] * 1.01, 0, 0, 0))[1] == E_LIMITS
        assert _one(lib, qdd0=(0, -lim[3, 1] * 1.01, 0, 0))[1] == E_LIMITS
        # within both limits, but the velocity must pass the limit: 1.9 rad/s, accelerating at 10
        assert _one(lib, qd0=(1.9, 0, 0, 0), qdd0=(10.0, 0, 0, 0))[1] == E_LIMITS
        # an overshoot out of the joint range: moving fast towards a goal at the limit
        assert _one(lib, q0=(1.3, 0, 0, 0), qd0=(2.0, 0, 0, 0), q_goal=(lim[1, 0], 0, 0, 0))[1] == E_LIMITS
        # a start outside the range may move back in
        assert _one(lib, q0=(lim[0, 0] - 0.1, 0, 0, 0), q_goal=(0.0, 0, 0, 0))[1] == OK


def test_sample_statuses(libs) -> None:
    for lib in libs.values():
        tr, st = _one(lib)
        for t, want in ((np.nan, E_NONFINITE), (np.inf, E_NONFINITE), (0.3, OK)):
            q, qd, qdd, s = lib.traj_sample(tr, np.array([[t]]))
            assert s[0, 0] == want
            if want != OK:
                assert np.all(q == SENTINEL) and np.all(qd == SENTINEL) and np.all(qdd == SENTINEL)
        bad = tr.copy()
        bad[0, 0] = -1.0
        assert lib.traj_sample(bad, np.array([[0.1]]))[3][0, 0] == E_ARG
        bad = tr.copy()
        bad[0, 20] = np.inf  # a struct not written by ade_traj_plan
        q, qd, qdd, s = lib.traj_sample(bad, np.array([[0.1, 10.0]]))
        assert np.all((s == OK) | (s == E_NONFINITE))
        assert np.all(np.isfinite(q[s == OK]))


def test_no_motion_and_zero_duration(libs) -> None:
    for lib in libs.values():
        tr, st = _one(lib, q_goal=(0.0,) * 4)
        assert st == OK and traj_fields(tr)["duration"][0] == 0.0
        q, qd, qdd, s = lib.traj_sample(tr, np.array([[0.0, 1.0]]))
        assert np.all(s == OK) and np.all(q == 0.0) and np.all(qd == 0.0)


# ---- the fuzzer's findings (tests/fuzz/fuzz_traj.inc, docs/testing.md) ----------------------------------

@pytest.mark.parametrize("precision", ["double", "float"])
@pytest.mark.parametrize("share", [0.9, 0.5, 0.99])
def test_long_cruise_from_a_moving_start_ends_at_the_goal(libs, precision: str, share: float) -> None:
    """Slow joints (1/1024 rad/s: a cruise of 1000 s) starting with an acceleration whose natural velocity
    is `share` of the limit: the acceleration at the end of each ramp used to carry its rounding (one ulp)
    into the cruise, where it integrated for the whole cruise (float: 0.06 rad off the goal, 12 % of the
    velocity limit left at the end; double: 2e-10 rad). Each piece now starts from the acceleration it
    is built to reach; the end is the goal at rest within rounding."""
    lib = libs[precision]
    V, A, J = 2.0**-10, 40.0, 1600.0
    lim = lib.traj_limits_of("left").astype(float)
    lim[2], lim[3], lim[4] = V, A, J
    qdd0 = np.sqrt(share * 2 * V * J) * np.array([[1.0, -1.0, 1.0, -1.0]])
    goal = np.array([[1.0, 0.5, -0.5, 0.25]])
    tr, st = lib.traj_plan(lim, np.zeros((1, 4)), np.zeros((1, 4)), qdd0, goal)
    assert st[0] == OK
    T = traj_fields(tr)["duration"][0]
    q, qd, qdd, s = lib.traj_sample(tr, np.array([[T]]))
    assert s[0, 0] == OK
    tol_q, tol_v = (1e-12, 1e-9) if precision == "double" else (1e-5, 1e-2)
    assert np.abs(q[0, 0] - goal[0]).max() <= tol_q
    assert np.abs(qd[0, 0]).max() <= tol_v * V


@pytest.mark.parametrize("precision", ["double", "float"])
def test_sample_of_a_plan_from_a_huge_start_is_finite(libs, precision: str) -> None:
    """A plan from q0 near the largest finite value (allowed: q0 may lie outside the joint range) is finite
    everywhere; its samples used to give ADE_E_NONFINITE (the sum of the 12 magnitudes that tests them
    at once overflowed)."""
    lib = libs[precision]
    big = float(np.finfo(np.float64 if precision == "double" else np.float32).max)
    lim = lib.traj_limits_of("left")
    for q0 in ([63456.0, big, 0.0, -big / 2], [-big, big, -big, big]):
        tr, st = lib.traj_plan(lim, np.array([q0]), np.zeros((1, 4)), np.zeros((1, 4)), np.array([[0.3, 0.4, 0.5, 0.6]]))
        assert st[0] == OK
        q, qd, qdd, s = lib.traj_sample(tr, np.array([[0.0, 1e-3, 0.5, 1e30]]))
        assert np.all(s == OK) and np.all(np.isfinite(q)) and np.all(np.isfinite(qd)) and np.all(np.isfinite(qdd))
        assert q[0, 0].tolist() == [float(lib.dtype(x)) for x in q0]  # t = 0: the start


@pytest.mark.parametrize("v1", [1e-117, 1e-3])
@pytest.mark.parametrize("precision", ["double", "float"])
def test_a_slow_jerk_with_high_limits_ends_at_the_goal(libs, precision: str, v1: float) -> None:
    """A joint whose jerk is slow (J = 100 / 4096) and whose velocity and acceleration limits are far out
    of reach (V = 8192, A = 5), starting all but at rest: the push's bracket spanned decades (uV ~ V / A)
    and the root search stopped 2e-3 rad short of the goal (double, v0 = 1e-117); the root searches'
    tolerance, scaled from the limits, was larger than the move (float, v0 = 1e-3: 0.67 rad off, ADE_OK).
    The end is the goal at rest within rounding, and the duration that of the same move from rest
    (the start's velocity is negligible)."""
    lib = libs[precision]
    lim = lib.traj_limits_of("left").astype(float)
    lim[2], lim[3], lim[4] = 8192.0, [40960.0, 5.0, 40960.0, 40960.0], [409600.0, 100 / 4096, 409600.0, 409600.0]
    q0 = np.array([[-1.1259698864749166, -np.pi / 2, -np.pi / 2, -0.44652684413890875]])
    goal = np.array([[-1.1259698864749166, -0.9035566663149267, -1.1259698864749166, -0.44652684413890875]])
    qd0 = np.array([[np.pi, v1, 0.0, 0.0]])
    tr, st = lib.traj_plan(lim, q0, qd0, np.zeros((1, 4)), goal)
    rest, st_rest = lib.traj_plan(lim, q0, np.zeros((1, 4)), np.zeros((1, 4)), goal)
    assert st[0] == OK and st_rest[0] == OK
    T, T_rest = traj_fields(tr)["duration"][0], traj_fields(rest)["duration"][0]
    q, qd, qdd, s = lib.traj_sample(tr, np.array([[T]]))
    assert s[0, 0] == OK
    tol_q = 1e-12 if precision == "double" else 1e-5
    assert np.abs(q[0, 0] - goal[0]).max() <= tol_q
    # the start's 1e-3 rad/s shortens the move by about v1 * T / (2 d) of T (the rest move's mean speed)
    assert abs(T - T_rest) <= (0.01 if v1 > 1e-6 else 1e-9 if precision == "double" else 1e-5) * T_rest


@pytest.mark.parametrize("precision", ["double", "float"])
def test_a_subnormal_start_acceleration_samples_as_its_rounded_ramp(libs, precision: str) -> None:
    """At rest but for a subnormal acceleration (49 x the smallest subnormal) on a slow jerk (0.390625 rad/s^3),
    every joint at its goal (the fuzzer's case, float -Os): the stop's ramp lasts about 125 subnormal time
    units. The samples are the exact profile of the stored segments (in rationals), each within one
    subnormal spacing (their rounding there is absolute); so consecutive samples differ by the profile's
    slope times the step plus at most one spacing (the float sample one ulp before the ramp's end is one
    spacing, at its end 0: the harness's continuity bound, relative only, did not allow for it). The ramp is
    the stop from a0: duration a0 / J within one time unit, slope -J, the end at rest."""
    lib = libs[precision]
    u = float(np.finfo(np.float64 if precision == "double" else np.float32).smallest_subnormal)
    a0, J = 49 * u, 0.390625
    lim = lib.traj_limits_of("left").astype(float)
    lim[2], lim[3], lim[4] = [2.0**-10, 2.0**-11, 2.0**-11, 2.0**-11], [5 * 2.0**-10] + [5 * 2.0**-11] * 3, [12800.0, J, 800.0, 0.0244140625]
    q0 = np.array([[-1.0, -1.0, -1.0, -0.75]])
    tr, st = lib.traj_plan(lim, q0, np.zeros((1, 4)), np.array([[0.0, a0, 0.0, 0.0]]), q0)
    assert st[0] == OK
    f = traj_fields(tr)
    t_seg, j_seg, a_seg = (f[k][0, 1].astype(float).tolist() for k in ("t", "j", "a"))
    T = t_seg[-1]
    assert abs(Fraction(T) - Fraction(a0) / Fraction(J)) <= Fraction(u)
    n = round(T / u)
    times = [k * u for k in range(n + 3)]

    def exact(t: float) -> Fraction:
        """The acceleration of the stored segments at t, in rationals (t clamped to the joint's end)."""
        t = min(t, T)
        k = max(i for i in range(7) if t_seg[i] <= t)
        return Fraction(a_seg[k]) + Fraction(j_seg[k]) * (Fraction(t) - Fraction(t_seg[k]))

    q, qd, qdd, s = lib.traj_sample(tr, np.array([times]))
    assert np.all(s == OK)
    a = qdd[0, :, 1].astype(float).tolist()
    assert a[0] == a0 and a[-1] == 0.0 and np.all(qd[0, :, 1] == 0.0) and np.all(q[0] == lib.dtype(q0[0]))
    assert all(abs(Fraction(x) - exact(t)) <= Fraction(u) for x, t in zip(a, times))
    assert all(abs(exact(t1) - exact(t0)) <= Fraction(J) * Fraction(t1 - t0) + Fraction(u) for t0, t1 in zip(times, times[1:]))
    assert all(abs(y - x) <= J * u + u for x, y in zip(a, a[1:]))

