"""Gravity models g(Z) [m/s^2] on altitude Z [m], pointing down."""

import abc

import equinox as eqx
from jaxtyping import Array, ArrayLike, Float

from ._constants import EARTH_RADIUS, G0
from ._validation import check_range


class AbstractGravity(eqx.Module):
    """Downward gravitational acceleration as a function of altitude."""

    @abc.abstractmethod
    def __call__(self, z: ArrayLike) -> Float[Array, "..."]:
        """g(Z) [m/s^2] at altitude Z [m]."""


class ConstantGravity(AbstractGravity):
    """Uniform gravity g = g0 (default 9.80665 m/s^2)."""

    g0: float | Array = G0

    def __check_init__(self):
        check_range("simulation.g0", self.g0, low=0.0, low_inclusive=True, unit="m/s^2")

    def __call__(self, z: ArrayLike) -> Float[Array, "..."]:
        return self.g0 + 0.0 * z


class InverseSquareGravity(AbstractGravity):
    """g(Z) = g0 (R / (R + Z))^2 with R = 6356766 m (planar model only)."""

    g0: float | Array = G0
    radius: float | Array = EARTH_RADIUS

    def __check_init__(self):
        check_range("simulation.g0", self.g0, low=0.0, low_inclusive=True, unit="m/s^2")
        check_range("simulation.earth_radius", self.radius, low=0.0, unit="m")

    def __call__(self, z: ArrayLike) -> Float[Array, "..."]:
        return self.g0 * (self.radius / (self.radius + z)) ** 2
