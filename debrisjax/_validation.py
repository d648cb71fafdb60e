"""Checks of user-supplied values that name the field, the value and the valid range.

`check_range` is for arguments that are not inputs of a fall (e.g. a footprint's contour
levels); the inputs of a fall have their ranges in `debrisjax._ranges`, read by the concrete
checks and by the solver's traced check alike. Checks run only on concrete values (Python or
NumPy numbers); under `jax.jit`, `jax.vmap` or `jax.grad` the values are tracers and skipped.
"""

import math

import jax
import numpy as np


def is_concrete(value) -> bool:
    """True when `value` holds no JAX tracer (so it can be inspected in Python)."""
    return not any(isinstance(leaf, jax.core.Tracer) for leaf in jax.tree_util.tree_leaves(value))


def _fmt(value) -> str:
    array = np.asarray(value)
    return repr(array.item()) if array.ndim == 0 else np.array2string(array, threshold=6)


def check_range(
    name: str,
    value,
    *,
    low: float = -math.inf,
    high: float = math.inf,
    low_inclusive: bool = False,
    high_inclusive: bool = True,
    unit: str = "",
) -> None:
    """Raise `ValueError` unless every element of `value` is finite and inside the range.

    The message names the field, the offending value and the valid range, e.g.
    ``body.mass = -3.0 kg is not valid: must be in (0, inf) kg``.
    """
    if not is_concrete(value):
        return
    array = np.asarray(value, dtype=float)
    ok = np.isfinite(array)
    ok &= (array > low) | ((array == low) & low_inclusive)
    ok &= (array < high) | ((array == high) & high_inclusive)
    if not np.all(ok):
        left = "[" if low_inclusive else "("
        right = "]" if high_inclusive and math.isfinite(high) else ")"
        suffix = f" {unit}" if unit else ""
        raise ValueError(
            f"{name} = {_fmt(value)}{suffix} is not valid: must be a finite number in "
            f"{left}{low:g}, {high:g}{right}{suffix}"
        )
