"""Gravity models g(Z) [m/s^2] on altitude Z [m], pointing down."""

import abc

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array, ArrayLike, Float

from ._constants import EARTH_RADIUS, G0
from ._ranges import Checked, check_all


class AbstractGravity(eqx.Module):
    """Downward gravitational acceleration as a function of altitude."""

    @abc.abstractmethod
    def __call__(self, z: ArrayLike) -> Float[Array, "..."]:
        """g(Z) [m/s^2] at altitude Z [m]."""

    @abc.abstractmethod
    def checked_fields(self) -> tuple[Checked, ...]:
        """The inputs with a valid range (`debrisjax._ranges`), paths relative to the model."""

    @abc.abstractmethod
    def is_uniform(self) -> bool:
        """True when g is the same at every altitude, whatever the values of the fields."""

    @abc.abstractmethod
    def ballistic_apogee(self, z: ArrayLike, w: ArrayLike) -> Float[Array, "..."]:
        """Highest altitude [m] reached in vacuum from altitude z [m] at vertical speed
        w >= 0 [m/s] (inf when the body escapes)."""


class ConstantGravity(AbstractGravity):
    """Uniform gravity g = g0 (default 9.80665 m/s^2)."""

    g0: float | Array = G0

    def __check_init__(self):
        check_all(self, self.checked_fields())

    def checked_fields(self) -> tuple[Checked, ...]:
        return (Checked("simulation.g0", "g0"),)

    def is_uniform(self) -> bool:
        return True

    def __call__(self, z: ArrayLike) -> Float[Array, "..."]:
        return self.g0 + 0.0 * z

    def ballistic_apogee(self, z: ArrayLike, w: ArrayLike) -> Float[Array, "..."]:
        """z + w^2 / (2 g0) (inf for g0 = 0 and w > 0)."""
        return z + jnp.where(w > 0, w**2 / (2.0 * self.g0), 0.0)


class InverseSquareGravity(AbstractGravity):
    """g(Z) = g0 (R / (R + Z))^2 with R = 6356766 m (planar model only)."""

    g0: float | Array = G0
    radius: float | Array = EARTH_RADIUS

    def __check_init__(self):
        check_all(self, self.checked_fields())

    def checked_fields(self) -> tuple[Checked, ...]:
        return (Checked("simulation.g0", "g0"), Checked("simulation.earth_radius", "radius"))

    def is_uniform(self) -> bool:
        return False

    def __call__(self, z: ArrayLike) -> Float[Array, "..."]:
        return self.g0 * (self.radius / (self.radius + z)) ** 2

    def ballistic_apogee(self, z: ArrayLike, w: ArrayLike) -> Float[Array, "..."]:
        """From energy, 1/(R + z_a) = 1/(R + z) - w^2 / (2 g0 R^2); inf when that is <= 0."""
        inverse = 1.0 / (self.radius + z) - w**2 / (2.0 * self.g0 * self.radius**2)
        return jnp.where(inverse > 0, 1.0 / jnp.where(inverse > 0, inverse, 1.0), jnp.inf) - (
            self.radius
        )
