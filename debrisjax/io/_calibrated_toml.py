"""`calibrated.toml`: a config's own text with fitted values in place of its values.

The text is edited line by line, so the user's comments, order and layout stay: a key's value
is replaced on its line (its trailing comment kept), a key the config leaves out (e.g. a
CM_alpha derived from cp_cm_distance) is added at the end of its table, or in a new table at
the end of the file. Values are written in SI with their unit ("0.512 1/rad"). The result is
parsed back and each fitted key checked to hold its new value.
"""

import math
import pathlib
import re
import tomllib

from .._config_error import ConfigError
from ._units import DIMENSIONS, parse_quantity
from ._writers import atomic_write

_TABLE = re.compile(r"^\s*\[([^\[\]]+)\]\s*(?:#.*)?$")
_KEY = re.compile(
    r"""^(\s*)((?:[A-Za-z0-9_-]+|"[^"]*"|'[^']*')(?:\s*\.\s*(?:[A-Za-z0-9_-]+|"[^"]*"|'[^']*'))*)\s*=\s*(.*)$"""
)  # noqa: E501
_SCALAR = re.compile(r"""^("(?:[^"\\]|\\.)*"|'[^']*'|[^\s#\[{"']+)(\s*(?:#.*)?)$""")
"""A one-line scalar value (a string or a bare number) and the rest of its line."""
_PART = re.compile(r""""[^"]*"|'[^']*'|[^.\s]+""")
"""One part of a dotted key: quoted, or bare."""
_DIMENSION_OF_UNIT = {dim.si: name for name, dim in DIMENSIONS.items()}


def calibrated_text(text: str, values: dict[str, float], units: dict[str, str]) -> str:
    """The TOML `text` with each `values` {key path: SI value} in place, in `units`
    {key path: SI unit}. Raises `ConfigError` for a key whose value is not a one-line
    scalar (an inline table or array spanning it)."""
    lines = text.splitlines()
    table, last_line, found = "", {"": -1}, set()
    for number, line in enumerate(lines):
        header = _TABLE.match(line)
        if header:
            table = _dotted(header.group(1))
            last_line[table] = number
            continue
        assignment = _KEY.match(line)
        if not assignment:
            continue
        last_line[table] = number
        key = ".".join(filter(None, (table, _dotted(assignment.group(2)))))
        if key in values:
            scalar = _SCALAR.match(assignment.group(3))
            if scalar is None:
                raise ConfigError(
                    f"calibrated.toml: {key} is not a one-line number or string in the config; "
                    "write it as `name = value` in its table to have its fitted value put in",
                    key=key,
                )
            new = _literal(values[key], units.get(key, ""))
            rest = scalar.group(2)
            if rest.lstrip():  # keep the comment's column where the new value leaves room
                gap = max(1, len(scalar.group(1)) + len(rest) - len(rest.lstrip()) - len(new))
                rest = " " * gap + rest.lstrip()
            lines[number] = f"{assignment.group(1)}{assignment.group(2)} = {new}{rest}"
            found.add(key)
    added: dict[str, list[str]] = {}
    for key in values:
        if key not in found:
            parent, name = key.rsplit(".", 1)
            added.setdefault(parent, []).append(
                f"{name} = {_literal(values[key], units.get(key, ''))}  # fitted by debrisjax "
                "calibrate"
            )
    for parent in sorted(added, key=lambda p: -last_line.get(p, len(lines))):
        if parent in last_line:
            lines[last_line[parent] + 1 : last_line[parent] + 1] = added[parent]
    new_tables = [p for p in added if p not in last_line]
    for parent in new_tables:
        lines += ["", f"[{parent}]", *added[parent]]
    out = "\n".join(lines) + "\n"
    _check(out, values, units)
    return out


def _dotted(name: str) -> str:
    """A TOML key or table name, its parts unquoted and joined by '.': 'body . "aero"' ->
    'body.aero'."""
    return ".".join(part.strip("\"'") for part in _PART.findall(name))


def _literal(value: float, unit: str) -> str:
    return f'"{float(value)!r} {unit}"' if unit else repr(float(value))


def _check(text: str, values: dict[str, float], units: dict[str, str]) -> None:
    """Every fitted key of the edited `text` holds its value (to 1e-12 relative)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"calibrated.toml: the edited config is not valid TOML ({exc})") from None
    for key, value in values.items():
        node = data
        for part in key.split("."):
            node = node.get(part) if isinstance(node, dict) else None
        if isinstance(node, str):
            node = parse_quantity(node, _DIMENSION_OF_UNIT[units.get(key, "")], key)
        if not isinstance(node, int | float) or not math.isclose(node, value, rel_tol=1e-12):
            raise ConfigError(
                f"calibrated.toml: the fitted value of {key} could not be put in the config's "
                "layout; write it as `name = value` in its own table",
                key=key,
            )


def write_calibrated_toml(path, config_path, values: dict[str, float], units) -> pathlib.Path:
    """Write `calibrated.toml` at `path`: the config at `config_path` with `values`."""
    text = pathlib.Path(config_path).read_text(encoding="utf-8")
    return atomic_write(path, calibrated_text(text, values, units))
