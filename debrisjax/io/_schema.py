"""Reading one config table with checks that name the full key path (e.g. `body.aero.CD0`)."""

import pathlib

from .._config_error import ConfigError, suggestion
from ._units import DIMENSIONS, allowed, parse_quantity

REQUIRED = object()
"""Default marking a key that must be given."""

MAX_INT = 2**31 - 1
"""Largest integer setting (counts, step limits) a config may give."""
MAX_DEPTH = 32
"""Deepest nesting of tables and arrays in a config (the examples reach 7)."""


def join(path: str, key: str) -> str:
    """The key path of `key` inside the table at `path` ('' is the top level)."""
    return f"{path}.{key}" if path else key


def check_depth(data, where: str) -> None:
    """Raise `ConfigError` when tables and arrays in `data` nest deeper than `MAX_DEPTH`
    (`where` names the file or object); the walk itself uses no recursion."""
    stack = [(data, "", 0)]
    while stack:
        value, path, depth = stack.pop()
        if isinstance(value, dict):
            children = [(join(path, str(key)), item) for key, item in value.items()]
        elif isinstance(value, list):
            children = [(f"{path}[{index}]", item) for index, item in enumerate(value)]
        else:
            continue
        if depth == MAX_DEPTH and children:
            raise ConfigError(
                f"{where}: {path or 'the top level'} holds tables or arrays nested more than "
                f"{MAX_DEPTH} levels deep; a config needs at most a few",
                key=path or None,
            )
        stack.extend((item, child, depth + 1) for child, item in children)


def flatten(table: dict, prefix: str = ""):
    """(key path, value) of every non-table value of a nested table, e.g. ('body.mass', 100.0)."""
    for key, value in table.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            yield from flatten(value, f"{path}.")
        else:
            yield path, value


class Reader:
    """Reads values out of config tables; `base_dir` resolves relative file paths, `units`
    collects the SI unit of every resolved quantity by key path, `derived` the key paths whose
    values were computed from other keys (e.g. a default inertia from mass and sizes)."""

    def __init__(self, base_dir: pathlib.Path):
        self.base_dir = pathlib.Path(base_dir)
        self.units: dict[str, str] = {}
        self.derived: set[str] = set()

    def table(self, data, path: str, keys, *, required=(), context: str = "") -> dict:
        """`data` checked to be a table whose keys are all in `keys` and include `required`."""
        if not isinstance(data, dict):
            raise ConfigError(f"{path} = {data!r}: expected a table ([{path}])", key=path)
        where = f"in [{path}]" if path else "at the top level"
        for key in data:
            if key not in keys:
                raise ConfigError(
                    f"{join(path, key)} is not a known key{suggestion(key, keys)}; allowed "
                    f"{where}{context}: {', '.join(keys)}",
                    key=join(path, key),
                )
        for key in required:
            if key not in data:
                raise ConfigError(
                    f"{join(path, key)} is missing (required {where}{context})", key=join(path, key)
                )
        return data

    def quantity(self, table: dict, path: str, key: str, dimension: str, default=REQUIRED):
        """The SI magnitude of `table[key]` (a number or a string with units), or `default`."""
        full = join(path, key)
        if key not in table:
            if default is REQUIRED:
                raise ConfigError(f"{full} is missing: {allowed(dimension)}", key=full)
            value = default
        else:
            value = parse_quantity(table[key], dimension, full)
        self.units[full] = DIMENSIONS[dimension].si
        return value

    def choice(self, table: dict, path: str, key: str, choices, default=REQUIRED) -> str:
        """`table[key]`, which must be one of the strings `choices`, or `default`."""
        full = join(path, key)
        options = ", ".join(repr(c) for c in choices)
        if key not in table:
            if default is REQUIRED:
                raise ConfigError(f"{full} is missing: expected one of {options}", key=full)
            return default
        value = table[key]
        if not isinstance(value, str) or value not in choices:
            hint = suggestion(value, choices) if isinstance(value, str) else ""
            raise ConfigError(f"{full} = {value!r}: expected one of {options}{hint}", key=full)
        return value

    def string(self, table: dict, path: str, key: str, default=REQUIRED) -> str:
        """`table[key]`, which must be a string, or `default`."""
        full = join(path, key)
        if key not in table:
            if default is REQUIRED:
                raise ConfigError(f"{full} is missing: expected a string", key=full)
            return default
        if not isinstance(table[key], str):
            raise ConfigError(f"{full} = {table[key]!r}: expected a string", key=full)
        return table[key]

    def integer(
        self, table: dict, path: str, key: str, default: int, low: int = 1, high: int = MAX_INT
    ) -> int:
        """`table[key]`, an integer in [`low`, `high`], or `default`."""
        full = join(path, key)
        value = table.get(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            huge = isinstance(value, int) and abs(value) > 10**30
            shown = f"an integer of {value.bit_length()} bits" if huge else repr(value)
            raise ConfigError(
                f"{full} = {shown}: expected an integer >= {low} and <= {high}", key=full
            )
        return value

    def file(self, table: dict, path: str, key: str) -> pathlib.Path:
        """`table[key]`, a path to an existing file, relative to `base_dir` unless absolute."""
        full = join(path, key)
        raw = self.string(table, path, key)
        target = (self.base_dir / pathlib.Path(raw).expanduser()).resolve()
        if not target.is_file():
            problem = (
                "is a directory, not a file"
                if target.is_dir()
                else "is not a regular file (a device, pipe or socket)"
                if target.exists()
                else "file not found"
            )
            raise ConfigError(f"{full} = {raw!r}: {problem}: {target}", key=full)
        return target
