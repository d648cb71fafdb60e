"""The set-ups of the NASA atmospheric check cases 1, 2, 3, 6, 7, 8, 9 and 10
(NASA/TM-2015-218675, volumes I and II), in SI units: each a body, a release state and an
environment, run for 30 s with output every 0.1 s (docs/checkcases.md)."""

import dataclasses

import numpy as np

from ..atmosphere import USSA76
from ..sixdof import (
    ConstantAero,
    RigidBody,
    SixDofEnvironment,
    SixDofInitial,
    SixDofTrajectory,
    WGS84Earth,
    WindNED,
    simulate_sixdof,
)
from ._units import DEGREE, FOOT, SLUG

DURATION = 30.0
"""[s] of every check case."""
OUTPUT_STEP = 0.1
"""[s] between the TM's output rows."""
TOLERANCE = 1e-12
"""rtol = atol of the check-case runs (the TM's references agree to about 1e-9)."""


@dataclasses.dataclass(frozen=True, eq=False)
class CheckCase:
    """One check case: its TM number and title, and its set-up in SI."""

    number: int
    title: str
    body: RigidBody
    initial: SixDofInitial
    environment: SixDofEnvironment


def _sphere(drag: float) -> RigidBody:
    """The 1 slug sphere of cases 1 and 6-10 (the cannonball): Ixx = Iyy = Izz = 3.6 slug ft^2,
    S = 0.1963495 ft^2 (a 0.5 ft diameter), constant CD."""
    return RigidBody(
        1.0 * SLUG,
        np.full(3, 3.6 * SLUG * FOOT**2),
        ConstantAero(CD=drag),
        reference_area=0.1963495 * FOOT**2,
        span=1.0 * FOOT,
        chord=1.0 * FOOT,
    )


def _brick(damping: float) -> RigidBody:
    """The 5 lbm (0.155404754 slug) 8 x 4 x 2.25 in brick of cases 2 and 3: moments 0.00189422,
    0.006211019, 0.007194665 slug ft^2, S = 0.22222 ft^2, b = 0.33333 ft, c = 0.66667 ft; the
    damping derivatives Clp = Cmq = Cnr = `damping` of its DAVE-ML model (brick_aero.dml);
    no aerodynamic force (the TM's reference runs carry none)."""
    moments = np.array([0.00189422, 0.006211019, 0.007194665]) * SLUG * FOOT**2
    return RigidBody(
        0.155404754 * SLUG,
        moments,
        ConstantAero(Clp=damping, Cmq=damping, Cnr=damping),
        reference_area=0.22222 * FOOT**2,
        span=0.33333 * FOOT,
        chord=0.66667 * FOOT,
    )


def _dropped(rates_deg=(0.0, 0.0, 0.0)) -> SixDofInitial:
    """At rest relative to the Earth, 30 000 ft over (0 N, 0 E), level, facing north, with
    body rates [deg/s] relative to inertial space."""
    return SixDofInitial(
        0.0, 0.0, 30_000 * FOOT, (0, 0, 0), (0, 0, 0), np.array(rates_deg) * DEGREE
    )


def _launched(north: bool) -> SixDofInitial:
    """The cannonball fired from (0 N, 0 E, 0 ft) at 1000 ft/s horizontally (north or east)
    and 1000 ft/s up, level and facing along its course, turning with the Earth."""
    omega = WGS84Earth().rotation_rate
    if north:
        return SixDofInitial(
            0.0, 0.0, 0.0, np.array([1000, 0, -1000]) * FOOT, (0, 0, 0), (omega, 0, 0)
        )
    return SixDofInitial(
        0.0,
        0.0,
        0.0,
        np.array([0, 1000, -1000]) * FOOT,
        (90 * DEGREE, 0, 0),
        (0, -omega, 0),
        heading=90 * DEGREE,
    )


def _environment(wind: WindNED = WindNED.constant()) -> SixDofEnvironment:
    """WGS-84 with J2, USSA76, damping from the body rates relative to inertial space (as the
    TM's reference runs: the aero model's `bodyAngularRate` inputs)."""
    return SixDofEnvironment(WGS84Earth(), USSA76(), wind, 0.0, damping_rates="inertial")


def _cases() -> dict[int, CheckCase]:
    shear = WindNED(np.array([0.0, 30_000.0]) * FOOT, 0.0, np.array([-20.0, 70.0]) * FOOT, 0.0)
    table = [
        (1, "Dropped sphere, no drag", _sphere(0.0), _dropped(), _environment()),
        (2, "Tumbling brick, no damping", _brick(0.0), _dropped((10, 20, 30)), _environment()),
        (3, "Tumbling brick with damping", _brick(-1.0), _dropped((10, 20, 30)), _environment()),
        (
            6,
            "Dropped sphere with drag over the ellipsoid",
            _sphere(0.1),
            _dropped(),
            _environment(),
        ),
        (
            7,
            "Dropped sphere in a steady 20 ft/s east wind",
            _sphere(0.1),
            _dropped(),
            _environment(WindNED.constant(east=20 * FOOT)),
        ),
        (8, "Dropped sphere in a 2-D wind shear", _sphere(0.1), _dropped(), _environment(shear)),
        (9, "Eastward cannonball", _sphere(0.1), _launched(north=False), _environment()),
        (10, "Northward cannonball", _sphere(0.1), _launched(north=True), _environment()),
    ]
    return {n: CheckCase(n, title, body, initial, env) for n, title, body, initial, env in table}


CASES: dict[int, CheckCase] = _cases()
"""Check-case number -> its set-up."""


def run_case(
    case: CheckCase, *, solver: str = "tsit5", tolerance: float = TOLERANCE
) -> SixDofTrajectory:
    """The 30 s run of a check case, sampled every 0.1 s (301 rows), no ground event."""
    times = np.round(np.arange(round(DURATION / OUTPUT_STEP) + 1) * OUTPUT_STEP, 10)
    flight = simulate_sixdof(
        case.body,
        case.initial,
        case.environment,
        solver=solver,
        rtol=tolerance,
        atol=tolerance,
        max_time=DURATION,
        saveat=times,
        ground=False,
    )
    return flight.trajectory
