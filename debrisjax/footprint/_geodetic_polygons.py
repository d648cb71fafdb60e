"""Local-plane polygons on the WGS84 ellipsoid as RFC 7946 geometries, and their geodesic areas.

A polygon of the local frame [m] (the site's azimuthal equidistant plane, `local_to_geodetic`)
is densified in that plane, every vertex is mapped to longitude, latitude [deg], and the result
is made RFC 7946-correct (section 3.1.6 and 3.1.9) by the `antimeridian` package's
`fix_polygon`: rings crossing the antimeridian are cut into parts on each side (longitudes in
[-180, 180], crossings on the great circle), a ring around a pole is closed along the pole
(which pole a ring encloses is decided in the local plane, where the pole is a point), exterior
rings run counterclockwise and holes clockwise. Each ring is fixed as the region it encloses
and the holes' regions are subtracted in the longitude-latitude plane, so that holes crossing the
antimeridian or around a pole come out right too; a result made invalid by rounding (a ring
that touched itself in the local plane) is repaired by make_valid.
"""

import antimeridian
import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Point, Polygon
from shapely.geometry.polygon import orient

from .._validation import check_range
from ._geodetic import LaunchSite, geodetic_to_local, local_to_geodetic
from ._regions import _polygonal


def to_geodetic_geometry(
    site: LaunchSite, geometry_local, *, max_segment: float = 1000.0
) -> Polygon | MultiPolygon:
    """`geometry_local` (a shapely Polygon or MultiPolygon, x, y [m]) in longitude, latitude
    [deg]: edges densified in the local plane to at most `max_segment` [m] (> 0), cut at the
    antimeridian, pole-enclosing rings closed along the pole, RFC 7946 winding."""
    check_range("max_segment", max_segment, low=0.0, unit="m")
    poles = [Point(np.ravel(geodetic_to_local(site, lat, 0.0))) for lat in (90.0, -90.0)]
    fixed = []
    for part in _polygon_parts("geometry_local", geometry_local):
        part = shapely.segmentize(part, max_segment)
        region = _fixed_ring(site, part.exterior, poles)
        if part.interiors:
            holes = shapely.union_all([_fixed_ring(site, r, poles) for r in part.interiors])
            region = region.difference(holes)
        fixed.extend(p for p in shapely.get_parts(region) if isinstance(p, Polygon))
    return _polygonal(MultiPolygon([p for p in fixed if not p.is_empty]))


def geodesic_area(geometry_lonlat) -> float:
    """Area [m^2] on the WGS84 ellipsoid of a shapely Polygon or MultiPolygon in longitude,
    latitude [deg] with RFC 7946 winding (edges read as geodesics; Karney 2013 by
    `pyproj.Geod.geometry_area_perimeter`, which counts clockwise holes negative)."""
    import pyproj  # imported where used, as by geodetic_to_local

    geod = pyproj.Geod(ellps="WGS84")
    parts = _polygon_parts("geometry_lonlat", geometry_lonlat)
    return float(sum(geod.geometry_area_perimeter(orient(p, 1.0))[0] for p in parts))


def _polygon_parts(name: str, geometry) -> list[Polygon]:
    if isinstance(geometry, Polygon):
        return [geometry]
    if isinstance(geometry, MultiPolygon):
        return list(geometry.geoms)
    raise ValueError(
        f"{name} is a {type(geometry).__name__}: it must be a shapely Polygon or MultiPolygon"
    )


def _fixed_ring(site: LaunchSite, ring, poles) -> Polygon | MultiPolygon:
    """The region inside a local ring, in longitude, latitude [deg], cut and closed by
    `antimeridian.fix_polygon` (told which of the `poles`, local Points, the ring encloses)."""
    inside = orient(Polygon(ring), 1.0)
    xy = np.asarray(inside.exterior.coords)
    latitude, longitude = local_to_geodetic(site, xy[:, 0], xy[:, 1])
    return antimeridian.fix_polygon(
        Polygon(np.stack([longitude, latitude], axis=1)),
        force_north_pole=inside.contains(poles[0]),
        force_south_pole=inside.contains(poles[1]),
        fix_winding=False,
    )
