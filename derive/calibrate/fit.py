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

Numerically: the singular value decomposition of the scaled design (never its normal matrix). A
direction whose squared singular value is below RANK_TOL of the largest is "not excited": the data
are ignored along it, so the estimate keeps the model value there and its uncertainty is the prior's.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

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
    """Rows [Y_B(q_i)_j, e_j] of every present cell (i, j), and the cell indices (i, j), in row-major
    order of the cells (the rows of one pose are consecutive)."""
    y = base_regressor(model, q)
    cells = np.argwhere(mask)
    a = np.zeros((len(cells), y.shape[2] + 4))
    a[:, : y.shape[2]] = y[cells[:, 0], cells[:, 1]]
    a[np.arange(len(cells)), y.shape[2] + cells[:, 1]] = 1.0
    return a, cells


def prior_scale(beta_cad: np.ndarray) -> np.ndarray:
    """Prior standard deviation of (beta, offsets)."""
    return np.concatenate([np.hypot(PRIOR_REL * beta_cad, PRIOR_FLOOR), np.full(4, OFFSET_PRIOR_NM)])


def normalized_condition(a: np.ndarray) -> float:
    """Condition number of ``a`` with unit-norm columns (inf if a column is zero or rank-deficient)."""
    norms = np.linalg.norm(a, axis=0)
    if a.shape[0] < a.shape[1] or np.any(norms == 0):
        return float("inf")
    # the singular values of the small triangular factor R of a = QR are those of a
    sv = np.linalg.svd(np.linalg.qr(a / norms, mode="r"), compute_uv=False)
    return float(sv[0] / sv[-1]) if sv[-1] > RANK_TOL * sv[0] else float("inf")


def _direction_text(v: np.ndarray, names: tuple[str, ...], rel: float = 1e-3) -> str:
    """A direction of x (in its own units: kg*m, N*m) as a signed combination, largest entry +1."""
    v = v / v[np.argmax(np.abs(v))]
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


@dataclass(frozen=True)
class Problem:
    """The scaled least-squares problem of a campaign: design a (rows: present cells, row-major),
    cells (i, j), readings z (N*m), prior mean x0 and prior scale s of x = (beta, offsets), and the
    residual r0 = z - a x0 of the prior mean. In the scaled unknown u = (x - x0) / s the prior is N(0, I)."""

    a: np.ndarray
    cells: np.ndarray
    z: np.ndarray
    x0: np.ndarray
    s: np.ndarray
    names: tuple[str, ...]

    @cached_property
    def a_s(self) -> np.ndarray:
        return self.a * self.s

    @cached_property
    def r0(self) -> np.ndarray:
        return self.z - self.a @ self.x0

    @cached_property
    def decomposition(self) -> "Decomposition":
        """:func:`decompose` of the scaled design (computed once)."""
        return decompose(self.a_s)

    @cached_property
    def condition(self) -> float:
        """:func:`normalized_condition` of the design (computed once)."""
        return normalized_condition(self.a)


def problem(model: ArmModel, q: np.ndarray, z_nm: np.ndarray) -> Problem:
    """The :class:`Problem` of readings z (N, 4) N*m (NaN = missing) at poses q (N, 4) rad."""
    model = resolve(model)
    z_nm = np.asarray(z_nm, float)
    mask = ~np.isnan(z_nm)
    if not mask.any():
        raise ValueError("no torque readings to fit (every cell is empty)")
    if not np.all(np.isfinite(z_nm[mask])):
        raise ValueError("a reading is not finite")
    a, cells = design(model, q, mask)
    beta_cad = base_values(model)
    x0 = np.concatenate([beta_cad, model_offsets_nm(model)])
    return Problem(a, cells, z_nm[mask], x0, prior_scale(beta_cad), base_parameters(model).names + OFFSET_NAMES)


@dataclass(frozen=True)
class Decomposition:
    """The SVD of the scaled design a_s = U diag(sv) V^T, split into the excited directions (sv^2 >
    RANK_TOL sv_max^2: columns ``u``, values ``sv``, directions ``v``) and the others (``v_null``)."""

    u: np.ndarray
    sv: np.ndarray
    v: np.ndarray
    v_null: np.ndarray
    lam_all: np.ndarray  # squared singular values of every direction (0 beyond the number of rows)
    v_all: np.ndarray

    @property
    def rank(self) -> int:
        return len(self.sv)


def decompose(a_s: np.ndarray) -> Decomposition:
    """:class:`Decomposition` of the scaled design ``a_s`` (n, p)."""
    n, p = a_s.shape
    u, sv, vt = np.linalg.svd(a_s, full_matrices=n < p)
    v_all = vt.T
    lam = np.zeros(p)
    lam[: len(sv)] = sv**2
    excited = lam > RANK_TOL * max(lam.max(), 1e-300)
    k = int(excited.sum())  # the singular values are sorted: the excited directions come first
    return Decomposition(u=u[:, :k], sv=sv[:k], v=v_all[:, :k], v_null=v_all[:, k:], lam_all=lam, v_all=v_all)


def estimate_sigma(d: Decomposition, r0: np.ndarray) -> tuple[float, int]:
    """(sigma, dof) from the residual of unregularised least squares on the excited directions;
    sigma is NaN when dof < 1 (no residual freedom)."""
    dof = len(r0) - d.rank
    if dof < 1:
        return float("nan"), dof
    res = r0 - d.u @ (d.u.T @ r0)
    return float(np.sqrt(np.sum(res**2) / dof)), dof


def posterior(d: Decomposition, r0: np.ndarray, sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """(u, cov_u): posterior mean and covariance of the scaled unknown u (prior N(0, I), noise sigma),
    the data ignored along the directions that are not excited (there u = 0 and the variance is 1)."""
    w = d.sv / (d.sv**2 + sigma**2) * (d.u.T @ r0)
    u = d.v @ w
    cov = (d.v * (sigma**2 / (d.sv**2 + sigma**2))) @ d.v.T + d.v_null @ d.v_null.T
    return u, cov


def fit(model: ArmModel, q: np.ndarray, z_nm: np.ndarray, sigma_nm: float | None = None) -> Fit:
    """Identify beta and the offsets from readings z (N, 4) N*m (NaN = missing) at poses q (N, 4).

    z uses the model's torque sign (see :func:`measured_nm`). ``sigma_nm`` fixes the noise level
    instead of estimating it from the residual. Raises ValueError without readings.
    """
    return fit_problem(problem(model, q, z_nm), sigma_nm)


def fit_problem(pb: Problem, sigma_nm: float | None = None, d: Decomposition | None = None,
                condition: float | None = None) -> Fit:
    """:func:`fit` of a :class:`Problem`; ``d`` and ``condition`` (its decomposition and
    normalized_condition(pb.a)) when already computed for the same design."""
    r0, s, names = pb.r0, pb.s, pb.names
    d = pb.decomposition if d is None else d
    warnings = []
    sigma, dof = estimate_sigma(d, r0)
    if sigma_nm is not None:
        sigma = float(sigma_nm)
    elif dof < 1:
        sigma = DEFAULT_SIGMA_NM
        warnings.append(f"no residual degrees of freedom ({len(r0)} readings, rank {d.rank}): sigma assumed "
                        f"{DEFAULT_SIGMA_NM} N*m, uncertainties are not estimated from the data")
    sigma = max(sigma, 1e-12)
    u, cov_u = posterior(d, r0, sigma)
    x = pb.x0 + s * u
    lam = d.lam_all
    for k in np.argsort(lam, kind="stable"):
        if k >= d.rank:
            warnings.append(f"not excited: the data do not determine the direction {_direction_text(s * d.v_all[:, k], names)} "
                            "(kept at the model value along it)")
        elif lam[k] < sigma**2:
            warnings.append(f"weakly excited: the prior toward the model dominates along "
                            f"{_direction_text(s * d.v_all[:, k], names)}")
    identifiable = np.sum(d.v_null**2, axis=1) < 1e-12  # x_i is orthogonal to every unexcited direction
    res_after = pb.z - pb.a @ x
    covariance = cov_u * np.outer(s, s)
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(covariance)) and np.isfinite(sigma)):
        raise ValueError("the fit is not finite (readings or model numbers far outside any physical range)")
    return Fit(names=names, x=x, x_cad=pb.x0, covariance=covariance, sigma_nm=sigma, dof=dof,
               rank=d.rank, condition=pb.condition if condition is None else condition, rms_before=_per_axis_rms(r0, pb.cells),
               rms_after=_per_axis_rms(res_after, pb.cells), residual_after=res_after, cells=len(r0),
               identifiable=identifiable, warnings=warnings)


def predict_nm(model: ArmModel, f: Fit, q: np.ndarray) -> np.ndarray:
    """Readings in N*m (model torque sign, fitted offsets included) that ``f`` predicts at q (N, 4)."""
    y = base_regressor(model, q)
    return y @ f.beta + f.offsets_nm
