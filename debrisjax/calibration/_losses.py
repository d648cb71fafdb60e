"""Robust losses as rescaled residuals: r -> rho-residual with 0.5 rho_r^2 = rho(r), so that
least squares on them minimises sum rho(r_i) (docs/calibration.md, "Robust losses")."""

import jax.numpy as jnp
import optax

LOSSES = ("linear", "huber", "cauchy")
"""The losses of `fit`: plain least squares, Huber (optax.huber_loss) and Cauchy; a loss is
passed to the compiled fit as its index here (one program for all)."""


def loss_value(r, loss: str, scale):
    """rho(r) of normalised residuals r at `scale` (in units of sigma): 0.5 r^2 (linear);
    optax's Huber loss (quadratic within `scale`, linear beyond); Cauchy
    0.5 scale^2 log(1 + (r / scale)^2) (optax has none)."""
    if loss == "linear":
        return 0.5 * r**2
    if loss == "huber":
        return optax.losses.huber_loss(r, delta=scale)
    return 0.5 * scale**2 * jnp.log1p((r / scale) ** 2)


def robust_residuals(r, code, scale):
    """sign(r) sqrt(2 rho(r)) for the loss `LOSSES[code]` (a traced index), written
    r sqrt(2 rho(r) / r^2) so that it is smooth at r = 0 (where the ratio is 1)."""
    zero = r == 0.0
    safe = jnp.where(zero, 1.0, r)
    ratios = [
        jnp.where(zero, 1.0, 2.0 * loss_value(safe, loss, scale) / safe**2) for loss in LOSSES
    ]
    return r * jnp.sqrt(jnp.select([code == i for i in range(len(LOSSES))], ratios))


def check_loss(loss: str, scale: float) -> None:
    """ValueError for an unknown loss or a scale that is not positive and finite."""
    if loss not in LOSSES:
        raise ValueError(f"fit: loss = {loss!r}; expected one of {', '.join(LOSSES)}")
    if not (0.0 < float(scale) < float("inf")):
        raise ValueError(f"fit: loss_scale = {scale!r} must be a positive number of sigmas")
