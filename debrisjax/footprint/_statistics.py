"""Statistics of a footprint of impact points: mean, covariance, k-sigma ellipses, 3-sigma
extents and bootstrap confidence intervals of those extents (NumPy only).

Frame: x is downrange along the launch azimuth [m], y cross-range [m], positive to the left of
the azimuth, so that (x, y, up) is right-handed like the simulator's (x, z) plane.

Convention: the k-sigma ellipse is the Mahalanobis ellipse (p - m)^T C^+ (p - m) <= k^2 of the
sample mean m and sample covariance C (divisor N - 1). For a Gaussian footprint it holds
P(chi^2 with 2 dof <= k^2) = 1 - exp(-k^2 / 2) of the impacts: 39.3 %, 86.5 %, 98.9 % for
k = 1, 2, 3 (not the 68.3 / 95.4 / 99.7 % of a 1-D k-sigma interval). When C has rank 1 (a
planar run, y constant) the ellipse is an interval holding P(chi^2 with 1 dof <= k^2) =
erf(k / sqrt 2): 68.3 %, 95.4 %, 99.7 %; with rank 0 (a single distinct point) it holds all.
"""

import dataclasses
import math

import numpy as np

from .._validation import check_range

_RANK_TOLERANCE = 1e-12
"""Eigenvalues of C below this fraction of the largest count as zero (a degenerate axis)."""
_BOOTSTRAP_CHUNK = 2**22
"""Resampled indices drawn at once (32 MiB of int64)."""
EXTENT_SIGMA = 3.0
"""The k of the reported extents and of their bootstrap intervals."""


def impact_points(x, y=None) -> tuple[np.ndarray, np.ndarray]:
    """Checked float arrays (N,) of downrange x [m] and cross-range y [m] (zeros when y is None,
    as for a planar run). Raises ValueError for non-1-D, non-finite, mismatched or < 2 points."""
    x = _finite_vector("x", x)
    y = np.zeros_like(x) if y is None else _finite_vector("y", y)
    if y.shape != x.shape:
        raise ValueError(f"y has shape {y.shape} and x has shape {x.shape}: they must be equal")
    if x.size < 2:
        raise ValueError(f"x holds {x.size} impact points: at least 2 are needed")
    return x, y


def _finite_vector(name: str, values) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.ndim != 1:
        raise ValueError(f"{name} has shape {array.shape}: must be 1-D, one value per impact [m]")
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        raise ValueError(
            f"{name}[{bad[0]}] = {array[bad[0]].item()!r} m is not valid: must be finite"
        )
    return array


def gaussian_containment(sigma: float, dimension: int) -> float:
    """Probability that a Gaussian of `dimension` (0, 1 or 2) lies in its k-sigma region."""
    if dimension not in (0, 1, 2):
        raise ValueError(f"dimension = {dimension!r} is not valid: must be 0, 1 or 2")
    return (1.0, math.erf(sigma / math.sqrt(2.0)), -math.expm1(-0.5 * sigma**2))[dimension]


@dataclasses.dataclass(frozen=True)
class Extents:
    """A bounding box [m]: downrange `x_min`, `x_max` and cross-range `y_min`, `y_max`."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def to_dict(self) -> dict:
        return {k: float(v) for k, v in dataclasses.asdict(self).items()}


@dataclasses.dataclass(frozen=True, eq=False)
class SigmaEllipse:
    """The k-sigma ellipse of a footprint (module docstring for the convention).

    sigma: k. probability: its Gaussian containment. fraction: share of the samples inside.
    semi_major, semi_minor [m] (semi_minor = 0: an interval). orientation [deg]: of the major axis,
    from +x towards +y, in (-90, 90]. extents: its bounding box. boundary (M, 2) [m]: x, y of a
    counterclockwise closed ring (first point repeated last), or the two ends of an interval.
    """

    sigma: float
    probability: float
    fraction: float
    semi_major: float
    semi_minor: float
    orientation: float
    extents: Extents
    boundary: np.ndarray

    def to_dict(self) -> dict:
        return {
            "sigma": float(self.sigma),
            "probability": float(self.probability),
            "fraction_inside": float(self.fraction),
            "semi_major_m": float(self.semi_major),
            "semi_minor_m": float(self.semi_minor),
            "orientation_deg": float(self.orientation),
            "extents_m": self.extents.to_dict(),
            "boundary_m": self.boundary.tolist(),
        }


@dataclasses.dataclass(frozen=True, eq=False)
class FootprintStatistics:
    """Statistics of N impact points.

    n: N. dimension: rank of the covariance (2; 1 for a planar run; 0 if all points coincide).
    mean (2,) [m]. covariance (2, 2) [m^2] (divisor N - 1). ellipses: one per requested sigma.
    extents: the 3-sigma ellipse's bounding box. extents_low, extents_high: percentile bootstrap
    confidence bounds of each extent at `level`, from `n_bootstrap` resamples drawn with
    `numpy.random.default_rng(seed)`.
    """

    n: int
    dimension: int
    mean: np.ndarray
    covariance: np.ndarray
    ellipses: tuple[SigmaEllipse, ...]
    extents: Extents
    extents_low: Extents
    extents_high: Extents
    level: float
    n_bootstrap: int
    seed: int

    def to_dict(self) -> dict:
        """A JSON-ready dict (SI units, angles in degrees)."""
        low, high = self.extents_low.to_dict(), self.extents_high.to_dict()
        return {
            "n_samples": int(self.n),
            "dimension": int(self.dimension),
            "mean_m": self.mean.tolist(),
            "covariance_m2": self.covariance.tolist(),
            "ellipses": [e.to_dict() for e in self.ellipses],
            "extents_3sigma_m": self.extents.to_dict(),
            "bootstrap": {
                "n_resamples": int(self.n_bootstrap),
                "level": float(self.level),
                "seed": int(self.seed),
                "extents_3sigma_ci_m": {k: [low[k], high[k]] for k in low},
            },
        }


def footprint_statistics(
    x,
    y=None,
    *,
    sigmas=(1.0, 2.0, 3.0),
    n_bootstrap: int = 1000,
    level: float = 0.95,
    seed: int = 0,
    n_vertices: int = 72,
) -> FootprintStatistics:
    """Mean, covariance, k-sigma ellipses and 3-sigma extents (with bootstrap CIs) of impacts.

    x, y: (N,) downrange and cross-range impact points [m] (y None: a planar run, zeros).
    sigmas: the k of the ellipses, each in (0, inf). n_bootstrap: resamples (>= 1). level: of the
    confidence intervals, in (0, 1). seed: of the resampling generator. n_vertices: of each ring.
    """
    x, y = impact_points(x, y)
    check_range("sigmas", sigmas, low=0.0)
    check_range("level", level, low=0.0, high=1.0, high_inclusive=False)
    _check_count("n_bootstrap", n_bootstrap, 1)
    _check_count("n_vertices", n_vertices, 3)
    _check_count("seed", seed, 0)
    points = np.stack([x, y], axis=1)
    mean = points.mean(axis=0)
    covariance = np.cov(points, rowvar=False)
    values, vectors = np.linalg.eigh(covariance)
    values = np.clip(values, 0.0, None)
    keep = values > _RANK_TOLERANCE * values[-1]
    whitened = (points - mean) @ vectors[:, keep] / np.sqrt(values[keep])
    distance2 = np.sum(whitened**2, axis=1)
    ellipses = tuple(
        _ellipse(
            mean, covariance, values, vectors, int(keep.sum()), float(k), distance2, n_vertices
        )
        for k in np.atleast_1d(sigmas)
    )
    low, high = _bootstrap_extents(x, y, n_bootstrap, level, np.random.default_rng(seed))
    return FootprintStatistics(
        n=x.size,
        dimension=int(keep.sum()),
        mean=mean,
        covariance=covariance,
        ellipses=ellipses,
        extents=_extents(mean, np.diag(covariance), EXTENT_SIGMA),
        extents_low=Extents(*low.tolist()),
        extents_high=Extents(*high.tolist()),
        level=float(level),
        n_bootstrap=int(n_bootstrap),
        seed=int(seed),
    )


def _check_count(name: str, value, minimum: int) -> None:
    if not isinstance(value, int | np.integer) or value < minimum:
        raise ValueError(f"{name} = {value!r} is not valid: must be an integer >= {minimum}")


def _extents(mean, variances, k: float) -> Extents:
    """Bounding box of the k-sigma ellipse: mean -/+ k sqrt(C_ii) on each axis [m]."""
    half = k * np.sqrt(np.clip(variances, 0.0, None))
    return Extents(*(float(v) for v in np.stack([mean - half, mean + half], axis=1).ravel()))


def _ellipse(mean, covariance, values, vectors, rank, k, distance2, n_vertices) -> SigmaEllipse:
    major, minor = vectors[:, 1], vectors[:, 0]
    if major[0] * minor[1] - major[1] * minor[0] < 0:  # right-handed: a counterclockwise ring
        minor = -minor
    semi_major = k * math.sqrt(values[1]) if rank else 0.0
    semi_minor = k * math.sqrt(values[0]) if rank == 2 else 0.0
    if rank == 2:
        theta = np.linspace(0.0, 2.0 * np.pi, n_vertices + 1)[:, None]
        boundary = mean + semi_major * np.cos(theta) * major + semi_minor * np.sin(theta) * minor
        boundary[-1] = boundary[0]
    else:
        boundary = mean + np.outer([-semi_major, semi_major], major)
    orientation = math.degrees(math.atan2(major[1], major[0])) if rank else 0.0
    orientation = (orientation + 90.0) % 180.0 - 90.0  # in [-90, 90)
    return SigmaEllipse(
        sigma=k,
        probability=gaussian_containment(k, rank),
        fraction=float(np.mean(distance2 <= k**2)),
        semi_major=semi_major,
        semi_minor=semi_minor,
        orientation=90.0 if orientation == -90.0 else orientation,
        extents=_extents(mean, np.diag(covariance), k),
        boundary=boundary,
    )


def _bootstrap_extents(x, y, n_bootstrap, level, rng) -> tuple[np.ndarray, np.ndarray]:
    """Percentile bootstrap bounds (4,), (4,) of the 3-sigma (x_min, x_max, y_min, y_max)."""
    chunk = max(1, _BOOTSTRAP_CHUNK // x.size)
    samples = []
    for start in range(0, n_bootstrap, chunk):
        index = rng.integers(0, x.size, size=(min(chunk, n_bootstrap - start), x.size))
        resampled = np.stack([x[index], y[index]], axis=1)  # (chunk, 2, N)
        mean = resampled.mean(axis=2)
        half = EXTENT_SIGMA * resampled.std(axis=2, ddof=1)
        samples.append(np.stack([mean - half, mean + half], axis=2).reshape(-1, 4))
    bounds = np.quantile(np.concatenate(samples), [(1 - level) / 2, (1 + level) / 2], axis=0)
    return bounds[0], bounds[1]
