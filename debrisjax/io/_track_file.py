"""Track files: a tracked fall as CSV, its header naming each column with its unit.

    t [s],x [m],z [m],theta [deg],sigma_x [cm]
    0.00,0.000,40.000,40.0,5
    0.04,0.481,39.992,39.6,5

`t` and any of `x`, `z` (altitude), `theta` (body pitch above the horizontal), each with an
optional `sigma_<name>` column of per-point standard deviations. Any unit of the right
dimension; a column without a unit is SI. The other columns of a `trajectory.csv` (u, w,
alpha, ...) are ignored, so a simulated trajectory is a valid track.
"""

import pathlib

import numpy as np

from .._config_error import ConfigError
from .._results import TRAJECTORY_UNITS
from ..calibration import TRACK_COLUMNS, Track
from ._files import csv_rows, number_at, read_text
from ._safety_units import unit_scale
from ._unit_csv import _HEADER

_DIMENSIONS = {"t": "time", "x": "length", "z": "length", "theta": "angle"}
"""Used column -> its dimension (a `sigma_<name>` column has the dimension of `name`)."""
MAX_NAME_CHARS = 40
"""Longest column name quoted in an error (messages quote no other file contents)."""
_UNIT_EXAMPLES = {"time": "s, ms", "length": "m, cm, ft", "angle": "deg, rad"}
KNOWN_COLUMNS = ("t", *TRACK_COLUMNS, *(f"sigma_{name}" for name in TRACK_COLUMNS))
IGNORED_COLUMNS = tuple(name for name in TRAJECTORY_UNITS if name not in KNOWN_COLUMNS)
"""Columns of a trajectory.csv that a track does not use."""


def load_track(path, key: str = "track") -> Track:
    """The `Track` in the CSV file at `path` (SI; theta unwrapped over full turns, period
    2 pi). `key` names the file's origin in errors (e.g. the CLI argument). Raises
    `ConfigError` naming the line and column of the first bad cell: an unknown column, a unit
    of the wrong dimension, a missing or non-finite value, a time not after the previous one,
    a sigma <= 0, a sigma column without its value column, fewer than 2 rows or no observed
    column."""
    path = pathlib.Path(path)
    where = f"{key} {str(path)!r}"
    rows = csv_rows(read_text(path, where, key), where, key)
    if not rows:
        raise ConfigError(f"{where}: empty; expected a header row such as 't [s],x [m]'", key=key)
    header, data = rows[0], rows[1:]
    columns = _read_header(header, where, key)
    if len(data) < 2:
        raise ConfigError(
            f"{where}: {len(data)} data row(s); a track needs at least 2 points", key=key
        )
    table = {}
    for name, (index, scale) in columns.items():
        table[name] = np.array([number_at(row, index, name, where, key) for row in data]) * scale
        bad, problem = _first_bad(name, table[name])
        if bad is not None:
            raise ConfigError(
                f"{where}: line {data[bad][0]}, column {index + 1} ({name}): {problem}",
                key=key,
            )
    values = {name: table[name] for name in TRACK_COLUMNS if name in table}
    if "theta" in values:
        values["theta"] = np.unwrap(values["theta"], period=2.0 * np.pi)
    sigma = {name: table.get(f"sigma_{name}") for name in values}
    return Track(table["t"], values, sigma)


def _first_bad(name: str, values: np.ndarray) -> tuple[int | None, str]:
    """(index of the first bad value of column `name` (SI) or None, what is wrong with it)."""
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        return int(bad[0]), "not a finite number"
    if name == "t":
        bad = np.flatnonzero(np.diff(values) <= 0) + 1
        if bad.size:
            i = int(bad[0])
            return i, f"t = {values[i]:.9g} s is not after the previous row's {values[i - 1]:.9g} s"
    if name.startswith("sigma_"):
        bad = np.flatnonzero(values <= 0)
        if bad.size:
            return int(bad[0]), f"{name} = {values[bad[0]]:.9g} SI: must be positive"
    return None, ""


def _read_header(header: tuple[int, list[str]], where: str, key: str) -> dict:
    """{used column: (0-based index, SI value of its unit)} of the header row."""
    line, cells = header
    columns = {}
    for index, cell in enumerate(cells):
        place = f"{where}: line {line}, column {index + 1}"
        found = _HEADER.match(cell)
        if found is None:
            raise ConfigError(f"{place}: expected a header 'name' or 'name [unit]'", key=key)
        name, unit = found.groups()
        if name in IGNORED_COLUMNS:
            continue
        if name not in KNOWN_COLUMNS:
            shown = name if len(name) <= MAX_NAME_CHARS else f"{name[:MAX_NAME_CHARS]}..."
            raise ConfigError(
                f"{place}: unknown column {shown!r}; known: {', '.join(KNOWN_COLUMNS)} (and the "
                f"ignored columns of a trajectory.csv: {', '.join(IGNORED_COLUMNS)})",
                key=key,
            )
        place = f"{place} ({name})"
        if name in columns:
            raise ConfigError(f"{place}: the column is given twice", key=key)
        dimension = _DIMENSIONS[name.removeprefix("sigma_")]
        try:
            scale = unit_scale(unit, dimension, cell) if unit else 1.0
        except ConfigError:
            raise ConfigError(
                f"{place}: its unit is not a unit of {dimension} (e.g. "
                f"{_UNIT_EXAMPLES[dimension]})",
                key=key,
            ) from None
        columns[name] = (index, scale)
    if "t" not in columns:
        raise ConfigError(f"{where}: line {line}: no time column 't [s]' in the header", key=key)
    for name in columns:
        value = name.removeprefix("sigma_")
        if name != value and value not in columns:
            raise ConfigError(
                f"{where}: line {line}, column {columns[name][0] + 1} ({name}): a sigma column "
                f"without its value column {value!r}",
                key=key,
            )
    if not any(name in columns for name in TRACK_COLUMNS):
        raise ConfigError(
            f"{where}: line {line}: no observed column; give any of "
            f"{', '.join(f'{n} [{u}]' for n, u in TRACK_COLUMNS.items())}",
            key=key,
        )
    return columns
