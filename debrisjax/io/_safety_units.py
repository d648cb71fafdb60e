"""Safety-area quantities with units: the core's dimensions plus force [N] and population
density [1/m^2], which `debrisjax.io.parse_quantity` does not cover."""

import math

from .._config_error import ConfigError
from ._units import PARSE_ERRORS, parse_quantity, registry

EXTRA_DIMENSIONS = {
    "force": ("a force", {"kilogram": 1, "meter": 1, "second": -2}, "N", "250 kN"),
    "per_area": ("a population density", {"meter": -2}, "1/m^2", "120 /km^2"),
}
"""Dimension name -> (description, SI base units, SI unit, example)."""


def quantity(value, dimension: str, key: str) -> float:
    """The SI magnitude of a config value (number: SI; string: with units) of `dimension`, a
    dimension of `debrisjax.io` or of `EXTRA_DIMENSIONS`. Raises `ConfigError` naming `key`."""
    if dimension not in EXTRA_DIMENSIONS:
        return parse_quantity(value, dimension, key)
    description, base_units, si, example = EXTRA_DIMENSIONS[dimension]
    fail = ConfigError(
        f"{key} = {value!r}: expected {description} (e.g. '{example}' or a number in {si})",
        key=key,
    )
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise fail
    if isinstance(value, str):
        try:
            base = registry().Quantity(value.strip()).to_base_units()
        except PARSE_ERRORS:
            raise fail from None
        if dict(base.unit_items()) != base_units:
            raise fail
        value = base.magnitude
    if not math.isfinite(float(value)):
        raise ConfigError(f"{key} = {value!r}: must be finite", key=key)
    return float(value)


def unit_scale(unit: str, dimension: str, key: str) -> float:
    """The SI value of one `unit` of `dimension` (e.g. 'km' -> 1000.0 for a length)."""
    return quantity(f"1 ({unit})", dimension, key)
