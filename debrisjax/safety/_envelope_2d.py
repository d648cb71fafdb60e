"""The 2-D safety area of a 6-DOF run: per class and failure time the impact statistics, the
kernel-density containment contours and the region of the config's `containment` level
(`class_footprint_2d`); the safety area is the union of those regions over every class and
failure time (each class taken alone, so a rare heavy class is not averaged away by many
light ones), in the site's local plane and as a WGS-84 lon/lat polygon (antimeridian cut,
RFC 7946 winding) with its geodesic area.
"""

import dataclasses

import numpy as np

from ..footprint import geodesic_area, to_geodetic_geometry, union_region
from ._class_footprint_2d import class_footprint_2d
from ._envelope import failures

CONTOUR_LEVELS = (0.97, 0.99, 0.999)
"""Containment probabilities of the reported contours (with the config's `containment`)."""


@dataclasses.dataclass(frozen=True, eq=False)
class SafetyArea2D:
    """`summary`: the content of safety_area.json; `regions[f][c]`: the containment region of
    class c at failure f (shapely, local x, y [m]; None below 3 impacts); `local`: their union
    [m]; `geodetic`: the union in lon/lat [deg] (None if no region)."""

    summary: dict
    regions: tuple
    local: object
    geodetic: object


def safety_area_2d(config, run) -> SafetyArea2D:
    """The `SafetyArea2D` of a `SixDofSafetyRun` of `config`."""
    from .. import __version__

    times, regions = [], []
    for f, time in enumerate(run.failure_times):
        classes, row = [], []
        for c, fragment in enumerate(config.fragments):
            status = run.impacts[f][c]["status"]
            seed = int(np.random.SeedSequence([run.seed, f, fragment.stream]).generate_state(1)[0])
            x, y = run.impact_local(f, c)
            stats, region = class_footprint_2d(
                x, y, levels=CONTOUR_LEVELS, containment=config.containment,
                bootstrap=config.bootstrap, confidence=config.confidence, seed=seed,
            )  # fmt: skip
            fails = failures(status)
            classes.append(
                {"name": fragment.name, "count": fragment.count, "samples": int(status.size),
                 "impacts": int(x.size), "failed": sum(fails.values()), "failures": fails,
                 "statistics": stats}
            )  # fmt: skip
            row.append(region)
        regions.append(tuple(row))
        nominal = {k: float(v[f]) for k, v in run.nominal.items()}
        times.append(
            {"failure_time_s": float(time), "nominal": nominal,
             "failed": sum(c["failed"] for c in classes), "classes": classes}
        )  # fmt: skip
    local, geodetic, area = _union(config.site, [r for row in regions for r in row if r])
    summary = {
        "name": config.name,
        "model": "sixdof",
        "samples_per_class": run.samples,
        "seed": run.seed,
        "containment": config.containment,
        "confidence": config.confidence,
        "site": dataclasses.asdict(config.site),
        "failure_times": times,
        "overall": {
            "failed": sum(t["failed"] for t in times),
            "safety_area_km2": area,
            "safety_area_local_km2": None if local is None else local.area / 1e6,
        },
        "debrisjax_version": __version__,
        "config": config.resolved,
    }
    return SafetyArea2D(summary, tuple(regions), local, geodetic)


def _union(site, regions: list):
    """(union [local m], union [lon/lat deg], geodesic area [km^2]); Nones without regions."""
    if not regions:
        return None, None, None
    local = union_region(regions)
    geodetic = to_geodetic_geometry(site, local)
    return local, geodetic, geodesic_area(geodetic) / 1e6
