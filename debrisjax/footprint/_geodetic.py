"""Footprints on the WGS84 ellipsoid: local (x, y) to latitude, longitude, and the geodetic
features of a footprint (written as GeoJSON / KML by `debrisjax.io`).

A local point (x downrange along the launch azimuth, y cross-range positive to the left) [m] is
placed at geodesic distance hypot(x, y) from the launch site, at the azimuth of the launch minus
atan2(y, x) (azimuths clockwise from north): the ground plane is read as the site's azimuthal
equidistant projection, which keeps distances and bearings from the site (widths across the
bearing grow by (s/R)^2 / 6: 4e-5 at 100 km). The geodesic is Vincenty's direct formula
(Vincenty 1975, Survey Review 23(176)), iterated to 1e-12 rad: better than 1 mm on WGS84.
Polygons are not split at the antimeridian.
"""

import dataclasses

import numpy as np

from .._validation import check_range
from ._statistics import _finite_vector, impact_points

WGS84_A = 6378137.0
"""WGS84 semi-major axis [m]."""
WGS84_F = 1.0 / 298.257223563
"""WGS84 flattening."""


def vincenty_direct(latitude, longitude, azimuth, distance, *, a=WGS84_A, f=WGS84_F):
    """End points of geodesics on an ellipsoid (Vincenty's direct formula), broadcast.

    latitude, longitude, azimuth (clockwise from north) [deg] of the start; distance [m] >= 0.
    Returns latitude, longitude in [-180, 180) and forward azimuth at the end [deg].
    """
    phi, lam0, alpha1 = (
        np.radians(np.asarray(v, dtype=float)) for v in (latitude, longitude, azimuth)
    )
    s = np.asarray(distance, dtype=float)
    b = (1.0 - f) * a
    tan_u1 = (1.0 - f) * np.tan(phi)
    cos_u1 = 1.0 / np.sqrt(1.0 + tan_u1**2)
    sin_u1 = tan_u1 * cos_u1
    sigma1 = np.arctan2(tan_u1, np.cos(alpha1))
    sin_alpha = cos_u1 * np.sin(alpha1)
    cos2_alpha = 1.0 - sin_alpha**2
    u2 = cos2_alpha * (a**2 - b**2) / b**2
    big_a = 1.0 + u2 / 16384.0 * (4096.0 + u2 * (-768.0 + u2 * (320.0 - 175.0 * u2)))
    big_b = u2 / 1024.0 * (256.0 + u2 * (-128.0 + u2 * (74.0 - 47.0 * u2)))
    sigma = s / (b * big_a)
    for _ in range(100):
        cos_2sm = np.cos(2.0 * sigma1 + sigma)
        sin_s, cos_s = np.sin(sigma), np.cos(sigma)
        c2 = cos_2sm**2
        inner = cos_s * (2.0 * c2 - 1.0) - big_b / 6.0 * cos_2sm * (4.0 * sin_s**2 - 3.0) * (
            4.0 * c2 - 3.0
        )
        delta = big_b * sin_s * (cos_2sm + big_b / 4.0 * inner)
        sigma, previous = s / (b * big_a) + delta, sigma
        if np.all(np.abs(sigma - previous) < 1e-12):
            break
    cos_2sm = np.cos(2.0 * sigma1 + sigma)
    sin_s, cos_s = np.sin(sigma), np.cos(sigma)
    tmp = sin_u1 * sin_s - cos_u1 * cos_s * np.cos(alpha1)
    phi2 = np.arctan2(
        sin_u1 * cos_s + cos_u1 * sin_s * np.cos(alpha1), (1.0 - f) * np.hypot(sin_alpha, tmp)
    )
    lam = np.arctan2(sin_s * np.sin(alpha1), cos_u1 * cos_s - sin_u1 * sin_s * np.cos(alpha1))
    c = f / 16.0 * cos2_alpha * (4.0 + f * (4.0 - 3.0 * cos2_alpha))
    big_l = lam - (1.0 - c) * f * sin_alpha * (
        sigma + c * sin_s * (cos_2sm + c * cos_s * (-1.0 + 2.0 * cos_2sm**2))
    )
    longitude2 = (np.degrees(lam0 + big_l) + 180.0) % 360.0 - 180.0
    return np.degrees(phi2), longitude2, np.degrees(np.arctan2(sin_alpha, -tmp))


@dataclasses.dataclass(frozen=True)
class LaunchSite:
    """Origin of the local frame: geodetic latitude in (-90, 90), longitude in [-180, 180] and
    launch azimuth (direction of +x, clockwise from north) in [0, 360) [deg]."""

    latitude: float
    longitude: float
    azimuth: float

    def __post_init__(self):
        check_range(
            "site.latitude", self.latitude, low=-90.0, high=90.0, high_inclusive=False, unit="deg"
        )
        check_range(
            "site.longitude", self.longitude, low=-180.0, high=180.0, low_inclusive=True, unit="deg"
        )
        check_range(
            "site.azimuth",
            self.azimuth,
            low=0.0,
            high=360.0,
            low_inclusive=True,
            high_inclusive=False,
            unit="deg",
        )


def local_to_geodetic(site: LaunchSite, x, y=None) -> tuple[np.ndarray, np.ndarray]:
    """Latitude, longitude [deg] (N,) of local points x, y [m] (y None: on the launch azimuth)."""
    x = _finite_vector("x", np.atleast_1d(x))
    y = np.zeros_like(x) if y is None else _finite_vector("y", np.atleast_1d(y))
    if y.shape != x.shape:
        raise ValueError(f"y has shape {y.shape} and x has shape {x.shape}: they must be equal")
    azimuth = site.azimuth - np.degrees(np.arctan2(y, x))
    latitude, longitude, _ = vincenty_direct(site.latitude, site.longitude, azimuth, np.hypot(x, y))
    return latitude, longitude


def geodetic_to_local(site: LaunchSite, latitude, longitude) -> tuple[np.ndarray, np.ndarray]:
    """Local x, y [m] (N,) of geodetic points latitude, longitude [deg] (N,): the inverse of
    `local_to_geodetic` (distance and azimuth of the geodesic from the site, by Karney's
    algorithm in `pyproj.Geod`, accurate to nanometres)."""
    import pyproj  # imported where used: the footprint statistics do not need it

    latitude = _finite_vector("latitude", np.atleast_1d(latitude))
    longitude = _finite_vector("longitude", np.atleast_1d(longitude))
    if latitude.shape != longitude.shape:
        raise ValueError(
            f"latitude has shape {latitude.shape} and longitude has shape {longitude.shape}: "
            "they must be equal"
        )
    geod = pyproj.Geod(a=WGS84_A, f=WGS84_F)
    origin_lon = np.full_like(longitude, site.longitude)
    origin_lat = np.full_like(latitude, site.latitude)
    azimuth, _, distance = geod.inv(origin_lon, origin_lat, longitude, latitude)
    bearing = np.radians(site.azimuth - np.asarray(azimuth))  # atan2(y, x)
    return distance * np.cos(bearing), distance * np.sin(bearing)


def geodetic_features(
    site: LaunchSite, statistics=None, contours=(), x=None, y=None
) -> list[tuple[str, str, np.ndarray, dict]]:
    """(name, geometry type, (M, 2) lon, lat [deg], properties) of each footprint element:
    impacts x, y [m] (MultiPoint), the mean (Point), the sigma ellipses of `statistics` and the
    `contours` (Polygons, counterclockwise; LineStrings if open or degenerate), as exported
    by `debrisjax.io.to_geojson` and `to_kml`."""

    def lonlat(points):
        latitude, longitude = local_to_geodetic(site, points[:, 0], points[:, 1])
        return np.stack([longitude, latitude], axis=1)

    features = []
    if x is not None:
        x, y = impact_points(x, y)
        impacts = {"kind": "impacts", "count": x.size}
        features.append(("impacts", "MultiPoint", lonlat(np.stack([x, y], 1)), impacts))
    if statistics is not None:
        mean = {"kind": "mean", "x_m": float(statistics.mean[0]), "y_m": float(statistics.mean[1])}
        features.append(("mean impact point", "Point", lonlat(statistics.mean[None]), mean))
        for e in statistics.ellipses:
            properties = e.to_dict()
            del properties["boundary_m"], properties["extents_m"]
            kind = "Polygon" if e.semi_minor > 0 else "LineString"
            name = f"{e.sigma:g}-sigma ellipse"
            features.append(
                (name, kind, lonlat(e.boundary), {"kind": "sigma_ellipse", **properties})
            )
    for c in contours:
        properties = {"kind": "containment_contour", **c.to_dict()}
        for line in c.lines:
            closed = line.shape[0] > 3 and np.array_equal(line[0], line[-1])
            name = f"{100 * c.probability:g} % containment contour"
            features.append((name, "Polygon" if closed else "LineString", lonlat(line), properties))
    return [(n, k, _counterclockwise(c) if k == "Polygon" else c, p) for n, k, c, p in features]


def _counterclockwise(ring: np.ndarray) -> np.ndarray:
    """`ring` (M, 2) lon, lat, reversed if its shoelace area is negative (RFC 7946 3.1.6)."""
    area = np.sum(ring[:-1, 0] * ring[1:, 1] - ring[1:, 0] * ring[:-1, 1])
    return ring if area >= 0 else ring[::-1]
