"""The 2-D footprint of one class at one failure time of a 6-DOF safety run, by
`debrisjax.footprint`: the impact statistics, containment contours and the containment region
polygon."""

import numpy as np

from ..footprint import (
    containment_contours,
    footprint_statistics,
    impact_grid,
    region_polygons,
)


def class_footprint_2d(x, y, *, levels, containment, bootstrap, confidence, seed):
    """(JSON-ready statistics, region polygon [local m] of `containment`) of impacts x, y (n,)
    [m]: mean, covariance, 1/2/3-sigma ellipses with their measured containment, contours of
    `levels` with their areas. (None, None) below 3 impacts or with no spread."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 3 or np.ptp(x) == 0.0 or np.ptp(y) == 0.0:
        return None, None
    stats = footprint_statistics(x, y, n_bootstrap=bootstrap, level=confidence, seed=seed)
    grid = impact_grid(x, y)
    probabilities = sorted({*levels, containment})
    contours = containment_contours(grid, probabilities)
    region = region_polygons(grid, contours[probabilities.index(containment)].level)
    out = stats.to_dict()
    out["contours"] = [c.to_dict() | {"area_km2": c.area / 1e6} for c in contours]
    out["region_area_km2"] = region.area / 1e6
    return out, region
