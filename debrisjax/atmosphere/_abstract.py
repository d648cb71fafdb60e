"""The interface every atmosphere model implements."""

import abc

import equinox as eqx
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, ArrayLike, Bool, Float

from .._ranges import Checked
from .._validation import is_concrete


class AbstractAtmosphere(eqx.Module):
    """An atmosphere as functions of geometric altitude `z` [m] above mean sea level.

    Every method takes a scalar or an array of altitudes and works elementwise. Out-of-range
    policy: inside `jax.jit` the altitude is clamped to `[z_min, z_max]` and `out_of_range(z)`
    flags it (the solver turns the flag into a status); at the API edge, with concrete values,
    `check_altitude` raises a `ValueError` naming the value and the valid range.
    """

    z_min: eqx.AbstractVar[float]
    z_max: eqx.AbstractVar[float]

    @abc.abstractmethod
    def checked_fields(self) -> tuple[Checked, ...]:
        """The inputs with a valid range (`debrisjax._ranges`), paths relative to the model."""

    @abc.abstractmethod
    def is_uniform(self) -> bool:
        """True when the air is the same at every altitude (d rho/dZ = 0), whatever the values
        of the model's fields (which may be traced)."""

    @abc.abstractmethod
    def density(self, z: ArrayLike) -> Float[Array, "..."]:
        """Air density [kg/m^3]."""

    @abc.abstractmethod
    def pressure(self, z: ArrayLike) -> Float[Array, "..."]:
        """Static pressure [Pa]."""

    @abc.abstractmethod
    def temperature(self, z: ArrayLike) -> Float[Array, "..."]:
        """Kinetic temperature [K]."""

    @abc.abstractmethod
    def speed_of_sound(self, z: ArrayLike) -> Float[Array, "..."]:
        """Speed of sound [m/s]."""

    def out_of_range(self, z: ArrayLike) -> Bool[Array, "..."]:
        """True where `z` lies outside `[z_min, z_max]` (where the methods clamp)."""
        z = jnp.asarray(z)
        return (z < self.z_min) | (z > self.z_max) | ~jnp.isfinite(z)

    def check_altitude(self, z: ArrayLike, name: str = "altitude") -> None:
        """Raise `ValueError` if a concrete `z` lies outside the model's range."""
        if not is_concrete((z, self.z_min, self.z_max)):
            return
        z = np.asarray(z, dtype=float)  # NumPy: also concrete under an outer jit
        if np.any((z < self.z_min) | (z > self.z_max) | ~np.isfinite(z)):
            raise ValueError(
                f"{name} = {z} m is outside the range of {type(self).__name__}: "
                f"must be in [{self.z_min:g}, {self.z_max:g}] m"
            )
