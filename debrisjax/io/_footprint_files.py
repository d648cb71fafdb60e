"""The footprint files of a stored Monte Carlo run (`run_footprint`'s folder): footprint.json
(mean, covariance, sigma ellipses, 3-sigma extents with bootstrap intervals, containment
contours, impact-probability grid), footprint.png, and with a [site] footprint.geojson,
footprint.kml and footprint.html (the offline map). Planar runs give 1-D footprints along the
ground track, 6-DOF runs 2-D ones."""

import dataclasses
import json
import math
import pathlib
import sys

import numpy as np
import shapely

from ..footprint import (
    LaunchSite,
    containment_contours,
    contour_area_intervals,
    footprint_statistics,
    geodetic_to_local,
    impact_grid,
    local_to_geodetic,
    region_polygons,
    to_geodetic_geometry,
)
from ._geodetic_formats import write_geojson, write_kml
from ._sample_store import read_samples
from ._writers import atomic_write

CONTAINMENT = (0.97, 0.99, 0.999)
"""Probabilities of the highest-density containment contours."""


def write_footprint(scenario, out, *, seed: int = 0, plots: bool = True) -> list[pathlib.Path]:
    """Footprint statistics of the successful samples stored in `out`: footprint.json, and
    footprint.png (`plots`), footprint.geojson, footprint.kml and footprint.html (when
    `scenario.site` is set). Returns the paths written (none with fewer than 2 successful
    samples). 2-D footprints (6-DOF runs) also get bootstrap intervals of the contour areas
    and, in the geodetic files, the ellipses and containment regions as polygons cut at the
    antimeridian (`footprint.to_geodetic_geometry`)."""
    site = _launch_site(scenario)
    x, y, failed = _impact_points(scenario, out, site)
    if x.size < 2 or (np.ptp(x) == 0 and (y is None or np.ptp(y) == 0)):
        print(
            f"warning: {x.size} successful samples, not enough distinct impact points for "
            "footprint statistics",
            file=sys.stderr,
        )
        return []
    out = pathlib.Path(out)
    statistics = footprint_statistics(x, y, seed=seed)
    grid = impact_grid(x, y)
    contours = containment_contours(grid, CONTAINMENT)
    rows = [c.to_dict() for c in contours]
    if grid.dimension == 2:
        intervals = contour_area_intervals(x, y, CONTAINMENT, seed=seed)
        for row, interval in zip(rows, intervals, strict=True):
            row["area_interval_m2"] = [interval.low, interval.high]
            row["area_interval_grid_m2"] = interval.area
    footprint = {
        "samples_used": int(x.size),
        "failed_excluded": failed,
        "frame": _FRAMES[scenario.model == "sixdof" and y is not None],
        **statistics.to_dict(),
        "containment_contours": rows,
        "contour_area_bootstrap": _BOOTSTRAP if grid.dimension == 2 else None,
        "impact_grid": {
            "dimension": grid.dimension,
            "bandwidth_m": grid.bandwidth.tolist(),
            "x_edges_m": grid.x_edges.tolist(),
            "y_edges_m": grid.y_edges.tolist(),
            "kde_probability": grid.kde_probability.tolist(),
            "histogram_probability": grid.histogram_probability.tolist(),
        },
    }
    paths = [atomic_write(out / "footprint.json", json.dumps(footprint, indent=1) + "\n")]
    if plots:
        from ..plotting import plot_footprint

        figure = plot_footprint(statistics, x, y, contours=contours)
        figure.savefig(out / "footprint.png", dpi=150)
        paths.append(out / "footprint.png")
    if site is not None:
        paths += _geodetic_files(out, scenario.name, site, statistics, grid, contours, x, y)
    return paths


_BOOTSTRAP = (
    "area_interval_m2: 95 % percentile-bootstrap interval of each contour area (100 resamples "
    "on a 100 x 100 grid, footprint.contour_area_intervals); area_interval_grid_m2: the area on "
    "that grid (area: on the 200 x 200 grid of impact_grid)"
)


def _geodetic_files(out, name, site, statistics, grid, contours, x, y) -> list[pathlib.Path]:
    """footprint.geojson, .kml and .html. 1-D: impacts, mean, sigma intervals and contour
    intervals as lines; 2-D: the ellipses and containment regions as polygons in lon/lat."""
    from ..plotting import footprint_map, save_map

    kwargs = dict(statistics=statistics, contours=contours, x=x, y=y)
    ellipses, regions = [], []
    if grid.dimension == 2:
        ellipses = [
            (
                f"{e.sigma:g}-sigma ellipse ({100 * e.fraction:.1f} % of the impacts)",
                to_geodetic_geometry(site, shapely.Polygon(e.boundary)),
                {"kind": "sigma_ellipse", **_without_rings(e.to_dict())},
            )
            for e in statistics.ellipses
        ]
        regions = [
            (
                f"{100 * c.probability:g} % containment region",
                to_geodetic_geometry(site, region_polygons(grid, c.level)),
                {"kind": "containment_region", **c.to_dict()},
            )
            for c in contours
        ]
        kwargs = dict(
            statistics=dataclasses.replace(statistics, ellipses=()),
            x=x,
            y=y,
            polygons=ellipses + regions,
        )
    paths = [
        write_geojson(out / "footprint.geojson", site, **kwargs),
        write_kml(out / "footprint.kml", site, name=name, **kwargs),
    ]
    latitude, longitude = local_to_geodetic(site, x, np.zeros_like(x) if y is None else y)
    fmap = footprint_map(
        impacts=np.stack([latitude, longitude], axis=1),
        ellipses=[(label, geometry) for label, geometry, _ in ellipses],
        contours=[(label, geometry) for label, geometry, _ in regions],
        site=(site.latitude, site.longitude),
        title=f"{name}: {x.size} impacts",
    )
    return [*paths, save_map(fmap, out / "footprint.html")]


def _without_rings(properties: dict) -> dict:
    return {k: v for k, v in properties.items() if k not in ("boundary_m", "extents_m")}


_FRAMES = {
    False: "x downrange along the launch azimuth [m] (planar model: y = 0)",
    True: "x downrange along site.heading, y cross-range to its left [m]: the site's azimuthal "
    "equidistant projection of the impact latitude and longitude (a flat Earth: the ground "
    "plane itself)",
}


def _launch_site(scenario):
    """The `LaunchSite` of the scenario's [site] (degrees), or None."""

    if scenario.site is None:
        return None
    site = scenario.site
    azimuth = site["heading"] if "heading" in site else site["azimuth"]
    return LaunchSite(
        math.degrees(site["latitude"]),
        math.degrees(site["longitude"]),
        math.degrees(azimuth) % 360.0,
    )


def _impact_points(scenario, out, site):
    """(x, y, failed count) of the stored samples that succeeded: y None for a planar run;
    for a 6-DOF run over WGS-84, x, y of the impact latitude and longitude by
    `geodetic_to_local` of the site; over a flat Earth, its downrange and cross-range."""

    if scenario.model != "sixdof":
        table = read_samples(out, columns=["impact_x", "failure"]).to_pydict()
        ok = np.array(table["failure"]) == ""
        return np.asarray(table["impact_x"], dtype=float)[ok], None, int((~ok).sum())
    columns = ["impact_latitude", "impact_longitude", "impact_downrange", "impact_crossrange"]
    table = read_samples(out, columns=[*columns, "failure"]).to_pydict()
    ok = np.array(table["failure"]) == ""
    value = {name: np.asarray(table[name], dtype=float)[ok] for name in columns}
    if scenario.resolved["earth"]["model"] == "flat":
        x, y = value["impact_downrange"], -value["impact_crossrange"]
    else:
        latitude, longitude = (np.degrees(value[name]) for name in columns[:2])
        x, y = geodetic_to_local(site, latitude, longitude)
    return x, y, int((~ok).sum())
