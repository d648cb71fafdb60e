"""Roots of the indicial equation, the regime classification and the local period."""

from typing import NamedTuple

import jax.numpy as jnp
from jaxtyping import Array, ArrayLike

from ._parameters import SmallAngleParameters

OSCILLATION = 0
"""disc < 0: complex roots s +/- i W, alpha oscillates (decaying when s < 0, i.e. beta > 1)."""
DIVERGENCE = 1
"""disc >= 0 and a root nu > 0: alpha grows like tau^nu, the body leaves small angles (rotation)."""
MONOTONIC_DECAY = 2
"""disc >= 0 and both roots <= 0: alpha decays without oscillating (it may change sign once); a
root exactly 0 (beta + mu = 0, alpha tends to a nonzero constant) is counted here too."""
LABELS = {
    OSCILLATION: "oscillation",
    DIVERGENCE: "divergence/rotation",
    MONOTONIC_DECAY: "monotonic decay",
}


class Roots(NamedTuple):
    """Roots of the indicial equation nu^2 - (1 - beta) nu - (beta + mu) = 0 (alpha ~ tau^nu).

    Real case (disc > 0): nu+ = `plus` = s + r, nu- = `minus` = s - r, r = sqrt(disc)/2, `imag` 0.
    Complex case (disc < 0): nu = `plus` +/- i `imag` = s +/- i W, W = sqrt(-disc)/2, `minus` = s.
    Double root (disc = 0): `plus` = `minus` = s, `imag` 0.
    """

    plus: Array
    minus: Array
    imag: Array


def roots(params: SmallAngleParameters) -> Roots:
    """The two roots nu+/- (see `Roots`); branch-safe (finite gradients, also at disc = 0,
    where the half-distance of the roots is not differentiable and is given gradient 0)."""
    disc = params.disc
    real, cplx = disc > 0, disc < 0
    r = jnp.where(real, 0.5 * jnp.sqrt(jnp.where(real, disc, 1.0)), 0.0)
    W = oscillation_frequency(params)
    s = params.s
    return Roots(s + r, s - r, jnp.where(cplx, W, 0.0))


def oscillation_frequency(params: SmallAngleParameters) -> Array:
    """W = sqrt(-disc)/2, the angular frequency of alpha in ln(tau) (0 unless disc < 0)."""
    disc = params.disc
    cplx = disc < 0
    return jnp.where(cplx, 0.5 * jnp.sqrt(jnp.where(cplx, -disc, 1.0)), 0.0)


def max_real_root(params: SmallAngleParameters) -> Array:
    """max Re(nu): alpha ~ tau^max_real_root at large times."""
    return roots(params).plus


def classify(params: SmallAngleParameters) -> Array:
    """Regime code (integer array): `OSCILLATION` if disc < 0, else `DIVERGENCE` if a root is
    positive (beta + mu > 0, or beta < 1 with both roots positive), else `MONOTONIC_DECAY`.
    `regime_label(code)` gives its name."""
    disc = params.disc
    grows = (params.p < 0) | (params.s > 0)
    code = jnp.where(disc < 0, OSCILLATION, jnp.where(grows, DIVERGENCE, MONOTONIC_DECAY))
    return code.astype(jnp.int32)


def regime_label(code) -> str:
    """'oscillation', 'divergence/rotation' or 'monotonic decay' for a concrete regime code."""
    return LABELS[int(code)]


def local_period(params: SmallAngleParameters, t: ArrayLike) -> Array:
    """Local oscillation period 2 pi T tau / W [s] at time t [s] (tau = 1 + t/T): successive zero
    crossings of alpha are pi T tau/W apart (exactly pi/W apart in ln tau). It grows like
    1/V(t). `inf` where the regime is not oscillatory (disc >= 0)."""
    W = oscillation_frequency(params)
    cplx = params.disc < 0
    tau = 1.0 + jnp.asarray(t, float) / params.T
    return jnp.where(cplx, 2.0 * jnp.pi * params.T * tau / jnp.where(cplx, W, 1.0), jnp.inf)
