"""Result files of a 6-DOF (2-D) safety-area run: safety_area.json, safety_area.geojson and
safety_area.kml (the safety polygon, lon/lat, with its geodesic area in km^2), impacts.csv,
casualties.json, envelope.png and the interactive map safety_area.html, each written atomically.
"""

import pathlib

import numpy as np

from ._geodetic_formats import write_geojson, write_kml
from ._safety_report import write_impacts_csv
from ._writers import write_json


def _polygons(area) -> list:
    """[(name, lon/lat geometry, properties)] of the safety polygon (empty without one)."""
    if area.geodetic is None:
        return []
    overall = area.summary["overall"]
    properties = {"kind": "safety_area", "area_km2": overall["safety_area_km2"],
                  "containment": area.summary["containment"]}  # fmt: skip
    return [("safety area", area.geodetic, properties)]


def write_safety_2d_results(
    out_dir, area, run, casualties: dict | None, population=None, plots: bool = True
) -> list[pathlib.Path]:
    """Write the files of the module docstring into `out_dir` (created if needed) for a
    `safety.SafetyArea2D` of a `safety.SixDofSafetyRun`; `population` (a `PopulationGrid`)
    is drawn on the map. Returns the paths."""
    out_dir = pathlib.Path(out_dir)
    polygons = _polygons(area)
    name = area.summary["name"]
    paths = [
        write_json(out_dir / "safety_area.json", area.summary),
        write_geojson(out_dir / "safety_area.geojson", run.site, polygons=polygons),
        write_kml(out_dir / "safety_area.kml", run.site, polygons=polygons, name=name),
        write_impacts_csv(out_dir / "impacts.csv", run),
    ]
    if casualties is not None:
        paths.append(write_json(out_dir / "casualties.json", casualties))
    if plots:
        paths += _figures(out_dir, area, run, population)
    return paths


def _figures(out_dir: pathlib.Path, area, run, population) -> list[pathlib.Path]:
    """envelope.png and safety_area.html."""
    from ..footprint import to_geodetic_geometry
    from ..plotting import footprint_map, plot_safety_area_2d, save_map, save_png

    impacts, labels, contours = [], [], []
    for f, time in enumerate(run.failure_times):
        for c, name in enumerate(run.classes):
            latitude, longitude = run.impact_geodetic(f, c)
            impacts.append(np.stack([latitude, longitude], axis=1))
            labels += [name] * latitude.size
            if area.regions[f][c] is not None:
                geometry = to_geodetic_geometry(run.site, area.regions[f][c])
                contours.append((f"{name}, t = {time:g} s", geometry))
    nominal = run.nominal
    site = (run.site.latitude, run.site.longitude)
    track = np.stack([[site[0], *nominal["latitude"]], [site[1], *nominal["longitude"]]], axis=1)
    page = footprint_map(
        impacts=np.concatenate(impacts),
        impact_labels=np.asarray(labels),
        contours=contours,
        safety_area=area.geodetic,
        trajectory=track,
        population=population,
        site=site,
        title=f"{area.summary['name']}: safety area",
    )
    return [
        save_png(plot_safety_area_2d(area, run), out_dir / "envelope.png"),
        save_map(page, out_dir / "safety_area.html"),
    ]
