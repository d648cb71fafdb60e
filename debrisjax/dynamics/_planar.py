"""The exact planar rigid-body model (docs/model.md section 2): inertial velocity state."""

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array

from .._body import Body
from .._environment import Environment
from .._initial import InitialConditions
from ._abstract import AbstractModel
from ._safe import safe_atan2, safe_norm


class PlanarState(eqx.Module):
    """Position X, Z [m], inertial velocity u, w [m/s], pitch angle theta [rad] (unwrapped)
    and pitch rate q [rad/s]. Each a scalar: structure of arrays under vmap."""

    x: Array
    z: Array
    u: Array
    w: Array
    theta: Array
    q: Array


def _air_relative(state: PlanarState, env: Environment):
    """Air-relative velocity (u - W(Z), w) [m/s] and airspeed V [m/s]."""
    u_air = state.u - env.wind(state.z)
    return u_air, state.w, safe_norm(u_air, state.w)


def _body_axis_velocity(theta, u_air, w):
    """The air-relative velocity in body axes, V (sin alpha, cos alpha) [m/s]: its components
    across and along the body axis (cos theta, sin theta)."""
    sin_theta, cos_theta = jnp.sin(theta), jnp.cos(theta)
    return u_air * sin_theta - w * cos_theta, u_air * cos_theta + w * sin_theta


def angle_of_attack(theta, u_air, w):
    """alpha = theta - gamma wrapped to (-pi, pi], from the body axis (cos theta, sin theta)
    and the air-relative velocity, without forming gamma (finite gradients at V = 0)."""
    return safe_atan2(*_body_axis_velocity(theta, u_air, w))


def _alpha_direction(theta, u_air, w, airspeed):
    """(sin alpha, cos alpha) of `angle_of_attack`: the body-axis velocity over the airspeed,
    no atan2, no trigonometry of alpha. (0, 1), i.e. alpha = 0, with zero gradient at V = 0."""
    sin_part, cos_part = _body_axis_velocity(theta, u_air, w)
    moving = airspeed > 0
    speed = jnp.where(moving, airspeed, 1.0)  # double where: no 0/0 in the unused branch
    return jnp.where(moving, sin_part / speed, 0.0), jnp.where(moving, cos_part / speed, 1.0)


class PlanarModel(AbstractModel):
    """m du/dt = -D cos(gamma) - L sin(gamma), m dw/dt = -D sin(gamma) + L cos(gamma) - m g,
    I dq/dt = M, written with the air-relative velocity components so that nothing divides
    by the airspeed V: D cos(gamma) = 1/2 rho S C_D V (u - W), etc. See docs/model.md."""

    def check_environment(self, env: Environment) -> None:
        """Every environment is accepted (any atmosphere, wind profile and gravity)."""

    def extra_event(self, body: Body, env: Environment) -> None:
        """No extra event: the fall ends at the ground."""
        return None

    def initial_state(self, body: Body, initial: InitialConditions, env: Environment):
        speed, gamma = initial.speed, initial.flight_path_angle
        return PlanarState(
            x=jnp.asarray(initial.x, float),
            z=jnp.asarray(initial.altitude, float),
            u=env.wind(initial.altitude) + speed * jnp.cos(gamma),
            w=speed * jnp.sin(gamma),
            theta=gamma + initial.angle_of_attack,
            q=jnp.asarray(initial.pitch_rate, float),
        )

    def vector_field(self, t, state: PlanarState, body: Body, env: Environment):
        u_air, w_air, airspeed = _air_relative(state, env)
        c_l, c_d, c_m = body.aero.coefficients_at(
            *_alpha_direction(state.theta, u_air, w_air, airspeed)
        )
        rho = env.atmosphere.density(state.z)
        half_rho_s_v = 0.5 * rho * body.reference_area * airspeed
        force_x = half_rho_s_v * (-c_d * u_air - c_l * w_air)
        force_z = half_rho_s_v * (-c_d * w_air + c_l * u_air)
        moment = (
            half_rho_s_v
            * body.length
            * (airspeed * c_m + body.aero.CMq * state.q * body.length / 2.0)
        )
        return PlanarState(
            x=state.u,
            z=state.w,
            u=force_x / body.mass,
            w=force_z / body.mass - env.gravity(state.z),
            theta=state.q,
            q=moment / body.inertia,
        )

    def observables(self, t, state: PlanarState, body: Body, env: Environment):
        u_air, w_air, airspeed = _air_relative(state, env)
        return dict(
            x=state.x,
            z=state.z,
            u=state.u,
            w=state.w,
            airspeed=airspeed,
            gamma=safe_atan2(w_air, u_air),
            theta=state.theta,
            q=state.q,
            alpha=angle_of_attack(state.theta, u_air, w_air),
            density=env.atmosphere.density(state.z),
        )

    def altitude(self, t, state: PlanarState):
        return state.z

    def vertical_speed(self, t, state: PlanarState, body: Body, env: Environment):
        return state.w
