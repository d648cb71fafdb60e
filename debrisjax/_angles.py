"""Angle helpers: wrapping to (-pi, pi] and unwrapping sampled series."""

import jax.numpy as jnp


def wrap_angle(angle):
    """The angle [rad] mapped to (-pi, pi]."""
    return jnp.pi - jnp.mod(jnp.pi - angle, 2.0 * jnp.pi)


def unwrap_series(wrapped, start):
    """Continuous angle series from wrapped samples, anchored at `start` [rad] for sample 0.

    Each increment is taken as the wrapped difference of neighbouring samples (|step| < pi).
    """
    steps = wrap_angle(jnp.diff(wrapped))
    return start + jnp.concatenate([jnp.zeros(1), jnp.cumsum(steps)])
