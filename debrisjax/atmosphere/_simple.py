"""Simple analytic atmospheres: constant density and isothermal exponential."""

import jax.numpy as jnp
from jaxtyping import Array, ArrayLike, Float

from .._constants import G0
from .._ranges import Checked, check_all
from .._validation import check_range
from ._abstract import AbstractAtmosphere
from ._ussa76 import GAMMA, M0, RSTAR


def _clamp(z: ArrayLike, low: float, high: float) -> Array:
    """Clamp `z` [m] to [low, high] (gradient 1 inside and at the ends)."""
    z = jnp.asarray(z, dtype=float)
    return jnp.where(z < low, low, jnp.where(z > high, high, z))


class ConstantDensity(AbstractAtmosphere):
    """Uniform air: density `rho` >= 0 [kg/m^3] (0 is vacuum) and temperature `temperature` [K]
    at every altitude.

    Pressure p = rho R* T/M0 [Pa] and speed of sound a = sqrt(gamma R* T/M0) [m/s], with the
    USSA76 constants R* and M0. Valid for z in [z_min, z_max] = [-10 km, 1000 km] by default
    (below sea level allowed); outside it the altitude is clamped and flagged.
    """

    rho: float | Array
    air_temperature: float | Array
    z_min: float
    z_max: float

    def __init__(
        self,
        rho: float | Array,
        temperature: float | Array = 288.15,
        *,
        z_min: float = -1.0e4,
        z_max: float = 1.0e6,
    ):
        self.rho = rho
        self.air_temperature = temperature
        self.z_min = z_min
        self.z_max = z_max

    def __check_init__(self):
        check_all(self, self.checked_fields())
        check_range("atmosphere.z_max", self.z_max, low=self.z_min, unit="m")

    def checked_fields(self) -> tuple[Checked, ...]:
        return (
            Checked("atmosphere.density", "rho"),
            Checked("atmosphere.temperature", "air_temperature"),
        )

    def is_uniform(self) -> bool:
        return True

    def density(self, z: ArrayLike) -> Float[Array, "..."]:
        """Air density [kg/m^3]: `rho` everywhere."""
        return jnp.zeros_like(_clamp(z, self.z_min, self.z_max)) + self.rho

    def pressure(self, z: ArrayLike) -> Float[Array, "..."]:
        """Static pressure [Pa]: rho R* T/M0."""
        return self.density(z) * RSTAR * self.air_temperature / M0

    def temperature(self, z: ArrayLike) -> Float[Array, "..."]:
        """Kinetic temperature [K]: `temperature` everywhere."""
        return jnp.zeros_like(_clamp(z, self.z_min, self.z_max)) + self.air_temperature

    def speed_of_sound(self, z: ArrayLike) -> Float[Array, "..."]:
        """Speed of sound [m/s]: sqrt(gamma R* T/M0)."""
        return jnp.sqrt(GAMMA * RSTAR * self.temperature(z) / M0)


class Exponential(AbstractAtmosphere):
    """Isothermal exponential atmosphere rho = rho0 exp(-z/scale_height).

    `rho0` [kg/m^3] is the density at z = 0, `scale_height` H [m]. The atmosphere is the
    isothermal one in hydrostatic balance with this H: T = g0 M0 H/R* [K], p = rho R* T/M0 =
    rho g0 H [Pa], a = sqrt(gamma R* T/M0) [m/s] (USSA76 constants). Valid for z in
    [z_min, z_max] = [-10 km, 1000 km] by default; outside it the altitude is clamped and flagged.
    """

    rho0: float | Array
    scale_height: float | Array
    z_min: float = -1.0e4
    z_max: float = 1.0e6

    def __check_init__(self):
        check_all(self, self.checked_fields())
        check_range("atmosphere.z_max", self.z_max, low=self.z_min, unit="m")

    def checked_fields(self) -> tuple[Checked, ...]:
        return (
            Checked("atmosphere.density", "rho0"),
            Checked("atmosphere.scale_height", "scale_height"),
        )

    def is_uniform(self) -> bool:
        return False

    def density(self, z: ArrayLike) -> Float[Array, "..."]:
        """Air density [kg/m^3]: rho0 exp(-z/scale_height)."""
        return self.rho0 * jnp.exp(-_clamp(z, self.z_min, self.z_max) / self.scale_height)

    def pressure(self, z: ArrayLike) -> Float[Array, "..."]:
        """Static pressure [Pa]: rho g0 H."""
        return self.density(z) * G0 * self.scale_height

    def temperature(self, z: ArrayLike) -> Float[Array, "..."]:
        """Kinetic temperature [K]: g0 M0 H/R* everywhere."""
        t = G0 * M0 * self.scale_height / RSTAR
        return jnp.zeros_like(_clamp(z, self.z_min, self.z_max)) + t

    def speed_of_sound(self, z: ArrayLike) -> Float[Array, "..."]:
        """Speed of sound [m/s]: sqrt(gamma R* T/M0) = sqrt(gamma g0 H)."""
        return jnp.sqrt(GAMMA * RSTAR * self.temperature(z) / M0)
