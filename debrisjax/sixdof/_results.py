"""What a 6-DOF fall returns: the impact (or end) point and the sampled trajectory."""

import equinox as eqx
import numpy as np
from jaxtyping import Array, Bool, Float, Int

OBSERVABLES: dict[str, tuple[str, str]] = {
    "position_x": ("m", "inertial position, X (ECI; flat Earth: north)"),
    "position_y": ("m", "inertial position, Y (ECI; flat Earth: east)"),
    "position_z": ("m", "inertial position, Z (ECI: north pole; flat Earth: down)"),
    "velocity_x": ("m/s", "inertial velocity, X"),
    "velocity_y": ("m/s", "inertial velocity, Y"),
    "velocity_z": ("m/s", "inertial velocity, Z"),
    "velocity_north": ("m/s", "velocity relative to the Earth, north"),
    "velocity_east": ("m/s", "velocity relative to the Earth, east"),
    "velocity_down": ("m/s", "velocity relative to the Earth, down"),
    "latitude": ("rad", "geodetic latitude"),
    "longitude": ("rad", "longitude"),
    "altitude": ("m", "geodetic altitude"),
    "downrange": ("m", "ground point along the heading from the release point (local ENU)"),
    "crossrange": ("m", "ground point to the right of the heading (local ENU)"),
    "local_gravity": ("m/s^2", "magnitude of the gravitational acceleration"),
    "yaw": ("rad", "3-2-1 Euler angle of the body relative to local NED, yaw"),
    "pitch": ("rad", "3-2-1 Euler angle of the body relative to local NED, pitch"),
    "roll": ("rad", "3-2-1 Euler angle of the body relative to local NED, roll"),
    "roll_rate": ("rad/s", "body rate relative to inertial space, p"),
    "pitch_rate": ("rad/s", "body rate relative to inertial space, q"),
    "yaw_rate": ("rad/s", "body rate relative to inertial space, r"),
    "speed_of_sound": ("m/s", "speed of sound"),
    "density": ("kg/m^3", "air density"),
    "pressure": ("Pa", "static pressure"),
    "temperature": ("K", "air temperature"),
    "force_x": ("N", "aerodynamic force, body x"),
    "force_y": ("N", "aerodynamic force, body y"),
    "force_z": ("N", "aerodynamic force, body z"),
    "moment_l": ("N m", "aerodynamic moment, body x (roll)"),
    "moment_m": ("N m", "aerodynamic moment, body y (pitch)"),
    "moment_n": ("N m", "aerodynamic moment, body z (yaw)"),
    "airspeed": ("m/s", "speed relative to the air"),
    "mach": ("", "Mach number"),
    "dynamic_pressure": ("Pa", "dynamic pressure rho V^2 / 2"),
    "total_alpha": ("rad", "total angle of attack, in [0, pi]"),
    "quaternion_norm": ("", "norm of the integrated attitude quaternion"),
}
"""Trajectory column -> (SI unit, meaning)."""


class SixDofImpact(eqx.Module):
    """The end of a 6-DOF fall (the ground impact when `status` is 0): time [s]; geodetic
    latitude, longitude [rad], altitude [m]; downrange and cross-range [m] of the ground point
    from the release point's (local ENU plane, axes along and to the right of the heading);
    Earth-relative NED velocity [m/s] (3,), its norm `speed` and the `airspeed` [m/s]; Euler
    angles (yaw, pitch, roll) [rad] (3,) and body rates [rad/s] (3,); kinetic energy [J]
    (Earth-relative) and rotational energy [J]; status (`debrisjax.Status`), the first invalid
    input (index in `debrisjax._ranges.INPUT_KEYS`, -1 if none), the solver steps taken."""

    time: Float[Array, ""]
    latitude: Float[Array, ""]
    longitude: Float[Array, ""]
    altitude: Float[Array, ""]
    downrange: Float[Array, ""]
    crossrange: Float[Array, ""]
    velocity_ned: Float[Array, "3"]
    speed: Float[Array, ""]
    airspeed: Float[Array, ""]
    euler: Float[Array, "3"]
    rates: Float[Array, "3"]
    kinetic_energy: Float[Array, ""]
    rotational_energy: Float[Array, ""]
    status: Int[Array, ""]
    invalid_input: Int[Array, ""]
    num_steps: Int[Array, ""]


class SixDofTrajectory(eqx.Module):
    """Samples at the requested times `t` [s] (n,): `valid` (n,) is False for times after the
    end of the fall (their values repeat the end point); `columns` maps every name of
    `OBSERVABLES` to its (n,) values in SI units; `state` is the sampled `SixDofState`;
    `end_t` [s] and `end` (the observables, scalars) are the end of the fall (the impact)."""

    t: Float[Array, " n"]
    valid: Bool[Array, " n"]
    columns: dict
    state: eqx.Module
    end_t: Float[Array, ""]
    end: dict

    def rows(self) -> dict[str, np.ndarray]:
        """NumPy columns of one (unbatched) trajectory: `t` and every observable at the valid
        samples, then at the end of the fall when it comes after the last of them (as the
        planar trajectory ends with the impact)."""
        keep = np.asarray(self.valid)
        rows = {"t": np.asarray(self.t)[keep]}
        rows |= {name: np.asarray(values)[keep] for name, values in self.columns.items()}
        if rows["t"].size and float(self.end_t) <= rows["t"][-1]:
            return rows
        ends = {"t": self.end_t, **self.end}
        return {name: np.append(values, np.asarray(ends[name])) for name, values in rows.items()}


class SixDofFlight(eqx.Module):
    """`impact` and, when output times were asked for, `trajectory` (else `None`)."""

    impact: SixDofImpact
    trajectory: SixDofTrajectory | None
