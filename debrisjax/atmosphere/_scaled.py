"""An atmosphere with its density scaled by a constant factor (dispersions, sensitivities)."""

import jax.numpy as jnp
from jaxtyping import Array, ArrayLike, Float

from .._ranges import Checked, check_all, under
from ._abstract import AbstractAtmosphere


class ScaledAtmosphere(AbstractAtmosphere):
    """`base` with density and pressure multiplied by `density_scale` > 0 (dimensionless) at
    every altitude; temperature and speed of sound unchanged (p = rho R* T / M0 still holds).

    Models a uniformly denser or thinner day: `density_scale = 1.1` is +10 % density.
    """

    base: AbstractAtmosphere
    density_scale: float | Array

    def __check_init__(self):
        check_all(self, self.checked_fields()[:1])

    def checked_fields(self) -> tuple[Checked, ...]:
        return (Checked("atmosphere.density_scale", "density_scale"),) + under(
            "base", self.base.checked_fields()
        )

    def is_uniform(self) -> bool:
        """Uniform where the base is (a constant factor keeps d rho/dZ = 0)."""
        return self.base.is_uniform()

    @property
    def z_min(self) -> float:
        return self.base.z_min

    @property
    def z_max(self) -> float:
        return self.base.z_max

    def density(self, z: ArrayLike) -> Float[Array, "..."]:
        """Air density [kg/m^3]: density_scale times the base density."""
        return self.density_scale * self.base.density(z)

    def pressure(self, z: ArrayLike) -> Float[Array, "..."]:
        """Static pressure [Pa]: density_scale times the base pressure."""
        return self.density_scale * self.base.pressure(z)

    def temperature(self, z: ArrayLike) -> Float[Array, "..."]:
        """Kinetic temperature [K] of the base atmosphere."""
        return jnp.asarray(self.base.temperature(z))

    def speed_of_sound(self, z: ArrayLike) -> Float[Array, "..."]:
        """Speed of sound [m/s] of the base atmosphere."""
        return jnp.asarray(self.base.speed_of_sound(z))
