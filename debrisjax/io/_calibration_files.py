"""The files of a calibration: `calibration.json` (written and read back, validated),
`residuals.csv`, `convergence.csv` and `posterior.parquet`. Every value is SI; units are named
per key (JSON), in the header (CSV) or in the metadata (Parquet)."""

import csv
import dataclasses
import io
import json
import math
import pathlib

import numpy as np

from .._config_error import ConfigError
from ..calibration import T0, TRACK_COLUMNS
from ._files import read_text
from ._writers import atomic_open, atomic_write, write_json

POSTERIOR_FILE = "posterior.parquet"


def write_calibration_json(path, calibration, units: dict[str, str], **context) -> pathlib.Path:
    """Write `calibration.as_dict()` (the issue's keys: parameters {key: value, std, initial},
    correlation, covariance, residual_rms, chi2_per_dof, iterations, converged,
    condition_number, warnings; and what else the fit reports), with `units` {key: SI unit}
    of the fitted keys (from the scenario's units; track.t0 in s), the SI unit of each
    residual_rms column and the `context` given (e.g. config and track paths). Non-finite
    numbers are written as null."""
    from .. import __version__

    data = calibration.as_dict()
    keys = list(data["parameters"])
    data["units"] = {key: _unit_of(key, units) for key in keys}
    data["residual_units"] = {column: TRACK_COLUMNS[column] for column in data["residual_rms"]}
    return write_json(path, {**data, **context, "debrisjax_version": __version__})


def _unit_of(key: str, units: dict[str, str]) -> str:
    return "s" if key == T0 else units.get(key, "")


@dataclasses.dataclass(frozen=True)
class CalibrationFile:
    """A `calibration.json` read back: the fitted `keys` (p,), their `values` (p,) and
    `covariance` (p, p) [SI], whether the fit `converged`, and the whole file as `data`."""

    path: pathlib.Path
    keys: tuple[str, ...]
    values: np.ndarray
    covariance: np.ndarray
    converged: bool
    data: dict

    def without(self, key: str) -> "CalibrationFile":
        """The same fit without `key` (its marginal: the other rows and columns)."""
        keep = [i for i, k in enumerate(self.keys) if k != key]
        return dataclasses.replace(
            self,
            keys=tuple(self.keys[i] for i in keep),
            values=self.values[keep],
            covariance=self.covariance[np.ix_(keep, keep)],
        )


def load_calibration(path, key: str = "calibration.file") -> CalibrationFile:
    """The `CalibrationFile` at `path`. Raises `ConfigError` naming `key` and the entry for
    a file that is not JSON, a missing entry, a non-finite value or std, a negative std and
    a covariance that is not a symmetric (p, p) matrix with `std**2` on its diagonal."""
    path = pathlib.Path(path)
    where = f"{key} = {str(path)!r}"
    try:
        data = json.loads(read_text(path, where, key))
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{where}: not a JSON file (line {exc.lineno})", key=key) from None
    fail = lambda entry, problem: ConfigError(f"{where}: {entry}: {problem}", key=key)  # noqa: E731
    if not isinstance(data, dict) or not isinstance(data.get("parameters"), dict):
        raise fail("parameters", "missing; expected the calibration.json of debrisjax calibrate")
    if not data["parameters"]:
        raise fail("parameters", "empty; no key was fitted")
    keys = tuple(data["parameters"])
    values, std = [], []
    for name in keys:
        entry = data["parameters"][name]
        for field, out in (("value", values), ("std", std)):
            number = entry.get(field) if isinstance(entry, dict) else None
            if isinstance(number, bool) or not isinstance(number, int | float):
                raise fail(f"parameters.{name}.{field}", f"{number!r} is not a number")
            if not math.isfinite(number):
                raise fail(f"parameters.{name}.{field}", "must be finite")
            out.append(float(number))
        if std[-1] < 0:
            raise fail(f"parameters.{name}.std", f"{std[-1]!r} must be >= 0")
    covariance = _matrix(data.get("covariance"), len(keys), fail)
    scale = np.maximum(np.abs(covariance).max(), np.finfo(float).tiny)
    if not np.allclose(covariance, covariance.T, rtol=1e-9, atol=1e-12 * scale):
        raise fail("covariance", "must be symmetric")
    if not np.allclose(np.diag(covariance), np.square(std), rtol=1e-6, atol=1e-12 * scale):
        raise fail("covariance", "its diagonal must be the parameters' std squared")
    return CalibrationFile(
        path=path,
        keys=keys,
        values=np.array(values),
        covariance=covariance,
        converged=bool(data.get("converged", False)),
        data=data,
    )


def _matrix(rows, n: int, fail) -> np.ndarray:
    """The finite (n, n) matrix `rows` (a list of lists of numbers)."""
    try:
        matrix = np.array(rows, dtype=float)
    except (TypeError, ValueError):
        raise fail("covariance", f"expected a {n} x {n} matrix of numbers") from None
    if matrix.shape != (n, n) or not np.all(np.isfinite(matrix)):
        raise fail("covariance", f"expected a {n} x {n} matrix of finite numbers (SI)")
    return matrix


RESIDUAL_COLUMNS = ("t", "column", "observed", "simulated", "residual", "sigma", "normalised")


def write_residuals_csv(path, residuals: dict) -> pathlib.Path:
    """Write the per-point table `residuals` ({name: (N,)} with the `RESIDUAL_COLUMNS`;
    `sigma` optional), one row per point and observed column, values in SI (the unit of each
    observed column in the comment line above the header), `normalised` = residual / sigma."""
    names = [name for name in RESIDUAL_COLUMNS if name in residuals]
    units = {"t": "s", "observed": "SI", "simulated": "SI", "residual": "SI", "sigma": "SI"}
    units["normalised"] = "1"
    header = [f"{name} [{units[name]}]" if name in units else name for name in names]
    si = ", ".join(f"{column} in {unit}" for column, unit in TRACK_COLUMNS.items())
    with atomic_open(path) as f:
        f.write(f"# SI units of observed, simulated and residual: {si}\n")
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(header)
        for row in zip(*(np.asarray(residuals[name]).tolist() for name in names), strict=True):
            writer.writerow([repr(v) if isinstance(v, float) else v for v in row])
    return pathlib.Path(path)


def write_convergence_csv(path, log) -> pathlib.Path:
    """Write the per-iteration records `log` (a sequence of dicts of numbers, a dict value
    {name: number} becoming columns `field.name`, e.g. the parameter values), one row each;
    the columns are those of the first record."""
    rows = [dict(_flat_record(record)) for record in log]
    columns = list(rows[0]) if rows else ["iteration"]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, columns, lineterminator="\n", restval="")
    writer.writeheader()
    writer.writerows(rows)
    return atomic_write(path, buffer.getvalue())


def _flat_record(record: dict, prefix: str = ""):
    for name, value in record.items():
        if isinstance(value, dict):
            yield from _flat_record(value, f"{prefix}{name}.")
        else:
            value = np.asarray(value).tolist()
            yield f"{prefix}{name}", repr(value) if isinstance(value, float) else value


def write_posterior_parquet(path, posterior, units: dict[str, str]) -> pathlib.Path:
    """Write `posterior.as_columns()` (chain, draw and one column per key, SI) of a
    `debrisjax.calibration.Posterior` as Parquet, the file's metadata `debrisjax.posterior`
    holding JSON {keys, units, mean, std, rhat, ess, divergences, acceptance_rate, priors,
    num_warmup, warnings}."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    keys = list(posterior.keys)
    per_key = lambda values: {key: float(values[key]) for key in keys}  # noqa: E731
    meta = {
        "keys": keys,
        "units": {key: _unit_of(key, units) for key in keys},
        "mean": per_key(posterior.mean),
        "std": per_key(posterior.std),
        "rhat": per_key(posterior.rhat),
        "ess": per_key(posterior.ess),
        "divergences": int(posterior.divergences),
        "acceptance_rate": float(posterior.acceptance_rate),
        "priors": {key: list(prior) for key, prior in dict(posterior.priors).items()},
        "num_warmup": int(posterior.num_warmup),
        "warnings": list(posterior.warnings),
    }
    columns = {name: np.asarray(values) for name, values in posterior.as_columns().items()}
    table = pa.table(columns).replace_schema_metadata(
        {"debrisjax.posterior": json.dumps(meta, allow_nan=True, default=str)}
    )
    with atomic_open(path, "wb") as f:
        pq.write_table(table, f)
    return pathlib.Path(path)


def read_posterior_draws(path, keys, key: str = "calibration.file") -> np.ndarray:
    """The draws (m, p) of `keys` in the `posterior.parquet` at `path` (all chains)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    where = f"{key}: posterior draws {str(path)!r}"
    if not pathlib.Path(path).is_file():
        raise ConfigError(
            f"{where}: file not found (run debrisjax calibrate with --posterior N)", key=key
        )
    try:
        table = pq.read_table(path)
    except (OSError, pa.ArrowException) as exc:
        raise ConfigError(f"{where}: not a Parquet file ({type(exc).__name__})", key=key) from None
    missing = [name for name in keys if name not in table.column_names]
    if missing or table.num_rows < 2:
        raise ConfigError(
            f"{where}: expected at least 2 draws of {', '.join(keys)}"
            + (f"; missing column(s) {', '.join(missing)}" if missing else ""),
            key=key,
        )
    draws = np.column_stack([table.column(name).to_numpy().astype(float) for name in keys])
    if not np.all(np.isfinite(draws)):
        raise ConfigError(f"{where}: the draws must be finite", key=key)
    return draws
