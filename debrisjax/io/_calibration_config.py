"""The [calibration] table of a config: a calibration's fitted keys as nominal values and
dispersions.

    [calibration]
    file = "fit/calibration.json"   # relative to the config's folder
    use = "covariance"              # or "posterior": the draws of fit/posterior.parquet

The fitted keys take their fitted values as nominal and are dispersed jointly: by the
multivariate normal of the fitted covariance (`use = "covariance"`), or by resampling the
posterior draws (`use = "posterior"`, `debrisjax.distributions.Empirical`). The other keys
are dispersed as [dispersion] says; a fitted key may not be in [dispersion] too. The time
offset `track.t0` is the track clock's, not the scenario's, and is left out.
"""

import copy
import dataclasses
import hashlib
import pathlib

import numpy as np

from .._config_error import ConfigError
from ..calibration import T0
from ..distributions import AbstractDistribution, Dispersion, Empirical, MultivariateNormal
from ._calibration_files import POSTERIOR_FILE, load_calibration, read_posterior_draws
from ._schema import Reader

USES = ("covariance", "posterior")


@dataclasses.dataclass(frozen=True)
class FittedDispersion:
    """The fitted `values` {key: SI} of a calibration and the `distribution` of its keys
    (in `values` order); `resolved` is the [calibration] table resolved: the absolute file
    path, use, and the SHA-256 of the files used (so a run's identity changes with them)."""

    values: dict[str, float]
    distribution: AbstractDistribution
    resolved: dict


def read_calibration(reader: Reader, data) -> FittedDispersion:
    """[calibration] -> its `FittedDispersion`; the file's path relative to the config's
    folder; `sha256`, when given (as the resolved table records it), must be that of the file
    (followed by the posterior draws' file with `use = "posterior"`).
    Raises `ConfigError` naming the key for a bad table, file or covariance."""
    table = reader.table(data, "calibration", ("file", "use", "sha256"), required=("file",))
    path = reader.file(table, "calibration", "file")
    use = reader.choice(table, "calibration", "use", USES, "covariance")
    fit = load_calibration(path)  # first: it reads regular files only
    draws_path = path.parent / POSTERIOR_FILE
    used = (path, draws_path) if use == "posterior" and draws_path.is_file() else (path,)
    digest = hashlib.sha256(b"".join(p.read_bytes() for p in used)).hexdigest()
    if reader.string(table, "calibration", "sha256", digest) != digest:
        raise ConfigError(
            f"calibration.sha256 = {table['sha256']!r}: {' or '.join(map(str, used))} has "
            f"changed since (the SHA-256 is now {digest!r})",
            key="calibration.sha256",
        )
    if T0 in fit.keys:
        fit = fit.without(T0)
    if not fit.keys:
        raise ConfigError(
            f"calibration.file = {str(path)!r}: fits no scenario parameter (only {T0})",
            key="calibration.file",
        )
    if use == "covariance":
        distribution = _normal(fit.values, fit.covariance, path)
    else:
        distribution = Empirical(read_posterior_draws(draws_path, fit.keys))
    values = dict(zip(fit.keys, fit.values.tolist(), strict=True))
    return FittedDispersion(values, distribution, {"file": str(path), "use": use, "sha256": digest})


def _normal(mean: np.ndarray, covariance: np.ndarray, path: pathlib.Path) -> MultivariateNormal:
    """The multivariate normal of `mean` and `covariance`, which must be positive definite."""
    std = np.sqrt(np.diag(covariance))
    if np.any(std <= 0) or np.any(np.linalg.eigvalsh(covariance / np.outer(std, std)) <= 1e-12):
        raise ConfigError(
            f"calibration.file = {str(path)!r}: the fitted covariance is not positive definite "
            "(a parameter not identified by the track); fit fewer keys, or use = 'posterior'",
            key="calibration.file",
        )
    return MultivariateNormal(mean, std, covariance / np.outer(std, std))


def with_values(data: dict, values: dict[str, float]) -> dict:
    """A copy of the config `data` with `values` {key path: SI number} in place."""
    data = copy.deepcopy(data)
    for key, value in values.items():
        *tables, name = key.split(".")
        node = data
        for part in tables:
            node = node.setdefault(part, {})
        node[name] = value
    return data


def with_fitted_dispersion(scenario, fitted: FittedDispersion):
    """`scenario` with the fitted keys dispersed by `fitted.distribution` beside its own
    [dispersion], and [calibration] in its resolved config. Raises `ConfigError` for a
    fitted key that [dispersion] disperses too."""
    keys = tuple(fitted.values)
    both = [key for key in keys if key in scenario.dispersion.names]
    if both:
        raise ConfigError(
            f'dispersion."{both[0]}": is fitted by calibration.file '
            f"{fitted.resolved['file']!r}, which disperses it by its fit; take it out of "
            "[dispersion] (or out of the fit)",
            key=f"dispersion.{both[0]}",
        )
    dispersion = Dispersion(
        (*scenario.dispersion.groups, keys),
        (*scenario.dispersion.distributions, fitted.distribution),
    )
    resolved = {**scenario.resolved, "calibration": fitted.resolved}
    return dataclasses.replace(scenario, dispersion=dispersion, resolved=resolved)
