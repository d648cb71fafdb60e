"""Highest-density regions as shapely polygons (against the cell count of `Contour.area` and the
grid's own cells) and unions (against the analytic area of two overlapping discs)."""

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import MultiPolygon, Point, Polygon

from debrisjax import footprint

N = 4000


def _gaussian(rng):
    return rng.normal(0.0, 1000.0, N), rng.normal(0.0, 500.0, N)


def _annulus(rng):
    angle, radius = rng.uniform(0.0, 2 * np.pi, N), rng.normal(3000.0, 300.0, N)
    return radius * np.cos(angle), radius * np.sin(angle)


def _two_modes(rng):
    x, y = _gaussian(rng)
    return np.concatenate([x, x + 8000.0]), np.concatenate([y, y])


@pytest.mark.parametrize("sample", [_gaussian, _annulus, _two_modes])
@pytest.mark.parametrize("probability", [0.9, 0.99])
def test_region_area_matches_the_cell_count_to_the_grid_resolution(sample, probability):
    grid = footprint.impact_grid(*sample(np.random.default_rng(0)), bins=80)
    (contour,) = footprint.containment_contours(grid, (probability,))
    region = footprint.region_polygons(grid, contour.level)
    assert isinstance(region, MultiPolygon) and region.is_valid and not region.is_empty
    width = max(np.diff(grid.x_edges)[0], np.diff(grid.y_edges)[0])
    assert abs(region.area - contour.area) <= 0.5 * region.length * width
    for part in region.geoms:
        assert shapely.is_ccw(part.exterior)
        assert not any(shapely.is_ccw(hole) for hole in part.interiors)


def test_region_covers_exactly_the_cell_centres_at_or_above_the_level():
    grid = footprint.impact_grid(*_annulus(np.random.default_rng(1)), bins=60)
    (contour,) = footprint.containment_contours(grid, (0.9,))
    region = footprint.region_polygons(grid, contour.level)
    assert [len(p.interiors) for p in region.geoms] == [1]  # the annulus keeps its hole
    cx, cy = np.meshgrid(grid.x_centres, grid.y_centres)
    margin = 1e-6 * np.diff(grid.x_edges)[0]
    inside = shapely.covers(region.buffer(margin), shapely.points(cx, cy))
    strictly = shapely.contains(region.buffer(-margin), shapely.points(cx, cy))
    above = grid.density >= contour.level
    np.testing.assert_array_equal(inside[above], True)
    np.testing.assert_array_equal(strictly[~above], False)


def test_region_refuses_a_planar_grid_and_a_non_finite_level():
    grid = footprint.impact_grid(np.random.default_rng(2).normal(size=100))
    with pytest.raises(ValueError, match="2-D grid"):
        footprint.region_polygons(grid, 1e-3)
    grid = footprint.impact_grid(*_gaussian(np.random.default_rng(2)), bins=20)
    with pytest.raises(ValueError, match="level = nan"):
        footprint.region_polygons(grid, float("nan"))


def test_a_level_above_the_peak_gives_an_empty_region():
    grid = footprint.impact_grid(*_gaussian(np.random.default_rng(3)), bins=20)
    assert footprint.region_polygons(grid, 2 * grid.density.max()).is_empty


def test_union_of_two_discs_has_the_lens_formula_area():
    r, d = 1000.0, 1200.0
    union = footprint.union_region(
        [Point(0, 0).buffer(r, 2048), MultiPolygon([Point(d, 0).buffer(r, 2048)])]
    )
    lens = 2 * r**2 * math.acos(d / (2 * r)) - 0.5 * d * math.sqrt(4 * r**2 - d**2)
    assert isinstance(union, Polygon) and union.is_valid and shapely.is_ccw(union.exterior)
    assert union.area == pytest.approx(2 * math.pi * r**2 - lens, rel=1e-5)


def test_union_of_disjoint_and_invalid_polygons_is_valid():
    bowtie = Polygon([(0, 0), (2, 2), (2, 0), (0, 2)])  # self-intersecting: two triangles
    assert not bowtie.is_valid
    union = footprint.union_region([bowtie, Point(10, 10).buffer(1.0)])
    assert isinstance(union, MultiPolygon) and union.is_valid
    assert union.area == pytest.approx(2.0 + Point(0, 0).buffer(1.0).area)
    assert footprint.union_region([]).is_empty


def test_union_refuses_a_non_polygon():
    with pytest.raises(ValueError, match=r"polygons\[1\] is a LineString"):
        footprint.union_region([Point(0, 0).buffer(1.0), shapely.LineString([(0, 0), (1, 1)])])
