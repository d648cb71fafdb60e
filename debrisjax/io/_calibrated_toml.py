"""`calibrated.toml`: a config's own text with fitted values in place of its values.

The text is edited line by line, so the user's comments, order and layout stay: a key's value
is replaced on its line (its trailing comment kept), a key the config leaves out (e.g. a
CM_alpha derived from cp_cm_distance) is added at the end of its table, or in a new table at
the end of the file. Values are written in SI with their unit ("0.512 1/rad"); files named by
relative paths are named by absolute ones (calibrated.toml lies in another folder). The result
is parsed back and each key checked to hold its new value.
"""

import json
import math
import pathlib
import re
import tomllib

from .._config_error import ConfigError
from ._units import DIMENSIONS, parse_quantity
from ._writers import atomic_write

_NAME = r"""[A-Za-z0-9_-]+|"[^"]*"|'[^']*'"""
"""One part of a dotted TOML key: bare, or quoted."""
_PART = re.compile(_NAME)
_TABLE = re.compile(rf"^\s*(\[\[?)\s*((?:{_NAME})(?:\s*\.\s*(?:{_NAME}))*)\s*\]\]?\s*(?:#.*)?$")
"""A table header [name] or array-of-tables header [[name]]."""
_KEY = re.compile(rf"^(\s*)((?:{_NAME})(?:\s*\.\s*(?:{_NAME}))*)\s*=\s*(.*)$")
"""A `key = value` line: indentation, key, value and the rest of the line."""
_SCALAR = re.compile(r"""^("(?:[^"\\]|\\.)*"|'[^']*'|[^\s#\[{"']+)(\s*(?:#.*)?)$""")
"""A one-line scalar value (a string or a bare number) and the rest of its line."""
_DIMENSION_OF_UNIT = {dim.si: name for name, dim in DIMENSIONS.items()}


def calibrated_text(
    text: str, values: dict[str, float], units: dict[str, str], strings: dict | None = None
) -> str:
    """The TOML `text` with each `values` {key path: SI value} in place, in `units`
    {key path: SI unit}, and each `strings` {key path: str} (e.g. a file path made absolute).
    Raises `ConfigError` for a key whose value is not a one-line scalar (e.g. inside an
    inline table) or that the edited text does not hold."""
    literals = {key: _literal(value, units.get(key, "")) for key, value in values.items()}
    literals |= {key: json.dumps(value) for key, value in (strings or {}).items()}
    lines = text.splitlines()
    table, found = "", set()
    last = {"": (-1, "")}  # table path -> (last line defining something in it, its table)
    for number, line in enumerate(lines):
        header = _TABLE.match(line)
        if header:  # keys of an array of tables are no parameters: "[[" marks its name
            table = ("" if header.group(1) == "[" else "[[") + _dotted(header.group(2))
            last[table] = (number, table)
            continue
        assignment = _KEY.match(line)
        if not assignment:
            continue
        key = ".".join(filter(None, (table, _dotted(assignment.group(2)))))
        parts = key.split(".")
        for end in range(len(table.split(".")) if table else 0, len(parts)):
            last[".".join(parts[:end])] = (number, table)
        if key in literals:
            lines[number] = _replaced(assignment, literals[key], key)
            found.add(key)
    added: dict[int, list[str]] = {}
    appended: dict[str, list[str]] = {}
    for key in literals:
        if key in found:
            continue
        parent, name = key.rsplit(".", 1)
        literal = f"{literals[key]}  # fitted by debrisjax calibrate"
        if parent in last:  # after the last line of the parent, relative to that line's table
            number, where = last[parent]
            added.setdefault(number, []).append(
                f"{key.removeprefix(where).lstrip('.')} = {literal}"
            )
        else:
            appended.setdefault(parent, []).append(f"{name} = {literal}")
    for number in sorted(added, reverse=True):
        lines[number + 1 : number + 1] = added[number]
    for parent, new in appended.items():
        lines += ["", f"[{parent}]", *new]
    out = "\n".join(lines) + "\n"
    _check(out, values, units, strings or {})
    return out


def _replaced(assignment: re.Match, new: str, key: str) -> str:
    """The `key = value` line of `assignment` with the `new` TOML literal, its comment kept
    (at its column where the new value leaves room)."""
    scalar = _SCALAR.match(assignment.group(3))
    if scalar is None:
        raise ConfigError(
            f"calibrated.toml: {key} is not a one-line number or string in the config; write "
            "it as `name = value` in its table to have its fitted value put in",
            key=key,
        )
    rest = scalar.group(2)
    if rest.lstrip():
        gap = max(1, len(scalar.group(1)) + len(rest) - len(rest.lstrip()) - len(new))
        rest = " " * gap + rest.lstrip()
    return f"{assignment.group(1)}{assignment.group(2)} = {new}{rest}"


def _dotted(name: str) -> str:
    """A TOML key or table name, its parts unquoted and joined by '.': 'body . "aero"' ->
    'body.aero'."""
    return ".".join(part.strip("\"'") for part in _PART.findall(name))


def _literal(value: float, unit: str) -> str:
    return f'"{float(value)!r} {unit}"' if unit else repr(float(value))


def _check(text: str, values: dict[str, float], units: dict[str, str], strings: dict) -> None:
    """Every key of the edited `text` holds its new value (numbers to 1e-12 relative)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(
            f"calibrated.toml: cannot put {', '.join(values)} in the config's layout ({exc}); "
            "write each as `name = value` in its own table",
            key=next(iter(values), None),
        ) from None
    for key in (*values, *strings):
        node = data
        for part in key.split("."):
            node = node.get(part) if isinstance(node, dict) else None
        if key in strings:
            held = node == strings[key]
        else:
            if isinstance(node, str):
                node = parse_quantity(node, _DIMENSION_OF_UNIT[units.get(key, "")], key)
            held = isinstance(node, int | float) and math.isclose(node, values[key], rel_tol=1e-12)
        if not held:
            raise ConfigError(
                f"calibrated.toml: the new value of {key} could not be put in the config's "
                "layout; write it as `name = value` in its own table",
                key=key,
            )


FILE_KEYS = ("body.aero.table", "wind.profile", "calibration.file")
"""Config keys naming files relative to the config's folder."""


def write_calibrated_toml(path, config_path, values: dict[str, float], units) -> pathlib.Path:
    """Write `calibrated.toml` at `path`: the config at `config_path` with `values`, and the
    files it names by relative paths (`FILE_KEYS`) named by absolute paths, so that it reads
    the same files from its own folder."""
    config_path = pathlib.Path(config_path)
    text = config_path.read_text(encoding="utf-8")
    data, strings = tomllib.loads(text), {}
    for key in FILE_KEYS:
        node = data
        for part in key.split("."):
            node = node.get(part) if isinstance(node, dict) else None
        if isinstance(node, str) and not pathlib.Path(node).is_absolute():
            strings[key] = str(config_path.resolve().parent / node)
    return atomic_write(path, calibrated_text(text, values, units, strings))
