"""What a simulated fall returns: the sampled trajectory and the impact summary."""

import warnings

import equinox as eqx
import numpy as np
from jaxtyping import Array, Bool, Float, Int, PyTree

from ._ranges import INPUT_KEYS
from ._status import status_label

TRAJECTORY_UNITS = {
    "t": "s",
    "x": "m",
    "z": "m",
    "u": "m/s",
    "w": "m/s",
    "airspeed": "m/s",
    "gamma": "rad",
    "gamma_wrapped": "rad",
    "theta": "rad",
    "q": "rad/s",
    "alpha": "rad",
    "alpha_wrapped": "rad",
    "density": "kg/m^3",
}
"""Columns of a trajectory table and their SI units."""


class Trajectory(eqx.Module):
    """Samples at the requested output times, then the impact point as the last sample.

    Every field has shape (n,) (plus batch axes under vmap). Samples after impact are not
    valid: `valid` marks the rows to use. `alpha` and `gamma` are unwrapped (continuous, so
    that full turns can be counted), `*_wrapped` lie in (-pi, pi]; `theta` is unwrapped.
    `state` holds the model's own state variables at the same times.
    """

    t: Float[Array, " n"]
    valid: Bool[Array, " n"]
    x: Float[Array, " n"]
    z: Float[Array, " n"]
    u: Float[Array, " n"]
    w: Float[Array, " n"]
    airspeed: Float[Array, " n"]
    gamma: Float[Array, " n"]
    gamma_wrapped: Float[Array, " n"]
    theta: Float[Array, " n"]
    q: Float[Array, " n"]
    alpha: Float[Array, " n"]
    alpha_wrapped: Float[Array, " n"]
    density: Float[Array, " n"]
    state: PyTree

    def columns(self, extra: dict | None = None) -> dict[str, np.ndarray]:
        """The valid rows of one (unbatched) trajectory as NumPy columns, keyed as
        `TRAJECTORY_UNITS`, and the valid rows of the arrays of `extra` (each of shape (n,),
        e.g. `debrisjax.trajectory_derivatives`) under their own keys."""
        keep = np.asarray(self.valid)
        arrays = {name: getattr(self, name) for name in TRAJECTORY_UNITS} | (extra or {})
        return {name: np.asarray(values)[keep] for name, values in arrays.items()}


class Impact(eqx.Module):
    """Summary of one fall (scalars; batch axes under vmap).

    time [s], x [m] downrange impact point, speed [m/s] ground-relative impact speed,
    airspeed [m/s], flight_path_angle [rad] of the ground-relative velocity at impact,
    pitch_angle [rad] wrapped to (-pi, pi], kinetic_energy 1/2 m (u^2 + w^2) [J],
    rotational_energy 1/2 I q^2 [J], apogee [m] (highest of the release altitude and the first
    apogee, located by an event) and its time [s], alpha_change [rad] net change of the
    unwrapped angle of attack, full_rotations = floor(|alpha_change| / 2 pi), status (a
    `Status` code), validity: the validity indicator of an approximate model at impact (for
    the free-fall-coordinate models g t / V, the maximum over the fall; 0.0 for the exact
    planar model; the approximation needs it << 1), num_steps: accepted solver steps over all
    segments, invalid_input: for status "non_physical", the index of the first invalid input
    in `debrisjax._ranges.INPUT_KEYS` (e.g. 'body.aero.CD0'; `invalid_input_key`), else -1.
    """

    time: Float[Array, ""]
    x: Float[Array, ""]
    speed: Float[Array, ""]
    airspeed: Float[Array, ""]
    flight_path_angle: Float[Array, ""]
    pitch_angle: Float[Array, ""]
    kinetic_energy: Float[Array, ""]
    rotational_energy: Float[Array, ""]
    apogee: Float[Array, ""]
    apogee_time: Float[Array, ""]
    alpha_change: Float[Array, ""]
    full_rotations: Int[Array, ""]
    status: Int[Array, ""]
    validity: Float[Array, ""]
    num_steps: Int[Array, ""]
    invalid_input: Int[Array, ""]


VALIDITY_WARNING = 1.0
"""`impact_summary` warns when the validity indicator exceeds this value."""


class Flight(eqx.Module):
    """A simulated fall: `impact` always, `trajectory` when output times were requested."""

    impact: Impact
    trajectory: Trajectory | None


def invalid_input_key(code) -> str:
    """The config key path of an `Impact.invalid_input` code ('' for -1)."""
    code = int(np.asarray(code))
    return "" if code < 0 else INPUT_KEYS[code]


def regime(impact: Impact) -> str:
    """'rotation' if the body made at least one full turn relative to the flow, else
    'oscillation' (one unbatched impact)."""
    return "rotation" if int(impact.full_rotations) >= 1 else "oscillation"


def impact_summary(impact: Impact) -> dict:
    """One unbatched impact as plain Python values (SI units, angles in degrees), with the
    keys of `summary.json`. Warns (`UserWarning`) when the validity indicator exceeds
    `VALIDITY_WARNING`."""
    validity = float(np.asarray(impact.validity))
    if validity > VALIDITY_WARNING:
        warnings.warn(
            f"validity indicator {validity:.3g} > {VALIDITY_WARNING:g}: the free-fall-coordinate "
            "approximation (g t << V) does not hold over this fall; use the planar model",
            stacklevel=2,
        )
    value = lambda field: float(np.asarray(getattr(impact, field)))  # noqa: E731
    return {
        "impact_time_s": value("time"),
        "impact_x_m": value("x"),
        "impact_speed_mps": value("speed"),
        "impact_airspeed_mps": value("airspeed"),
        "impact_flight_path_angle_deg": float(np.degrees(value("flight_path_angle"))),
        "impact_pitch_deg": float(np.degrees(value("pitch_angle"))),
        "impact_kinetic_energy_j": value("kinetic_energy"),
        "impact_rotational_energy_j": value("rotational_energy"),
        "apogee_m": value("apogee"),
        "apogee_time_s": value("apogee_time"),
        "regime": regime(impact),
        "full_rotations": int(np.asarray(impact.full_rotations)),
        "status": status_label(impact.status),
        "validity_indicator": value("validity"),
        "solver_steps": int(np.asarray(impact.num_steps)),
        "invalid_input": invalid_input_key(impact.invalid_input),
    }
