"""Initial conditions of a fall, in the user's terms (air-relative speed and angles)."""

import equinox as eqx
from jaxtyping import Array

from ._validation import check_range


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
        check_range("initial.x", self.x, unit="m")
        check_range("initial.altitude", self.altitude, unit="m")
        check_range("initial.speed", self.speed, low=0.0, low_inclusive=True, unit="m/s")
        check_range("initial.flight_path_angle", self.flight_path_angle, unit="rad")
        check_range("initial.angle_of_attack", self.angle_of_attack, unit="rad")
        check_range("initial.pitch_rate", self.pitch_rate, unit="rad/s")
