"""Population density on a 2-D map: a regular latitude/longitude grid of cells or a set of
polygons, looked up at impact points (latitude, longitude [deg]) for the expected casualties.

Regular grid (`PopulationGrid.regular`): cell centres on a lattice lat0 + i dlat, lon0 + j dlon;
cell (i, j) covers [lat - dlat/2, lat + dlat/2) x [lon - dlon/2, lon + dlon/2) (half-open, so a
point on a shared edge is in exactly one cell), longitudes taken modulo 360 deg (a grid may cross
the antimeridian). Cells of the lattice that are not given have density 0. Polygons
(`PopulationGrid.polygons`): non-overlapping shapely Polygons in lon/lat degrees (RFC 7946: cut
at the antimeridian), a point in a polygon or on its boundary takes its density (the polygon
listed first where two share an edge). Outside every cell the density is 0 (sea, empty land).
Read from CSV or GeoJSON by `debrisjax.io.read_population_grid`.
"""

import dataclasses

import numpy as np
import shapely

SPACING_TOLERANCE = 1e-6
"""Largest offset of a centre from the lattice, as a fraction of the spacing."""
MAX_LATTICE_NODES = 10**7
"""Largest lattice (rows x columns, listed or not) of a regular grid: its index is dense."""


@dataclasses.dataclass(frozen=True, eq=False)
class PopulationGrid:
    """Cells with `density` (k,) [people/m^2] >= 0: `cells` (k,) shapely Polygons in lon/lat
    [deg]; `lattice` (lat0, dlat, lon0, dlon [deg], index (nlat, nlon) of the cell at each
    lattice node, -1 where none) for a regular grid, None for polygons. `source`: the file.
    Build with `regular` or `polygons`."""

    cells: tuple
    density: np.ndarray
    lattice: tuple | None = None
    source: str = ""

    @classmethod
    def regular(cls, latitude, longitude, density, source: str = "") -> "PopulationGrid":
        """The grid of cells centred at `latitude`, `longitude` (k,) [deg] on a regular lattice
        (spacings: the smallest gaps between distinct centres) with `density` (k,)
        [people/m^2]. Raises ValueError naming the row of a centre off the lattice, a
        repeated centre or a bad value."""
        lat, lon, rho = (_column(name, v) for name, v in _named(latitude, longitude, density))
        if not lat.shape == lon.shape == rho.shape:
            raise ValueError("population: latitude, longitude and density need one value per row")
        _check_rows(lat, lon, rho)
        spacing = _spacing(lat, lon)
        lat0, dlat, i = _lattice(lat, "latitude", spacing[0], circular=False)
        lon0, dlon, j = _lattice(lon, "longitude", spacing[1], circular=True)
        shape = (int(i.max()) + 1, int(j.max()) + 1)
        if shape[0] * shape[1] > MAX_LATTICE_NODES:
            raise ValueError(
                f"population: the lattice of spacings {dlat!r} deg x {dlon!r} deg spans "
                f"{shape[0]} x {shape[1]} cells, more than {MAX_LATTICE_NODES}: use coarser "
                "cells or a GeoJSON of polygons"
            )
        index = np.full(shape, -1)
        for row, (a, b) in enumerate(zip(i, j, strict=True)):
            if index[a, b] >= 0:
                raise ValueError(
                    f"population data row {row + 1}: centre ({float(lat[row])!r}, "
                    f"{float(lon[row])!r}) deg repeats data row {index[a, b] + 1}"
                )
            index[a, b] = row
        cells = tuple(
            shapely.box(
                x - dlon / 2, max(y - dlat / 2, -90.0), x + dlon / 2, min(y + dlat / 2, 90.0)
            )
            for y, x in zip(lat, lon, strict=True)
        )
        return cls(cells, rho, (lat0, dlat, lon0, dlon, index), source)

    @classmethod
    def polygons(cls, polygons, density, source: str = "") -> "PopulationGrid":
        """Cells `polygons` (k,) (shapely Polygon or MultiPolygon, lon/lat [deg]) with `density`
        (k,) [people/m^2]. Raises ValueError naming the polygon that is invalid or overlaps
        another."""
        rho = _column("density", density)
        cells = tuple(polygons)
        if len(cells) != rho.size or not cells:
            raise ValueError("population: expected one density per polygon (at least one)")
        _check_rows(None, None, rho)
        for row, cell in enumerate(cells):
            if cell.geom_type not in ("Polygon", "MultiPolygon") or not cell.is_valid:
                reason = shapely.is_valid_reason(cell)
                raise ValueError(f"population features[{row}]: not a valid polygon ({reason})")
        tree = shapely.STRtree(cells)
        pairs = tree.query(cells, predicate="overlaps").T
        for a, b in pairs:
            if a < b:
                raise ValueError(f"population features[{b}]: overlaps features[{a}]")
        return cls(cells, rho, None, source)

    def cell_of(self, latitude, longitude) -> np.ndarray:
        """Index (k,) of the cell holding each point (latitude, longitude (k,) [deg]), -1
        outside every cell."""
        lat = np.atleast_1d(np.asarray(latitude, dtype=float))
        lon = np.atleast_1d(np.asarray(longitude, dtype=float))
        if self.lattice is None:
            points = shapely.points(lon, lat)
            hits = shapely.STRtree(self.cells).query(points, predicate="covered_by")
            found = np.full(lat.size, -1)
            for point, cell in hits.T[::-1]:  # reversed: the first listed cell wins
                found[point] = cell
            return found
        lat0, dlat, lon0, dlon, index = self.lattice
        i = np.floor((lat - lat0) / dlat + 0.5).astype(int)
        j = np.floor(np.mod(lon - lon0 + dlon / 2, 360.0) / dlon).astype(int)
        inside = (i >= 0) & (i < index.shape[0]) & (j < index.shape[1])
        rows, columns = np.clip(i, 0, index.shape[0] - 1), np.minimum(j, index.shape[1] - 1)
        return np.where(inside, index[rows, columns], -1)

    def density_at(self, latitude, longitude) -> np.ndarray:
        """Density (k,) [people/m^2] at latitude, longitude (k,) [deg]; 0 outside every cell."""
        index = self.cell_of(latitude, longitude)
        return np.where(index >= 0, self.density[np.clip(index, 0, None)], 0.0)

    def cell_polygons(self) -> list[tuple]:
        """[(cell polygon in lon/lat deg, density people/km^2)] of the cells, for maps."""
        return [
            (cell, float(rho) * 1e6) for cell, rho in zip(self.cells, self.density, strict=True)
        ]


def _named(latitude, longitude, density):
    return (("latitude", latitude), ("longitude", longitude), ("density", density))


def _column(name: str, values) -> np.ndarray:
    values = np.asarray(values, dtype=float)
    if values.ndim != 1 or values.size < 1:
        raise ValueError(f"population.{name}: expected one value per cell (1-D, >= 1)")
    return values


def _check_rows(lat, lon, rho) -> None:
    """ValueError naming the first row whose value is not finite or out of range."""
    ok = np.isfinite(rho) & (rho >= 0.0)
    checks = [(rho, "density", "people/m^2: must be finite and >= 0", ok)]
    if lat is not None:
        checks += [
            (lat, "latitude", "deg: must be in (-90, 90) deg", np.abs(lat) < 90.0),
            (lon, "longitude", "deg: must be in [-180, 180) deg", (lon >= -180.0) & (lon < 180.0)),
        ]
    for values, name, requirement, ok in checks:
        if not np.all(ok):
            row = int(np.flatnonzero(~ok)[0])
            label = f"data row {row + 1}" if lat is not None else f"features[{row}]"
            raise ValueError(f"population {label}: {name} = {float(values[row])!r} {requirement}")


def _gaps(centres: np.ndarray, circular: bool) -> np.ndarray:
    """Gaps between the sorted distinct centres [deg] (with the one across +-180 if circular)."""
    unique = np.unique(centres)
    gaps = np.diff(unique)
    return np.append(gaps, unique[0] + 360.0 - unique[-1]) if circular else gaps


def _spacing(lat: np.ndarray, lon: np.ndarray) -> tuple[float, float]:
    """(dlat, dlon) [deg]: the smallest gaps between distinct centres; a grid of one row (or
    column) takes the other direction's spacing."""
    dlat, dlon = (float(g.min()) if g.size else None for g in (_gaps(lat, False), _gaps(lon, True)))
    if np.unique(lon).size < 2:
        dlon = None
    if dlat is None and dlon is None:
        raise ValueError(
            "population: every row has the same centre; a regular grid needs 2 distinct centres "
            "in at least one direction (the spacing is the smallest gap between them)"
        )
    return (dlon if dlat is None else dlat), (dlat if dlon is None else dlon)


def _lattice(centres: np.ndarray, name: str, spacing: float, *, circular: bool):
    """(first centre, index (k,)) of centres on a regular lattice of `spacing` [deg]; for a
    circular (longitude) lattice the first centre follows the widest gap."""
    unique = np.unique(centres)
    start = unique[0]
    if circular:
        gaps = _gaps(centres, True)
        start = unique[(int(np.argmax(gaps)) + 1) % unique.size]
    offset = np.mod(centres - start, 360.0) if circular else centres - start
    steps = offset / spacing
    index = np.rint(steps).astype(int)
    off = np.abs(steps - index) > SPACING_TOLERANCE
    if np.any(off):
        row = int(np.flatnonzero(off)[0])
        raise ValueError(
            f"population data row {row + 1}: {name} = {float(centres[row])!r} deg is not on the "
            f"regular grid of spacing {spacing!r} deg through {float(start)!r} deg"
        )
    return float(start), spacing, index
