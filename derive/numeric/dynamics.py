"""NumPy evaluation of the rigid-body dynamics (derive.symbolic.dynamics), batched like derive.numeric.api.

q, qd, qdd, tau: shape (4,) or (N, 4) (rad, rad/s, rad/s^2, N*m); payload_kg >= 0, a point mass at the
tool origin. Bad shapes, non-finite values, a negative payload, or a qd, qdd or tau beyond
derive.numeric.inputs.MAX_JOINT_SPEED_RAD_S (1e3 rad/s), MAX_JOINT_ACCELERATION_RAD_S2 (1e6 rad/s^2),
MAX_JOINT_TORQUE_NM (1e4 N*m) in magnitude (where the terms would overflow): ValueError. As in derive.numeric.api,
the shipped model evaluates the committed generated code (no SymPy at call time); another model
compiles its SymPy expressions once.
"""

from __future__ import annotations

import numpy as np

from derive.model.parse import ArmModel
from derive.numeric import generated
from derive.numeric.api import ArrayFn, as_joint_array, compile_with_values
from derive.numeric import inputs
from derive.numeric.inputs import payload as _payload
from derive.symbolic.arms import per_model, resolve

#: short name -> the generated function's name (derive.emit.numpy_code); its vector inputs
_GENERATED = {"id": ("inverse_dynamics", 3), "bias": ("bias", 2), "M": ("mass_matrix", 1)}


@per_model
def _compiled(arm: ArmModel, name: str) -> ArrayFn:
    """f(*columns, payload) -> (N, rows, cols): the generated code for the shipped model, else the SymPy
    expression compiled for ``arm`` (SymPy imported then)."""
    fn_name, vectors = _GENERATED[name]
    fn = generated.function(arm, fn_name)
    if fn is not None:
        def evaluate(*cols: np.ndarray) -> np.ndarray:
            groups = [np.asarray(cols[4 * k:4 * k + 4], dtype=float) for k in range(vectors)]
            entries = fn(*groups, cols[-1], generated.NUMPY)
            n = groups[0].shape[1]
            return np.stack([np.broadcast_to(np.asarray(e, dtype=float), (n,)) for e in entries], axis=-1).reshape(
                (n, *generated.shape(fn_name)))
        return evaluate
    from derive.symbolic import dynamics as dyn
    from derive.symbolic.symbols import PAYLOAD, Q

    sources = {"id": (dyn.inverse_dynamics, Q + dyn.QD + dyn.QDD), "bias": (dyn.bias, Q + dyn.QD), "M": (dyn.mass_matrix, Q)}
    build, args = sources[name]
    return compile_with_values(build(arm), tuple(args) + (PAYLOAD,), dyn.dynamics_values(arm))


#: The bound (magnitude, unit) of each input other than q.
_BOUNDS = {"qd": (inputs.MAX_JOINT_SPEED_RAD_S, "rad/s"), "qdd": (inputs.MAX_JOINT_ACCELERATION_RAD_S2, "rad/s^2"),
           "tau": (inputs.MAX_JOINT_TORQUE_NM, "N*m")}


def _batch(*named: tuple[object, str]) -> tuple[list[np.ndarray], bool]:
    arrays, singles = zip(*(as_joint_array(v, n) for v, n in named))
    for a, (_, n) in zip(arrays, named):
        if n in _BOUNDS:
            inputs.bounded_rows(a, n, *_BOUNDS[n])
    sizes = {a.shape[0] for a in arrays}
    if len(sizes) != 1:
        raise ValueError(f"{', '.join(n for _, n in named)} must have the same number of rows, got {sorted(sizes)}")
    return list(arrays), all(singles)


def inverse_dynamics(q: object, qd: object, qdd: object, arm: str | ArmModel = "left", payload_kg: float = 0.0) -> np.ndarray:
    """tau = M(q) qdd + C(q, qd) qd + g(q) (N*m), shape (4,) or (N, 4)."""
    p = _payload(payload_kg)
    (a, b, c), single = _batch((q, "q"), (qd, "qd"), (qdd, "qdd"))
    out = _compiled(resolve(arm), "id")(*a.T, *b.T, *c.T, p)[..., 0]
    return out[0] if single else out


def bias(q: object, qd: object, arm: str | ArmModel = "left", payload_kg: float = 0.0) -> np.ndarray:
    """h = C(q, qd) qd + g(q) (N*m), shape (4,) or (N, 4)."""
    p = _payload(payload_kg)
    (a, b), single = _batch((q, "q"), (qd, "qd"))
    out = _compiled(resolve(arm), "bias")(*a.T, *b.T, p)[..., 0]
    return out[0] if single else out


def mass_matrix(q: object, arm: str | ArmModel = "left", payload_kg: float = 0.0) -> np.ndarray:
    """M(q) (kg*m^2), shape (4, 4) or (N, 4, 4); symmetric positive definite."""
    p = _payload(payload_kg)
    a, single = as_joint_array(q)
    out = _compiled(resolve(arm), "M")(*a.T, p)
    return out[0] if single else out


def forward_dynamics(q: object, qd: object, tau: object, arm: str | ArmModel = "left", payload_kg: float = 0.0) -> np.ndarray:
    """qdd = M^-1 (tau - h) (rad/s^2), shape (4,) or (N, 4), by Cholesky."""
    (a, b, t), single = _batch((q, "q"), (qd, "qd"), (tau, "tau"))
    m = mass_matrix(a, arm, payload_kg)
    rhs = t - bias(a, b, arm, payload_kg)
    low = np.linalg.cholesky(m)
    y = np.linalg.solve(low, rhs[..., None])
    out = np.linalg.solve(np.swapaxes(low, -1, -2), y)[..., 0]
    return out[0] if single else out
