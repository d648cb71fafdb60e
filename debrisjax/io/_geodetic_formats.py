"""Footprints as GeoJSON (RFC 7946) and KML 2.2: the geodetic features of
`debrisjax.footprint.geodetic_features` and extra named polygons (shapely Polygons and
MultiPolygons with holes, e.g. of `footprint.to_geodetic_geometry`); coordinates [longitude,
latitude] in degrees."""

import json
import xml.etree.ElementTree as ET

import numpy as np
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.polygon import orient

from .._config_error import ConfigError
from ..footprint import Contour, FootprintStatistics, LaunchSite, geodetic_features
from ._writers import atomic_write

KML_NAMESPACE = "http://www.opengis.net/kml/2.2"


def to_geojson(
    site: LaunchSite,
    *,
    statistics: FootprintStatistics | None = None,
    contours: tuple[Contour, ...] = (),
    x=None,
    y=None,
    polygons=(),
) -> dict:
    """A GeoJSON (RFC 7946) FeatureCollection: impacts x, y [m] (one MultiPoint), the mean
    (Point), the sigma ellipses and the contours (Polygons; LineStrings if open or degenerate),
    then one Polygon / MultiPolygon Feature per (name, geometry [lon, lat deg], properties) of
    `polygons` (exteriors counterclockwise, holes clockwise); coordinates [longitude, latitude]
    in degrees; each Feature's properties give its `name`, its `kind` (impacts, mean,
    sigma_ellipse, containment_contour, or the caller's) and its statistics (SI units)."""
    collection = []
    for name, kind, coords, properties in geodetic_features(site, statistics, contours, x, y):
        positions = _positions(coords)
        coordinates = {"Point": positions[0], "Polygon": [positions]}.get(kind, positions)
        collection.append(_feature(name, {"type": kind, "coordinates": coordinates}, properties))
    for name, parts, properties in _checked_polygons(polygons):
        rings = [[_positions(r.coords) for r in (p.exterior, *p.interiors)] for p in parts]
        geometry = (
            {"type": "Polygon", "coordinates": rings[0]}
            if len(rings) == 1
            else {"type": "MultiPolygon", "coordinates": rings}
        )
        collection.append(_feature(name, geometry, properties))
    return {"type": "FeatureCollection", "features": collection}


def _feature(name: str, geometry: dict, properties: dict) -> dict:
    return {"type": "Feature", "geometry": geometry, "properties": {"name": name, **properties}}


def _positions(coords) -> list:
    return np.round(np.asarray(coords, dtype=float)[:, :2], 9).tolist()


def _checked_polygons(polygons) -> list[tuple[str, list[Polygon], dict]]:
    """(name, oriented parts, properties) of each (name, Polygon | MultiPolygon in lon, lat
    [deg], properties) entry; `ConfigError` naming the entry if one is malformed."""
    checked = []
    for k, entry in enumerate(polygons):
        if not (isinstance(entry, tuple | list) and len(entry) == 3):
            raise ConfigError(
                f"polygons[{k}] = {entry!r} is not valid: must be (name, geometry, properties)"
            )
        name, geometry, properties = entry
        if not isinstance(geometry, Polygon | MultiPolygon) or geometry.is_empty:
            raise ConfigError(
                f"polygons[{k}] ({name!r}) geometry is a {type(geometry).__name__}: it must be a "
                "non-empty shapely Polygon or MultiPolygon"
            )
        lon_min, lat_min, lon_max, lat_max = geometry.bounds
        if not (-180 <= lon_min and lon_max <= 180 and -90 <= lat_min and lat_max <= 90):
            raise ConfigError(
                f"polygons[{k}] ({name!r}) has bounds {geometry.bounds}: longitudes must lie in "
                "[-180, 180] and latitudes in [-90, 90] deg"
            )
        parts = [geometry] if isinstance(geometry, Polygon) else list(geometry.geoms)
        checked.append((str(name), [orient(p, 1.0) for p in parts], dict(properties)))
    return checked


def to_kml(
    site: LaunchSite,
    *,
    statistics: FootprintStatistics | None = None,
    contours: tuple[Contour, ...] = (),
    x=None,
    y=None,
    polygons=(),
    name: str = "debris footprint",
) -> str:
    """A KML 2.2 document with one Placemark per element of `to_geojson` (properties in its
    ExtendedData; a MultiPolygon as a MultiGeometry of Polygons, holes as innerBoundaryIs), as
    an XML string."""
    root = ET.Element("kml", xmlns=KML_NAMESPACE)
    document = ET.SubElement(root, "Document")
    ET.SubElement(document, "name").text = name
    for feature_name, kind, coords, properties in geodetic_features(
        site, statistics, contours, x, y
    ):
        _kml_geometry(_placemark(document, feature_name, properties), kind, coords)
    for feature_name, parts, properties in _checked_polygons(polygons):
        placemark = _placemark(document, feature_name, properties)
        parent = placemark if len(parts) == 1 else ET.SubElement(placemark, "MultiGeometry")
        for part in parts:
            _kml_polygon(parent, part.exterior.coords, [r.coords for r in part.interiors])
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True)


def _placemark(document: ET.Element, name: str, properties: dict) -> ET.Element:
    placemark = ET.SubElement(document, "Placemark")
    ET.SubElement(placemark, "name").text = name
    data = ET.SubElement(placemark, "ExtendedData")
    for key, value in properties.items():
        ET.SubElement(ET.SubElement(data, "Data", name=key), "value").text = str(value)
    return placemark


def _kml_coordinates(coords) -> str:
    return " ".join(f"{lon:.9f},{lat:.9f},0" for lon, lat in np.asarray(coords)[:, :2])


def _kml_polygon(parent: ET.Element, exterior, interiors=()) -> None:
    polygon = ET.SubElement(parent, "Polygon")
    for boundary, ring in [("outerBoundaryIs", exterior)] + [
        ("innerBoundaryIs", r) for r in interiors
    ]:
        linear = ET.SubElement(ET.SubElement(polygon, boundary), "LinearRing")
        ET.SubElement(linear, "coordinates").text = _kml_coordinates(ring)


def _kml_geometry(parent: ET.Element, kind: str, coords: np.ndarray) -> None:
    if kind == "MultiPoint":
        multi = ET.SubElement(parent, "MultiGeometry")
        for point in coords:
            ET.SubElement(ET.SubElement(multi, "Point"), "coordinates").text = _kml_coordinates(
                point[None]
            )
    elif kind == "Point":
        ET.SubElement(ET.SubElement(parent, "Point"), "coordinates").text = _kml_coordinates(coords)
    elif kind == "LineString":
        line = ET.SubElement(parent, "LineString")
        ET.SubElement(line, "tessellate").text = "1"
        ET.SubElement(line, "coordinates").text = _kml_coordinates(coords)
    else:
        _kml_polygon(parent, coords)


def write_geojson(
    path, site: LaunchSite, *, statistics=None, contours=(), x=None, y=None, polygons=()
):
    """Write `to_geojson(...)` to `path` atomically (temporary file, then os.replace); its path."""
    collection = to_geojson(
        site, statistics=statistics, contours=contours, x=x, y=y, polygons=polygons
    )
    return atomic_write(path, json.dumps(collection) + "\n")


def write_kml(
    path,
    site: LaunchSite,
    *,
    statistics=None,
    contours=(),
    x=None,
    y=None,
    polygons=(),
    name="debris footprint",
):
    """Write `to_kml(...)` to `path` atomically (temporary file, then os.replace); its path."""
    text = to_kml(
        site, statistics=statistics, contours=contours, x=x, y=y, polygons=polygons, name=name
    )
    return atomic_write(path, text + "\n")
