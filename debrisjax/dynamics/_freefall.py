"""The free-fall-coordinate model (docs/model.md section 3): the paper's approximation."""

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array

from .._body import Body, aerodynamic_constants
from .._environment import Environment
from .._initial import InitialConditions
from ._abstract import AbstractModel
from ._safe import safe_norm


def check_uniform_gravity_constant_wind(model_name: str, env: Environment) -> None:
    """Raise `ValueError` unless gravity is uniform (`AbstractGravity.is_uniform`, e.g.
    `ConstantGravity`) and the wind constant (`AbstractWind.is_constant`: `ConstantWind`, or a
    `ProfileWind` whose concrete speeds are all equal)."""
    if not env.gravity.is_uniform():
        raise ValueError(
            f"{model_name} requires uniform gravity (ConstantGravity), got "
            f"{type(env.gravity).__name__}: use the planar model for non-uniform gravity"
        )
    if not env.wind.is_constant():
        raise ValueError(
            f"{model_name} requires no wind (or a constant wind), got {type(env.wind).__name__} "
            "varying with altitude: use the planar model for wind shear"
        )


def uniform_gravity(env: Environment):
    """g [m/s^2] of a uniform gravity field."""
    return env.gravity(0.0)


def freefall_observables(t, x, z, speed, gamma, theta, q, env: Environment) -> dict:
    """Observables of a free-fall-coordinate state: position X, Z [m], the model's speed V
    [m/s] and path angle gamma [rad], pitch angle theta [rad] and rate q [rad/s] at time t [s].
    `u`, `w`, `airspeed` are the TRUE ground velocity and airspeed; `validity` = g t / V."""
    g = uniform_gravity(env)
    u_air = speed * jnp.cos(gamma)
    w = speed * jnp.sin(gamma) - g * t
    positive = speed > 0
    validity = jnp.where(positive, g * t / jnp.where(positive, speed, 1.0), jnp.inf)
    return dict(
        x=x,
        z=z,
        u=env.wind(z) + u_air,
        w=w,
        airspeed=safe_norm(u_air, w),
        gamma=jnp.arctan2(jnp.sin(gamma), jnp.cos(gamma)),
        theta=theta,
        q=q,
        alpha=jnp.arctan2(jnp.sin(theta - gamma), jnp.cos(theta - gamma)),
        density=env.atmosphere.density(z),
        model_speed=speed,
        validity=jnp.where(t > 0, validity, 0.0),
    )


class FreefallState(eqx.Module):
    """Altitude-independent free-fall-coordinate state (scalars):

    - `x`, `z`: the ABSOLUTE position X, Z [m] (not the perturbation): dX/dt = W + V cos(gamma),
      dZ/dt = V sin(gamma) - g t, i.e. Z = z0 - g t^2/2 + z_perturbation.
    - `speed` V [m/s] and `gamma` [rad] (unwrapped): speed and path angle of the aerodynamic
      perturbation velocity (the model's own, NOT the true airspeed and path angle).
    - `theta` [rad] (unwrapped pitch angle) and `q` = d theta/dt [rad/s].
    """

    x: Array
    z: Array
    speed: Array
    gamma: Array
    theta: Array
    q: Array


class FreefallModel(AbstractModel):
    """Free-fall coordinates: the free-fall parabola plus an aerodynamic perturbation, with the
    aerodynamics evaluated on the perturbation speed V and path angle gamma (docs/model.md
    section 3):

        dV/dt = -k V^2 C_D(alpha),  dgamma/dt = k V C_L(alpha),  alpha = theta - gamma,
        d theta/dt = q,  dq/dt = qa (V^2 C_M(alpha) + C_Mq l q V / 2),
        dX/dt = W + V cos(gamma),  dZ/dt = V sin(gamma) - g t,

    k = rho S/(2m), qa = rho S l/(2 I), rho = rho(Z(t)). Requires uniform gravity and no wind
    (a constant wind W only shifts X by W t); otherwise `simulate` raises `ValueError`.

    Observables: `u`, `w` are the true ground velocity (W + V cos(gamma), V sin(gamma) - g t),
    `airspeed` the true airspeed U = |(V cos(gamma), V sin(gamma) - g t)| (so the impact speed,
    angle and energy use U), `gamma` and `alpha` the model's own angles (alpha = theta - gamma,
    the angle fed to the aerodynamics), `model_speed` V, and `validity` = g t / V: since
    C_D >= 0, V never increases, so g t / V is non-decreasing and its impact value is its
    maximum over the fall. The approximation needs g t / V << 1.
    """

    def check_environment(self, env: Environment) -> None:
        check_uniform_gravity_constant_wind("FreefallModel", env)

    def extra_event(self, body: Body, env: Environment) -> None:
        """No extra event: the fall ends at the ground."""
        return None

    def initial_state(self, body: Body, initial: InitialConditions, env: Environment):
        gamma = jnp.asarray(initial.flight_path_angle, float)
        return FreefallState(
            x=jnp.asarray(initial.x, float),
            z=jnp.asarray(initial.altitude, float),
            speed=jnp.asarray(initial.speed, float),
            gamma=gamma,
            theta=gamma + initial.angle_of_attack,
            q=jnp.asarray(initial.pitch_rate, float),
        )

    def vector_field(self, t, state: FreefallState, body: Body, env: Environment):
        alpha = state.theta - state.gamma
        c_l, c_d, c_m = body.aero.coefficients(alpha)
        rho = env.atmosphere.density(state.z)
        k, qa = aerodynamic_constants(body, rho)
        v = state.speed
        g = uniform_gravity(env)
        return FreefallState(
            x=env.wind(state.z) + v * jnp.cos(state.gamma),
            z=v * jnp.sin(state.gamma) - g * t,
            speed=-k * v**2 * c_d,
            gamma=k * v * c_l,
            theta=state.q,
            q=qa * (v**2 * c_m + body.aero.CMq * body.length * state.q * v / 2.0),
        )

    def observables(self, t, state: FreefallState, body: Body, env: Environment):
        return freefall_observables(
            t, state.x, state.z, state.speed, state.gamma, state.theta, state.q, env
        )

    def altitude(self, t, state: FreefallState):
        return state.z

    def vertical_speed(self, t, state: FreefallState, body: Body, env: Environment):
        return state.speed * jnp.sin(state.gamma) - uniform_gravity(env) * t
