"""Horizontal wind profiles W(Z) [m/s], positive toward +X (downrange)."""

import abc

import equinox as eqx
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, ArrayLike, Float

from ._ranges import Checked, check_all
from ._validation import is_concrete


class AbstractWind(eqx.Module):
    """Horizontal wind speed W as a function of altitude Z [m]."""

    @abc.abstractmethod
    def __call__(self, z: ArrayLike) -> Float[Array, "..."]:
        """W(Z) [m/s]."""

    @abc.abstractmethod
    def max_speed(self) -> Float[Array, ""]:
        """The largest |W| [m/s] at any altitude."""

    @abc.abstractmethod
    def checked_fields(self) -> tuple[Checked, ...]:
        """The inputs with a valid range (`debrisjax._ranges`), paths relative to the wind."""

    @abc.abstractmethod
    def is_constant(self) -> bool:
        """True when W is known to be the same at every altitude."""


class ConstantWind(AbstractWind):
    """The same wind W at every altitude (W = 0: still air)."""

    speed: float | Array = 0.0

    def __check_init__(self):
        check_all(self, self.checked_fields())

    def checked_fields(self) -> tuple[Checked, ...]:
        return (Checked("wind.speed", "speed"),)

    def is_constant(self) -> bool:
        return True

    def max_speed(self) -> Float[Array, ""]:
        return jnp.abs(jnp.asarray(self.speed, float))

    def __call__(self, z: ArrayLike) -> Float[Array, "..."]:
        return self.speed + 0.0 * jnp.asarray(z)


class ProfileWind(AbstractWind):
    """Wind interpolated linearly in altitude between tabulated points.

    Outside the table the end values hold (W is constant beyond the first and last altitude):
    `covers(z)` tells whether an altitude lies inside the table, so callers can warn.
    """

    altitudes: Float[Array, " n"]
    speeds: Float[Array, " n"]

    def __check_init__(self):
        if not is_concrete(self.altitudes):
            return
        altitudes = np.asarray(self.altitudes, dtype=float)
        if altitudes.ndim != 1 or altitudes.size < 2:
            raise ValueError(f"wind.profile needs at least 2 altitudes, got {altitudes.size}")
        if np.any(np.diff(altitudes) <= 0):
            raise ValueError("wind.profile altitudes must be strictly increasing")
        check_all(self, self.checked_fields())

    def checked_fields(self) -> tuple[Checked, ...]:
        return (
            Checked("wind.profile.altitude", "altitudes"),
            Checked("wind.profile.speed", "speeds"),
        )

    def max_speed(self) -> Float[Array, ""]:
        return jnp.max(jnp.abs(self.speeds))

    def is_constant(self) -> bool:
        """True when the speeds are concrete and all equal (traced speeds may vary)."""
        if not is_concrete(self.speeds):
            return False
        speeds = np.asarray(self.speeds, float)
        return bool(np.all(speeds == speeds[0]))

    def covers(self, z: ArrayLike) -> Array:
        """True where `z` [m] lies inside the tabulated altitudes."""
        return (z >= self.altitudes[0]) & (z <= self.altitudes[-1])

    def __call__(self, z: ArrayLike) -> Float[Array, "..."]:
        return jnp.interp(z, self.altitudes, self.speeds)
