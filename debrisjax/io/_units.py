"""Quantities with units at the I/O edge: "10 km", "45 deg", "8 deg/s" -> SI magnitudes.

A plain number is taken as SI (m, kg, s, rad, rad/s, ...). A string is parsed by pint and
converted to SI; its units must match the expected dimension exactly in SI base units, so that
radians are told apart from pure numbers ("8 deg/s" is a rate, "1 Hz" is not).
"""

import functools
import math
import os
import pathlib
import re
import tokenize
from typing import NamedTuple

import pint

from .._config_error import ConfigError


@functools.cache
def registry() -> pint.UnitRegistry:
    """The package's unit registry (pint's bundled definitions; nothing is downloaded), made on
    first use. Where a cache folder is set (DEBRISJAX_CACHE_DIR, else JAX's persistent
    compilation cache folder, as the CLI sets it), pint keeps its parsed definitions in
    `pint/` there: building the registry then takes 0.01 s instead of 0.15 s. pint writes
    its cache files in place, so a process may meet another's half-written file: any failure
    of the cached registry falls back to building it afresh."""
    import jax

    folder = os.environ.get("DEBRISJAX_CACHE_DIR") or jax.config.jax_compilation_cache_dir
    if folder:
        try:
            return pint.UnitRegistry(cache_folder=pathlib.Path(folder) / "pint")
        except Exception:  # noqa: BLE001  (a cache must never stop a run)
            pass
    return pint.UnitRegistry()


class Dimension(NamedTuple):
    """What a dimension is called, its SI base units and an example."""

    description: str
    base_units: dict
    si: str
    example: str


DIMENSIONS = {
    "length": Dimension("a length", {"meter": 1}, "m", "10 km"),
    "mass": Dimension("a mass", {"kilogram": 1}, "kg", "100 kg"),
    "speed": Dimension("a speed", {"meter": 1, "second": -1}, "m/s", "300 m/s"),
    "angle": Dimension("an angle", {"radian": 1}, "rad", "30 deg"),
    "angular_rate": Dimension("an angular rate", {"radian": 1, "second": -1}, "rad/s", "8 deg/s"),
    "area": Dimension("an area", {"meter": 2}, "m^2", "0.07 m^2"),
    "inertia": Dimension("a moment of inertia", {"kilogram": 1, "meter": 2}, "kg m^2", "50 kg*m^2"),
    "density": Dimension("a density", {"kilogram": 1, "meter": -3}, "kg/m^3", "1.2 kg/m^3"),
    "time": Dimension("a time", {"second": 1}, "s", "1 h"),
    "per_angle": Dimension("a slope per angle", {"radian": -1}, "1/rad", "0.035 /deg"),
    "dimensionless": Dimension("a dimensionless number", {}, "", "0.4"),
}
"""The dimensions a config value may have, keyed by the name `parse_quantity` takes."""

# pint raises many kinds of exception on malformed expressions (its own errors, tokenizer
# errors, assertion errors of its parser); all of them mean "not a quantity".
PARSE_ERRORS = (
    pint.PintError, ValueError, TypeError, SyntaxError, AssertionError, AttributeError,
    KeyError, IndexError, ZeroDivisionError, OverflowError, tokenize.TokenError,
)  # fmt: skip


MAX_QUANTITY_CHARS = 200
"""Longest quantity string parsed: pint's parser takes time quadratic in the length."""
_INTEGER = re.compile(r"(?<![\w.])(?<![eE][-+])(\d[\d_]*)(?![\w.])")
"""An integer literal (not part of a float, a name or an exponent of a float)."""


def _with_float_literals(text: str) -> str:
    """`text` with every integer literal written as a float ("10 km" -> "10.0 km"): pint
    computes powers of integers exactly, so "10**10**10 kg" would never end; powers of floats
    overflow at once."""
    return _INTEGER.sub(r"\1.0", text)


def allowed(dimension: str) -> str:
    """What a value of `dimension` may look like, for error messages."""
    dim = DIMENSIONS[dimension]
    if not dim.si:
        return f"expected {dim.description} (e.g. {dim.example})"
    return f"expected {dim.description} (e.g. '{dim.example}' or a number in {dim.si})"


def parse_quantity(value, dimension: str, key: str) -> float:
    """The SI magnitude of a config value of the given `dimension` (a key of `DIMENSIONS`).

    `value` is a number (already SI) or a string with units of at most `MAX_QUANTITY_CHARS`
    characters. Raises `ConfigError` naming `key` for bools, non-numbers, unparseable or
    too long strings, wrong dimensions and NaN/inf.
    """
    if dimension not in DIMENSIONS:
        raise KeyError(f"unknown dimension {dimension!r}; expected one of {sorted(DIMENSIONS)}")
    dim = DIMENSIONS[dimension]
    fail = ConfigError(f"{key} = {value!r}: {allowed(dimension)}", key=key)
    if isinstance(value, bool):
        raise fail
    if isinstance(value, int | float):
        try:
            magnitude = float(value)
        except OverflowError:  # an integer beyond the float range
            magnitude = math.inf
    elif isinstance(value, str):
        if len(value) > MAX_QUANTITY_CHARS:
            raise ConfigError(
                f"{key} = {value[:40]!r}... ({len(value)} characters): a quantity may have at "
                f"most {MAX_QUANTITY_CHARS} characters; {allowed(dimension)}",
                key=key,
            )
        try:
            base = registry().Quantity(_with_float_literals(value.strip())).to_base_units()
            units = {name: power for name, power in base.unit_items()}
            magnitude = float(base.magnitude)
        except PARSE_ERRORS:
            raise fail from None
        if units != dim.base_units:
            raise fail
    else:
        raise fail
    if not math.isfinite(magnitude):
        raise ConfigError(f"{key} = {value!r}: must be finite; {allowed(dimension)}", key=key)
    return magnitude
