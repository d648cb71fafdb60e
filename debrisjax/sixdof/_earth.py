"""Earth models of the 6-DOF model (docs/model.md section 10): the rotating WGS-84 ellipsoid
with J2 gravitation, and a flat, non-rotating Earth. Positions are in the model's inertial
frame: for WGS-84 the Earth-centred inertial frame that coincides with the Earth-fixed frame
at t = 0 (Earth turning about +Z); for the flat Earth a north-east-down frame whose origin is
on the ground (altitude 0) under the site."""

import abc

import equinox as eqx
import jax.numpy as jnp
from jaxtyping import Array, Float

from .._gravity import AbstractGravity, ConstantGravity
from .._ranges import Checked, under
from ._rotations import axis_rotation, multiply

Vector = Float[Array, "3"]
MEAN_EARTH_RADIUS = 6371008.8
"""Mean Earth radius [m] (IUGG R1): the flat Earth's latitude/longitude of a point."""


class AbstractEarth(eqx.Module):
    """Gravitation, rotation and geodetic coordinates of a planet model."""

    @abc.abstractmethod
    def gravitation(self, r: Vector) -> Vector:
        """Gravitational acceleration [m/s^2] at inertial position r [m], inertial axes."""

    @abc.abstractmethod
    def earth_rate(self) -> Vector:
        """The Earth's angular velocity [rad/s] in inertial axes."""

    @abc.abstractmethod
    def geodetic(self, t, r: Vector):
        """(latitude [rad], longitude [rad], altitude [m]) of inertial position r at time t."""

    @abc.abstractmethod
    def ned_quaternion(self, t, latitude, longitude) -> Float[Array, "4"]:
        """The quaternion that rotates local north-east-down components into inertial ones."""

    @abc.abstractmethod
    def inertial_position(self, t, latitude, longitude, altitude) -> Vector:
        """The inertial position [m] of a geodetic point at time t [s]."""

    @abc.abstractmethod
    def checked_fields(self) -> tuple[Checked, ...]:
        """The model's inputs with a valid range (`debrisjax._ranges`)."""


class WGS84Earth(AbstractEarth):
    """The rotating WGS-84 ellipsoid with J2 gravitation, with the constants of the NASA
    atmospheric check cases (NASA/TM-2015-218675): semi-major axis a [m], flattening f,
    GM [m^3/s^2], J2, rotation rate [rad/s]."""

    equatorial_radius: float = 6378137.0
    flattening: float = 1.0 / 298.257223563
    gm: float = 3.986004418e14
    j2: float = 1.08262982e-3
    rotation_rate: float = 7.292115e-5

    @property
    def eccentricity_squared(self):
        return self.flattening * (2.0 - self.flattening)

    def gravitation(self, r: Vector) -> Vector:
        """-grad of U = -GM/r (1 - J2 (a/r)^2 (3 sin^2(phi_c) - 1)/2):
        g_xy = -GM r_xy/r^3 (1 + 3/2 J2 (a/r)^2 (1 - 5 z^2/r^2)),
        g_z = -GM z/r^3 (1 + 3/2 J2 (a/r)^2 (3 - 5 z^2/r^2))."""
        r2 = jnp.dot(r, r)
        scale = 1.5 * self.j2 * self.equatorial_radius**2 / r2
        zz = r[2] * r[2] / r2
        factor = jnp.array([1.0, 1.0, 1.0]) + scale * (jnp.array([1.0, 1.0, 3.0]) - 5.0 * zz)
        return -self.gm * r / (r2 * jnp.sqrt(r2)) * factor

    def checked_fields(self) -> tuple[Checked, ...]:
        """None: the constants are the TM's."""
        return ()

    def earth_rate(self) -> Vector:
        return jnp.array([0.0, 0.0, self.rotation_rate])

    def earth_fixed(self, t, r: Vector) -> Vector:
        """Earth-fixed (ECEF) components [m] of inertial position r at time t [s]."""
        angle = self.rotation_rate * t
        c, s = jnp.cos(angle), jnp.sin(angle)
        return jnp.stack([c * r[0] + s * r[1], -s * r[0] + c * r[1], r[2]])

    def geodetic(self, t, r: Vector):
        """Geodetic latitude by four fixed-point steps tan(phi) = (z + e^2 N sin phi) / p from
        phi_0 = atan2(z, p (1 - e^2)) (exact on the ellipsoid; error below 1e-13 rad up to
        100 km), altitude h = p cos(phi) + z sin(phi) - a^2 / N (well conditioned at the
        poles too)."""
        x, y, z = self.earth_fixed(t, r)
        a, e2 = self.equatorial_radius, self.eccentricity_squared
        p = jnp.hypot(x, y)
        latitude = jnp.arctan2(z, p * (1.0 - e2))
        for _ in range(4):
            sin_lat = jnp.sin(latitude)
            n = a / jnp.sqrt(1.0 - e2 * sin_lat * sin_lat)
            latitude = jnp.arctan2(z + e2 * n * sin_lat, p)
        sin_lat, cos_lat = jnp.sin(latitude), jnp.cos(latitude)
        n = a / jnp.sqrt(1.0 - e2 * sin_lat * sin_lat)
        altitude = p * cos_lat + z * sin_lat - a * a / n
        return latitude, jnp.arctan2(y, x), altitude

    def ned_quaternion(self, t, latitude, longitude):
        """q_z(lambda + omega t) (x) q_y(-phi - pi/2): north-east-down to inertial."""
        return multiply(
            axis_rotation(2, longitude + self.rotation_rate * t),
            axis_rotation(1, -latitude - 0.5 * jnp.pi),
        )

    def inertial_position(self, t, latitude, longitude, altitude):
        a, e2 = self.equatorial_radius, self.eccentricity_squared
        sin_lat, cos_lat = jnp.sin(latitude), jnp.cos(latitude)
        n = a / jnp.sqrt(1.0 - e2 * sin_lat * sin_lat)
        angle = longitude + self.rotation_rate * t
        horizontal = (n + altitude) * cos_lat
        return jnp.stack(
            [
                horizontal * jnp.cos(angle),
                horizontal * jnp.sin(angle),
                (n * (1 - e2) + altitude) * sin_lat,
            ]
        )


class FlatEarth(AbstractEarth):
    """A flat, non-rotating Earth: inertial axes north, east, down with the origin on the ground
    under the site (`latitude`, `longitude` [rad]); gravity g(altitude) [m/s^2] of a planar
    gravity model, pointing down. Latitude and longitude of a point are the site's plus
    north / R and east / (R cos(latitude)) (R = `MEAN_EARTH_RADIUS`), for reporting only."""

    gravity: AbstractGravity = ConstantGravity()
    latitude: float = 0.0
    longitude: float = 0.0

    def checked_fields(self) -> tuple[Checked, ...]:
        return under("gravity", self.gravity.checked_fields())

    def gravitation(self, r: Vector) -> Vector:
        return jnp.stack([0.0 * r[0], 0.0 * r[1], self.gravity(-r[2])])

    def earth_rate(self) -> Vector:
        return jnp.zeros(3)

    def geodetic(self, t, r: Vector):
        latitude = self.latitude + r[0] / MEAN_EARTH_RADIUS
        longitude = self.longitude + r[1] / (MEAN_EARTH_RADIUS * jnp.cos(self.latitude))
        return latitude, longitude, -r[2]

    def ned_quaternion(self, t, latitude, longitude):
        return jnp.array([1.0, 0.0, 0.0, 0.0])

    def inertial_position(self, t, latitude, longitude, altitude):
        north = (latitude - self.latitude) * MEAN_EARTH_RADIUS
        east = (longitude - self.longitude) * MEAN_EARTH_RADIUS * jnp.cos(self.latitude)
        return jnp.stack([north, east, -jnp.asarray(altitude, float)])
