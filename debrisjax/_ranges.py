"""The valid range of every checked input, by config key path: the one table that both the
concrete checks (config files, constructors) and the traced check of the solver read.

A concrete value outside its range raises `ValueError` naming the key, the value and the
range. A traced value (under `jax.jit`, `jax.vmap`, `jax.grad`) outside its range gives the
fall the status "non_physical" and the index of the first failing key (`INPUT_KEYS`), and
is replaced by the range's `safe` value before anything is computed from it, so that no NaN
or overflow of a bad batch element reaches the gradients of the others.

The bounds are physical: a fragment from a milligram flake to a whole stage (1e-6 to 1e8 kg,
0.1 mm to 1 km), tolerances at which the step-size control still controls something.
"""

import math
import operator
from collections.abc import Mapping
from typing import NamedTuple

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, Bool, Int

from ._validation import is_concrete

INF = math.inf


class Range(NamedTuple):
    """The valid values of one input: finite, between `low` and `high` (each bound included
    or not), in SI `unit`; `safe` is a valid value that stands in for an invalid one."""

    low: float | Array = -INF
    high: float | Array = INF
    low_inclusive: bool = False
    high_inclusive: bool = True
    unit: str = ""
    safe: float | Array = 1.0

    def contains(self, value, xp=jnp) -> Bool[Array, ""]:
        """True when every element of `value` is finite and inside the range; `xp` is
        `jax.numpy` (traceable) or `numpy` (concrete values, also under an outer jit)."""
        value = xp.asarray(value, float)
        above = (value >= self.low) if self.low_inclusive else (value > self.low)
        below = (value <= self.high) if self.high_inclusive else (value < self.high)
        return xp.all(xp.isfinite(value) & above & below)

    def text(self) -> str:
        """The range as written in messages, e.g. '(0, 1e+08] kg'."""
        left = "[" if self.low_inclusive and math.isfinite(self.low) else "("
        right = "]" if self.high_inclusive and math.isfinite(self.high) else ")"
        unit = f" {self.unit}" if self.unit else ""
        return f"{left}{float(self.low):g}, {float(self.high):g}{right}{unit}"


def _positive(high, unit, safe=1.0, low=0.0):
    return Range(low, high, low_inclusive=low > 0.0, unit=unit, safe=safe)


def _finite(unit, safe=0.0):
    return Range(unit=unit, safe=safe)


def _non_negative(unit="", high=INF, safe=0.0):
    return Range(0.0, high, low_inclusive=True, unit=unit, safe=safe)


RANGES: Mapping[str, Range] = {
    "body.mass": _positive(1e8, "kg", low=1e-6),
    "body.length": _positive(1e3, "m", low=1e-4),
    "body.radius": _positive(1e3, "m", low=1e-4),
    "body.reference_area": _positive(1e7, "m^2", low=1e-8),
    "body.inertia": _positive(1e16, "kg m^2", low=1e-18),
    "body.cp_cm_distance": Range(-1e3, 1e3, True, True, "m", 0.0),
    "body.aero.CD0": _non_negative(high=1e3),
    "body.aero.CL_alpha": _non_negative("1/rad", high=1e3),
    "body.aero.CW": _non_negative(high=1e3),
    "body.aero.CM_alpha": Range(-1e3, 1e3, True, True, "1/rad", 0.0),
    "body.aero.CMq": Range(-1e4, 0.0, True, True, "", 0.0),
    "body.aero.CD": _non_negative(high=1e3),
    "body.aero.table": _finite(""),
    "initial.x": Range(-1e8, 1e8, True, True, "m", 0.0),
    "initial.altitude": _finite("m", 1e3),
    "initial.speed": _non_negative("m/s", high=2e4),
    "initial.flight_path_angle": Range(-1e3, 1e3, True, True, "rad", 0.0),
    "initial.angle_of_attack": Range(-1e3, 1e3, True, True, "rad", 0.0),
    "initial.pitch_rate": Range(-1e4, 1e4, True, True, "rad/s", 0.0),
    "atmosphere.density": _non_negative("kg/m^3", high=1e3, safe=1.0),
    "atmosphere.scale_height": _positive(1e7, "m", safe=8e3),
    "atmosphere.density_scale": _positive(1e6, ""),
    "atmosphere.temperature": _positive(1e5, "K", safe=288.15),
    "wind.speed": Range(-1e3, 1e3, True, True, "m/s", 0.0),
    "wind.profile.speed": Range(-1e3, 1e3, True, True, "m/s", 0.0),
    "wind.profile.altitude": Range(-1e4, 1e6, True, True, "m", 0.0),
    "simulation.ground_altitude": Range(-1e4, 1e5, True, True, "m", 0.0),
    "simulation.g0": _non_negative("m/s^2", high=1e3, safe=9.80665),
    "simulation.earth_radius": _positive(1e9, "m", safe=6.356766e6),
    "simulation.rtol": Range(1e-14, 1e-2, True, True, "", 1e-8),
    "simulation.atol": Range(0.0, 1e-2, False, True, "", 1e-8),
    "simulation.max_time": _positive(1e7, "s", safe=1.0),
    "simulation.output_step": _positive(1e7, "s"),
    "body.span": _positive(1e3, "m", low=1e-4),
    "body.chord": _positive(1e3, "m", low=1e-4),
    "body.products_of_inertia": Range(-1e16, 1e16, True, True, "kg m^2", 0.0),
    **{
        f"body.aero.{c}": Range(-1e3, 1e3, True, True, "", 0.0)
        for c in ("CY", "CL", "Cl", "Cm", "Cn")
    },
    **{f"body.aero.{c}": Range(-1e4, 0.0, True, True, "", 0.0) for c in ("Clp", "Cmq", "Cnr")},
    **{f"body.aero.{c}": Range(-1e4, 1e4, True, True, "", 0.0) for c in ("Clr", "Cnp")},
    "site.latitude": Range(-0.5 * math.pi, 0.5 * math.pi, True, True, "rad", 0.0),
    "site.longitude": Range(-1e3, 1e3, True, True, "rad", 0.0),
    "site.heading": Range(-1e3, 1e3, True, True, "rad", 0.0),
    "initial.velocity_ned": Range(-2e4, 2e4, True, True, "m/s", 0.0),
    "initial.euler": Range(-1e3, 1e3, True, True, "rad", 0.0),
    "initial.rates": Range(-1e4, 1e4, True, True, "rad/s", 0.0),
    "site.altitude": Range(-1e4, 1e5, True, True, "m", 0.0),
    "initial.heading": Range(-1e3, 1e3, True, True, "rad", 0.0),
    "initial.quaternion": Range(-1e3, 1e3, True, True, "", 0.0),
    "wind.direction_from": Range(-1e3, 1e3, True, True, "rad", 0.0),
    "wind.speed_factor": _non_negative(high=10.0, safe=1.0),
    "wind.rotation": Range(-1e3, 1e3, True, True, "rad", 0.0),
}
"""Key path -> valid range. Keys are the config's (`site.altitude`, `initial.heading`,
`initial.quaternion` and `wind.direction_from` are read by 6-DOF configs only, never traced;
the 6-DOF config's inertia components body.Ixx ... body.Iyz are checked against
`body.inertia` and `body.products_of_inertia`, its NED winds against `wind.speed` and
`wind.profile.speed`); `initial.altitude` and
`simulation.ground_altitude` are further bounded by `Environment.release_range` (above the
ground, at most the atmosphere model's top) and `Environment.ground_range`."""

CONFIG_ONLY_KEYS = ("site.altitude", "initial.heading", "initial.quaternion", "wind.direction_from")
"""Keys that only the config reader checks (6-DOF configs): no core object holds them."""

INPUT_KEYS: tuple[str, ...] = tuple(RANGES)
"""The keys in a fixed order: `Impact.invalid_input` indexes this tuple (-1: none)."""


def _fmt(value) -> str:
    array = np.asarray(value)
    return repr(array.item()) if array.ndim == 0 else np.array2string(array, threshold=6)


def invalid_message(key: str, value, valid: Range | None = None) -> str:
    """'body.mass = -3.0 kg is not valid: must be a finite number in (1e-06, 1e+08] kg'."""
    valid = RANGES[key] if valid is None else valid
    unit = f" {valid.unit}" if valid.unit else ""
    return f"{key} = {_fmt(value)}{unit} is not valid: must be a finite number in {valid.text()}"


def check(key: str, value, valid: Range | None = None) -> None:
    """Raise `ValueError` (see `invalid_message`) unless the concrete `value` is valid.
    Traced values are not checked here: see `first_invalid`."""
    if not is_concrete((value, valid)):
        return
    valid = RANGES[key] if valid is None else valid
    if not bool(valid.contains(value, np)):
        raise ValueError(invalid_message(key, value, valid))


class Checked(NamedTuple):
    """One checked input: its config `key`, its attribute `path` inside the object checked
    (e.g. 'aero.CD0'), and its range (default `RANGES[key]`)."""

    key: str
    path: str
    valid: Range | None = None

    @property
    def range(self) -> Range:
        return RANGES[self.key] if self.valid is None else self.valid


def under(prefix: str, fields) -> tuple[Checked, ...]:
    """`fields` of an attribute `prefix` (e.g. 'aero'), with paths relative to its owner."""
    return tuple(Checked(f.key, f"{prefix}.{f.path}", f.valid) for f in fields)


def check_all(obj, fields) -> None:
    """The concrete check of every field of `obj`."""
    for f in fields:
        check(f.key, operator.attrgetter(f.path)(obj), f.valid)


def first_invalid(obj, fields) -> Int[Array, ""]:
    """The index in `INPUT_KEYS` of the first invalid field of `obj`, or -1. Traceable."""
    code = jnp.asarray(-1)
    for f in reversed(fields):
        leaf = jax.lax.stop_gradient(jnp.asarray(operator.attrgetter(f.path)(obj), float))
        code = jnp.where(f.range.contains(leaf), code, INPUT_KEYS.index(f.key))
    return code


def sanitized(obj, fields):
    """`obj` with each invalid traced field replaced by its range's `safe` value (the
    gradient with respect to a replaced value is zero, never NaN). Concrete fields were
    checked when their object was made and are left as they are (constants of the
    program)."""
    fields = [f for f in fields if not is_concrete(operator.attrgetter(f.path)(obj))]
    getters = [operator.attrgetter(f.path) for f in fields]
    leaves = [g(obj) for g in getters]
    safe = [
        jnp.where(
            f.range.contains(jax.lax.stop_gradient(leaf)), jnp.asarray(leaf, float), f.range.safe
        )
        for f, leaf in zip(fields, leaves, strict=True)
    ]
    return eqx.tree_at(lambda o: [g(o) for g in getters], obj, safe)
