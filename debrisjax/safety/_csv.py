"""Numeric CSV tables whose header names each column with its unit: `altitude [km]`.

Blank lines and lines starting with '#' are skipped; the first other line is the header. A
column without a unit in brackets is in SI. Columns not asked for are ignored.
"""

import csv
import pathlib
import re

import numpy as np

from ..io import ConfigError
from ._units import unit_scale

_HEADER = re.compile(r"^\s*([A-Za-z_]\w*)\s*(?:\[(.*)\])?\s*$")


def read_columns(path: pathlib.Path, columns: dict[str, str], key: str) -> dict[str, np.ndarray]:
    """{name: (n,) SI values} of the `columns` ({name: dimension}) of the CSV file at `path`;
    `key` is the config key that named the file. Raises `ConfigError` for a missing column, a
    unit of the wrong dimension and a value that is not a finite number (with its line)."""
    where = f"{key} = {str(path)!r}"
    try:
        text = pathlib.Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{where}: cannot read the file: {exc}", key=key) from None
    lines = [
        (number, line)
        for number, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    rows = list(csv.reader(line for _, line in lines))
    if len(rows) < 2:
        raise ConfigError(f"{where}: expected a header row and at least one data row", key=key)
    names, scales = {}, {}
    for index, cell in enumerate(rows[0]):
        found = _HEADER.match(cell)
        if found is None:
            raise ConfigError(
                f"{where}: header column {cell!r}: expected 'name' or 'name [unit]'", key=key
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
            f"{', '.join(columns)} (units in brackets, e.g. 'x [km]'), got {rows[0]}",
            key=key,
        )
    out = {name: [] for name in columns}
    for (number, _), row in zip(lines[1:], rows[1:], strict=True):
        for name in columns:
            try:
                value = float(row[names[name]])
            except (ValueError, IndexError):
                value = float("nan")
            if not np.isfinite(value):
                raise ConfigError(
                    f"{where}: line {number}: {name} is not a finite number: {row}", key=key
                )
            out[name].append(value * scales.get(name, 1.0))
    return {name: np.asarray(values) for name, values in out.items()}
