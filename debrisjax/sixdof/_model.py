"""The 6-DOF equations of motion of one body over an Earth model (docs/model.md section 10):
inertial position and velocity, attitude quaternion, body rates relative to inertial space."""

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array, Float

from ._aero import safe_norm
from ._body import RigidBody
from ._rotations import euler_angles, from_euler, kinematics, multiply, rotation_matrix
from ._setup import SixDofEnvironment, SixDofInitial

QUATERNION_GAIN = 1.0
"""[1/s] of the norm correction of the attitude kinematics (`_rotations.kinematics`)."""


class SixDofState(eqx.Module):
    """Inertial position [m] and velocity [m/s] (3,), the body-to-inertial quaternion (4,)
    (scalar first) and the body rates relative to inertial space (p, q, r) [rad/s] (3,)."""

    position: Float[Array, "3"]
    velocity: Float[Array, "3"]
    quaternion: Float[Array, "4"]
    rates: Float[Array, "3"]


def initial_state(initial: SixDofInitial, env: SixDofEnvironment) -> SixDofState:
    """The state at t = 0 from the geodetic release state: r from (lat, lon, h), v = v_E +
    omega_E x r with v_E the NED velocity rotated to inertial axes, q = q_NED (x) q_euler."""
    earth = env.earth
    q_ned = earth.ned_quaternion(0.0, initial.latitude, initial.longitude)
    position = earth.inertial_position(0.0, initial.latitude, initial.longitude, initial.altitude)
    velocity = rotation_matrix(q_ned) @ initial.velocity_ned + jnp.cross(
        earth.earth_rate(), position
    )
    quaternion = multiply(q_ned, from_euler(*initial.euler))
    return SixDofState(position, velocity, quaternion, initial.rates)


class _Frame(eqx.Module):
    """What the vector field and the observables share at (t, state)."""

    latitude: Array
    longitude: Array
    altitude: Array
    ned_to_inertial: Float[Array, "3 3"]
    body_to_inertial: Float[Array, "3 3"]
    velocity_earth: Float[Array, "3"]  # Earth-relative velocity, inertial axes
    v_air: Float[Array, "3"]  # air-relative velocity, body axes
    rates_earth: Float[Array, "3"]  # body rates the damping sees (`damping_rates`), body axes


def frame(t, state: SixDofState, env: SixDofEnvironment) -> _Frame:
    earth = env.earth
    latitude, longitude, altitude = earth.geodetic(t, state.position)
    ned = rotation_matrix(earth.ned_quaternion(t, latitude, longitude))
    body = rotation_matrix(state.quaternion)
    omega_earth = earth.earth_rate()
    velocity_earth = state.velocity - jnp.cross(omega_earth, state.position)
    v_air = body.T @ (velocity_earth - ned @ env.wind(altitude))
    rates_earth = state.rates
    if env.damping_rates == "earth":
        rates_earth = rates_earth - body.T @ omega_earth
    return _Frame(latitude, longitude, altitude, ned, body, velocity_earth, v_air, rates_earth)


def air_loads(f: _Frame, body: RigidBody, env: SixDofEnvironment):
    """Aerodynamic force [N] and moment [N m] in body axes at the frame `f`."""
    altitude = f.altitude
    return body.aero.loads(
        f.v_air,
        f.rates_earth,
        env.atmosphere.density(altitude),
        env.atmosphere.speed_of_sound(altitude),
        body,
    )


def vector_field(t, state: SixDofState, body: RigidBody, inverse_inertia, env) -> SixDofState:
    """dr/dt = v; dv/dt = g(r) + C_bi F / m; dq/dt = q (x) (0, omega) / 2 (+ norm
    correction); domega/dt = I^-1 (M - omega x I omega). `inverse_inertia` [1/(kg m^2)]
    (3, 3), computed once per fall."""
    f = frame(t, state, env)
    force, moment = air_loads(f, body, env)
    omega = state.rates
    gyroscopic = jnp.cross(omega, body.inertia @ omega)
    return SixDofState(
        position=state.velocity,
        velocity=env.earth.gravitation(state.position) + f.body_to_inertial @ force / body.mass,
        quaternion=kinematics(state.quaternion, omega, QUATERNION_GAIN),
        rates=inverse_inertia @ (moment - gyroscopic),
    )


def observables(t, state: SixDofState, body: RigidBody, env) -> dict[str, Array]:
    """The physical quantities at (t, state) named in `OBSERVABLES`, SI units, scalars
    (downrange/cross-range are added by the caller, which knows the release point)."""
    f = frame(t, state, env)
    force, moment = air_loads(f, body, env)
    atmosphere, altitude = env.atmosphere, f.altitude
    airspeed = safe_norm(f.v_air)
    sound = atmosphere.speed_of_sound(altitude)
    density = atmosphere.density(altitude)
    velocity_ned = f.ned_to_inertial.T @ f.velocity_earth
    yaw, pitch, roll = euler_angles(f.ned_to_inertial.T @ f.body_to_inertial)
    gravity = env.earth.gravitation(state.position)
    columns = dict(
        latitude=f.latitude,
        longitude=f.longitude,
        altitude=altitude,
        velocity_north=velocity_ned[0],
        velocity_east=velocity_ned[1],
        velocity_down=velocity_ned[2],
        yaw=yaw,
        pitch=pitch,
        roll=roll,
        roll_rate=state.rates[0],
        pitch_rate=state.rates[1],
        yaw_rate=state.rates[2],
        local_gravity=jnp.sqrt(jnp.dot(gravity, gravity)),
        speed_of_sound=sound,
        density=density,
        pressure=atmosphere.pressure(altitude),
        temperature=atmosphere.temperature(altitude),
        airspeed=airspeed,
        mach=airspeed / sound,
        dynamic_pressure=0.5 * density * airspeed**2,
        total_alpha=jnp.arctan2(jnp.hypot(f.v_air[1], f.v_air[2]), f.v_air[0]),
        quaternion_norm=jnp.sqrt(jnp.dot(state.quaternion, state.quaternion)),
    )
    for axis, i in (("x", 0), ("y", 1), ("z", 2)):
        columns[f"position_{axis}"] = state.position[i]
        columns[f"velocity_{axis}"] = state.velocity[i]
        columns[f"force_{axis}"] = force[i]
    for axis, i in (("l", 0), ("m", 1), ("n", 2)):
        columns[f"moment_{axis}"] = moment[i]
    return columns
