"""An aerodynamic table read from a CSV file; errors name the file, row, line and column, and
never quote the file's text (a wrong path may point at a secret)."""

import csv
import pathlib
from collections.abc import Callable

import numpy as np

COLUMNS = ("alpha_deg", "CL", "CD", "CM")
"""The columns of a table: angle of attack [deg], then C_L, C_D, C_M (dimensionless)."""
MAX_BYTES = 16 * 2**20
"""Largest table file read [bytes]."""


def read_table_csv(path) -> tuple[dict, Callable[[int], str]]:
    """The numpy columns `COLUMNS` of the CSV table at `path` and the label of data row i (from
    0) for messages, e.g. 'row 3 (line 12)'. Raises `ValueError` naming the file and the problem."""
    path = pathlib.Path(path)
    lines = [
        (number, line)
        for number, line in enumerate(_text(path).splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise ValueError(f"{path}: no header row (expected columns {', '.join(COLUMNS)})")
    rows = [_cells(path, number, line) for number, line in lines]  # one line, one row
    header = [name.strip() for name in rows[0]]
    missing = [name for name in COLUMNS if header.count(name) != 1]
    if missing:
        raise ValueError(
            f"{path}: line {lines[0][0]}: the header row lacks or repeats the column(s) "
            f"{', '.join(missing)}; expected the columns {', '.join(COLUMNS)} (in any order)"
        )
    where = {name: header.index(name) for name in COLUMNS}
    data = {name: [] for name in COLUMNS}
    numbers = [number for number, _ in lines[1:]]
    for r, (number, row) in enumerate(zip(numbers, rows[1:], strict=True), start=1):
        if len(row) != len(header):
            raise ValueError(
                f"{path}: row {r} (line {number}) has {len(row)} fields; header has {len(header)}"
            )
        for name, j in where.items():
            try:
                data[name].append(float(row[j]))
            except ValueError:
                raise ValueError(
                    f"{path}: row {r} (line {number}): {name} (field {j + 1}) is not a number"
                ) from None
    columns = {name: np.asarray(v, dtype=float) for name, v in data.items()}
    return columns, lambda i: f"row {i + 1} (line {numbers[i]})"


def _cells(path: pathlib.Path, number: int, line: str) -> list[str]:
    """The cells of one CSV line (an open quote does not run on into the next line)."""
    try:
        return next(csv.reader([line]))
    except csv.Error as exc:
        raise ValueError(f"{path}: line {number}: not a CSV row ({exc})") from None


def _text(path: pathlib.Path) -> str:
    """The file's text (UTF-8), or `ValueError` saying why it cannot be a table."""
    if path.is_dir():
        raise ValueError(f"{path}: is a directory, not a CSV file")
    if not path.exists():
        raise ValueError(f"{path}: no such file")
    if not path.is_file():
        raise ValueError(f"{path}: is not a regular file (a device, pipe or socket)")
    try:
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise ValueError(f"{path}: {size} bytes; a table file is at most {MAX_BYTES} bytes")
        return path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise ValueError(f"{path}: cannot be read ({exc.strerror})") from None
