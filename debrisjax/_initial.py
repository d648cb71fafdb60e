"""Initial conditions of a fall, in the user's terms (air-relative speed and angles)."""

import equinox as eqx
from jaxtyping import Array

from ._ranges import Checked, check_all

_CHECKED = tuple(
    Checked(f"initial.{name}", name)
    for name in ("x", "altitude", "speed", "flight_path_angle", "angle_of_attack", "pitch_rate")
)


class InitialConditions(eqx.Module):
    """Release state: downrange position x [m], altitude [m], AIR-RELATIVE speed V0 [m/s],
    flight-path angle gamma0 of the air-relative velocity above the horizontal [rad],
    angle of attack alpha0 = theta0 - gamma0 [rad] and pitch rate q0 = d theta/dt [rad/s].
    """

    x: float | Array = 0.0
    altitude: float | Array = 10_000.0
    speed: float | Array = 300.0
    flight_path_angle: float | Array = 0.0
    angle_of_attack: float | Array = 0.0
    pitch_rate: float | Array = 0.0

    def __check_init__(self):
        check_all(self, _CHECKED)

    def checked_fields(self) -> tuple[Checked, ...]:
        """Every checked field (`debrisjax._ranges`); the altitude is further bounded by the
        environment (`Environment.release_range`)."""
        return _CHECKED
