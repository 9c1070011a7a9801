"""Host-side test vectors for the Cortex-M4F firmware harness, written as a C table (vectors_data.c).

Expected values come from the NumPy/SymPy model (``derive.fk``, ``where``, ``jacobian``,
``gravity_torque``, ``point``), never from the C library under test. Every input is rounded to a
float32-representable double first, so the float and double builds of the library receive exactly the
inputs the expected values were computed for. Deterministic: fixed seed, ``repr`` float formatting.

Usage: ``python tests/firmware/gen_vectors.py OUT_DIR`` writes OUT_DIR/vectors_data.c.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

import derive
from derive.symbolic import kinematics as kin
from derive.numeric import api as numeric

ARMS = ("left", "right")
SEED = 20120521
N_RANDOM_Q = 128  # per arm
N_POINT = 64  # per arm, each with both solutions
N_IK = 64  # per arm
LIMIT_MARGIN_IK = 0.02  # rad: q_true of IK targets stays this far inside the limits
# ade_point's status when the target is within |d2| of the pan axis (no pointing ray exists): set by
# the C contract of the generated library (see generated/c/ade_arm.h).
POINT_NO_SOLUTION = "ADE_E_UNREACHABLE"


def f32(a: object) -> np.ndarray:
    """Round to the nearest float32, returned as float64 (exactly representable in both builds)."""
    return np.asarray(a, dtype=np.float64).astype(np.float32).astype(np.float64)


def limits(arm: str) -> tuple[np.ndarray, np.ndarray]:
    m = derive.load_model(arm)
    return np.array(m.q_min, dtype=float), np.array(m.q_max, dtype=float)


def inside(arm: str, n: int, rng: np.random.Generator, margin: float = 0.0) -> np.ndarray:
    """n random joint vectors uniformly inside the limits (shrunk by margin), float32-representable."""
    lo, hi = limits(arm)
    q = f32(rng.uniform(lo + margin, hi - margin, size=(n, 4)))
    return np.clip(q, f32(lo + margin + 1e-6), f32(hi - margin - 1e-6))


@lru_cache(maxsize=None)
def _o2_fn(arm: str) -> numeric.ArrayFn:
    """Origin of frame 2 in the base frame as a function of q (depends on theta1 only)."""
    return numeric.compile_matrix(kin.base_transforms(arm)[1][:3, 3], tuple(kin.Q), arm)


def frame2_origin(q: np.ndarray, arm: str) -> np.ndarray:
    q = np.atleast_2d(q)
    return _o2_fn(arm)(*q.T)[..., 0]


def reach(q: np.ndarray, arm: str) -> np.ndarray:
    """|tool origin - frame-2 origin| (m) for each row of q."""
    return np.linalg.norm(derive.where(q, arm)[:, :3, 3] - frame2_origin(q, arm), axis=1)


def reach_extremes(arm: str) -> tuple[float, float, float, float]:
    """(theta4 of the most stretched arm, its reach, theta4 of the most folded, its reach), in limits.

    The reach depends on theta4 only (theta1..theta3 move the tool on a sphere about the frame-2
    origin); the maximum is the position-Jacobian singularity at the workspace's outer shell."""
    lo, hi = limits(arm)
    t4 = np.linspace(lo[3], hi[3], 20001)
    q = np.zeros((t4.size, 4))
    q[:, 3] = t4
    r = reach(q, arm)
    i, j = int(np.argmax(r)), int(np.argmin(r))
    return float(t4[i]), float(r[i]), float(t4[j]), float(r[j])


@dataclass
class Tables:
    """Rows of each table, as dicts of Python values (read by the pytest wrapper too)."""

    q: list[dict] = field(default_factory=list)
    point: list[dict] = field(default_factory=list)
    ik: list[dict] = field(default_factory=list)
    limits: list[dict] = field(default_factory=list)
    probe: list[dict] = field(default_factory=list)


def q_inputs(arm: str, rng: np.random.Generator) -> np.ndarray:
    """Random in-limit q, the 16 limit corners, zero, singular (stretched/folded elbow), out-of-limit."""
    lo, hi = limits(arm)
    rows = [inside(arm, N_RANDOM_Q, rng)]
    corners = np.array([[(hi if (k >> i) & 1 else lo)[i] for i in range(4)] for k in range(16)])
    rows.append(f32(corners))
    rows.append(np.zeros((1, 4)))
    t4_max, _, t4_min, _ = reach_extremes(arm)
    for t4 in (t4_max, t4_min):
        s = inside(arm, 4, rng)
        s[:, 3] = t4
        rows.append(f32(s))
    wrap = inside(arm, 4, rng) + 2 * math.pi * np.array([[1, -1, 2, -3]])  # any finite q: FK computes
    rows.append(f32(wrap))
    rows.append(f32(np.array([[lo[0] - 0.5, hi[1] + 0.5, lo[2] - 1.0, hi[3] + 1.0]])))
    return np.vstack(rows)


def add_q(t: Tables, arm: str, rng: np.random.Generator) -> None:
    q = q_inputs(arm, rng)
    payload = f32(rng.choice([0.0, 0.0, 0.1, 0.25, 0.5], size=q.shape[0]))
    fk, wh = derive.fk(q, arm), derive.where(q, arm)
    jb, jt = derive.jacobian(q, arm, "base"), derive.jacobian(q, arm, "tool")
    tau = np.array([derive.gravity_torque(qi, arm, p) for qi, p in zip(q, payload)])
    for i in range(q.shape[0]):
        t.q.append(dict(arm=arm, q=q[i], payload_kg=payload[i], T04=fk[i].ravel(), T=wh[i].ravel(),
                        J=jb[i].ravel(), Jt=jt[i].ravel(), tau=tau[i]))


def point_targets(arm: str, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """(targets with a pointing solution, targets without one), base frame, m."""
    delta = abs(derive.load_model(arm).distances["d2"])
    ang = rng.uniform(-math.pi, math.pi, N_POINT)
    rho = rng.uniform(delta + 0.02, 0.9, N_POINT)
    good = np.stack([rho * np.cos(ang), rho * np.sin(ang), rng.uniform(-0.6, 0.6, N_POINT)], axis=1)
    axes = np.array([[0.3, 0, 0.1], [-0.3, 0, -0.1], [0, 0.3, 0.2], [0, -0.3, -0.2], [0.2, 0.2, 0.0],
                     [delta * 1.001, 0.0, 0.0], [0.0, -delta * 1.001, 0.3], [0.4, -0.1, 0.0]])
    bad = np.array([[0.0, 0.0, 0.3], [0.0, 0.0, 0.0], [delta * 0.5, 0.0, 0.1], [0.0, -delta * 0.9, -0.2]])
    return f32(np.vstack([good, axes])), f32(bad)


def add_point(t: Tables, arm: str, rng: np.random.Generator) -> None:
    good, bad = point_targets(arm, rng)
    for solution in (1, 2):
        pt = derive.point(good, arm, solution)
        for x, a in zip(good, pt):
            t.point.append(dict(arm=arm, target=x, solution=solution, status="ADE_OK", pan_tilt=a))
        for x in bad:
            t.point.append(dict(arm=arm, target=x, solution=solution, status=POINT_NO_SOLUTION,
                                pan_tilt=np.zeros(2)))


def add_ik(t: Tables, arm: str, rng: np.random.Generator) -> None:
    q_true = inside(arm, N_IK, rng, LIMIT_MARGIN_IK)
    seeds = inside(arm, N_IK, rng)
    seeds[: N_IK // 8] = f32(np.clip(q_true[: N_IK // 8] + 0.01, *limits(arm)))  # warm start near it
    lo, hi = limits(arm)
    seeds[-4:] = f32(np.where(np.arange(4) % 2 == 0, lo - 0.3, hi + 0.3))  # seeds outside the limits
    t4_max, r_max, t4_min, r_min = reach_extremes(arm)
    stretched = inside(arm, 4, rng, LIMIT_MARGIN_IK)
    stretched[:, 3] = f32(t4_max)  # on the outer shell: the singular, stretched arm
    q_true = np.vstack([q_true, stretched])
    seeds = np.vstack([seeds, inside(arm, 4, rng)])
    targets = derive.where(q_true, arm)[:, :3, 3]  # kept in double; see fw_ik_vector
    for x, s, qt in zip(targets, seeds, q_true):
        t.ik.append(dict(arm=arm, target=x, seed=s, reachable=1, q_true=qt))
    # Unreachable whatever the limits: farther from the frame-2 origin than the stretched arm, or
    # closer than the folded one.
    q1 = inside(arm, 4, rng)
    o2 = frame2_origin(q1, arm)
    far = o2 + np.array([[1, 0, 0], [0, 1, 0], [0, 0, -1], [0.6, 0.6, 0.5]]) * 1.5 * r_max
    rows = [far] + ([o2 + np.array([[0, 0, 0.3 * r_min]])] if r_min > 1e-3 else [])
    for x, s in zip(np.vstack(rows), np.vstack([q1, q1])):
        t.ik.append(dict(arm=arm, target=f32(x), seed=s, reachable=0, q_true=np.zeros(4)))


def add_limits(t: Tables, arm: str) -> None:
    lo, hi = limits(arm)
    mid = f32((lo + hi) / 2)
    t.limits.append(dict(arm=arm, q=mid, status="ADE_OK"))
    for i in range(4):
        for value, status in ((lo[i], "ADE_OK"), (hi[i], "ADE_OK"),  # the limits themselves (inclusive)
                              (lo[i] - 1e-5, "ADE_E_LIMITS"), (hi[i] + 1e-5, "ADE_E_LIMITS"),
                              (lo[i] - 0.5, "ADE_E_LIMITS"), (hi[i] + 0.5, "ADE_E_LIMITS"),
                              (lo[i] + 1e-5, "ADE_OK"), (hi[i] - 1e-5, "ADE_OK")):
            q = mid.copy()
            q[i] = value  # exact double limit: the float build rounds it like its own constant
            t.limits.append(dict(arm=arm, q=q, status=status))


def build(seed: int = SEED) -> Tables:
    rng = np.random.default_rng(seed)
    t = Tables()
    for arm in ARMS:
        add_q(t, arm, rng)
        add_point(t, arm, rng)
        add_ik(t, arm, rng)
        add_limits(t, arm)
        # |q| past the float (~201 rad) and double (~1.6e6 rad) thresholds of newlib's slow range reduction
        probes = f32(np.array([[300.1, -250.3, 1000.7, 123.4], [-1e4, 2e4, -3e4, 4e4], [1e7, -3e6, 2.5e6, 1e6]]))
        t.probe.extend(dict(arm=arm, q=p) for p in probes)
    return t


def _num(v: object) -> str:
    if isinstance(v, str):
        return v
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return str(int(v))
    x = float(v)
    if not math.isfinite(x):
        raise ValueError(f"non-finite expected value {x!r} in the vector table")
    return repr(x)


def _row(d: dict) -> str:
    parts = []
    for key, v in d.items():
        if key == "arm":
            parts.append("1" if v == "right" else "0")
        elif isinstance(v, np.ndarray):
            parts.append("{" + ", ".join(_num(x) for x in v.ravel()) + "}")
        else:
            parts.append(_num(v))
    return "    {" + ", ".join(parts) + "},"


def render(t: Tables) -> str:
    out = ["/* Generated by tests/firmware/gen_vectors.py from the NumPy/SymPy model. Do not edit. */",
           '#include "ade_arm.h"', '#include "vectors.h"', ""]
    for name, ctype, rows in (("q", "fw_q_vector", t.q), ("point", "fw_point_vector", t.point),
                              ("ik", "fw_ik_vector", t.ik), ("limits", "fw_limits_vector", t.limits),
                              ("probe", "fw_probe_vector", t.probe)):
        out.append(f"const {ctype} fw_{name}_vectors[] = {{")
        out.extend(_row(r) for r in rows)
        out += ["};", f"const unsigned fw_{name}_count = {len(rows)}u;", ""]
    for bound in ("min", "max"):
        rows = [limits(arm)[0 if bound == "min" else 1] for arm in ARMS]
        body = ", ".join("{" + ", ".join(_num(x) for x in r) + "}" for r in rows)
        out.append(f"const double fw_q_{bound}[2][4] = {{{body}}};")
    return "\n".join(out) + "\n"


def write(out_dir: Path, seed: int = SEED) -> tuple[Path, Tables]:
    """Write out_dir/vectors_data.c; returns its path and the tables (for host-side checks)."""
    t = build(seed)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "vectors_data.c"
    text = render(t)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)
    return path, t


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit("usage: gen_vectors.py OUT_DIR")
    p, tables = write(Path(sys.argv[1]))
    print(p, {k: len(v) for k, v in vars(tables).items()})
