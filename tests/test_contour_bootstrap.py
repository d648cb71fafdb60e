"""Bootstrap intervals of containment-contour areas against the 2-D Gaussian's highest-density
ellipse.

Oracle: for impacts N(0, S) with S diagonal, the kernel (h_i = f s_i) keeps the KDE a function of
the S-Mahalanobis distance, so the region holding a fraction p of the samples is the S-ellipse
of area pi (-2 ln(1 - p)) sqrt(det S) (S the sample covariance). The ellipse of S + H^2 holds p
of the KDE's mass instead, larger by 1 + f^2 (6 % at N = 4000): not the contour's definition.
"""

import math

import numpy as np
import pytest

from debrisjax import footprint

N = 4000


@pytest.fixture(scope="module")
def impacts():
    rng = np.random.default_rng(0)
    return rng.normal(0.0, 1000.0, N), rng.normal(0.0, 500.0, N)


def test_interval_covers_the_gaussian_ellipse_and_the_estimate_matches_it(impacts):
    x, y = impacts
    (interval,) = footprint.contour_area_intervals(x, y, (0.9,), n_bootstrap=40, bins=64)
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


def test_bad_arguments_are_refused(impacts):
    x, y = impacts
    with pytest.raises(ValueError, match="n_bootstrap = 1"):
        footprint.contour_area_intervals(x, y, n_bootstrap=1)
    with pytest.raises(ValueError, match="level"):
        footprint.contour_area_intervals(x, y, level=1.0)
    with pytest.raises(ValueError, match="planar run"):
        footprint.contour_area_intervals(x, np.zeros_like(x), n_bootstrap=2)
