"""Body-axis aerodynamics of the 6-DOF model (docs/model.md section 10): forces and moments
[N, N m] in body axes (x forward, y right, z down) from the air-relative velocity and the
body rates. Every model is written with rho S V / 2 factored out, so that nothing divides by
the airspeed V and the loads vanish smoothly at V = 0."""

import abc

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array, Float

from .._ranges import Checked, under
from ..aero import AbstractAero

Vector = Float[Array, "3"]


def safe_norm(v):
    """|v| with gradient 0 (not NaN) at v = 0."""
    squared = jnp.dot(v, v)
    positive = squared > 0
    return jnp.where(positive, jnp.sqrt(jnp.where(positive, squared, 1.0)), 0.0)


def _ratio(numerator, denominator, default):
    """numerator / denominator, `default` where the denominator is 0 (double where)."""
    nonzero = denominator > 0
    return jnp.where(nonzero, numerator / jnp.where(nonzero, denominator, 1.0), default)


def wind_axis_force(v_air: Vector, CD, CY, CL) -> Vector:
    """V C_F: the body-axis force coefficients times the airspeed V [m/s] of drag CD along
    -v_air, side force CY and lift CL along the wind axes' y and -z (stability axes; angle
    of attack atan2(w, u), sideslip asin(v / V)); 0 at V = 0."""
    u, v, w = v_air
    speed = safe_norm(v_air)
    plane = safe_norm(jnp.stack([u, w]))  # V cos(beta)
    cos_alpha, sin_alpha = _ratio(u, plane, 1.0), _ratio(w, plane, 0.0)
    v_y_wind = jnp.stack([-cos_alpha * v, plane, -sin_alpha * v])  # V * wind y axis
    v_z_wind = jnp.stack([-sin_alpha * speed, 0.0 * speed, cos_alpha * speed])  # V * z axis
    return -CD * v_air + CY * v_y_wind - CL * v_z_wind


class AbstractBodyAero(eqx.Module):
    """Aerodynamic loads of one body in body axes."""

    @abc.abstractmethod
    def loads(
        self, v_air: Vector, rates: Vector, density, speed_of_sound, body
    ) -> tuple[Vector, Vector]:
        """(force [N], moment about the centre of mass [N m]), body axes, from the
        air-relative velocity v_air [m/s] and the body rates relative to the Earth (the air)
        [rad/s], both in body axes; air density [kg/m^3], speed of sound [m/s]; `body` a
        `RigidBody` (reference area, span, chord)."""

    @abc.abstractmethod
    def checked_fields(self) -> tuple[Checked, ...]:
        """The model's inputs with a valid range (`debrisjax._ranges`)."""


class ConstantAero(AbstractBodyAero):
    """Constant coefficients: wind-axis forces, drag CD along -v_air (the wind x axis), side
    force CY along the wind y axis and lift CL along the wind -z axis (angle of attack
    alpha = atan2(w, u), sideslip beta = asin(v / V); at beta = 0 the wind and stability axes
    coincide); body
    moments Cl, Cm, Cn plus the damping derivatives [1/rad]: C_l += Clp p b/2V + Clr r b/2V,
    C_m += Cmq q c/2V, C_n += Cnp p b/2V + Cnr r b/2V. Force = qbar S C, moments qbar S
    (b C_l, c C_m, b C_n)."""

    CD: float | Array = 0.0
    CY: float | Array = 0.0
    CL: float | Array = 0.0
    Cl: float | Array = 0.0
    Cm: float | Array = 0.0
    Cn: float | Array = 0.0
    Clp: float | Array = 0.0
    Clr: float | Array = 0.0
    Cmq: float | Array = 0.0
    Cnp: float | Array = 0.0
    Cnr: float | Array = 0.0

    def checked_fields(self) -> tuple[Checked, ...]:
        names = ("CD", "CY", "CL", "Cl", "Cm", "Cn", "Clp", "Clr", "Cmq", "Cnp", "Cnr")
        return tuple(Checked(f"body.aero.{name}", name) for name in names)

    def loads(self, v_air, rates, density, speed_of_sound, body):
        speed = safe_norm(v_air)
        half_rho_s_v = 0.5 * density * body.reference_area * speed
        force = half_rho_s_v * wind_axis_force(v_air, self.CD, self.CY, self.CL)
        p, q, r = rates
        b, c = body.span, body.chord
        moment = half_rho_s_v * jnp.stack(
            [
                b * (speed * self.Cl + 0.5 * b * (self.Clp * p + self.Clr * r)),
                c * (speed * self.Cm + 0.5 * c * self.Cmq * q),
                b * (speed * self.Cn + 0.5 * b * (self.Cnp * p + self.Cnr * r)),
            ]
        )
        return force, moment


class AxisymmetricAero(AbstractBodyAero):
    """An axisymmetric body with a planar full-circle or tabulated law (`debrisjax.aero`):
    C_L, C_D, C_M at the total angle of attack alpha_t = atan2(sqrt(v^2 + w^2), u) in
    [0, pi], resolved in the crossflow plane of aerodynamic roll phi_a = atan2(v, w): axial
    C_A = C_D cos(alpha_t) - C_L sin(alpha_t) along -x, normal C_N = C_L cos(alpha_t) +
    C_D sin(alpha_t) opposite the crossflow (0, v, w), pitching moment C_M about
    (0, cos(phi_a), -sin(phi_a)). Damping: the planar model's CMq in pitch and yaw, `Clp` in
    roll; one reference length l = the body's chord for all moments."""

    aero: AbstractAero
    Clp: float | Array = 0.0

    def checked_fields(self) -> tuple[Checked, ...]:
        return under("aero", self.aero.checked_fields()) + (Checked("body.aero.Clp", "Clp"),)

    def loads(self, v_air, rates, density, speed_of_sound, body):
        u, v, w = v_air
        speed = safe_norm(v_air)
        crossflow = safe_norm(jnp.stack([v, w]))
        c_l, c_d, c_m = self.aero.coefficients_at(
            _ratio(crossflow, speed, 0.0), _ratio(u, speed, 1.0)
        )
        sin_roll, cos_roll = _ratio(v, crossflow, 0.0), _ratio(w, crossflow, 1.0)
        # rho S V / 2 factored out: V C_A = C_D u - C_L |(v, w)|, V C_N = C_L u + C_D |(v, w)|
        axial = c_d * u - c_l * crossflow
        normal = c_l * u + c_d * crossflow
        half_rho_s_v = 0.5 * density * body.reference_area * speed
        length = body.chord
        force = half_rho_s_v * jnp.stack([-axial, -normal * sin_roll, -normal * cos_roll])
        static = speed * c_m * jnp.stack([0.0 * speed, cos_roll, -sin_roll])
        p, q, r = rates
        damping = 0.5 * length * jnp.stack([self.Clp * p, self.aero.CMq * q, self.aero.CMq * r])
        return force, half_rho_s_v * length * (static + damping)
