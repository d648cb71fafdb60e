"""Numeric CSV tables whose header names each column with its unit: `altitude [km]`.

Blank lines and lines starting with '#' are skipped; the first other line is the header. A
column without a unit in brackets is in SI. Columns not asked for are ignored.
"""

import pathlib
import re

import numpy as np

from .._config_error import ConfigError
from ._files import csv_rows, number_at, read_text
from ._safety_units import unit_scale

_HEADER = re.compile(r"^\s*([A-Za-z_]\w*)\s*(?:\[(.*)\])?\s*$")


def read_columns(
    path: pathlib.Path, columns: dict[str, str], key: str, default_units: dict | None = None
) -> dict[str, np.ndarray]:
    """{name: (n,) SI values} of the `columns` ({name: dimension}) of the CSV file at `path`;
    `key` is the config key that named the file; `default_units` ({name: unit}) gives the unit
    of a column whose header has none (default SI). Raises `ConfigError` for a missing column, a
    unit of the wrong dimension and a value that is not a finite number (with its line and
    column); messages never quote the file's contents."""
    where = f"{key} = {str(path)!r}"
    rows = csv_rows(read_text(path, where, key), where, key)
    if len(rows) < 2:
        raise ConfigError(f"{where}: expected a header row and at least one data row", key=key)
    names, scales = {}, {}
    for index, cell in enumerate(rows[0][1]):
        found = _HEADER.match(cell)
        if found is None:
            raise ConfigError(
                f"{where}: header column {index + 1}: expected 'name' or 'name [unit]'", key=key
            )
        names[found.group(1)] = index
        if found.group(1) in columns and found.group(2):
            dimension = columns[found.group(1)]
            try:
                scales[found.group(1)] = unit_scale(found.group(2), dimension, cell)
            except ConfigError:
                raise ConfigError(
                    f"{where}: header column {cell!r}: [{found.group(2)}] is not a unit of "
                    f"{dimension.replace('_', ' ')}",
                    key=key,
                ) from None
    missing = [name for name in columns if name not in names]
    if missing:
        raise ConfigError(
            f"{where}: missing column(s) {', '.join(missing)}; the header must name "
            f"{', '.join(columns)} (units in brackets, e.g. 'x [km]')",
            key=key,
        )
    out = {}
    for name in columns:
        values = np.array([number_at(row, names[name], name, where, key) for row in rows[1:]])
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise ConfigError(
                f"{where}: line {rows[1 + bad[0]][0]}, column {names[name] + 1} ({name}): not a "
                "finite number",
                key=key,
            )
        default = (default_units or {}).get(name)
        scale = 1.0 if default is None else unit_scale(default, columns[name], name)
        out[name] = values * scales.get(name, scale)
    return out
