"""The rigid body that falls: mass properties, geometry and aerodynamics."""

import math

import equinox as eqx
from jaxtyping import Array

from ._ranges import Checked, check_all, under
from .aero import AbstractAero

_CHECKED = tuple(
    Checked(f"body.{name}", name)
    for name in ("mass", "length", "radius", "reference_area", "inertia", "cp_cm_distance")
)


def default_pitch_inertia(mass, length, radius):
    """Pitch inertia of a solid circular cylinder about a transverse axis through its centre.

    I = m (3 r^2 + l^2) / 12  [kg m^2], for mass m [kg], length l [m], radius r [m]. Products,
    not powers: a Python float too large to square gives inf (refused by the range check of the
    value it came from) instead of raising OverflowError.
    """
    return mass * (3.0 * radius * radius + length * length) / 12.0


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

    Valid ranges: `debrisjax._ranges.RANGES`. Concrete values outside them raise `ValueError`
    naming the field, the value and the range; traced ones give the status "non_physical".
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
        if reference_area is None:
            reference_area = math.pi * radius * radius
        if inertia is None:
            inertia = default_pitch_inertia(mass, length, radius)
        self.reference_area = reference_area
        self.inertia = inertia
        self.cp_cm_distance = cp_cm_distance
        self.aero = aero

    def __check_init__(self):
        check_all(self, _CHECKED)

    def checked_fields(self) -> tuple[Checked, ...]:
        """Every checked input of the body and its aero model (`debrisjax._ranges`)."""
        return _CHECKED + under("aero", self.aero.checked_fields())
