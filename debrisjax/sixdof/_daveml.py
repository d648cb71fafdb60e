"""A DAVE-ML 2.0 function (AIAA S-119, https://daveml.org) evaluated in JAX: the parsed
structure of one file (`debrisjax.io.load_daveml` builds it) and its evaluation in the file's
own units.

An expression is a nested tuple: ("ci", varID) | ("cn", value) | (op, *arguments), with op a
MathML content operator (`OPERATORS`, `RELATIONS`), ("piecewise", ((value, condition), ...),
otherwise) with `otherwise` None for NaN, or ("table", table, *arguments) for a gridded table
(`GriddedTable`) of the arguments."""

import functools
from typing import NamedTuple

import equinox as eqx
import jax.numpy as jnp


def _minus(*args):
    return -args[0] if len(args) == 1 else args[0] - args[1]


OPERATORS = {
    "plus": lambda *args: functools.reduce(jnp.add, args),
    "minus": _minus,
    "times": lambda *args: functools.reduce(jnp.multiply, args),
    "divide": jnp.divide,
    "power": jnp.power,
    "abs": jnp.abs,
    "sqrt": jnp.sqrt,
    "sin": jnp.sin,
    "cos": jnp.cos,
    "tan": jnp.tan,
    "arcsin": jnp.arcsin,
    "arccos": jnp.arccos,
    "arctan": jnp.arctan,
    "exp": jnp.exp,
    "ln": jnp.log,
    "floor": jnp.floor,
    "ceiling": jnp.ceil,
    "min": lambda *args: functools.reduce(jnp.minimum, args),
    "max": lambda *args: functools.reduce(jnp.maximum, args),
}
"""MathML content operators on numbers: name -> function of the evaluated arguments."""

RELATIONS = {
    "lt": jnp.less,
    "leq": jnp.less_equal,
    "gt": jnp.greater,
    "geq": jnp.greater_equal,
    "eq": jnp.equal,
    "neq": jnp.not_equal,
    "and": lambda *args: functools.reduce(jnp.logical_and, args),
    "or": lambda *args: functools.reduce(jnp.logical_or, args),
    "not": jnp.logical_not,
}
"""MathML relations and logical operators (conditions of a piecewise)."""


class GriddedTable(NamedTuple):
    """A DAVE-ML gridded table with linear interpolation: `breakpoints` one strictly
    increasing tuple per argument (in the function's order of independentVarRef), `data` the
    values flattened with the last argument varying fastest, `extrapolate` per argument
    "neither" (hold the end values) | "min" | "max" | "both" (linear beyond that end), and the
    optional `limits` (min, max) per argument (None: none) applied before the lookup."""

    breakpoints: tuple[tuple[float, ...], ...]
    data: tuple[float, ...]
    extrapolate: tuple[str, ...]
    limits: tuple[tuple[float | None, float | None], ...]


def clip(value, low, high):
    """`value` limited to [low, high]; a bound None is no bound."""
    value = value if low is None else jnp.maximum(value, low)
    return value if high is None else jnp.minimum(value, high)


def _bracket(points, extrapolate, x):
    """(lower index i, fraction t) with x = points[i] + t (points[i + 1] - points[i]);
    t is clamped to [0, 1] at an end that does not extrapolate."""
    points = jnp.asarray(points, float)
    if points.shape[0] == 1:
        return jnp.asarray(0), 0.0 * x
    i = jnp.clip(jnp.searchsorted(points, x, side="right") - 1, 0, points.shape[0] - 2)
    t = (x - points[i]) / (points[i + 1] - points[i])
    low = -jnp.inf if extrapolate in ("min", "both") else 0.0
    high = jnp.inf if extrapolate in ("max", "both") else 1.0
    return i, jnp.clip(t, low, high)


def interpolate(table: GriddedTable, *arguments):
    """The multilinear interpolation of `table` at `arguments` (one scalar each)."""
    shape = tuple(len(points) for points in table.breakpoints)
    values = jnp.asarray(table.data, float).reshape(shape)
    for points, extrapolate, (low, high), x in zip(
        table.breakpoints, table.extrapolate, table.limits, arguments, strict=True
    ):
        i, t = _bracket(points, extrapolate, clip(x, low, high))
        below = jnp.take(values, i, axis=0)
        above = jnp.take(values, jnp.minimum(i + 1, len(points) - 1), axis=0)
        values = below + t * (above - below)
    return values


def _piecewise(pieces, otherwise, values):
    result = jnp.nan if otherwise is None else evaluate_expression(otherwise, values)
    for value, condition in reversed(pieces):
        test = evaluate_expression(condition, values)
        result = jnp.where(test, evaluate_expression(value, values), result)
    return result


def evaluate_expression(expression, values: dict):
    """The value of one expression given `values` {varID: value} of the variables it uses."""
    op, *args = expression
    if op == "ci":
        return values[args[0]]
    if op == "cn":
        return args[0]
    if op == "piecewise":
        return _piecewise(args[0], args[1], values)
    if op == "table":
        return interpolate(args[0], *(evaluate_expression(arg, values) for arg in args[1:]))
    function = OPERATORS.get(op) or RELATIONS[op]
    return function(*(evaluate_expression(arg, values) for arg in args))


class DaveMLFunction(eqx.Module):
    """One DAVE-ML file's model, in the file's own units.

    - `constants`: {varID: value} of the variables with an initialValue and no calculation
      (an input's initialValue is its default); a pytree of floats, so that it can be
      vmapped or differentiated.
    - `calculations`: ((varID, expression), ...) in dependency order.
    - `inputs`: {name: varID} of the variables marked isInput (by their AIAA standard name
      where they have one).
    - `outputs`: {name: varID} of the variables marked isOutput.
    - `units`: {varID: unit as written in the file}; `to_si`: {varID: SI value of one unit}
      (e.g. 0.3048 for "ft"); `limits`: {varID: (minValue, maxValue)}, None where absent.
    - `name`: the file header's name (for messages).
    """

    constants: dict[str, float]
    calculations: tuple = eqx.field(static=True)
    inputs: dict[str, str] = eqx.field(static=True)
    outputs: dict[str, str] = eqx.field(static=True)
    units: dict[str, str] = eqx.field(static=True)
    to_si: dict[str, float] = eqx.field(static=True)
    limits: dict[str, tuple] = eqx.field(static=True, default_factory=dict)
    name: str = eqx.field(static=True, default="")

    def output(self, values: dict, name: str, default=None):
        """The output `name` (AIAA name) from `evaluate_daveml`'s `values` in SI, or `default`
        where the function has no such output."""
        var_id = self.outputs.get(name)
        return default if var_id is None else values[var_id] * self.to_si[var_id]

    def input_id(self, key: str) -> str:
        """The varID of input `key` (an input's name or varID)."""
        if key in self.inputs:
            return self.inputs[key]
        if key in self.inputs.values():
            return key
        known = sorted(self.inputs)
        raise ValueError(f"DAVE-ML function {self.name!r}: no input {key!r} (inputs: {known})")


def evaluate_daveml(function: DaveMLFunction, inputs: dict) -> dict:
    """Every variable {varID: value} of `function` in the file's units, from `inputs` {input
    name or varID: value in the file's units}; an input not given takes its initialValue.
    Every variable is limited to its [minValue, maxValue] after it is computed or given (the
    DAVE-ML 2.0 rule). Traceable; raises `ValueError` for an unknown input or a missing one."""
    given = {function.input_id(key): value for key, value in inputs.items()}
    values = {**function.constants, **given}
    missing = [key for key, var_id in function.inputs.items() if var_id not in values]
    if missing:
        raise ValueError(f"DAVE-ML function {function.name!r}: inputs {missing} not given")
    no_limit = (None, None)
    values = {
        key: clip(value, *function.limits.get(key, no_limit)) for key, value in values.items()
    }
    for var_id, expression in function.calculations:
        value = evaluate_expression(expression, values)
        values[var_id] = clip(value, *function.limits.get(var_id, no_limit))
    return values
