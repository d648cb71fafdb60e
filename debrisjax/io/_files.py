"""Text files a config names (the config itself, CSV tables): regular files of bounded size,
UTF-8, and CSV rows with their line numbers. Errors name the file and the problem, never the
file's contents (a config may name any file, e.g. /proc/self/environ)."""

import csv
import os
import pathlib
import stat

from .._config_error import ConfigError

MAX_TEXT_BYTES = 64 * 2**20
"""Largest text file read (64 MiB)."""


def read_text(path, where: str, key: str | None = None) -> str:
    """The UTF-8 text of the regular file `path`; `where` starts each error message (e.g.
    "wind.profile = 'w.csv': /abs/w.csv"), `key` is the config key that named the file."""
    path = pathlib.Path(path)
    try:
        mode = os.stat(path).st_mode
        if stat.S_ISDIR(mode):
            raise ConfigError(f"{where}: is a directory, not a file", key=key)
        if not stat.S_ISREG(mode):  # opening a pipe would wait, a device could never end
            raise ConfigError(f"{where}: is not a regular file (a device, pipe or socket)", key=key)
        with open(path, "rb") as f:
            data = f.read(MAX_TEXT_BYTES + 1)
    except FileNotFoundError:
        raise ConfigError(f"{where}: file not found", key=key) from None
    except OSError as exc:
        raise ConfigError(f"{where}: cannot read the file: {exc.strerror}", key=key) from None
    if len(data) > MAX_TEXT_BYTES:
        raise ConfigError(f"{where}: larger than {MAX_TEXT_BYTES // 2**20} MiB", key=key)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{where}: not a UTF-8 text file (byte {exc.start})", key=key) from None


def csv_rows(text: str, where: str, key: str | None = None) -> list[tuple[int, list[str]]]:
    """(line number, cells) of every line of the CSV `text` but blank and '#' lines. A line
    is one row: an open quote does not carry a row over to the next line."""
    rows = []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        try:
            rows.append((number, next(csv.reader([line]))))
        except csv.Error as exc:
            raise ConfigError(f"{where}: line {number}: not a CSV row ({exc})", key=key) from None
    return rows


def number_at(row: tuple[int, list[str]], column: int, name: str, where: str, key=None) -> float:
    """The number in cell `column` (0-based) of `row` (a `csv_rows` item), the column
    called `name`; `ConfigError` naming the line and column if it is missing or not a number."""
    number, cells = row
    place = f"{where}: line {number}, column {column + 1} ({name})"
    if column >= len(cells):
        raise ConfigError(f"{place}: missing (the row has {len(cells)} columns)", key=key)
    try:
        return float(cells[column])
    except ValueError:
        raise ConfigError(f"{place}: not a number", key=key) from None
