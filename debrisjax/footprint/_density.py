"""Impact probability on a grid (histogram and Gaussian kernel density) and highest-density
containment contours of a footprint (NumPy; contour lines by contourpy, matplotlib's engine).

Kernel: a Gaussian product kernel with one bandwidth per axis, h_i = f s_i, s_i the sample
standard deviation and f = N^(-1 / (d + 4)) by Scott's rule (d = 2; d = 1 for a planar run, y
constant, whose KDE is 1-D along x). In 2-D Silverman's rule gives the same f. The kernel is
aligned with x and y (a diagonal bandwidth matrix, where `scipy.stats.gaussian_kde` scales the
full covariance): the KDE's probability in each grid cell is then an exact product of 1-D normal
CDF differences, summed over samples as a matrix product in chunks of samples (memory O(N + cells)).
For a strongly correlated footprint it smooths the minor axis more than a full-covariance kernel.
"""

import dataclasses
import math

import contourpy
import numpy as np

from .._validation import check_range
from ._statistics import _check_count, impact_points

_CHUNK = 2**21
"""Array elements per chunk of samples (16 MiB of float64)."""
_PAD = 5.0
"""The default grid spans the samples plus this many bandwidths on each side (mass lost < 1e-6)."""
_ERFC = np.frompyfunc(math.erfc, 1, 1)
SQRT_2PI = math.sqrt(2.0 * math.pi)


@dataclasses.dataclass(frozen=True, eq=False)
class ImpactGrid:
    """Impact probability on a regular grid of ny x nx cells (row j: y cell, column i: x cell).

    dimension: 2, or 1 for a planar run (y constant): then ny = 1, y_edges = [y, y] and densities
    are per metre of x. x_edges (nx + 1,), y_edges (ny + 1,) [m]. kde_probability (ny, nx): the
    KDE's probability of impact in each cell, integrated exactly. histogram_probability (ny, nx):
    sample counts / N. Each sums to <= 1 (1 when the grid holds all). density (ny, nx) [1/m^2]:
    kde_probability / cell area, the KDE averaged over each cell. bandwidth (2,) [m] (h_y = 0 in
    1-D). sample_density (N,): density at each sample, bilinear between cell centres (0 outside).
    """

    dimension: int
    x_edges: np.ndarray
    y_edges: np.ndarray
    kde_probability: np.ndarray
    histogram_probability: np.ndarray
    density: np.ndarray
    bandwidth: np.ndarray
    sample_density: np.ndarray

    @property
    def x_centres(self) -> np.ndarray:
        return 0.5 * (self.x_edges[1:] + self.x_edges[:-1])

    @property
    def y_centres(self) -> np.ndarray:
        return 0.5 * (self.y_edges[1:] + self.y_edges[:-1])

    @property
    def cell_area(self) -> float:
        """m^2 (m in 1-D)."""
        return _cell_area(self.x_edges, self.y_edges, self.dimension)


@dataclasses.dataclass(frozen=True, eq=False)
class Contour:
    """The highest-density region {density >= level} holding `probability` of the samples.

    level [1/m^2] ([1/m] in 1-D): the (1 - probability) quantile of the samples' densities.
    fraction: share of samples with density >= level. kde_mass: KDE probability of the cells with
    density >= level. area [m^2] ([m] in 1-D) of those cells. lines: (M, 2) arrays of x, y [m]:
    closed rings (first point repeated last), open lines where the region meets the grid's edge;
    in 1-D the region's intervals, as 2-point segments at the constant y.
    """

    probability: float
    level: float
    fraction: float
    kde_mass: float
    area: float
    lines: tuple[np.ndarray, ...]

    def to_dict(self) -> dict:
        """A JSON-ready dict without the lines."""
        return {
            "probability": float(self.probability),
            "density_level": float(self.level),
            "fraction_inside": float(self.fraction),
            "kde_mass": float(self.kde_mass),
            "area": float(self.area),
        }


def impact_grid(x, y=None, *, bins=200, extent=None, bandwidth_factor=None) -> ImpactGrid:
    """Histogram and KDE probability of impact per cell of a regular grid.

    x, y: (N,) impact points [m] (y None or constant: a planar run, 1-D KDE along x).
    bins: cells along x and y, an int or (nx, ny), each >= 2 (ny is 1 in 1-D).
    extent: (x_min, x_max, y_min, y_max) [m], y ignored in 1-D; default: the samples' range
    padded by 5 bandwidths. bandwidth_factor: f of the module docstring, default Scott's rule.
    """
    x, y = impact_points(x, y)
    dimension = 1 if np.ptp(y) == 0 else 2
    nx, ny = (bins, bins) if isinstance(bins, int | np.integer) else bins
    _check_count("bins[0]", nx, 2)
    _check_count("bins[1]", ny, 2)
    factor = x.size ** (-1.0 / (dimension + 4)) if bandwidth_factor is None else bandwidth_factor
    check_range("bandwidth_factor", factor, low=0.0)
    bandwidth = factor * np.array([x.std(ddof=1), y.std(ddof=1) if dimension == 2 else 0.0])
    if bandwidth[0] == 0:
        raise ValueError("x has no spread: a kernel density needs two distinct downrange values")
    if extent is None:
        span = (x.min(), x.max(), y.min(), y.max())
        extent = np.array(span) + _PAD * np.repeat(bandwidth, 2) * np.array([-1, 1, -1, 1])
    extent = np.asarray(extent, dtype=float)
    valid = extent.shape == (4,) and np.all(np.isfinite(extent))
    if not (valid and extent[0] < extent[1] and (dimension == 1 or extent[2] < extent[3])):
        raise ValueError(
            f"extent = {extent} m is not valid: must be finite (x_min, x_max, y_min, y_max) with "
            "x_min < x_max and y_min < y_max"
        )
    x_edges = np.linspace(extent[0], extent[1], nx + 1)
    if dimension == 1:
        y_edges = np.array([y[0], y[0]])
        histogram = np.histogram(x, x_edges)[0][None, :]
        kde = _kde_cells(x, bandwidth[0], x_edges, None, None, None)
    else:
        y_edges = np.linspace(extent[2], extent[3], ny + 1)
        histogram = np.histogram2d(x, y, bins=[x_edges, y_edges])[0].T
        kde = _kde_cells(x, bandwidth[0], x_edges, y, bandwidth[1], y_edges)
    density = kde / _cell_area(x_edges, y_edges, dimension)
    return ImpactGrid(
        dimension=dimension,
        x_edges=x_edges,
        y_edges=y_edges,
        kde_probability=kde,
        histogram_probability=histogram / x.size,
        density=density,
        bandwidth=bandwidth,
        sample_density=_sample_density(x_edges, y_edges, density, x, y),
    )


def containment_contours(grid: ImpactGrid, levels=(0.97, 0.99)) -> tuple[Contour, ...]:
    """Highest-density regions of `grid`'s KDE holding each of `levels` (in (0, 1)) of the
    samples (Hyndman 1996: the level is the (1 - p) quantile of the density at the samples),
    the density at each sample taken without its own kernel (`leave_one_out_density`)."""
    check_range("levels", levels, low=0.0, high=1.0, high_inclusive=False)
    density = leave_one_out_density(grid)
    contours = []
    for p in np.atleast_1d(levels):
        level = float(np.quantile(density, 1.0 - p))
        inside = grid.density >= level
        contours.append(
            Contour(
                probability=float(p),
                level=level,
                fraction=float(np.mean(density >= level)),
                kde_mass=float(grid.kde_probability[inside].sum()),
                area=float(inside.sum() * grid.cell_area),
                lines=_lines(grid, level),
            )
        )
    return tuple(contours)


def leave_one_out_density(grid: ImpactGrid) -> np.ndarray:
    """(N,) KDE density at each sample without the sample's own kernel [1/m^2] ([1/m] in 1-D):
    (N f_i - K(0)) / (N - 1), K(0) = 1 / (2 pi h_x h_y) (1 / (sqrt(2 pi) h_x) in 1-D), f_i the
    grid's `sample_density`. With the own kernel, every sample sees a density raised by K(0) / N,
    which moves the level of a high containment probability down into the tail: at N = 10^4
    the 99 % region of a Gaussian came out 2.5 % too small, and a bootstrap resample, which
    repeats samples, smaller still."""
    n = grid.sample_density.size
    return np.maximum(n * grid.sample_density - own_kernel(grid), 0.0) / (n - 1)


def own_kernel(grid: ImpactGrid) -> float:
    """K(0), the kernel's peak density [1/m^2] ([1/m] in 1-D)."""
    h = grid.bandwidth
    return 1.0 / (2.0 * np.pi * h[0] * h[1]) if grid.dimension == 2 else 1.0 / (SQRT_2PI * h[0])


def _lines(grid: ImpactGrid, level: float) -> tuple[np.ndarray, ...]:
    """Contour lines (2-D, by contourpy over the cell centres) or intervals (1-D) at `level`."""
    if grid.dimension == 1:
        return _intervals(grid.x_centres, grid.density[0], level, grid.y_edges[0])
    generator = contourpy.contour_generator(
        grid.x_centres, grid.y_centres, grid.density, line_type=contourpy.LineType.Separate
    )
    return tuple(np.asarray(line) for line in generator.lines(level))


def _cell_area(x_edges, y_edges, dimension) -> float:
    dy = y_edges[1] - y_edges[0] if dimension == 2 else 1.0
    return float((x_edges[1] - x_edges[0]) * dy)


def _normal_cdf(z: np.ndarray) -> np.ndarray:
    """Standard normal CDF, exact to double precision (0 or 1 beyond |z| = 8.5)."""
    out = (z > 0).astype(float)
    near = np.abs(z) < 8.5
    out[near] = 0.5 * _ERFC(-z[near] / math.sqrt(2.0)).astype(float)
    return out


def _cell_masses(centres: np.ndarray, h: float, edges: np.ndarray) -> np.ndarray:
    """(C, cells): probability of N(centre, h^2) in each cell between `edges`."""
    return np.diff(_normal_cdf((edges[None, :] - centres[:, None]) / h), axis=1)


def _kde_cells(x, hx, x_edges, y, hy, y_edges) -> np.ndarray:
    """(ny, nx) KDE probability per cell; 1-D (y None): (1, nx)."""
    chunk = max(1, _CHUNK // (x_edges.size + (0 if y is None else y_edges.size)))
    total = np.zeros((1 if y is None else y_edges.size - 1, x_edges.size - 1))
    for start in range(0, x.size, chunk):
        px = _cell_masses(x[start : start + chunk], hx, x_edges)
        if y is None:
            total += px.sum(axis=0)
        else:
            total += _cell_masses(y[start : start + chunk], hy, y_edges).T @ px
    return total / x.size


def _sample_density(x_edges, y_edges, density, x, y) -> np.ndarray:
    """(N,) density at each sample, bilinear between cell centres, 0 outside the grid."""
    i, tx = _locate(0.5 * (x_edges[1:] + x_edges[:-1]), x)
    outside = (x < x_edges[0]) | (x > x_edges[-1])
    if density.shape[0] == 1:
        value = (1 - tx) * density[0, i] + tx * density[0, i + 1]
    else:
        j, ty = _locate(0.5 * (y_edges[1:] + y_edges[:-1]), y)
        lower = (1 - tx) * density[j, i] + tx * density[j, i + 1]
        upper = (1 - tx) * density[j + 1, i] + tx * density[j + 1, i + 1]
        value = (1 - ty) * lower + ty * upper
        outside |= (y < y_edges[0]) | (y > y_edges[-1])
    return np.where(outside, 0.0, value)


def _locate(centres: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Index of the left centre (clipped to the grid) and weight in [0, 1] of the right one."""
    position = (values - centres[0]) / (centres[1] - centres[0])
    index = np.clip(np.floor(position).astype(int), 0, centres.size - 2)
    return index, np.clip(position - index, 0.0, 1.0)


def _intervals(centres, density, level, y) -> tuple[np.ndarray, ...]:
    """The intervals of x where the linear interpolant of `density` is >= `level`, as segments."""
    above = np.concatenate([[False], density >= level, [False]])
    starts = np.flatnonzero(~above[:-1] & above[1:])  # first centre above
    ends = np.flatnonzero(above[:-1] & ~above[1:]) - 1  # last centre above
    segments = []
    for s, e in zip(starts, ends, strict=True):
        lo = centres[s] if s == 0 else _crossing(centres, density, s - 1, level)
        hi = centres[e] if e == centres.size - 1 else _crossing(centres, density, e, level)
        segments.append(np.array([[lo, y], [hi, y]]))
    return tuple(segments)


def _crossing(centres, density, k, level) -> float:
    """x between centres k and k + 1 where the linear interpolant of density equals level."""
    t = (level - density[k]) / (density[k + 1] - density[k])
    return float(centres[k] + t * (centres[k + 1] - centres[k]))
