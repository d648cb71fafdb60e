"""The breakup velocity increment: a random magnitude, isotropic in the vertical plane, added to
the vehicle's velocity at the failure time to give each fragment's release state.

Magnitude distributions: `Maxwell(sigma)` (the speed of a 3-D isotropic Gaussian velocity with
standard deviation `sigma` per component: mean 2 sigma sqrt(2 / pi)), `Fixed(value)`, and the
`debrisjax.distributions` `Uniform`, `TruncatedNormal` (a normal truncated at 0) and
`LogNormal`. Direction: an angle uniform on [0, 2 pi) in the (x, z) plane. The planar model has
no cross-range, so the whole increment lies in the plane (conservative for the downrange
spread).
"""

import math
import zlib

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, Float, PRNGKeyArray

from ..distributions import AbstractDistribution

MAGNITUDE_STREAM = zlib.crc32(b"breakup.delta_v") & 0x7FFFFFFF
DIRECTION_STREAM = zlib.crc32(b"breakup.direction") & 0x7FFFFFFF
"""Sub-streams of a sample's key (Dispersion groups use the CRC-32 of their names likewise)."""


class Maxwell(AbstractDistribution):
    """Maxwell-Boltzmann speed: |v| of v ~ N(0, sigma^2 I_3), `sigma` > 0 [m/s]."""

    sigma: float | Array

    @property
    def size(self) -> int:
        return 1

    def sample(self, key: PRNGKeyArray) -> Float[Array, " 1"]:
        v = self.sigma * jax.random.normal(key, (3,))
        return jnp.reshape(jnp.sqrt(jnp.sum(v**2)), (1,))

    def mean(self) -> Float[Array, " 1"]:
        return jnp.reshape(2.0 * self.sigma * math.sqrt(2.0 / math.pi), (1,))

    def covariance(self) -> Float[Array, "1 1"]:
        return jnp.reshape(self.sigma**2 * (3.0 * math.pi - 8.0) / math.pi, (1, 1))


class Fixed(AbstractDistribution):
    """Always `value` (e.g. 0: the fragments keep the vehicle's velocity)."""

    value: float | Array

    @property
    def size(self) -> int:
        return 1

    def sample(self, key: PRNGKeyArray) -> Float[Array, " 1"]:
        return jnp.reshape(jnp.asarray(self.value, float), (1,))

    def mean(self) -> Float[Array, " 1"]:
        return jnp.reshape(jnp.asarray(self.value, float), (1,))

    def covariance(self) -> Float[Array, "1 1"]:
        return jnp.zeros((1, 1))


class Breakup(eqx.Module):
    """The velocity increment of one fragment: `magnitude` [m/s] (a one-parameter
    distribution), direction uniform in the vertical plane."""

    magnitude: AbstractDistribution

    def sample(self, key: PRNGKeyArray) -> tuple[Float[Array, ""], Float[Array, ""]]:
        """(magnitude [m/s], direction [rad] from the downrange axis, counter-clockwise)."""
        dv = self.magnitude.sample(jax.random.fold_in(key, MAGNITUDE_STREAM))[0]
        angle = jax.random.uniform(
            jax.random.fold_in(key, DIRECTION_STREAM), (), float, 0.0, 2.0 * math.pi
        )
        return dv, angle


def release_velocity(speed, flight_path_angle, delta_v, direction, wind):
    """Air-relative release speed [m/s] and flight-path angle [rad] of fragments, arrays (k,):
    the vehicle's ground-relative velocity (`speed`, `flight_path_angle`) plus the increment
    (`delta_v`, `direction`), less the horizontal `wind` [m/s] at the release altitude."""
    u = speed * np.cos(flight_path_angle) + delta_v * np.cos(direction) - wind
    w = speed * np.sin(flight_path_angle) + delta_v * np.sin(direction)
    return np.hypot(u, w), np.arctan2(w, u)
