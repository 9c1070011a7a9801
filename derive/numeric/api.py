"""NumPy evaluation of the symbolic model, vectorised over a batch of joint vectors.

Two routes to the same expressions, never re-typed. For the shipped model (an arm name, or a model
equal to the shipped one) the committed generated code is evaluated (generated/python/ade_model.py,
written by ``derive all`` from the SymPy expressions, derive.numeric.generated): no SymPy import and no
derivation at call time. For any other model (another file, a recalibrated copy) each function is
compiled once per model from the SymPy expressions (common subexpressions eliminated, model numbers
substituted), SymPy being imported then.
q: shape (4,) or (N, 4), radians, document DH convention. Bad input (wrong shape, non-finite, complex,
text, ...): ValueError, checked by :mod:`derive.numeric.inputs`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import numpy as np

from derive.model.parse import ArmModel
from derive.numeric import generated, inputs
from derive.symbolic.arms import per_model, resolve

if TYPE_CHECKING:
    import sympy as sp

ArrayFn = Callable[..., np.ndarray]


def compile_matrix(expr: sp.Matrix, args: tuple[sp.Symbol, ...], arm: str | ArmModel) -> ArrayFn:
    """Compile ``expr`` (model numbers of ``arm`` substituted) to f(*arrays) -> (N, rows, cols)."""
    from derive.symbolic.symbols import parameter_values

    return compile_with_values(expr, args, parameter_values(resolve(arm)))


def compile_with_values(expr: sp.Matrix, args: tuple[sp.Symbol, ...], values: dict) -> ArrayFn:
    """Compile ``expr`` with the numbers ``values`` ({symbol: float}) substituted to
    f(*arrays) -> (N, rows, cols), broadcasting the argument arrays."""
    import sympy as sp

    flat = [e.xreplace(values) for e in expr]
    f = sp.lambdify(args, flat, modules="numpy", cse=True)
    shape = expr.shape

    def evaluate(*arrays: np.ndarray) -> np.ndarray:
        n = np.broadcast(*arrays).shape
        cols = [np.broadcast_to(np.asarray(v, dtype=float), n) for v in f(*arrays)]
        return np.stack(cols, axis=-1).reshape(n + shape)

    return evaluate


def _source(arm: ArmModel, name: str) -> sp.Matrix:
    """The SymPy expression of ``name`` for ``arm`` (the derivation; SymPy route only)."""
    import sympy as sp

    from derive.symbolic import gravity as grav
    from derive.symbolic import kinematics as kin
    from derive.symbolic import pointing as pnt

    if name.startswith("point"):
        return sp.Matrix(pnt.pointing(arm)[int(name[-1])])
    return {"fk": kin.fk, "where": kin.where, "jacobian_base": kin.jacobian_base,
            "jacobian_tool": kin.jacobian_tool, "gravity": grav.gravity_torque}[name](arm)


@per_model
def _compiled(arm: ArmModel, name: str) -> ArrayFn:
    """f(*columns) -> (N, rows, cols) for ``name``: the generated code for the shipped model, else the
    SymPy expression compiled for ``arm``."""
    fn = generated.function(arm, name)
    if fn is not None:
        k = 3 if name.startswith("point") else 4  # input coordinates; a payload (gravity) follows
        return lambda *cols: generated.evaluate(fn, name, np.asarray(cols[:k], dtype=float), *cols[k:])
    from derive.symbolic.pointing import TARGET
    from derive.symbolic.symbols import PAYLOAD, Q

    args = TARGET if name.startswith("point") else tuple(Q) + ((PAYLOAD,) if name == "gravity" else ())
    return compile_matrix(_source(arm, name), args, arm)


def as_joint_array(q: object, name: str = "q") -> tuple[np.ndarray, bool]:
    """Validate q: returns (array of shape (N, 4), whether the input was a single (4,) vector)."""
    return inputs.batch(q, 4, name)


def _evaluate(name: str, q: object, arm: str | ArmModel, *extra: float) -> np.ndarray:
    model = resolve(arm)
    a, single = as_joint_array(q)
    out = _compiled(model, name)(*a.T, *extra)
    return out[0] if single else out


def fk(q: object, arm: str = "left") -> np.ndarray:
    """0_4T: frame 4 in the base frame, (4, 4) or (N, 4, 4); metres."""
    return _evaluate("fk", q, arm)


def where(q: object, arm: str = "left", station: np.ndarray | None = None) -> np.ndarray:
    """Craig's WHERE: the tool frame in the station frame (default: station = base), (4, 4) or (N, 4, 4).
    station: the station frame in the base frame, a rigid (4, 4) transform (m), else ValueError."""
    t = _evaluate("where", q, arm)
    if station is None:
        return t
    s = inputs.rigid_transform(station, "station")
    inv = np.eye(4)
    inv[:3, :3] = s[:3, :3].T
    inv[:3, 3] = -s[:3, :3].T @ s[:3, 3]
    return inv @ t


def jacobian(q: object, arm: str = "left", frame: str = "base") -> np.ndarray:
    """6x4 Jacobian of the tool origin. frame="base": rows (vx, vy, vz, wx, wy, wz) in the base frame;
    frame="tool": the document's form, rows (wx, wy, wz, vx, vy, vz) in the tool frame. m/s and rad/s per rad/s."""
    if frame not in ("base", "tool"):
        raise ValueError(f"frame must be 'base' or 'tool', got {frame!r}")
    return _evaluate("jacobian_" + frame, q, arm)


def gravity_torque(q: object, arm: str = "left", payload_kg: float = 0.0) -> np.ndarray:
    """Holding torque tau = dV/dq (N*m), (4,) or (N, 4), with a point payload (kg) at the tool origin,
    0 <= payload_kg <= inputs.MAX_PAYLOAD_KG. The document's M_i (torque applied by gravity) is -tau."""
    p = inputs.payload(payload_kg)
    return _evaluate("gravity", q, arm, p)[..., 0]


def _compiled_pointing(arm: str | ArmModel, solution: int) -> ArrayFn:
    """f(x, y, z) -> (N, 2, 1) pan/tilt of pointing ``solution`` (1 or 2), as :func:`_compiled` gives it."""
    return _compiled(arm, f"point{solution}")


def as_target_array(target: object, name: str = "target_xyz") -> tuple[np.ndarray, bool]:
    """Validate a target: returns (array (N, 3), whether the input was a single (3,) point)."""
    return inputs.batch(target, 3, name)


def point(target_xyz: object, arm: str = "left", solution: int = 1) -> np.ndarray:
    """(pan, tilt) in rad that aim the frame-2 y axis at the target (base frame, m). Shape (2,) or (N, 2).
    Raises ValueError for a target within |d2| of the pan axis (no pointing solution exists) or with a
    coordinate beyond inputs.MAX_TARGET_M."""
    arm = resolve(arm)
    solution = inputs.choice(solution, "solution", (1, 2))
    a, single = as_target_array(target_xyz)
    inputs.bounded_targets(a, "target_xyz")
    delta = abs(arm.distances["d2"])
    rho = np.hypot(a[:, 0], a[:, 1])
    if np.any(rho <= delta):
        raise ValueError(f"target within {delta} m of the pan axis: the y_2 axis cannot point at it")
    out = _compiled(arm, f"point{solution}")(*a.T)[..., 0]
    return out[0] if single else out
