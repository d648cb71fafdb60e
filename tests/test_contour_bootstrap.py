"""Bootstrap intervals of containment-contour areas against the 2-D Gaussian's highest-density
ellipse.

Oracle: for impacts N(0, S) with S diagonal, the kernel (h_i = f s_i) keeps the KDE a function of
the S-Mahalanobis distance, so the region holding a fraction p of the samples is the S-ellipse
of area pi (-2 ln(1 - p)) sqrt(det S) (S the sample covariance). The ellipse of S + H^2 holds p
of the KDE's mass instead, larger by 1 + f^2 (6 % at N = 4000): not the contour's definition.
At p >= 0.97 the estimate runs low by 1-5 % (each sample's own kernel raises the density at
it, so the level quantile is high) and the percentile interval, whose resamples repeat samples,
lower still: it is checked at p = 0.9, where the bias is under 1 %.
"""

import math

import numpy as np
import pytest

from debrisjax import footprint
from debrisjax.footprint import _contour_bootstrap, _density

N = 4000


@pytest.fixture(scope="module")
def impacts():
    rng = np.random.default_rng(0)
    return rng.normal(0.0, 1000.0, N), rng.normal(0.0, 500.0, N)


def test_interval_covers_the_gaussian_ellipse_and_the_estimate_matches_it(impacts):
    x, y = impacts
    (interval,) = footprint.contour_area_intervals(x, y, (0.9,), bins=64)
    ellipse = math.pi * -2 * math.log(0.1) * math.sqrt(np.linalg.det(np.cov(x, y)))
    assert interval.low < ellipse < interval.high
    assert interval.area == pytest.approx(ellipse, rel=0.03)
    assert interval.low < interval.area < interval.high


def test_point_estimate_is_the_contour_area_and_the_seed_fixes_the_interval(impacts):
    x, y = impacts
    grid = footprint.impact_grid(x, y, bins=32)
    areas = [c.area for c in footprint.containment_contours(grid, (0.5, 0.97))]
    first = footprint.contour_area_intervals(x, y, (0.5, 0.97), n_bootstrap=8, bins=32, seed=3)
    again = footprint.contour_area_intervals(x, y, (0.5, 0.97), n_bootstrap=8, bins=32, seed=3)
    other = footprint.contour_area_intervals(x, y, (0.5, 0.97), n_bootstrap=8, bins=32, seed=4)
    assert [i.area for i in first] == areas
    assert first == again and first != other
    area, low, high = first[1]  # unpacks as (area, low, high)
    assert low <= high


def test_a_resampled_grid_is_the_kde_of_the_resample_with_the_full_bandwidth(impacts):
    x, y = impacts
    grid = footprint.impact_grid(x, y, bins=(40, 30))
    (hx, hy), pick = grid.bandwidth, np.random.default_rng(5).integers(0, N, N)
    masses = (
        _density._cell_masses(x, hx, grid.x_edges),
        _density._cell_masses(y, hy, grid.y_edges),
    )
    regrid = _contour_bootstrap._resampled_grid(grid, masses, x, y, pick)
    direct = _density._kde_cells(x[pick], hx, grid.x_edges, y[pick], hy, grid.y_edges)
    np.testing.assert_allclose(regrid.kde_probability, direct, rtol=1e-12, atol=1e-18)
    counts = np.histogram2d(x[pick], y[pick], bins=[grid.x_edges, grid.y_edges])[0].T
    np.testing.assert_allclose(regrid.histogram_probability, counts / N, rtol=1e-12)
    expected = _density._sample_density(
        grid.x_edges, grid.y_edges, regrid.density, x[pick], y[pick]
    )
    copies = np.bincount(pick, minlength=N)[pick] - 1  # their kernels are removed too
    own = 1.0 / (2.0 * np.pi * hx * hy)
    np.testing.assert_allclose(regrid.sample_density, expected - copies * own / N, rtol=1e-12)


def test_bad_arguments_are_refused(impacts):
    x, y = impacts
    with pytest.raises(ValueError, match="n_bootstrap = 1"):
        footprint.contour_area_intervals(x, y, n_bootstrap=1)
    with pytest.raises(ValueError, match="level"):
        footprint.contour_area_intervals(x, y, level=1.0)
    with pytest.raises(ValueError, match="planar run"):
        footprint.contour_area_intervals(x, np.zeros_like(x), n_bootstrap=2)
