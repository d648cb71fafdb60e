"""The [dispersion] table of a config: a distribution for any continuous parameter.

    [dispersion]
    "body.aero.CD0" = { dist = "normal", mean = 0.5, std = 0.05 }
    "initial.angle_of_attack" = { dist = "uniform", low = "0 deg", high = "360 deg" }
    "body.mass" = { dist = "truncated_normal", std = "5 kg", low = "80 kg", high = "120 kg" }
    "body.aero.CW" = { dist = "lognormal", median = 10, sigma = 0.2 }
    "body.aero.CMq" = { dist = "choice", values = [-20, -10], weights = [0.7, 0.3] }

    [[dispersion.multivariate_normal]]
    keys = ["initial.speed", "initial.flight_path_angle"]
    std = ["10 m/s", "1 deg"]
    correlation = [[1, 0.5], [0.5, 1]]

Keys are the config key paths of `Scenario.parameters()` (quoted; unquoted dotted keys work
too). Distribution parameters take units like the key they disperse (sigma of the lognormal
and weights are pure numbers). `mean` (normal, truncated normal, multivariate normal) and
`median` (lognormal) default to the config's own value of the key.
"""

import numpy as np

from .._config_error import ConfigError, suggestion
from ..distributions import (
    Choice,
    Dispersion,
    LogNormal,
    MultivariateNormal,
    Normal,
    TruncatedNormal,
    Uniform,
)
from ..scenario import check_parameter_keys, parameters
from ._units import DIMENSIONS, parse_quantity

DISTRIBUTIONS = {
    "normal": ("mean", "std"),
    "truncated_normal": ("mean", "std", "low", "high"),
    "uniform": ("low", "high"),
    "lognormal": ("median", "sigma"),
    "choice": ("values", "weights"),
}
"""dist name -> its keys (mean and median are optional: the config's value by default)."""
MULTIVARIATE = "multivariate_normal"
_OPTIONAL = {"mean", "median", "weights"}
_DIMENSION_OF_UNIT = {dim.si: name for name, dim in DIMENSIONS.items()}


def read_dispersion(scenario, data) -> tuple[Dispersion, dict]:
    """[dispersion] of `scenario` -> (`Dispersion`, resolved table in SI)."""
    if not isinstance(data, dict):
        raise ConfigError(
            f"dispersion = {data!r}: expected a table ([dispersion])", key="dispersion"
        )
    nominal = parameters(scenario)
    groups, dists, resolved = [], [], {}
    for name, spec in _flatten(data):
        if name == MULTIVARIATE:
            for index, table in enumerate(_as_list(spec)):
                where = f"dispersion.{MULTIVARIATE}[{index}]"
                group, dist, table_resolved = _read_multivariate(scenario, nominal, table, where)
                groups.append(group)
                dists.append(dist)
                resolved.setdefault(MULTIVARIATE, []).append(table_resolved)
            continue
        check_parameter_keys(scenario, [name], "dispersion")
        dist, table_resolved = _read_scalar(scenario, nominal, name, spec)
        groups.append((name,))
        dists.append(dist)
        resolved[name] = table_resolved
    try:
        return Dispersion(tuple(groups), tuple(dists)), resolved
    except ValueError as exc:
        raise ConfigError(str(exc), key="dispersion") from exc


def _flatten(data: dict, prefix: str = ""):
    """(key path, spec) pairs: nested tables (from unquoted dotted keys) are joined with '.'
    until a table with `dist` (or the multivariate list) is reached."""
    for key, value in data.items():
        path = f"{prefix}.{key}" if prefix else key
        if path == MULTIVARIATE or (isinstance(value, dict) and "dist" in value):
            yield path, value
        elif isinstance(value, dict):
            yield from _flatten(value, path)
        else:
            raise ConfigError(
                f"dispersion.{path} = {value!r}: expected a table with dist = one of "
                f'{", ".join(repr(d) for d in DISTRIBUTIONS)} (e.g. {{ dist = "normal", '
                "std = 0.05 }})",
                key=f"dispersion.{path}",
            )


def _as_list(spec):
    return spec if isinstance(spec, list) else [spec]


def parameter_dimension(scenario, name: str) -> str:
    """The `parse_quantity` dimension of parameter `name` of `scenario` (from its SI unit)."""
    return _DIMENSION_OF_UNIT[scenario.units.get(name, "")]


def _read_scalar(scenario, nominal: dict, name: str, spec: dict):
    where = f'dispersion."{name}"'
    dist = spec["dist"]
    _check_keys(spec, dist, where)
    dimension = parameter_dimension(scenario, name)
    if dist == "choice":
        return _read_choice(spec, dimension, where)
    q = lambda key, dim=dimension: parse_quantity(spec[key], dim, f"{where}.{key}")  # noqa: E731
    values = {}
    for key in DISTRIBUTIONS[dist]:
        if key in ("mean", "median") and key not in spec:
            values[key] = nominal[name]
        elif key == "sigma":
            values[key] = q(key, "dimensionless")
        else:
            values[key] = q(key)
    _check_parameters(values, spec, dist, where)
    build = {
        "normal": lambda v: Normal(v["mean"], v["std"]),
        "truncated_normal": lambda v: TruncatedNormal(v["mean"], v["std"], v["low"], v["high"]),
        "uniform": lambda v: Uniform(v["low"], v["high"]),
        "lognormal": lambda v: LogNormal(v["median"], v["sigma"]),
    }[dist]
    try:
        return build(values), {"dist": dist, **values}
    except ValueError as exc:  # a constructor's own check (e.g. bounds too many std away)
        raise ConfigError(f"{where}: {exc}", key=where) from exc


def _check_keys(spec: dict, dist, where: str) -> None:
    """`dist` names a distribution, and `spec` holds its keys and no others."""
    if not isinstance(dist, str) or dist not in DISTRIBUTIONS:
        raise ConfigError(
            f"{where}.dist = {dist!r}: expected one of "
            f"{', '.join(repr(d) for d in DISTRIBUTIONS)}{suggestion(str(dist), DISTRIBUTIONS)}",
            key=f"{where}.dist",
        )
    keys = DISTRIBUTIONS[dist]
    for key in spec:
        if key != "dist" and key not in keys:
            raise ConfigError(
                f"{where}.{key} is not a key of dist = {dist!r}{suggestion(key, keys)}; "
                f"allowed: dist, {', '.join(keys)}",
                key=f"{where}.{key}",
            )
    for key in keys:
        if key not in spec and key not in _OPTIONAL:
            raise ConfigError(
                f"{where}.{key} is missing (required for dist = {dist!r})", key=f"{where}.{key}"
            )


def _check_parameters(values: dict, spec: dict, dist: str, where: str) -> None:
    """Positive spreads, low < high, a positive lognormal median."""
    for key in ("std", "sigma"):
        if key in values:
            _check(values[key] > 0, f"{where}.{key}", spec.get(key), "must be positive")
    if "low" in values:
        _check(
            values["low"] < values["high"],
            f"{where}.high",
            spec["high"],
            f"must be above low = {spec['low']!r}",
        )
    if dist == "lognormal":
        _check(
            values["median"] > 0,
            f"{where}.median",
            values["median"],
            "must be positive (a lognormal variable is positive)",
        )


def _read_choice(spec: dict, dimension: str, where: str):
    """dist = "choice": values and weights (default equal)."""
    values = _vector(spec["values"], dimension, f"{where}.values")
    weights = (
        _vector(spec["weights"], "dimensionless", f"{where}.weights")
        if "weights" in spec
        else np.ones_like(values)
    )
    _check(
        len(weights) == len(values),
        f"{where}.weights",
        weights,
        f"must have one weight per value ({len(values)})",
    )
    _check(
        np.all(weights >= 0) and weights.sum() > 0,
        f"{where}.weights",
        weights,
        "must be >= 0 with a positive sum",
    )
    return Choice(values, weights), {
        "dist": "choice",
        "values": values.tolist(),
        "weights": weights.tolist(),
    }


def _read_multivariate(scenario, nominal: dict, table, where: str):
    if not isinstance(table, dict):
        raise ConfigError(f"{where} = {table!r}: expected a table", key=where)
    allowed = ("keys", "mean", "std", "correlation")
    for key in table:
        if key not in allowed:
            raise ConfigError(
                f"{where}.{key} is not a known key{suggestion(key, allowed)}; "
                f"allowed: {', '.join(allowed)}",
                key=f"{where}.{key}",
            )
    for key in ("keys", "std", "correlation"):
        if key not in table:
            raise ConfigError(f"{where}.{key} is missing", key=f"{where}.{key}")
    names = table["keys"]
    _check(
        isinstance(names, list) and names and all(isinstance(n, str) for n in names),
        f"{where}.keys",
        names,
        "must be a non-empty list of parameter key paths",
    )
    check_parameter_keys(scenario, names, where)
    n = len(names)
    per_key = lambda key: [  # noqa: E731
        parse_quantity(v, parameter_dimension(scenario, name), f"{where}.{key}[{i}]")
        for i, (name, v) in enumerate(
            zip(names, _sized(table[key], n, f"{where}.{key}"), strict=True)
        )
    ]
    mean = np.array(per_key("mean") if "mean" in table else [nominal[k] for k in names])
    std = np.array(per_key("std"))
    _check(np.all(std > 0), f"{where}.std", table["std"], "every entry must be positive")
    corr = table["correlation"]
    rows = _sized(corr, n, f"{where}.correlation")
    matrix = np.array(
        [
            _vector(
                _sized(r, n, f"{where}.correlation[{i}]"),
                "dimensionless",
                f"{where}.correlation[{i}]",
            )
            for i, r in enumerate(rows)
        ]
    )
    _check(
        np.allclose(matrix, matrix.T) and np.allclose(np.diag(matrix), 1.0),
        f"{where}.correlation",
        corr,
        "must be symmetric with ones on the diagonal",
    )
    _check(
        np.all(np.linalg.eigvalsh(matrix) > 0),
        f"{where}.correlation",
        corr,
        "must be positive definite (every eigenvalue > 0)",
    )
    resolved = {
        "keys": list(names),
        "mean": mean.tolist(),
        "std": std.tolist(),
        "correlation": matrix.tolist(),
    }
    return tuple(names), MultivariateNormal(mean, std, matrix), resolved


def _sized(value, n: int, where: str) -> list:
    _check(
        isinstance(value, list) and len(value) == n,
        where,
        value,
        f"expected a list of {n} entries (one per key)",
    )
    return value


def _vector(values, dimension: str, where: str) -> np.ndarray:
    _check(isinstance(values, list) and len(values) > 0, where, values, "expected a non-empty list")
    return np.array([parse_quantity(v, dimension, f"{where}[{i}]") for i, v in enumerate(values)])


def _check(ok, where: str, value, requirement: str) -> None:
    if not ok:
        raise ConfigError(f"{where} = {value!r}: {requirement}", key=where)
