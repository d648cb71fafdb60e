"""The 2-D geometry a 6-DOF safety run uses from `debrisjax.footprint`, in one place: local
(x, y) of geodetic impacts, and per class and failure time the statistics, containment
contours and region polygons."""

import numpy as np
import pyproj

from ..footprint import (
    LaunchSite,
    containment_contours,
    footprint_statistics,
    impact_grid,
    region_polygons,
)

_GEOD = pyproj.Geod(ellps="WGS84")


def geodetic_to_local(site: LaunchSite, latitude, longitude) -> tuple[np.ndarray, np.ndarray]:
    """Local x (downrange along site.azimuth), y (cross-range, left) [m] (k,) of points at
    latitude, longitude [deg] (k,): the inverse of `footprint.local_to_geodetic` (the site's
    azimuthal equidistant plane; geodesic inverse by pyproj.Geod, WGS-84)."""
    latitude, longitude = np.atleast_1d(latitude), np.atleast_1d(longitude)
    azimuth, _, distance = _GEOD.inv(
        np.full(latitude.shape, site.longitude),
        np.full(latitude.shape, site.latitude),
        longitude,
        latitude,
    )
    theta = np.radians(site.azimuth - np.asarray(azimuth))
    return distance * np.cos(theta), distance * np.sin(theta)


def class_regions(x, y, *, levels, containment, bootstrap, confidence, seed):
    """(JSON-ready statistics, region polygon [local m] of `containment`) of impacts x, y (n,)
    [m]: mean, covariance, 1/2/3-sigma ellipses with their measured containment, contours of
    `levels` with their areas. (None, None) below 3 impacts or with no spread."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 3 or np.ptp(x) == 0.0 or np.ptp(y) == 0.0:
        return None, None
    stats = footprint_statistics(x, y, n_bootstrap=bootstrap, level=confidence, seed=seed)
    grid = impact_grid(x, y)
    probabilities = sorted({*levels, containment})
    contours = containment_contours(grid, probabilities)
    region = region_polygons(grid, contours[probabilities.index(containment)].level)
    out = stats.to_dict()
    out["contours"] = [c.to_dict() | {"area_km2": c.area / 1e6} for c in contours]
    out["region_area_km2"] = region.area / 1e6
    return out, region
