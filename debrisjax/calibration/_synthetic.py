"""Synthetic tracks: a simulated fall sampled like a camera would, with Gaussian noise; the
oracle of the calibration tests and notebooks (the truth is known)."""

from collections.abc import Mapping

import numpy as np

from ..scenario import build_case, simulate_case
from ._track import TRACK_COLUMNS, Track

DEFAULT_NOISE = {"x": 0.05, "z": 0.05, "theta": float(np.radians(1.0))}
"""Standard deviations [SI] of the noise of `synthetic_track`: 5 cm, 5 cm, 1 deg."""


def synthetic_track(
    scenario,
    values: Mapping[str, float] | None = None,
    *,
    rate: float = 30.0,
    noise: Mapping[str, float] = DEFAULT_NOISE,
    seed: int = 0,
    t0: float = 0.0,
    per_point_sigma: bool = False,
) -> Track:
    """The fall of `scenario` with `values` ({key: SI}, `build_case`) observed at `rate` [Hz]
    from t0 + 1 / rate [s, track clock] to the last frame before impact, with independent
    Gaussian noise of standard deviation `noise[column]` [SI] on each column of `noise`
    (seeded by `seed`). `per_point_sigma`: the track carries the noise's sigma per point."""
    flight = simulate_case(scenario, build_case(scenario, values))
    impact = float(flight.impact.time)
    times = np.arange(1, int(np.ceil(impact * rate))) / rate
    times = times[times < impact]
    trajectory = simulate_case(scenario, build_case(scenario, values), saveat=times).trajectory
    rng = np.random.default_rng(seed)
    observed = {
        c: np.asarray(getattr(trajectory, c))[:-1] + rng.normal(0.0, noise[c], times.size)
        for c in TRACK_COLUMNS
        if c in noise
    }
    sigma = {c: np.full(times.size, noise[c]) for c in observed} if per_point_sigma else None
    return Track(times + t0, observed, sigma)
