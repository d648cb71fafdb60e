"""The small-angle linear law (not periodic): for small alpha and the analytic tests."""

from typing import final

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array, ArrayLike, Float

from .._ranges import Checked, check_all
from ._abstract import AbstractAlphaAero


def _as_float(x) -> Array:
    return jnp.asarray(x, dtype=float)


@final
class LinearAero(AbstractAlphaAero):
    """Small-angle laws, linear in alpha [rad] and NOT periodic:

        C_L = CL_alpha a,    C_D = CD0,    C_M = CM_alpha a

    Valid only for small angles of attack; it is the model of the small-angle analytic solution
    (docs/model.md section 3c) and of the tests that use it. Use `FullCircleAero` for tumbling
    bodies.

    Fields: `CD0` >= 0; `CL_alpha` >= 0 [1/rad]; `CM_alpha` [1/rad] (< 0 statically stable);
    `CMq` <= 0 pitch damping (dimensionless).
    """

    CD0: Array = eqx.field(converter=_as_float)
    CL_alpha: Array = eqx.field(converter=_as_float)
    CM_alpha: Array = eqx.field(converter=_as_float)
    CMq: Array = eqx.field(default=0.0, converter=_as_float)

    def __check_init__(self):
        check_all(self, self.checked_fields())

    def checked_fields(self) -> tuple[Checked, ...]:
        return tuple(
            Checked(f"body.aero.{name}", name) for name in ("CD0", "CL_alpha", "CM_alpha", "CMq")
        )

    def coefficients(
        self, alpha: ArrayLike
    ) -> tuple[Float[Array, "..."], Float[Array, "..."], Float[Array, "..."]]:
        """`(C_L, C_D, C_M)` at angle of attack `alpha` [rad] (small), any shape."""
        alpha = jnp.asarray(alpha, dtype=float)
        C_L = self.CL_alpha * alpha
        C_D = self.CD0 + jnp.zeros_like(alpha)
        C_M = self.CM_alpha * alpha
        return C_L, C_D, C_M
