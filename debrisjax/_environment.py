"""Where the body falls: atmosphere, wind, gravity and ground elevation."""

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array

from ._gravity import AbstractGravity, ConstantGravity
from ._ranges import RANGES, Checked, Range, check_all, under
from ._wind import AbstractWind, ConstantWind
from .atmosphere import USSA76, AbstractAtmosphere

_GROUND = Checked("simulation.ground_altitude", "ground_altitude")


class Environment(eqx.Module):
    """The static surroundings of a fall.

    Fields: `atmosphere` (density etc. on altitude), `wind` (horizontal W(Z) [m/s]), `gravity`
    (g(Z) [m/s^2]) and `ground_altitude` h_ground [m]: the fall ends at Z = h_ground.
    """

    atmosphere: AbstractAtmosphere = USSA76()
    wind: AbstractWind = ConstantWind(0.0)
    gravity: AbstractGravity = ConstantGravity()
    ground_altitude: float | Array = 0.0

    def __check_init__(self):
        check_all(self, (_GROUND,))

    def checked_fields(self) -> tuple[Checked, ...]:
        """Every checked input of the environment (`debrisjax._ranges`) in the order the
        constructors check them; the ground's place in the atmosphere model is
        `ground_range`."""
        return (
            *under("atmosphere", self.atmosphere.checked_fields()),
            *under("wind", self.wind.checked_fields()),
            *under("gravity", self.gravity.checked_fields()),
            _GROUND,
        )

    def ground_range(self) -> Range:
        """Valid ground altitudes: inside the atmosphere model's [z_min, z_max] [m]."""
        base = RANGES["simulation.ground_altitude"]
        low = jnp.maximum(base.low, self.atmosphere.z_min)
        high = jnp.minimum(base.high, self.atmosphere.z_max)
        return Range(low, high, True, True, "m", jnp.clip(0.0, low, high))

    def release_range(self) -> Range:
        """Valid release altitudes: above the ground, at most the atmosphere model's z_max
        [m]. The ground altitude may be traced."""
        z_max = self.atmosphere.z_max
        safe = jnp.minimum(self.ground_altitude + 1e3, 0.5 * (self.ground_altitude + z_max))
        return Range(self.ground_altitude, z_max, False, True, "m", safe)
