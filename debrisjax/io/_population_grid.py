"""Population grids for 2-D expected casualties, read into `debrisjax.safety.PopulationGrid`.

(a) CSV of cell centres on a regular latitude/longitude grid: a header naming the columns,
units in brackets, then one row per cell ('#' lines are comments):

    latitude [deg], longitude [deg], density [1/km^2]
    5.05, -52.45, 120
    5.05, -52.35, 80

latitude, longitude: the cell's centre (degrees without a unit); density: people per km^2
without a unit. The spacings are the smallest gaps between distinct centres (at least 2 in each
direction); lattice cells not listed have density 0.

(b) GeoJSON FeatureCollection (RFC 7946) of Polygon / MultiPolygon features (lon, lat degrees),
each with a numeric `density` property in people per km^2; the polygons must not overlap.

The file's suffix chooses: .csv or .geojson / .json.
"""

import json
import pathlib

import numpy as np
import shapely
import shapely.geometry

from .._config_error import ConfigError
from ..safety import PopulationGrid
from ._files import read_text
from ._unit_csv import read_columns

GRID_COLUMNS = {"latitude": "angle", "longitude": "angle", "density": "per_area"}
"""CSV column -> dimension."""
DEFAULT_UNITS = {"latitude": "deg", "longitude": "deg", "density": "1/km^2"}
"""The unit of a CSV column whose header gives none."""
PER_KM2 = 1e-6
"""1 person/km^2 in people/m^2."""


def read_population_grid(path, key: str = "population.grid") -> PopulationGrid:
    """The `PopulationGrid` in the CSV or GeoJSON file at `path` (formats above); `key` names
    the file in errors (`ConfigError`, naming the file, the row or feature and the value)."""
    path = pathlib.Path(path)
    where = f"{key} = {str(path)!r}"
    suffix = path.suffix.lower()
    try:
        if suffix == ".csv":
            columns = read_columns(path, GRID_COLUMNS, key, DEFAULT_UNITS)
            return PopulationGrid.regular(
                *(np.degrees(columns[name]) for name in ("latitude", "longitude")),
                columns["density"],
                source=str(path),
            )
        if suffix in (".geojson", ".json"):
            cells, density = _features(json.loads(read_text(path, where, key)), where, key)
            return PopulationGrid.polygons(cells, density, source=str(path))
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{where}: not JSON (line {exc.lineno}: {exc.msg})", key=key) from None
    except ValueError as exc:
        raise ConfigError(f"{where}: {exc}", key=key) from None
    raise ConfigError(
        f"{where}: unknown suffix {path.suffix!r}: expected .csv (cell centres) or .geojson",
        key=key,
    )


def _features(data, where: str, key: str):
    """(shapely cells, densities [people/m^2]) of a GeoJSON FeatureCollection."""
    if not isinstance(data, dict) or data.get("type") != "FeatureCollection":
        raise ConfigError(f"{where}: expected a GeoJSON FeatureCollection", key=key)
    features = data.get("features")
    if not isinstance(features, list) or not features:
        raise ConfigError(f"{where}: 'features' must be a non-empty list", key=key)
    cells, density = [], []
    for i, feature in enumerate(features):
        geometry = feature.get("geometry") if isinstance(feature, dict) else None
        properties = (feature.get("properties") or {}) if isinstance(feature, dict) else {}
        value = properties.get("density") if isinstance(properties, dict) else None
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise ConfigError(
                f"{where}: features[{i}].properties.density = {value!r}: expected a number "
                "(people per km^2)",
                key=key,
            )
        kind = geometry.get("type") if isinstance(geometry, dict) else None
        if kind not in ("Polygon", "MultiPolygon"):
            raise ConfigError(
                f"{where}: features[{i}].geometry.type = {kind!r}: expected Polygon or "
                "MultiPolygon",
                key=key,
            )
        try:
            cells.append(shapely.geometry.shape(geometry))
        except (TypeError, ValueError, IndexError, AttributeError, shapely.errors.ShapelyError):
            raise ConfigError(
                f"{where}: features[{i}].geometry: not valid {kind} coordinates", key=key
            ) from None
        density.append(float(value) * PER_KM2)
    return cells, density
