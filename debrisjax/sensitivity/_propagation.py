"""Linear uncertainty propagation C = J Sigma J^T of a [dispersion], and its Monte Carlo check.

J is the Jacobian of the metrics at the dispersion's mean input, Sigma the input covariance
(`Dispersion.covariance`). The linearisation holds while the metrics are close to linear over
the spread of the inputs: `compare_monte_carlo` measures how close.
"""

import statistics
from collections.abc import Sequence

import equinox as eqx
import numpy as np

from .._status import Status
from ..montecarlo import DEFAULT_LANES, ChunkSolver, draw_samples
from ..scenario import parameters
from ._jacobian import jacobian

PROPAGATED_METRICS = ("impact_x", "impact_time", "impact_speed")
"""Metrics of `linear_covariance` by default: the impact point, time and speed."""

MONTE_CARLO_COLUMNS = {
    "impact_x": lambda out, x0: out["impact_x"],
    "impact_range": lambda out, x0: out["impact_x"] - x0,
    "impact_time": lambda out, x0: out["impact_time"],
    "impact_speed": lambda out, x0: out["impact_speed"],
    "impact_flight_path_angle": lambda out, x0: out["impact_flight_path_angle"],
    "apogee": lambda out, x0: out["apogee"],
    "turns": lambda out, x0: out["alpha_change"] / (2.0 * np.pi),
}
"""Metric -> its samples from the Monte Carlo outputs (`montecarlo.OUTPUTS`) and x0."""


class LinearPropagation(eqx.Module):
    """The linearised distribution of m metrics over n dispersed parameters.

    `mean_input` (n,) [SI] and `input_covariance` (n, n) of the dispersion, `value` (m,) the
    metrics at the mean input, `jacobian` (m, n) there [SI per SI], `covariance` (m, m) =
    J Sigma J^T [SI^2], `status` of the fall at the mean input."""

    metrics: tuple[str, ...] = eqx.field(static=True)
    parameters: tuple[str, ...] = eqx.field(static=True)
    mean_input: np.ndarray
    input_covariance: np.ndarray
    value: np.ndarray
    jacobian: np.ndarray
    covariance: np.ndarray
    status: int


class MonteCarloComparison(eqx.Module):
    """Monte Carlo covariance of the metrics against a `LinearPropagation`.

    `samples`: falls that reached the ground (of `requested`); `mean` (m,), `covariance`
    (m, m) their sample mean and covariance; `covariance_stderr` (m, m) the sampling error of
    each covariance entry (standard deviation of the products of deviations / sqrt(N));
    `ratio` (m, m) = Monte Carlo / linear covariance and `ratio_stderr` its sampling error;
    `variance_interval` (2,): the `level` interval of a variance ratio when the metrics are
    Gaussian with the linear variances, chi^2_{N-1} quantiles / (N - 1) (Wilson-Hilferty);
    `within` (m,): whether each variance ratio lies in it."""

    metrics: tuple[str, ...] = eqx.field(static=True)
    requested: int
    samples: int
    mean: np.ndarray
    covariance: np.ndarray
    covariance_stderr: np.ndarray
    ratio: np.ndarray
    ratio_stderr: np.ndarray
    level: float
    variance_interval: np.ndarray
    within: np.ndarray


def _dispersion_of(scenario, dispersion):
    dispersion = scenario.dispersion if dispersion is None else dispersion
    if dispersion.empty():
        raise ValueError(
            f"{scenario.name}: nothing is dispersed; add a [dispersion] table to the config "
            '(e.g. "body.aero.CD0" = { dist = "normal", std = 0.05 })'
        )
    return dispersion


def linear_covariance(
    scenario,
    metrics: Sequence[str] = PROPAGATED_METRICS,
    *,
    dispersion=None,
    mode: str = "auto",
) -> LinearPropagation:
    """J Sigma J^T of `metrics` over the dispersed parameters of `dispersion` (default
    `scenario.dispersion`), with J at the dispersion's mean input (`jacobian`, `mode`)."""
    dispersion = _dispersion_of(scenario, dispersion)
    names = dispersion.names
    mean = {name: float(v) for name, v in dispersion.mean().items()}
    s = jacobian(scenario, names, metrics, values=mean, mode=mode)
    sigma = np.asarray(dispersion.covariance())
    return LinearPropagation(
        metrics=s.metrics,
        parameters=names,
        mean_input=np.array([mean[name] for name in names]),
        input_covariance=sigma,
        value=s.value,
        jacobian=s.jacobian,
        covariance=s.jacobian @ sigma @ s.jacobian.T,
        status=int(s.status),
    )


def chi2_interval(dof: int, level: float) -> np.ndarray:
    """The central `level` interval (2,) of chi^2_dof / dof (Wilson-Hilferty approximation;
    relative error below 1e-3 for dof >= 100 and level <= 0.99, 3e-6 for dof = 2000)."""
    if not 0 < level < 1:
        raise ValueError(f"level = {level!r}: must be in (0, 1)")
    z = statistics.NormalDist().inv_cdf(0.5 + level / 2)
    c = 2.0 / (9.0 * dof)
    return np.array([(1.0 - c - z * np.sqrt(c)) ** 3, (1.0 - c + z * np.sqrt(c)) ** 3])


def compare_monte_carlo(
    scenario,
    linear: LinearPropagation,
    *,
    samples: int = 2000,
    seed: int = 0,
    level: float = 0.95,
    dispersion=None,
    lanes: int = DEFAULT_LANES,
) -> MonteCarloComparison:
    """Run `samples` Monte Carlo falls of `dispersion` (default `scenario.dispersion`; draws
    `draw_samples(dispersion, seed, range(samples))`, solved by `montecarlo.ChunkSolver`) and
    compare their covariance with `linear`. Falls without ground impact are left out."""
    dispersion = _dispersion_of(scenario, dispersion)
    for name in linear.metrics:
        if name not in MONTE_CARLO_COLUMNS:
            raise ValueError(
                f"compare_monte_carlo: metric {name!r} is not a Monte Carlo output; use "
                f"{', '.join(MONTE_CARLO_COLUMNS)}"
            )
    if samples < 3:
        raise ValueError(f"samples = {samples!r}: need at least 3 Monte Carlo samples")
    values = draw_samples(dispersion, seed, np.arange(samples))
    out = ChunkSolver(scenario, dispersion.names, lanes)(values)
    x0 = values.get("initial.x", parameters(scenario)["initial.x"])
    columns = np.stack([MONTE_CARLO_COLUMNS[name](out, x0) for name in linear.metrics], -1)
    columns = columns[out["status"] == Status.IMPACT]
    count = columns.shape[0]
    if count < 3:
        raise ValueError(f"compare_monte_carlo: only {count} of {samples} samples hit the ground")
    deviation = columns - columns.mean(0)
    products = deviation[:, :, None] * deviation[:, None, :]
    covariance = products.sum(0) / (count - 1)
    stderr = products.std(0, ddof=1) / np.sqrt(count)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = covariance / linear.covariance
        ratio_stderr = stderr / np.abs(linear.covariance)
    interval = chi2_interval(count - 1, level)
    variance_ratio = np.diag(ratio)
    return MonteCarloComparison(
        metrics=linear.metrics,
        requested=int(samples),
        samples=int(count),
        mean=columns.mean(0),
        covariance=covariance,
        covariance_stderr=stderr,
        ratio=ratio,
        ratio_stderr=ratio_stderr,
        level=float(level),
        variance_interval=interval,
        within=(variance_ratio >= interval[0]) & (variance_ratio <= interval[1]),
    )
