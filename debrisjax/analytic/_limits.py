"""Limits of the small-angle solution at t = 0 and t -> infinity."""

from typing import NamedTuple

import jax.numpy as jnp
from jaxtyping import Array, Bool

from ._parameters import SmallAngleParameters


class SmallAngleLimits(NamedTuple):
    """t = 0: `alpha_0` [rad], `alpha_dot_0` [rad/s] (the free-fall model's alpha'(0)), `V_0`
    [m/s], `gamma_0` [rad]. t -> infinity: V -> 0 like V0 T/t always; `converges` is True when
    both roots have Re(nu) < 0 (s < 0 and p > 0: beta > 1 and beta + mu < 0), then alpha -> 0
    and gamma -> `gamma_inf`; otherwise `gamma_inf` is +inf (no finite limit; never NaN)."""

    alpha_0: Array
    alpha_dot_0: Array
    V_0: Array
    gamma_0: Array
    converges: Bool[Array, ""]
    gamma_inf: Array


def limits(params: SmallAngleParameters) -> SmallAngleLimits:
    """Initial values and large-time limits. When Re(nu+/-) < 0,

        gamma_inf = gamma0 + beta (T alpha'0 - 2 s alpha0)/p,   p = nu+ nu- = -(beta + mu) > 0,

    the limit of J = integral_0^L alpha(e^l) dl = [(s alpha0 - b)(tau^s Ch - 1) + ...]/p as
    tau^s Ch, tau^s L Shc -> 0 (b = T alpha'0 - s alpha0); in the real case it equals
    gamma0 - beta (A+/nu+ + A-/nu-).
    """
    P = params
    p = P.p
    converges = (P.s < 0) & (p > 0)
    p_safe = jnp.where(converges, p, 1.0)
    finite = P.gamma0 + P.beta * (P.T * P.alpha_dot0 - 2.0 * P.s * P.alpha0) / p_safe
    return SmallAngleLimits(
        alpha_0=P.alpha0,
        alpha_dot_0=P.alpha_dot0,
        V_0=P.V0,
        gamma_0=P.gamma0,
        converges=converges,
        gamma_inf=jnp.where(converges, finite, jnp.inf),
    )
