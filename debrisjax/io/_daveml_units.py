"""The units of DAVE-ML files (AIAA S-119 unit strings) to SI: a unit is a product of
symbols with optional integer powers, an underscore starting the denominator ("ft_s2" is
ft/s^2, "slugft2" slug ft^2, "_rad" per radian, "nd" a pure number)."""

import math
import re

SYMBOLS = {
    "ft": 0.3048,
    "in": 0.0254,
    "nmi": 1852.0,
    "m": 1.0,
    "km": 1000.0,
    "slug": 14.59390294,  # NASA TM-2015-218675's value
    "lbm": 0.45359237,
    "kg": 1.0,
    "lbf": 0.45359237 * 9.80665,
    "N": 1.0,
    "Pa": 1.0,
    "s": 1.0,
    "sec": 1.0,
    "min": 60.0,
    "hr": 3600.0,
    "kts": 1852.0 / 3600.0,
    "rad": 1.0,
    "deg": math.pi / 180.0,
    "nd": 1.0,
}
"""SI value of each unit symbol: ft = 0.3048 m, slug = 14.59390294 kg, lbf = lbm g0."""

_SYMBOL = re.compile(
    "(" + "|".join(sorted(map(re.escape, SYMBOLS), key=len, reverse=True)) + r")(\d*)"
)


def _product(text: str) -> float | None:
    """The SI value of a product of symbols with powers ("slugft2"), None if not one."""
    value, position = 1.0, 0
    while position < len(text):
        found = _SYMBOL.match(text, position)
        if found is None:
            return None
        value *= SYMBOLS[found.group(1)] ** int(found.group(2) or 1)
        position = found.end()
    return value


def unit_to_si(unit: str) -> float | None:
    """The SI value of one `unit` (e.g. 0.3048 for "ft", 0.3048 for "ft_s"), None if it is
    not made of `SYMBOLS`."""
    numerator, *denominators = unit.strip().split("_")
    values = [_product(numerator), *(_product(part) for part in denominators)]
    if any(value is None for value in values) or (not unit.strip()) or "" in denominators:
        return None
    result = values[0]
    for value in values[1:]:
        result /= value
    return result
