"""Regularised least-squares identification of the base gravity parameters and the torque offsets.

Measurement model, per reading of axis j at pose q_i (docs/identify.md):

    z_ij = torque_sign_j * torque_nm_per_unit_j * raw_ij = (Y_B(q_i) beta)_j + o_j + e_ij

z is the reading in N*m with the holding-torque sign of the model data, beta the base parameters
(derive.symbolic.regressor), o_j = torque_sign_j * scale_j * offset_units_j the axis's torque offset
(N*m) and e_ij independent noise of one common standard deviation sigma (N*m), estimated from the
residual. The prior pulls toward the model (CAD) values: beta ~ N(beta_cad, s^2) with
s = hypot(PRIOR_REL * beta_cad, PRIOR_FLOOR), offsets ~ N(0, OFFSET_PRIOR_NM^2). The estimate is the
posterior mean, its uncertainty the posterior standard deviation; where the data excite a direction
well, both reduce to ordinary least squares.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from derive.model.parse import ArmModel
from derive.numeric.api import compile_matrix
from derive.symbolic.arms import per_model, resolve
from derive.symbolic.regressor import base_parameters, base_values
from derive.symbolic.symbols import Q

PRIOR_REL = 0.5
PRIOR_FLOOR = 0.05          # kg*m (or kg): e.g. a 3 cm COM shift of the 1.76 kg forearm
OFFSET_PRIOR_NM = 5.0       # N*m: a weak prior on each torque offset
RANK_TOL = 1e-9             # relative eigenvalue below which a direction is not excited at all
DEFAULT_SIGMA_NM = 0.05     # N*m, used (with a warning) when the readings leave no residual freedom
OFFSET_NAMES = tuple(f"offset_{j}_nm" for j in range(1, 5))


@per_model
def _regressor_fn(model: ArmModel):  # type: ignore[no-untyped-def]
    return compile_matrix(base_parameters(model).regressor, tuple(Q), model)


def base_regressor(arm: str | ArmModel, q: np.ndarray) -> np.ndarray:
    """Y_B(q) of ``arm`` at poses q (N, 4) rad: (N, 4, r), tau = Y_B beta (N*m)."""
    q = np.atleast_2d(np.asarray(q, float))
    return _regressor_fn(resolve(arm))(*q.T)


def measured_nm(model: ArmModel, raw: np.ndarray) -> np.ndarray:
    """Raw readings in N*m with the model's torque sign, offset NOT removed: sign * scale * raw."""
    return np.asarray(raw, float) * np.array(model.torque_sign) * np.array(model.torque_nm_per_unit)


def model_offsets_nm(model: ArmModel) -> np.ndarray:
    """The model data's torque offsets as N*m in the holding-torque sign: sign * scale * offset_units."""
    return np.array(model.torque_sign) * np.array(model.torque_nm_per_unit) * np.array(model.torque_offset_units)


@dataclass
class Fit:
    """The result of :func:`fit`: x = (beta, offsets) with names, values, prior (CAD) values and
    standard uncertainties; sigma (N*m) and its degrees of freedom; excitation diagnostics."""

    names: tuple[str, ...]
    x: np.ndarray
    x_cad: np.ndarray
    covariance: np.ndarray
    sigma_nm: float
    dof: int
    rank: int
    condition: float
    rms_before: np.ndarray
    rms_after: np.ndarray
    residual_after: np.ndarray
    cells: int
    identifiable: np.ndarray
    warnings: list[str] = field(default_factory=list)

    @property
    def uncertainty(self) -> np.ndarray:
        """Standard uncertainty of every entry of x (posterior standard deviation)."""
        return np.sqrt(np.diag(self.covariance))

    @property
    def n_base(self) -> int:
        return len(self.names) - 4

    @property
    def beta(self) -> np.ndarray:
        return self.x[: self.n_base]

    @property
    def offsets_nm(self) -> np.ndarray:
        return self.x[self.n_base:]


def design(model: ArmModel, q: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows [Y_B(q_i)_j, e_j] of every present cell (i, j), and the cell indices (i, j)."""
    y = base_regressor(model, q)
    cells = np.argwhere(mask)
    a = np.zeros((len(cells), y.shape[2] + 4))
    for k, (i, j) in enumerate(cells):
        a[k, : y.shape[2]] = y[i, j]
        a[k, y.shape[2] + j] = 1.0
    return a, cells


def prior_scale(beta_cad: np.ndarray) -> np.ndarray:
    """Prior standard deviation of (beta, offsets)."""
    return np.concatenate([np.hypot(PRIOR_REL * beta_cad, PRIOR_FLOOR), np.full(4, OFFSET_PRIOR_NM)])


def normalized_condition(a: np.ndarray) -> float:
    """Condition number of ``a`` with unit-norm columns (inf if a column is zero or rank-deficient)."""
    norms = np.linalg.norm(a, axis=0)
    if a.shape[0] < a.shape[1] or np.any(norms == 0):
        return float("inf")
    sv = np.linalg.svd(a / norms, compute_uv=False)
    return float(sv[0] / sv[-1]) if sv[-1] > RANK_TOL * sv[0] else float("inf")


def _direction_text(v: np.ndarray, names: tuple[str, ...], rel: float = 1e-3) -> str:
    """A direction of x (in its own units: kg*m, N*m) as a signed combination, largest entry 1."""
    v = v / np.max(np.abs(v))
    big = np.abs(v) >= rel
    terms = [f"{c:.3g} {n}" for c, n in zip(v[big], np.array(names)[big])]
    return " ".join(t if i == 0 else ("- " + t[1:] if t.startswith("-") else "+ " + t) for i, t in enumerate(terms))


def _per_axis_rms(res: np.ndarray, cells: np.ndarray) -> np.ndarray:
    out = np.full(4, np.nan)
    for j in range(4):
        r = res[cells[:, 1] == j]
        if r.size:
            out[j] = float(np.sqrt(np.mean(r**2)))
    return out


def fit(model: ArmModel, q: np.ndarray, z_nm: np.ndarray) -> Fit:
    """Identify beta and the offsets from readings z (N, 4) N*m (NaN = missing) at poses q (N, 4).

    z uses the model's torque sign (see :func:`measured_nm`). Raises ValueError without readings.
    """
    model = resolve(model)
    mask = ~np.isnan(z_nm)
    if not mask.any():
        raise ValueError("no torque readings to fit")
    a, cells = design(model, q, mask)
    z = z_nm[mask]
    bp = base_parameters(model)
    names = bp.names + OFFSET_NAMES
    beta_cad = base_values(model)
    x0 = np.concatenate([beta_cad, model_offsets_nm(model)])
    s = prior_scale(beta_cad)
    a_s = a * s
    r0 = z - a @ x0
    lam, v = np.linalg.eigh(a_s.T @ a_s)
    excited = lam > RANK_TOL * max(lam.max(), 1e-300)
    rank = int(excited.sum())
    warnings = []
    # sigma from the unregularised minimum-norm least squares on the excited subspace
    u_ls = v[:, excited] @ ((v[:, excited].T @ (a_s.T @ r0)) / lam[excited])
    dof = len(z) - rank
    if dof >= 1:
        sigma = float(np.sqrt(np.sum((r0 - a_s @ u_ls) ** 2) / dof))
    else:
        sigma = DEFAULT_SIGMA_NM
        warnings.append(f"no residual degrees of freedom ({len(z)} readings, rank {rank}): sigma assumed "
                        f"{DEFAULT_SIGMA_NM} N*m, uncertainties are not estimated from the data")
    sigma = max(sigma, 1e-12)
    shrink = 1.0 / (lam + sigma**2)
    u = v @ (shrink * (v.T @ (a_s.T @ r0)))
    cov_u = v @ np.diag(sigma**2 * shrink) @ v.T
    x = x0 + s * u
    for k in np.argsort(lam):
        if not excited[k]:
            warnings.append(f"not excited: the data do not determine the direction {_direction_text(s * v[:, k], names)} "
                            "(kept at the model value along it)")
        elif lam[k] < sigma**2:
            warnings.append(f"weakly excited: the prior toward the model dominates along "
                            f"{_direction_text(s * v[:, k], names)}")
    null = v[:, ~excited]
    identifiable = np.sum(null**2, axis=1) < 1e-12  # x_i is orthogonal to every unexcited direction
    res_after = z - a @ x
    return Fit(names=names, x=x, x_cad=x0, covariance=cov_u * np.outer(s, s), sigma_nm=sigma, dof=dof,
               rank=rank, condition=normalized_condition(a), rms_before=_per_axis_rms(r0, cells),
               rms_after=_per_axis_rms(res_after, cells), residual_after=res_after, cells=len(z),
               identifiable=identifiable, warnings=warnings)


def predict_nm(model: ArmModel, f: Fit, q: np.ndarray) -> np.ndarray:
    """Readings in N*m (model torque sign, fitted offsets included) that ``f`` predicts at q (N, 4)."""
    y = base_regressor(model, q)
    return y @ f.beta + f.offsets_nm
