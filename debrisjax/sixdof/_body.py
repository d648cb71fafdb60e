"""The rigid body of the 6-DOF model: mass, full inertia tensor, reference geometry, aero."""

import equinox as eqx
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, Bool, Float

from .._ranges import Checked, check_all, under
from .._validation import is_concrete
from ._aero import AbstractBodyAero

_CHECKED = (
    Checked("body.mass", "mass"),
    Checked("body.reference_area", "reference_area"),
    Checked("body.span", "span"),
    Checked("body.chord", "chord"),
    Checked("body.inertia", "moments"),
    Checked("body.products_of_inertia", "products"),
)


def _principal_moments(moments, products):
    ixx, iyy, izz = moments[0], moments[1], moments[2]
    ixy, ixz, iyz = products[0], products[1], products[2]
    return jnp.linalg.eigvalsh(jnp.array([[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]]))


class RigidBody(eqx.Module):
    """A fragment as a rigid body: mass [kg]; moments of inertia (Ixx, Iyy, Izz) and products
    (Ixy, Ixz, Iyz) [kg m^2] about the centre of mass in body axes (x forward, y right, z
    down; I = [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]]); reference area S
    [m^2], span b (lateral reference length: roll, yaw) and chord c (longitudinal: pitch) [m];
    body-axis aerodynamics. The tensor must be positive definite with principal moments that
    satisfy the triangle inequality (`is_physical`)."""

    mass: float | Array
    moments: Float[Array, "3"]
    products: Float[Array, "3"]
    reference_area: float | Array
    span: float | Array
    chord: float | Array
    aero: AbstractBodyAero

    def __init__(self, mass, moments, aero, *, reference_area, span, chord, products=(0, 0, 0)):
        self.mass = mass
        self.moments = jnp.asarray(moments, float)
        self.products = jnp.asarray(products, float)
        self.reference_area = reference_area
        self.span = span
        self.chord = chord
        self.aero = aero

    def __check_init__(self):
        check_all(self, _CHECKED)
        if is_concrete((self.moments, self.products)) and not bool(self.is_physical()):
            principal = np.asarray(_principal_moments(self.moments, self.products))
            raise ValueError(
                f"body.inertia = {np.asarray(self.inertia).tolist()} kg m^2 is not valid: must "
                "be positive definite with principal moments A, B, C satisfying A + B >= C "
                f"(principal moments {principal.tolist()})"
            )

    @property
    def inertia(self) -> Float[Array, "3 3"]:
        """The inertia tensor [kg m^2] in body axes."""
        (ixx, iyy, izz), (ixy, ixz, iyz) = self.moments, 0.0 - self.products  # 0 - 0 = +0
        return jnp.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])

    def is_physical(self) -> Bool[Array, ""]:
        """Positive definite, and the largest principal moment at most the sum of the other
        two (with a relative slack of 1e-12 for thin plates and rods). Traceable."""
        low, mid, high = _principal_moments(self.moments, self.products)
        return (low > 0) & (high <= (low + mid) * (1.0 + 1e-12))

    def checked_fields(self) -> tuple[Checked, ...]:
        """Every checked input of the body and its aero model (`debrisjax._ranges`)."""
        return _CHECKED + under("aero", self.aero.checked_fields())
