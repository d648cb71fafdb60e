"""Exact time derivatives of observables along the flow, by nested forward-mode autodiff.

Along a solution y(t) of dy/dt = f(t, y), an observable g(t, y) has the total derivative
D g = dg/dt + (dg/dy) f: one `jax.jvp` of g at (t, y) with tangent (1, f(t, y)). Applying D again
gives g'', g''', ... exactly (to round-off), with no finite differences.
"""

import jax
import jax.numpy as jnp

from ._body import Body
from ._environment import Environment
from .dynamics import AbstractModel

DERIVATIVE_UNITS = {
    "alpha_dot": "rad/s",
    "alpha_ddot": "rad/s^2",
    "alpha_dddot": "rad/s^3",
    "gamma_dot": "rad/s",
}
"""Keys of `time_derivatives` (order 3) and their SI units."""


def _along_flow(g, field):
    """t, y -> D g (t, y) = d/dt g(t, y(t)) along dy/dt = field(t, y)."""

    def derivative(t, y):
        return jax.jvp(g, (t, y), (jnp.ones_like(t), field(t, y)))[1]

    return derivative


def time_derivatives(
    model: AbstractModel, body: Body, env: Environment, t, state, order: int = 3
) -> dict:
    """Derivatives of the angle of attack alpha and flight-path angle gamma at one (t, state).

    **Arguments:** the `model` of motion, `body`, `env`, time `t` [s] and the model's `state`
    (one sample; `jax.vmap` for many). `order` >= 1: highest derivative of alpha.

    **Returns:** `{"alpha_dot": alpha' [rad/s], "alpha_ddot": alpha'' [rad/s^2],
    "alpha_dddot": alpha''' [rad/s^3], "gamma_dot": gamma' [rad/s]}`, up to `order` for alpha
    (keys `alpha_d{'d' * k}ot`). Exact derivatives of the model's own observables, explicit
    time dependence included; the wrapping of alpha and gamma to (-pi, pi] does not matter.
    """
    if order < 1:
        raise ValueError(f"order = {order!r}: must be at least 1")
    t = jnp.asarray(t, float)

    def field(time, y):
        return model.vector_field(time, y, body, env)

    def angles(time, y):
        obs = model.observables(time, y, body, env)
        return jnp.stack([obs["alpha"], obs["gamma"]])

    result, g = {}, angles
    for k in range(1, order + 1):
        g = _along_flow(g, field)
        values = g(t, state)
        result[f"alpha_{'d' * k}ot"] = values[0]
        if k == 1:
            result["gamma_dot"] = values[1]
    return result


def trajectory_derivatives(model: AbstractModel, body: Body, env: Environment, trajectory, order=3):
    """`time_derivatives` at every sample of one (unbatched) `Trajectory` (vmapped); arrays of
    shape (n,), valid where `trajectory.valid`."""
    one = lambda t, y: time_derivatives(model, body, env, t, y, order)  # noqa: E731
    return jax.jit(jax.vmap(one))(trajectory.t, trajectory.state)
