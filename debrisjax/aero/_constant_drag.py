"""A tumble-averaged ballistic body: constant drag, no lift, no moment."""

from typing import final

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array, ArrayLike, Float

from .._ranges import Checked, check_all
from ._abstract import AbstractAlphaAero


def _as_float(x) -> Array:
    return jnp.asarray(x, dtype=float)


@final
class ConstantDragAero(AbstractAlphaAero):
    """Tumble-averaged body with ballistic coefficient m / (C_D S):

        C_L = 0,    C_D = CD,    C_M = 0,    CMq = 0

    Fields: `CD` > 0 (dimensionless, referred to S); `CMq` is fixed to 0.0 (not an argument).
    """

    CD: Array = eqx.field(converter=_as_float)
    CMq: Array = eqx.field(converter=_as_float)

    def __init__(self, CD: ArrayLike):
        self.CD = CD
        self.CMq = 0.0

    def __check_init__(self):
        check_all(self, self.checked_fields())

    def checked_fields(self) -> tuple[Checked, ...]:
        return (Checked("body.aero.CD", "CD"),)

    def coefficients(
        self, alpha: ArrayLike
    ) -> tuple[Float[Array, "..."], Float[Array, "..."], Float[Array, "..."]]:
        """`(0, CD, 0)` broadcast to the shape of `alpha` [rad]."""
        alpha = jnp.asarray(alpha, dtype=float)
        zero = jnp.zeros_like(alpha)
        return zero, zero + self.CD, zero
