"""Local polygons as RFC 7946 geodetic polygons across the antimeridian and around the poles
(valid, closed, wound per RFC 7946 3.1.6, in range; geodesic area = local area to 0.1 %: the
azimuthal equidistant plane's distortion is (s/R)^2 / 6), and geodesic areas against the closed
form of a latitude-longitude box on the ellipsoid; the polygons written as GeoJSON (round trip
through shapely.geometry.shape) and KML (outer and inner boundaries, MultiGeometry)."""

import json
import math
import xml.etree.ElementTree as ET

import numpy as np
import pyproj
import pytest
import shapely
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import MultiPolygon, Point, Polygon

from debrisjax import footprint
from debrisjax import io as dio

KML = "{http://www.opengis.net/kml/2.2}"
GEOD = pyproj.Geod(ellps="WGS84")
A, F = 6378137.0, 1 / 298.257223563


def _disc(x, y, radius, hole=None):
    disc = Point(x, y).buffer(radius, 64)
    return disc if hole is None else disc.difference(Point(*hole[:2]).buffer(hole[2], 64))


POLE_DISTANCE = GEOD.inv(-173.0, 89.3, -173.0, 90.0)[2]  # on +x for a site with azimuth 0
CASES = {  # name: site, local polygon, expected shape (parts on each side / closed at the pole)
    "antimeridian": (footprint.LaunchSite(10.0, 179.9, 90.0), _disc(20e3, 5e3, 40e3), "cut"),
    "antimeridian with hole": (
        footprint.LaunchSite(0.0, 179.95, 0.0),
        _disc(0.0, 0.0, 40e3, (0.0, 0.0, 20e3)),
        "cut",
    ),
    "north pole": (footprint.LaunchSite(89.5, 30.0, 10.0), _disc(10e3, 0.0, 100e3), "cap"),
    "south pole with hole": (
        footprint.LaunchSite(-89.5, 30.0, 10.0),
        _disc(10e3, 0.0, 100e3, (10e3, 60e3, 20e3)),
        "holed cap",
    ),
    "north pole in the hole": (
        footprint.LaunchSite(89.3, -173.0, 0.0),
        _disc(POLE_DISTANCE - 20e3, 10e3, 90e3, (POLE_DISTANCE + 5e3, 0.0, 25e3)),
        "band",
    ),
    "70 S": (footprint.LaunchSite(-70.0, -60.0, 200.0), _disc(50e3, -10e3, 30e3), "plain"),
}


def _check_rfc7946(geometry):
    assert geometry.is_valid, shapely.is_valid_reason(geometry)
    parts = geometry.geoms if isinstance(geometry, MultiPolygon) else [geometry]
    for part in parts:
        assert shapely.is_ccw(part.exterior)
        assert not any(shapely.is_ccw(hole) for hole in part.interiors)
        for ring in [part.exterior, *part.interiors]:
            xy = np.asarray(ring.coords)
            np.testing.assert_array_equal(xy[0], xy[-1])
            assert np.all(np.abs(xy[:, 0]) <= 180.0) and np.all(np.abs(xy[:, 1]) <= 90.0)
    return parts


@pytest.mark.parametrize("name", CASES)
def test_geodetic_polygon_is_valid_rfc7946_with_the_local_area(name):
    site, local, shape = CASES[name]
    geometry = footprint.to_geodetic_geometry(site, local)
    parts = _check_rfc7946(geometry)
    assert footprint.geodesic_area(geometry) == pytest.approx(local.area, rel=1e-3)
    # a hole crossing the antimeridian is cut with its exterior: two C-shaped parts, no hole
    assert sum(len(p.interiors) for p in parts) == (shape == "holed cap")
    pole = Point(0.0, 90.0 if site.latitude > 0 else -90.0)
    if shape == "cut":  # one part on each side, none crossing
        assert len(parts) == 2
        assert sorted(p.bounds[0] for p in parts)[0] == -180.0
        assert sorted(p.bounds[2] for p in parts)[1] == 180.0
        assert all(p.bounds[2] - p.bounds[0] < 1.0 for p in parts)
    elif shape == "plain":
        assert len(parts) == 1 and np.all(np.abs(np.asarray(parts[0].exterior.coords)) < 180)
    else:  # around the pole: all longitudes, the pole's edge covered or (band) not
        assert len(parts) == 1 and parts[0].bounds[::2] == (-180.0, 180.0)
        assert parts[0].covers(pole) == (shape != "band")


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    latitude=st.one_of(st.floats(-89.95, 89.95), st.floats(85.0, 89.95), st.floats(-89.95, -85.0)),
    longitude=st.one_of(st.floats(-180.0, 179.999), st.floats(179.5, 179.999)),
    azimuth=st.floats(0.0, 359.9),
    centre=st.tuples(st.floats(-150e3, 150e3), st.floats(-150e3, 150e3)),
    radius=st.floats(1e3, 150e3),
    shape=st.tuples(st.floats(0.2, 1.0), st.floats(0.0, 180.0)),
    hole=st.one_of(st.none(), st.floats(0.05, 0.3)),
)
@example(0.0, 0.0, 0.0, (0.0, 0.0), 1000.0, (0.296875, 0.0), 0.296875)  # hole touching the ellipse
def test_any_ellipse_near_the_poles_or_the_antimeridian_is_valid_with_its_area(
    latitude, longitude, azimuth, centre, radius, shape, hole
):
    ellipse = affinity.rotate(
        affinity.scale(Point(*centre).buffer(radius, 32), 1.0, shape[0]), shape[1]
    )
    if hole is not None:
        ellipse = ellipse.difference(ellipse.centroid.buffer(hole * radius, 32))
    site = footprint.LaunchSite(latitude, longitude, azimuth)
    geometry = footprint.to_geodetic_geometry(site, ellipse)
    _check_rfc7946(geometry)
    assert footprint.geodesic_area(geometry) == pytest.approx(ellipse.area, rel=1e-3)


@pytest.mark.parametrize("max_segment", [500.0, 2000.0])
def test_edges_are_densified_to_max_segment(max_segment):
    site, local, _ = CASES["70 S"]
    geometry = footprint.to_geodetic_geometry(site, local, max_segment=max_segment)
    ring = np.asarray(geometry.exterior.coords)
    lengths = GEOD.line_lengths(ring[:, 0], ring[:, 1])
    assert max(lengths) <= 1.001 * max_segment
    assert len(lengths) >= local.exterior.length / max_segment


def test_bad_geometry_and_segment_are_refused():
    site, local, _ = CASES["70 S"]
    with pytest.raises(ValueError, match="geometry_local is a Point"):
        footprint.to_geodetic_geometry(site, Point(0, 0))
    with pytest.raises(ValueError, match="max_segment"):
        footprint.to_geodetic_geometry(site, local, max_segment=0.0)
    with pytest.raises(ValueError, match="geometry_lonlat is a LineString"):
        footprint.geodesic_area(shapely.LineString([(0, 0), (1, 1)]))


def _box_area(lat1, lat2, lon1, lon2):
    """Closed form: area between two parallels and two meridians on the WGS84 ellipsoid,
    (dlon / 2) b^2 [q(lat2) - q(lat1)], q(lat) = sin / (1 - e^2 sin^2) + atanh(e sin) / e."""
    e = math.sqrt(F * (2 - F))
    b = A * (1 - F)

    def q(lat):
        s = math.sin(math.radians(lat))
        return s / (1 - e**2 * s**2) + math.atanh(e * s) / e

    return 0.5 * math.radians(lon2 - lon1) * b**2 * (q(lat2) - q(lat1))


def _box(lat1, lat2, lon1, lon2, step=0.005):
    """A lat/lon box, counterclockwise, its parallels densified (geodesic edges hug them)."""
    lons = np.arange(lon1, lon2 + step / 2, step)
    south = [(lon, lat1) for lon in lons]
    north = [(lon, lat2) for lon in lons[::-1]]
    return Polygon(south + north)


def test_geodesic_area_of_a_lat_lon_box_matches_the_closed_form():
    assert footprint.geodesic_area(_box(10.0, 12.0, 30.0, 33.0)) == pytest.approx(
        _box_area(10.0, 12.0, 30.0, 33.0), rel=1e-7
    )
    outer, inner = _box(-40.0, -38.0, 0.0, 4.0), _box(-39.5, -38.5, 1.0, 2.0)
    holed = Polygon(outer.exterior, [inner.exterior.coords[::-1]])
    expected = _box_area(-40.0, -38.0, 0.0, 4.0) - _box_area(-39.5, -38.5, 1.0, 2.0)
    assert footprint.geodesic_area(holed) == pytest.approx(expected, rel=1e-7)
    assert footprint.geodesic_area(MultiPolygon([outer, inner])) == pytest.approx(
        _box_area(-40.0, -38.0, 0.0, 4.0) + _box_area(-39.5, -38.5, 1.0, 2.0), rel=1e-7
    )


def _lonlat_features(tmp_path):
    """The antimeridian, north-pole and holed south-pole polygons written by io.write_geojson."""
    site = footprint.LaunchSite(0.0, 0.0, 0.0)
    polygons = [
        (name, footprint.to_geodetic_geometry(*CASES[name][:2]), {"kind": "safety_area", "k": i})
        for i, name in enumerate(["antimeridian", "north pole", "south pole with hole"])
    ]
    path = dio.write_geojson(tmp_path / "areas.geojson", site, polygons=polygons)
    return polygons, json.loads(path.read_text())["features"]


def test_geojson_polygons_round_trip_through_shapely_valid_per_rfc7946(tmp_path):
    polygons, features = _lonlat_features(tmp_path)
    assert [f["geometry"]["type"] for f in features] == ["MultiPolygon", "Polygon", "Polygon"]
    for (name, geometry, properties), feature in zip(polygons, features, strict=True):
        assert feature["properties"] == {"name": name, **properties}
        shape = shapely.geometry.shape(feature["geometry"])
        _check_rfc7946(shape)
        assert shape.hausdorff_distance(geometry) < 1e-8  # coordinates rounded to 1e-9 deg
        assert footprint.geodesic_area(shape) == pytest.approx(
            footprint.geodesic_area(geometry), rel=1e-9
        )


def test_kml_polygons_have_outer_and_inner_boundaries(tmp_path):
    site, local, _ = CASES["south pole with hole"]
    polygons = [
        ("cut", footprint.to_geodetic_geometry(*CASES["antimeridian"][:2]), {}),
        ("holed", footprint.to_geodetic_geometry(site, local), {"area_km2": 1.0}),
    ]
    path = dio.write_kml(tmp_path / "areas.kml", site, polygons=polygons)
    placemarks = ET.parse(path).getroot().findall(f"{KML}Document/{KML}Placemark")
    cut, holed = placemarks
    assert len(cut.findall(f"{KML}MultiGeometry/{KML}Polygon/{KML}outerBoundaryIs")) == 2
    assert len(holed.findall(f"{KML}Polygon/{KML}outerBoundaryIs/{KML}LinearRing")) == 1
    inner = holed.findall(f"{KML}Polygon/{KML}innerBoundaryIs/{KML}LinearRing/{KML}coordinates")
    ring = [tuple(map(float, p.split(",")[:2])) for p in inner[0].text.split()]
    assert len(inner) == 1 and not shapely.is_ccw(shapely.LinearRing(ring))
    assert holed.find(f"{KML}ExtendedData/{KML}Data[@name='area_km2']/{KML}value").text == "1.0"


def test_writers_refuse_malformed_polygons(tmp_path):
    site = footprint.LaunchSite(0.0, 0.0, 0.0)
    for polygons, match in [
        ([("a", Point(0, 0), {})], r"polygons\[0\] \('a'\) geometry is a Point"),
        ([("b", Point(200, 0).buffer(1.0), {})], r"polygons\[0\] \('b'\) has bounds"),
        ([("c", Point(0, 0).buffer(1.0))], r"polygons\[0\] = .* must be \(name, geometry"),
    ]:
        with pytest.raises(dio.ConfigError, match=match):
            dio.to_geojson(site, polygons=polygons)
        with pytest.raises(dio.ConfigError, match=match):
            dio.to_kml(site, polygons=polygons)


def test_a_containment_region_across_the_antimeridian_keeps_its_area_in_geojson(tmp_path):
    rng = np.random.default_rng(7)
    x, y = rng.normal(30e3, 8e3, 3000), rng.normal(0.0, 4e3, 3000)
    grid = footprint.impact_grid(x, y, bins=60)
    regions = [
        footprint.region_polygons(grid, c.level)
        for c in footprint.containment_contours(grid, (0.9, 0.99))
    ]
    local = footprint.union_region(regions)  # the 99 % region holds the 90 % one
    assert local.area == pytest.approx(regions[1].area, rel=1e-12)
    site = footprint.LaunchSite(-20.0, 179.8, 95.0)
    geometry = footprint.to_geodetic_geometry(site, local)
    path = dio.write_geojson(tmp_path / "a.geojson", site, polygons=[("99 %", geometry, {})])
    shape = shapely.geometry.shape(json.loads(path.read_text())["features"][0]["geometry"])
    assert len(_check_rfc7946(shape)) == 2
    assert footprint.geodesic_area(shape) == pytest.approx(local.area, rel=1e-3)
