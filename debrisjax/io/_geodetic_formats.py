"""Footprints as GeoJSON (RFC 7946) and KML 2.2: the geodetic features of
`debrisjax.footprint.geodetic_features` (coordinates [longitude, latitude] in degrees)."""

import json
import xml.etree.ElementTree as ET

import numpy as np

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
) -> dict:
    """A GeoJSON (RFC 7946) FeatureCollection: impacts x, y [m] (one MultiPoint), the mean
    (Point), the sigma ellipses and the contours (Polygons; LineStrings if open or degenerate),
    coordinates [longitude, latitude] in degrees; each Feature's properties give its `name`, its
    `kind` (impacts, mean, sigma_ellipse, containment_contour) and its statistics (SI units)."""
    collection = []
    for name, kind, coords, properties in geodetic_features(site, statistics, contours, x, y):
        positions = np.round(coords, 9).tolist()
        coordinates = {"Point": positions[0], "Polygon": [positions]}.get(kind, positions)
        collection.append(
            {
                "type": "Feature",
                "geometry": {"type": kind, "coordinates": coordinates},
                "properties": {"name": name, **properties},
            }
        )
    return {"type": "FeatureCollection", "features": collection}


def to_kml(
    site: LaunchSite,
    *,
    statistics: FootprintStatistics | None = None,
    contours: tuple[Contour, ...] = (),
    x=None,
    y=None,
    name: str = "debris footprint",
) -> str:
    """A KML 2.2 document with one Placemark per element of `to_geojson` (properties in its
    ExtendedData), as an XML string."""
    root = ET.Element("kml", xmlns=KML_NAMESPACE)
    document = ET.SubElement(root, "Document")
    ET.SubElement(document, "name").text = name
    for feature_name, kind, coords, properties in geodetic_features(
        site, statistics, contours, x, y
    ):
        placemark = ET.SubElement(document, "Placemark")
        ET.SubElement(placemark, "name").text = feature_name
        data = ET.SubElement(placemark, "ExtendedData")
        for key, value in properties.items():
            ET.SubElement(ET.SubElement(data, "Data", name=key), "value").text = str(value)
        _kml_geometry(placemark, kind, coords)
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True)


def _kml_geometry(parent: ET.Element, kind: str, coords: np.ndarray) -> None:
    text = " ".join(f"{lon:.9f},{lat:.9f},0" for lon, lat in coords)
    if kind == "MultiPoint":
        multi = ET.SubElement(parent, "MultiGeometry")
        for lon, lat in coords:
            ET.SubElement(
                ET.SubElement(multi, "Point"), "coordinates"
            ).text = f"{lon:.9f},{lat:.9f},0"
    elif kind == "Point":
        ET.SubElement(ET.SubElement(parent, "Point"), "coordinates").text = text
    elif kind == "LineString":
        line = ET.SubElement(parent, "LineString")
        ET.SubElement(line, "tessellate").text = "1"
        ET.SubElement(line, "coordinates").text = text
    else:
        ring = ET.SubElement(
            ET.SubElement(ET.SubElement(parent, "Polygon"), "outerBoundaryIs"), "LinearRing"
        )
        ET.SubElement(ring, "coordinates").text = text


def write_geojson(path, site: LaunchSite, *, statistics=None, contours=(), x=None, y=None):
    """Write `to_geojson(...)` to `path` atomically (temporary file, then os.replace); its path."""
    collection = to_geojson(site, statistics=statistics, contours=contours, x=x, y=y)
    return atomic_write(path, json.dumps(collection) + "\n")


def write_kml(
    path, site: LaunchSite, *, statistics=None, contours=(), x=None, y=None, name="debris footprint"
):
    """Write `to_kml(...)` to `path` atomically (temporary file, then os.replace); its path."""
    return atomic_write(
        path, to_kml(site, statistics=statistics, contours=contours, x=x, y=y, name=name) + "\n"
    )
