"""The set-up of a 6-DOF fall besides the body: where and how it is released, and its
surroundings."""

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array, Float

from .._ranges import Checked, check_all, under
from ..atmosphere import USSA76, AbstractAtmosphere
from ._earth import AbstractEarth, WGS84Earth
from ._wind import WindNED

_INITIAL = (
    Checked("site.latitude", "latitude"),
    Checked("site.longitude", "longitude"),
    Checked("initial.altitude", "altitude"),
    Checked("initial.velocity_ned", "velocity_ned"),
    Checked("initial.euler", "euler"),
    Checked("initial.rates", "rates"),
    Checked("site.heading", "heading"),
)
_GROUND = Checked("simulation.ground_altitude", "ground_altitude")


class SixDofInitial(eqx.Module):
    """The release state at t = 0: geodetic latitude, longitude [rad] and altitude [m];
    velocity relative to the Earth in local north-east-down axes [m/s]; attitude of the body
    relative to local NED as 3-2-1 Euler angles (yaw, pitch, roll) [rad]; body rates (p, q, r)
    relative to inertial space [rad/s]; `heading` [rad from north, clockwise]: the downrange
    axis of the impact point's downrange/cross-range coordinates."""

    latitude: float | Array
    longitude: float | Array
    altitude: float | Array
    velocity_ned: Float[Array, "3"]
    euler: Float[Array, "3"]
    rates: Float[Array, "3"]
    heading: float | Array = 0.0

    def __init__(
        self,
        latitude,
        longitude,
        altitude,
        velocity_ned,
        euler=(0, 0, 0),
        rates=(0, 0, 0),
        heading=0.0,
    ):
        self.latitude, self.longitude, self.altitude = latitude, longitude, altitude
        self.velocity_ned = jnp.asarray(velocity_ned, float)
        self.euler = jnp.asarray(euler, float)
        self.rates = jnp.asarray(rates, float)
        self.heading = heading

    def __check_init__(self):
        check_all(self, _INITIAL)

    def checked_fields(self) -> tuple[Checked, ...]:
        return _INITIAL


DAMPING_RATES = ("earth", "inertial")


class SixDofEnvironment(eqx.Module):
    """The surroundings of a 6-DOF fall: the Earth model, the atmosphere (of geodetic
    altitude), the wind (NED, of geodetic altitude) and the ground's geodetic altitude [m].

    `damping_rates`: the body rates the aerodynamic damping sees. "earth" (default): relative
    to the air, which turns with the Earth; "inertial": relative to inertial space, the
    convention of the NASA check cases' reference runs (AIAA S-119 `bodyAngularRate`); the
    two differ by the Earth's rate, 7.3e-5 rad/s."""

    earth: AbstractEarth = WGS84Earth()
    atmosphere: AbstractAtmosphere = USSA76()
    wind: WindNED = WindNED.constant()
    ground_altitude: float | Array = 0.0
    damping_rates: str = eqx.field(static=True, default="earth")

    def __check_init__(self):
        check_all(self, (_GROUND,))
        if self.damping_rates not in DAMPING_RATES:
            raise ValueError(
                f"damping_rates = {self.damping_rates!r} is not valid: must be one of "
                f"{DAMPING_RATES}"
            )

    def checked_fields(self) -> tuple[Checked, ...]:
        return (
            *under("earth", self.earth.checked_fields()),
            *under("atmosphere", self.atmosphere.checked_fields()),
            *under("wind", self.wind.checked_fields()),
            _GROUND,
        )
