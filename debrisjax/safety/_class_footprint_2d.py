"""The 2-D footprint of one class at one failure time of a 6-DOF safety run, by
`debrisjax.footprint`: the impact statistics, containment contours and the containment region
polygon."""

import numpy as np

from ..footprint import (
    containment_contours,
    contour_area_intervals,
    footprint_statistics,
    impact_grid,
    region_polygons,
)

AREA_RESAMPLES = 100
"""Bootstrap resamples of each contour-area interval (`contour_area_intervals`, 100 x 100
grid): the [safety] bootstrap count sets the other intervals."""


def class_footprint_2d(x, y, *, levels, containment, bootstrap, confidence, seed):
    """(JSON-ready statistics, region polygon [local m] of `containment`) of impacts x, y (n,)
    [m]: mean, covariance, 1/2/3-sigma ellipses with their measured containment, contours of
    `levels` with their areas and `confidence` bootstrap intervals of the areas. (None, None)
    below 3 impacts or with no spread."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 3 or np.ptp(x) == 0.0 or np.ptp(y) == 0.0:
        return None, None
    stats = footprint_statistics(x, y, n_bootstrap=bootstrap, level=confidence, seed=seed)
    grid = impact_grid(x, y)
    probabilities = sorted({*levels, containment})
    contours = containment_contours(grid, probabilities)
    region = region_polygons(grid, contours[probabilities.index(containment)].level)
    intervals = contour_area_intervals(
        x, y, probabilities, n_bootstrap=AREA_RESAMPLES, level=confidence, seed=seed
    )
    out = stats.to_dict()
    out["contours"] = [
        c.to_dict() | {"area_km2": c.area / 1e6, "area_interval_km2": [i.low / 1e6, i.high / 1e6]}
        for c, i in zip(contours, intervals, strict=True)
    ]
    out["region_area_km2"] = region.area / 1e6
    return out, region
