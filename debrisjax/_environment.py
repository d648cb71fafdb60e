"""Where the body falls: atmosphere, wind, gravity and ground elevation."""

import equinox as eqx
from jaxtyping import Array

from ._gravity import AbstractGravity, ConstantGravity
from ._validation import check_range
from ._wind import AbstractWind, ConstantWind
from .atmosphere import USSA76, AbstractAtmosphere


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
        check_range("simulation.ground_altitude", self.ground_altitude, unit="m")
