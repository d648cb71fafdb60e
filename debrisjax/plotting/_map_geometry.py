"""The map's inputs checked and read as arrays in degrees (points, paths, polygon rings,
population cells), and the longitude wrapping that moves them by whole turns next to one
central longitude, so that a footprint across the antimeridian is drawn in one piece (Leaflet
draws a longitude of 181 deg east of 179 deg, and one of -179 deg half a world away)."""

import numpy as np
import shapely


def latlon_array(values, field: str) -> np.ndarray:
    """`values` as an (M, 2) float array of latitude, longitude [deg]; ValueError naming
    `field` for another shape, a non-finite value or a latitude outside [-90, 90]."""
    array = np.asarray(values, dtype=float)
    if array.ndim != 2 or array.shape[1] != 2 or len(array) == 0:
        raise ValueError(
            f"{field} must be an (M, 2) array of latitude, longitude [deg], M >= 1; "
            f"got shape {array.shape}"
        )
    if not np.all(np.isfinite(array)) or np.any(np.abs(array[:, 0]) > 90.0):
        bad = array[~(np.isfinite(array).all(axis=1) & (np.abs(array[:, 0]) <= 90.0))][0]
        raise ValueError(
            f"{field}: latitude must lie in [-90, 90] deg and longitude be finite; got {bad}"
        )
    return array


def polygon_rings(geometry, field: str) -> list[list[np.ndarray]]:
    """The polygons of `geometry` (a shapely Polygon or MultiPolygon in lon/lat [deg], or an
    (M, 2) array of latitude, longitude [deg] tracing one ring) as lists of (n, 2) lon/lat
    rings, exterior first, holes after."""
    if isinstance(geometry, shapely.Polygon | shapely.MultiPolygon):
        if geometry.is_empty:
            raise ValueError(f"{field} is an empty {geometry.geom_type}")
        parts = getattr(geometry, "geoms", [geometry])
        return [
            [np.asarray(p.exterior.coords)[:, :2]]
            + [np.asarray(r.coords)[:, :2] for r in p.interiors]
            for p in parts
        ]
    if isinstance(geometry, shapely.Geometry):
        raise ValueError(
            f"{field} must be a Polygon, a MultiPolygon or an (M, 2) lat/lon array; "
            f"got a {geometry.geom_type}"
        )
    ring = latlon_array(geometry, field)[:, ::-1]
    closed = ring if np.array_equal(ring[0], ring[-1]) else np.vstack([ring, ring[:1]])
    return [[closed]]


def central_longitude(longitudes: np.ndarray) -> float:
    """The circular mean of `longitudes` [deg]: the centre of the map's longitude window."""
    radians = np.deg2rad(np.asarray(longitudes, dtype=float))
    return float(np.rad2deg(np.arctan2(np.sin(radians).mean(), np.cos(radians).mean())))


def wrap_points(longitudes, center: float) -> np.ndarray:
    """Each longitude [deg] moved by whole turns into [center - 180, center + 180]."""
    longitudes = np.asarray(longitudes, dtype=float)
    return longitudes - 360.0 * np.round((longitudes - center) / 360.0)


def wrap_path(longitudes, center: float) -> np.ndarray:
    """A path's longitudes [deg] made continuous (no step over 180 deg between
    neighbours), then moved by one whole number of turns so that their mean is within 180
    deg of `center`."""
    continuous = np.unwrap(np.asarray(longitudes, dtype=float), period=360.0)
    return continuous - 360.0 * np.round((continuous.mean() - center) / 360.0)


def wrap_ring(ring: np.ndarray, center: float) -> np.ndarray:
    """A closed (n, 2) lon/lat [deg] ring made continuous like `wrap_path`, except along the
    pole (an edge between two vertices at latitude +-90 keeps its longitude step, as a ring
    that `footprint.to_geodetic_geometry` closes along the pole has one of 360 deg); a ring
    that goes once round a pole without such an edge is closed along that pole. The ring is
    then moved by whole turns so that its mean longitude is within 180 deg of `center`."""
    longitude, latitude = ring[:, 0], ring[:, 1]
    step = np.diff(longitude)
    along_pole = (np.abs(latitude[:-1]) == 90.0) & (np.abs(latitude[1:]) == 90.0)
    step = np.where(along_pole, step, (step + 180.0) % 360.0 - 180.0)
    longitude = longitude[0] + np.concatenate([[0.0], np.cumsum(step)])
    if abs(longitude[-1] - longitude[0]) > 180.0:
        pole = np.copysign(90.0, latitude.mean())
        longitude = np.concatenate([longitude, [longitude[-1], longitude[0], longitude[0]]])
        latitude = np.concatenate([latitude, [pole, pole, latitude[0]]])
    longitude = longitude - 360.0 * np.round((longitude.mean() - center) / 360.0)
    return np.column_stack([longitude, latitude])


def population_cells(population) -> list[tuple[list[list[np.ndarray]], float]]:
    """The populated cells of `population` as (polygon rings, density [people/km^2]): from an
    object's `cell_polygons()` (a list of (shapely polygon lon/lat, density people/km^2)), or
    from arrays (latitude (k,), longitude (k,), density (k,) [people/km^2][, dlat, dlon
    [deg]]) of cell centres (the cell size defaults to the grid's smallest spacing).
    Cells of zero density are left out."""
    if hasattr(population, "cell_polygons"):
        cells = [
            (polygon_rings(p, "population cell"), float(d)) for p, d in population.cell_polygons()
        ]
    else:
        cells = _grid_cells(population)
    for _, density in cells:
        if not np.isfinite(density) or density < 0.0:
            raise ValueError(f"population density must be >= 0 people/km^2; got {density}")
    return [(rings, density) for rings, density in cells if density > 0.0]


def _grid_cells(population) -> list[tuple[list[list[np.ndarray]], float]]:
    """Cells of a regular grid given as (latitude, longitude, density[, dlat, dlon])."""
    if not isinstance(population, tuple | list) or len(population) not in (3, 5):
        raise ValueError(
            "population must have cell_polygons() or be (latitude, longitude, density"
            f"[, dlat, dlon]); got {type(population).__name__}"
        )
    latitude, longitude, density = (np.atleast_1d(np.asarray(v, float)) for v in population[:3])
    if not latitude.shape == longitude.shape == density.shape or latitude.ndim != 1:
        raise ValueError(
            "population latitude, longitude and density must be (k,) arrays of one length; got "
            f"shapes {latitude.shape}, {longitude.shape}, {density.shape}"
        )
    centres = latlon_array(np.column_stack([latitude, longitude]), "population cell centres")
    sizes = population[3:] or (_spacing(latitude, "dlat"), _spacing(longitude, "dlon"))
    for name, size in zip(("dlat", "dlon"), sizes, strict=True):
        if not np.isfinite(size) or size <= 0.0:
            raise ValueError(f"population {name} must be > 0 deg; got {size}")
    dy, dx = sizes[0] / 2.0, sizes[1] / 2.0
    corners = np.array([[-dx, -dy], [dx, -dy], [dx, dy], [-dx, dy], [-dx, -dy]])
    return [([[corners + [x, y]]], d) for (y, x), d in zip(centres, density, strict=True)]


def _spacing(values: np.ndarray, name: str) -> float:
    """The smallest spacing [deg] between the distinct `values` of a grid's cell centres."""
    steps = np.diff(np.unique(values))
    if len(steps) == 0:
        raise ValueError(f"population: one cell centre per row or column; give {name} [deg]")
    return float(steps.min())
