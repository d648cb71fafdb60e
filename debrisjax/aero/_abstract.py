"""The interface every aerodynamic model implements."""

import abc

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array, ArrayLike, Float


class AbstractAero(eqx.Module):
    """Aerodynamic coefficients of a body over the full circle of angle of attack.

    `coefficients(alpha)` takes the angle of attack `alpha` [rad] (any real value; models are
    2*pi-periodic unless stated) and returns `(C_L, C_D, C_M)`, dimensionless, referred to the
    reference area S and, for C_M, the reference length l, about the centre of mass (positive
    nose up). `CMq` is the pitch-damping derivative dC_M/d(q l / (2 V)) (<= 0 for damping).
    One example at a time: vmap for batches.
    """

    CMq: eqx.AbstractVar[float | Array]

    @abc.abstractmethod
    def checked_fields(self) -> tuple:
        """The `debrisjax._ranges.Checked` inputs of the model, paths relative to it."""

    @abc.abstractmethod
    def coefficients(
        self, alpha: ArrayLike
    ) -> tuple[Float[Array, "..."], Float[Array, "..."], Float[Array, "..."]]:
        """Lift, drag and pitching-moment coefficients at angle of attack `alpha` [rad]."""

    @abc.abstractmethod
    def coefficients_at(
        self, sin_alpha: ArrayLike, cos_alpha: ArrayLike
    ) -> tuple[Float[Array, "..."], Float[Array, "..."], Float[Array, "..."]]:
        """`coefficients` at the angle of attack whose sine and cosine are given (a unit
        vector): what the planar equations call. A law of sin and cos alone (`FullCircleAero`)
        spares them an atan2 and two trigonometric calls per evaluation."""


class AbstractAlphaAero(AbstractAero):
    """An aerodynamic model given as a law of the angle of attack itself: `coefficients_at`
    recovers alpha by atan2."""

    def coefficients_at(
        self, sin_alpha: ArrayLike, cos_alpha: ArrayLike
    ) -> tuple[Float[Array, "..."], Float[Array, "..."], Float[Array, "..."]]:
        """`coefficients` at alpha = atan2(sin_alpha, cos_alpha) [rad]."""
        return self.coefficients(jnp.arctan2(sin_alpha, cos_alpha))
