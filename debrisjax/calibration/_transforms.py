"""Bounds by parameter transforms: each fitted key lives in an unbounded coordinate z that maps
onto the open interior of its valid range (`debrisjax._ranges`, the one table), scaled so that
z = 0 is the start and dp/dz there is the key's scale (docs/calibration.md, "Transforms")."""

import math
from collections.abc import Sequence

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .._ranges import RANGES


def valid_bounds(key: str) -> tuple[float, float]:
    """(low, high) [SI] of a fitted key: its valid range, unbounded for keys outside the
    table (track.t0)."""
    valid = RANGES.get(key)
    return (-math.inf, math.inf) if valid is None else (float(valid.low), float(valid.high))


def to_unbounded(p, low: float, high: float):
    """phi(p): log(p - low) below a lower bound, -log(high - p) under an upper bound,
    logit((p - low) / (high - low)) inside an interval, p itself when unbounded."""
    if math.isfinite(low) and math.isfinite(high):
        s = (p - low) / (high - low)
        return jnp.log(s) - jnp.log1p(-s)
    if math.isfinite(low):
        return jnp.log(p - low)
    if math.isfinite(high):
        return -jnp.log(high - p)
    return p


def from_unbounded(u, low: float, high: float):
    """The inverse of `to_unbounded`: R -> (low, high)."""
    if math.isfinite(low) and math.isfinite(high):
        return low + (high - low) * jax.nn.sigmoid(u)
    if math.isfinite(low):
        return low + jnp.exp(u)
    if math.isfinite(high):
        return high - jnp.exp(-u)
    return u


def key_scale(value: float) -> float:
    """The scale [SI] of one unit of z at the start: |value|, or 1 for a zero start."""
    return abs(value) if value != 0.0 else 1.0


class Coordinates(eqx.Module):
    """The map z (k,) -> p (k,) [SI] of the fitted keys:
    p_k = phi_k^-1(phi_k(start_k) + z_k scale_k / phi_k'(start_k)), so that p(0) = start and
    dp_k/dz_k = scale_k at z = 0; p stays strictly inside (low_k, high_k) for every z."""

    bounds: tuple[tuple[float, float], ...] = eqx.field(static=True)
    origin: jax.Array
    slope: jax.Array

    def __init__(self, keys: Sequence[str], start, bounds=None):
        self.bounds = tuple(valid_bounds(key) for key in keys) if bounds is None else bounds
        start = np.asarray(start, float)
        for key, value, (low, high) in zip(keys, start.tolist(), self.bounds, strict=True):
            if not low < value < high:
                raise ValueError(
                    f"{key} = {value!r} starts on or outside the bounds ({low:g}, {high:g}) "
                    "of the fit (the valid range, or a uniform prior): give a start inside"
                )
        origin, derivative = [], []
        for value, (low, high) in zip(start, self.bounds, strict=True):
            phi = lambda p, low=low, high=high: to_unbounded(p, low, high)  # noqa: E731
            origin.append(phi(value))
            derivative.append(jax.grad(phi)(value))
        self.origin = jnp.asarray(origin, float)
        scales = np.array([key_scale(v) for v in start])
        self.slope = jnp.asarray(scales, float) * jnp.asarray(derivative, float)

    def values(self, z):
        """p (k,) [SI] at z (k,)."""
        u = self.origin + z * self.slope
        return jnp.stack(
            [from_unbounded(u[i], low, high) for i, (low, high) in enumerate(self.bounds)]
        )

    def coordinates(self, p):
        """z (k,) at p (k,) [SI], each strictly inside its bounds."""
        u = jnp.stack([to_unbounded(p[i], lo, hi) for i, (lo, hi) in enumerate(self.bounds)])
        return (u - self.origin) / self.slope

    def log_jacobian(self, z):
        """log |det dp/dz| at z (the change of variables of a density)."""
        diagonal = jnp.diagonal(jax.jacfwd(self.values)(z))
        return jnp.sum(jnp.log(jnp.abs(diagonal)))
