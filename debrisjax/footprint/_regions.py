"""Highest-density regions of an impact grid as shapely polygons, and unions of regions.

The region {density >= level} is contourpy's filled contour (the same marching squares as
`containment_contours`' lines) over the cell centres, linear between centres: each outer
boundary with its holes becomes one shapely Polygon. Its area differs from the cell count of
`Contour.area` by at most about one cell width times the boundary's length.
"""

import contourpy
import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon
from shapely.geometry.polygon import orient

from ._density import ImpactGrid


def region_polygons(grid: ImpactGrid, level: float) -> MultiPolygon:
    """The region {density >= level} [1/m^2] of a 2-D `grid` as a MultiPolygon in local x, y
    [m] (holes kept, exteriors counterclockwise; empty if no cell centre reaches `level`)."""
    if grid.dimension != 2:
        raise ValueError("grid.dimension = 1 (a planar run): a region polygon needs a 2-D grid")
    if not np.isfinite(level):
        raise ValueError(f"level = {level} 1/m^2 is not valid: must be finite")
    generator = contourpy.contour_generator(
        grid.x_centres, grid.y_centres, grid.density, fill_type=contourpy.FillType.OuterOffset
    )
    points, offsets = generator.filled(level, np.inf)
    polygons = []
    for xy, offset in zip(points, offsets, strict=True):
        rings = [xy[start:end] for start, end in zip(offset[:-1], offset[1:], strict=True)]
        polygons.append(orient(Polygon(rings[0], rings[1:]), 1.0))
    return _as_multipolygon(shapely.make_valid(MultiPolygon(polygons)))


def union_region(polygons) -> Polygon | MultiPolygon:
    """The union of shapely Polygons / MultiPolygons (an iterable, local x, y [m]) as one valid
    Polygon or MultiPolygon, exteriors counterclockwise (invalid inputs repaired by make_valid)."""
    polygons = list(polygons)
    for k, p in enumerate(polygons):
        if not isinstance(p, Polygon | MultiPolygon):
            raise ValueError(
                f"polygons[{k}] is a {type(p).__name__}: it must be a shapely Polygon or "
                "MultiPolygon"
            )
    return _polygonal(shapely.union_all([shapely.make_valid(p) for p in polygons]))


def _polygonal(geometry) -> Polygon | MultiPolygon:
    """`geometry` repaired by make_valid if invalid, its polygonal parts oriented, as one
    Polygon or a MultiPolygon."""
    parts = _as_multipolygon(shapely.make_valid(geometry)).geoms
    return parts[0] if len(parts) == 1 else MultiPolygon(list(parts))


def _as_multipolygon(geometry) -> MultiPolygon:
    """The polygonal parts of `geometry` (lines and points from make_valid dropped), oriented."""
    parts = shapely.get_parts(geometry)
    polygons = []
    for part in parts:
        if isinstance(part, Polygon) and not part.is_empty:
            polygons.append(orient(part, 1.0))
        elif isinstance(part, MultiPolygon | shapely.GeometryCollection):
            polygons.extend(_as_multipolygon(part).geoms)
    return MultiPolygon(polygons)
