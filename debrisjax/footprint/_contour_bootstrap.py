"""Percentile-bootstrap confidence intervals of containment-contour areas (Efron & Tibshirani
1993, ch. 13): the N impacts are resampled with replacement `n_bootstrap` times; each resample
gets its own grid (the full sample's extent and bins, its own Scott bandwidth) and its own
density level (`containment_contours`), and the interval is the (1 -+ level) / 2 quantiles of
the resampled areas. Cost: one `impact_grid` per resample, linear in N x bins.
"""

import typing

import numpy as np

from .._validation import check_range
from ._density import containment_contours, impact_grid
from ._statistics import _check_count, impact_points


class AreaInterval(typing.NamedTuple):
    """A containment-contour area [m^2] and its bootstrap confidence interval [low, high]."""

    area: float
    low: float
    high: float


def contour_area_intervals(
    x, y, probabilities=(0.97, 0.99), *, n_bootstrap=50, level=0.95, seed=0, bins=100
) -> tuple[AreaInterval, ...]:
    """Per probability (in (0, 1)): the area of its containment contour on the grid of the
    (N,) impacts x, y [m] with `bins` cells per axis, and the `level` (in (0, 1)) percentile-
    bootstrap interval over `n_bootstrap` (>= 2) resamples drawn with numpy's PCG64 from `seed`.
    """
    x, y = impact_points(x, y)
    _check_count("n_bootstrap", n_bootstrap, 2)
    check_range("level", level, low=0.0, high=1.0, high_inclusive=False)
    grid = impact_grid(x, y, bins=bins)
    if grid.dimension != 2:
        raise ValueError("y is constant (a planar run): contour areas need 2-D impacts")
    extent = (*grid.x_edges[[0, -1]], *grid.y_edges[[0, -1]])
    areas = np.array([c.area for c in containment_contours(grid, probabilities)])
    rng = np.random.default_rng(seed)
    resampled = np.empty((n_bootstrap, areas.size))
    for b in range(n_bootstrap):
        pick = rng.integers(0, x.size, x.size)
        regrid = impact_grid(x[pick], y[pick], bins=bins, extent=extent)
        resampled[b] = [c.area for c in containment_contours(regrid, probabilities)]
    low, high = np.quantile(resampled, [(1.0 - level) / 2, (1.0 + level) / 2], axis=0)
    return tuple(
        AreaInterval(float(a), float(lo), float(hi))
        for a, lo, hi in zip(areas, low, high, strict=True)
    )
