"""Config values read with their units and checked against their row of the one table of
valid ranges (`debrisjax._ranges.RANGES`): scalars and fixed-length vectors."""

import numpy as np

from .._config_error import ConfigError
from .._ranges import check
from ._schema import REQUIRED, Reader, join
from ._units import DIMENSIONS, allowed, parse_quantity


def range_checked(key: str, value, raw=None, row: str | None = None):
    """`value` (SI) if inside the range of `RANGES[row or key]`, else `ConfigError` naming
    `key` (a key path, or one followed by words: 'wind.file column north'), the value, the
    range and the value as written (`raw`, when it was a string or an array)."""
    try:
        check(row or key, value)
    except ValueError as exc:
        message = str(exc).replace(row, key, 1) if row else str(exc)
        written = f" (given as {raw!r})" if isinstance(raw, str | list) else ""
        raise ConfigError(f"{message}{written}", key=key.split(" ")[0]) from None
    return value


def checked(reader: Reader, table: dict, path: str, key: str, dimension: str, default=REQUIRED):
    """The SI value of `table[key]` checked against `RANGES[path.key]`, or `default`
    (unchecked) when not given."""
    value = reader.quantity(table, path, key, dimension, default)
    if key not in table:
        return value
    return range_checked(join(path, key), value, table[key])


def vector(reader: Reader, table: dict, path: str, key: str, dimension: str, length: int):
    """`table[key]`, an array of `length` quantities, as a float array in SI checked against
    `RANGES[path.key]`; `None` when not given."""
    full = join(path, key)
    if key not in table:
        return None
    raw = table[key]
    if not isinstance(raw, list) or len(raw) != length:
        raise ConfigError(
            f"{full} = {raw!r}: expected an array of {length} values, each "
            f"{allowed(dimension).removeprefix('expected ')}",
            key=full,
        )
    values = np.array(
        [parse_quantity(item, dimension, f"{full}[{i}]") for i, item in enumerate(raw)]
    )
    reader.units[full] = DIMENSIONS[dimension].si
    return range_checked(full, values, raw)


def matrix(reader: Reader, table: dict, path: str, key: str, dimension: str) -> np.ndarray | None:
    """`table[key]`, a 3 x 3 array of quantities, in SI (unchecked); `None` when not given."""
    full = join(path, key)
    if key not in table:
        return None
    raw = table[key]
    if not (isinstance(raw, list) and len(raw) == 3 and all(isinstance(r, list) for r in raw)):
        raise ConfigError(f"{full} = {raw!r}: expected a 3 x 3 array [[..], [..], [..]]", key=full)
    rows = []
    for i, row in enumerate(raw):
        if len(row) != 3:
            raise ConfigError(f"{full}[{i}] = {row!r}: expected a row of 3 values", key=full)
        rows.append([parse_quantity(v, dimension, f"{full}[{i}][{j}]") for j, v in enumerate(row)])
    reader.units[full] = DIMENSIONS[dimension].si
    return np.array(rows)
