"""The rigid body that falls: mass properties, geometry and aerodynamics."""

import math

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array, Bool

from ._validation import check_range
from .aero import AbstractAero


def default_pitch_inertia(mass, length, radius):
    """Pitch inertia of a solid circular cylinder about a transverse axis through its centre.

    I = m (3 r^2 + l^2) / 12  [kg m^2], for mass m [kg], length l [m], radius r [m].
    """
    return mass * (3.0 * radius**2 + length**2) / 12.0


def aerodynamic_constants(body, rho):
    """k = rho S / (2 m) [1/m] and qa = rho S l / (2 I) [1/m^2] of the free-fall-coordinate
    equations (docs/model.md section 3) at air density rho [kg/m^3]."""
    k = rho * body.reference_area / (2.0 * body.mass)
    qa = rho * body.reference_area * body.length / (2.0 * body.inertia)
    return k, qa


class Body(eqx.Module):
    """A fragment: mass m [kg], length l [m], radius r [m], reference area S [m^2] (default
    pi r^2), pitch inertia I about the centre of mass [kg m^2] (default: solid cylinder,
    `default_pitch_inertia`), centre-of-pressure distance d = x_cp - x_cm behind the centre of
    mass [m] (informational unless the aero model was built from it) and an aero model.

    Concrete non-physical values raise `ValueError` naming the field, the value and the valid
    range; traced values are judged by `is_physical()` (the solver reports "non_physical").
    """

    mass: float | Array
    length: float | Array
    radius: float | Array
    reference_area: float | Array
    inertia: float | Array
    cp_cm_distance: float | Array
    aero: AbstractAero

    def __init__(
        self,
        mass,
        length,
        radius,
        aero: AbstractAero,
        *,
        reference_area=None,
        inertia=None,
        cp_cm_distance=0.0,
    ):
        self.mass = mass
        self.length = length
        self.radius = radius
        self.reference_area = math.pi * radius**2 if reference_area is None else reference_area
        self.inertia = default_pitch_inertia(mass, length, radius) if inertia is None else inertia
        self.cp_cm_distance = cp_cm_distance
        self.aero = aero

    def __check_init__(self):
        for field, unit in [
            ("mass", "kg"),
            ("length", "m"),
            ("radius", "m"),
            ("reference_area", "m^2"),
            ("inertia", "kg m^2"),
        ]:
            check_range(f"body.{field}", getattr(self, field), low=0.0, unit=unit)
        check_range("body.cp_cm_distance", self.cp_cm_distance, unit="m")

    def is_physical(self) -> Bool[Array, ""]:
        """True when every field is finite and mass, sizes, area and inertia are positive."""
        positive = jnp.stack(
            [
                jnp.asarray(x, float)
                for x in (self.mass, self.length, self.radius, self.reference_area, self.inertia)
            ]
        )
        return (
            jnp.all(positive > 0)
            & jnp.all(jnp.isfinite(positive))
            & jnp.isfinite(self.cp_cm_distance)
        )
