"""The parametric full-circle law: C_L, C_D, C_M over every angle of attack (2*pi-periodic)."""

from typing import final

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array, ArrayLike, Float

from .._ranges import Checked, check, check_all
from ._abstract import AbstractAero


def _as_float(x) -> Array:
    return jnp.asarray(x, dtype=float)


@final
class FullCircleAero(AbstractAero):
    """Parametric full-circle coefficients, 2*pi-periodic in alpha [rad] (docs/model.md section 4).

        C_L = CL_alpha sin(a) cos(a)                        lift of the normal force CL_alpha sin(a)
        C_D = CD0 + CL_alpha sin^2(a) + CW sin^2(a) |sin(a)|    friction + induced + cross-flow wake
        C_M = CM_alpha sin(a)

    For small a: C_L ~ CL_alpha a, C_D ~ CD0, C_M ~ CM_alpha a. The wake term is evaluated as
    s*s*|s| (C2-smooth; finite first and second derivatives everywhere). Zero lift at 0, 90, 180
    and 270 deg; C_D maximal broadside (90 and 270 deg).

    Fields (dimensionless, per radian where a slope): `CD0` >= 0 zero-lift drag; `CL_alpha` >= 0
    normal-force slope [1/rad]; `CW` >= 0 broadside wake drag referred to S; `CM_alpha` [1/rad]
    (< 0 statically stable at 0 deg); `CMq` <= 0 pitch damping.
    """

    CD0: Array = eqx.field(converter=_as_float)
    CL_alpha: Array = eqx.field(converter=_as_float)
    CW: Array = eqx.field(converter=_as_float)
    CM_alpha: Array = eqx.field(converter=_as_float)
    CMq: Array = eqx.field(default=0.0, converter=_as_float)

    def __check_init__(self):
        check_all(self, self.checked_fields())

    def checked_fields(self) -> tuple[Checked, ...]:
        return tuple(
            Checked(f"body.aero.{name}", name)
            for name in ("CD0", "CL_alpha", "CW", "CM_alpha", "CMq")
        )

    @classmethod
    def from_cp_cm_distance(
        cls,
        CD0: ArrayLike,
        CL_alpha: ArrayLike,
        CW: ArrayLike,
        cp_cm_distance: ArrayLike,
        length: ArrayLike,
        CMq: ArrayLike = 0.0,
    ) -> "FullCircleAero":
        """Build the law with CM_alpha = -CL_alpha d / l.

        `cp_cm_distance` d = x_cp - x_cm [m], positive when the centre of pressure lies behind the
        centre of mass (statically stable at 0 deg, unstable at 180 deg); `length` l > 0 [m] is the
        reference length of C_M.
        """
        check("body.cp_cm_distance", cp_cm_distance)
        check("body.length", length)
        # Plain arithmetic: Python floats stay Python floats (no eager JAX op to dispatch).
        CM_alpha = -CL_alpha * cp_cm_distance / length
        return cls(CD0=CD0, CL_alpha=CL_alpha, CW=CW, CM_alpha=CM_alpha, CMq=CMq)

    def coefficients(
        self, alpha: ArrayLike
    ) -> tuple[Float[Array, "..."], Float[Array, "..."], Float[Array, "..."]]:
        """`(C_L, C_D, C_M)` at angle of attack `alpha` [rad], any real value and shape."""
        alpha = jnp.asarray(alpha, dtype=float)
        return self.coefficients_at(jnp.sin(alpha), jnp.cos(alpha))

    def coefficients_at(
        self, sin_alpha: ArrayLike, cos_alpha: ArrayLike
    ) -> tuple[Float[Array, "..."], Float[Array, "..."], Float[Array, "..."]]:
        """`(C_L, C_D, C_M)` from sin(alpha) and cos(alpha) directly (no trigonometry)."""
        s, c = sin_alpha, cos_alpha
        s2 = s * s
        C_L = self.CL_alpha * s * c
        C_D = self.CD0 + self.CL_alpha * s2 + self.CW * s2 * jnp.abs(s)
        C_M = self.CM_alpha * s
        return C_L, C_D, C_M
