"""Elementary functions with finite gradients where the textbook form has none."""

import jax.numpy as jnp


def safe_norm(x, y):
    """sqrt(x^2 + y^2) with gradient 0 (not NaN) at x = y = 0."""
    squared = x * x + y * y
    positive = squared > 0
    return jnp.where(positive, jnp.sqrt(jnp.where(positive, squared, 1.0)), 0.0)


def safe_atan2(y, x):
    """atan2(y, x) in (-pi, pi], equal to 0 with zero gradient at x = y = 0."""
    defined = (x != 0) | (y != 0)
    return jnp.where(
        defined, jnp.arctan2(jnp.where(defined, y, 0.0), jnp.where(defined, x, 1.0)), 0.0
    )
