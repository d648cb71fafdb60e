"""Percentile-bootstrap confidence intervals of containment-contour areas (Efron & Tibshirani
1993, ch. 13): the N impacts are resampled with replacement `n_bootstrap` times; each resample
gets its own KDE grid (the full sample's extent, bins and bandwidth: a smoothed bootstrap with
the bandwidth held as a tuning constant, Hall 1992) and its own density level
(`containment_contours`), and the interval is the (1 -+ level) / 2 quantiles of the resampled
areas. A resample's KDE is the full sample's per-sample cell masses weighted by how often each
sample was drawn, so the normal CDFs are evaluated once: cost one `impact_grid` plus one
(ny, N) x (N, nx) product per resample, memory 8 N (nx + ny) bytes.
"""

import dataclasses
import typing

import numpy as np

from .._validation import check_range
from ._density import (
    ImpactGrid,
    _cell_masses,
    _sample_density,
    containment_contours,
    impact_grid,
    own_kernel,
)
from ._statistics import _check_count, impact_points


class AreaInterval(typing.NamedTuple):
    """A containment-contour area [m^2] and its bootstrap confidence interval [low, high]."""

    area: float
    low: float
    high: float


def contour_area_intervals(
    x, y, probabilities=(0.97, 0.99), *, n_bootstrap=100, level=0.95, seed=0, bins=100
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
    areas = np.array([c.area for c in containment_contours(grid, probabilities)])
    masses = (
        _cell_masses(x, grid.bandwidth[0], grid.x_edges),
        _cell_masses(y, grid.bandwidth[1], grid.y_edges),
    )
    rng = np.random.default_rng(seed)
    resampled = np.empty((n_bootstrap, areas.size))
    for b in range(n_bootstrap):
        regrid = _resampled_grid(grid, masses, x, y, rng.integers(0, x.size, x.size))
        resampled[b] = [c.area for c in containment_contours(regrid, probabilities)]
    low, high = np.quantile(resampled, [(1.0 - level) / 2, (1.0 + level) / 2], axis=0)
    return tuple(
        AreaInterval(float(a), float(lo), float(hi))
        for a, lo, hi in zip(areas, low, high, strict=True)
    )


def _resampled_grid(grid: ImpactGrid, masses, x, y, pick) -> ImpactGrid:
    """`grid` rebuilt for the resample x[pick], y[pick] with its bandwidth: the per-sample cell
    masses (px (N, nx), py (N, ny)) weighted by each sample's draw count / N. A sample drawn
    c times sees the c - 1 kernels of its copies removed from its density as well (the
    leave-one-out level then removes its own): copies would otherwise make the tail look dense
    and shrink every resampled region."""
    px, py = masses
    counts = np.bincount(pick, minlength=x.size)
    weight = counts / x.size
    kde = (py.T * weight) @ px
    density = kde / grid.cell_area
    histogram = np.histogram2d(x, y, bins=[grid.x_edges, grid.y_edges], weights=weight)[0].T
    return dataclasses.replace(
        grid,
        kde_probability=kde,
        histogram_probability=histogram,
        density=density,
        sample_density=_sample_density(grid.x_edges, grid.y_edges, density, x, y)[pick]
        - (counts[pick] - 1) * own_kernel(grid) / x.size,
    )
