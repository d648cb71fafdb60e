"""The constants of the small-angle closed forms (docs/model.md section 3c)."""

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array

from .._body import aerodynamic_constants
from .._ranges import check
from .._validation import check_range, is_concrete
from ..aero import FullCircleAero, LinearAero
from ..atmosphere import AbstractAtmosphere, ConstantDensity


def _as_float(x) -> Array:
    return jnp.asarray(x, dtype=float)


class SmallAngleParameters(eqx.Module):
    """Inputs of the small-angle solution of the free-fall-coordinate model (docs/model.md 3c):
    constant density, C_L = CL_alpha alpha, C_D = CD0, C_M = CM_alpha alpha, C_Mq = 0.

    Fields (SI): `k` = rho S/(2 m) [1/m], `qa` = rho S l/(2 I) [1/m^2], `CD0` > 0,
    `CL_alpha` [1/rad], `CM_alpha` [1/rad], release speed `V0` > 0 [m/s], flight-path angle
    `gamma0` [rad], angle of attack `alpha0` [rad] and pitch rate `omega0` = theta'(0) [rad/s].
    Every field may be a traced JAX array (jit, vmap and grad pass through).

    Derived constants (properties):

        T = 1/(k CD0 V0) [s]            tau = 1 + t/T,  V = V0/tau
        beta = CL_alpha/CD0             mu = qa CM_alpha/(k^2 CD0^2)
        s = (1 - beta)/2                disc = (1 + beta)^2 + 4 mu,  D = disc/4
        p = nu+ nu- = -(beta + mu)      alpha'0 = omega0 - k V0 CL_alpha alpha0 [rad/s]
    """

    k: Array = eqx.field(converter=_as_float)
    qa: Array = eqx.field(converter=_as_float)
    CD0: Array = eqx.field(converter=_as_float)
    CL_alpha: Array = eqx.field(converter=_as_float)
    CM_alpha: Array = eqx.field(converter=_as_float)
    V0: Array = eqx.field(converter=_as_float)
    gamma0: Array = eqx.field(default=0.0, converter=_as_float)
    alpha0: Array = eqx.field(default=0.0, converter=_as_float)
    omega0: Array = eqx.field(default=0.0, converter=_as_float)

    def __check_init__(self):
        check_range("k", self.k, low=0.0, unit="1/m")
        check_range("qa", self.qa, low=0.0, low_inclusive=True, unit="1/m^2")
        for key, value in [
            ("body.aero.CD0", self.CD0),
            ("body.aero.CL_alpha", self.CL_alpha),
            ("body.aero.CM_alpha", self.CM_alpha),
            ("initial.speed", self.V0),
            ("initial.flight_path_angle", self.gamma0),
            ("initial.angle_of_attack", self.alpha0),
            ("initial.pitch_rate", self.omega0),
        ]:
            check(key, value)

    @classmethod
    def from_body(
        cls, body, initial, rho, *, ignore_damping: bool = False
    ) -> "SmallAngleParameters":
        """Parameters of `body` (a `Body` whose aero is a `LinearAero` or a `FullCircleAero`,
        of which the small-angle slopes CD0, CL_alpha, CM_alpha are read) released in the state
        `initial` (`InitialConditions`), in air of density `rho`: a number [kg/m^3] or a
        `ConstantDensity`.

        k = rho S/(2 m) [1/m] and qa = rho S l/(2 I) [1/m^2]. The closed forms assume C_Mq = 0:
        a concrete nonzero `aero.CMq` raises `ValueError` unless `ignore_damping=True` (then the
        damping is dropped). Another atmosphere or aero model raises `TypeError`.
        """
        if isinstance(rho, ConstantDensity):
            rho = rho.rho
        elif isinstance(rho, AbstractAtmosphere):
            raise TypeError(
                f"the small-angle solution needs a constant density: got {type(rho).__name__}; "
                "pass a ConstantDensity or a number, e.g. atmosphere.density(initial.altitude)"
            )
        aero = body.aero
        if not isinstance(aero, LinearAero | FullCircleAero):
            raise TypeError(
                "the small-angle solution reads CD0, CL_alpha and CM_alpha of a LinearAero or "
                f"FullCircleAero: got {type(aero).__name__}"
            )
        if not ignore_damping and is_concrete(aero.CMq) and bool(jnp.any(aero.CMq != 0.0)):
            raise ValueError(
                f"body.aero.CMq = {float(aero.CMq)!r}: the small-angle solution assumes C_Mq = 0; "
                "pass ignore_damping=True to drop the pitch damping"
            )
        check("atmosphere.density", rho)
        rho = _as_float(rho)
        k, qa = aerodynamic_constants(body, rho)
        return cls(
            k=k,
            qa=qa,
            CD0=aero.CD0,
            CL_alpha=aero.CL_alpha,
            CM_alpha=aero.CM_alpha,
            V0=initial.speed,
            gamma0=initial.flight_path_angle,
            alpha0=initial.angle_of_attack,
            omega0=initial.pitch_rate,
        )

    @property
    def T(self) -> Array:
        """Drag time constant T = 1/(k CD0 V0) [s]: V(T) = V0/2."""
        return 1.0 / (self.k * self.CD0 * self.V0)

    @property
    def beta(self) -> Array:
        """Lift-to-drag slope ratio beta = CL_alpha/CD0 [1/rad]."""
        return self.CL_alpha / self.CD0

    @property
    def mu(self) -> Array:
        """Scaled static stability mu = qa CM_alpha/(k^2 CD0^2) (< 0: statically stable)."""
        return self.qa * self.CM_alpha / (self.k**2 * self.CD0**2)

    @property
    def s(self) -> Array:
        """Mean root s = (1 - beta)/2 = Re(nu) in the complex and double-root cases."""
        return 0.5 * (1.0 - self.beta)

    @property
    def disc(self) -> Array:
        """Discriminant (1 + beta)^2 + 4 mu = (nu+ - nu-)^2: < 0 oscillation, 0 double root."""
        return (1.0 + self.beta) ** 2 + 4.0 * self.mu

    @property
    def p(self) -> Array:
        """Product of the roots nu+ nu- = s^2 - disc/4 = -(beta + mu)."""
        return -(self.beta + self.mu)

    @property
    def alpha_dot0(self) -> Array:
        """Initial d alpha/dt of the free-fall model, alpha'0 = omega0 - k V0 CL_alpha alpha0
        [rad/s] (it differs from the planar model's by g cos(gamma0)/V0)."""
        return self.omega0 - self.k * self.V0 * self.CL_alpha * self.alpha0
