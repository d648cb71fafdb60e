"""Footprint extents per class and failure time, and the safety-area envelope.

Per class and failure time, over the samples that reached the ground (by `debrisjax.footprint`):
the extent (min, max of impact x), mean and standard deviation, the 3-sigma interval mean -/+
3 std with percentile-bootstrap confidence bounds of each end, and the containment interval:
the hull of the kernel-density highest-density region holding `containment` of the samples
(`debrisjax.footprint.containment_contours`; a point when every sample lands at one x).

The class's envelope is the hull of its 3-sigma and containment intervals. Per failure time the
envelope is the hull over the classes, each class taken alone (a rare heavy class is not
averaged away by many light ones); overall it is the hull over the failure times: the
downrange interval of the safety area. The planar model has no cross-range: it is reported as
unavailable (null), not as zero width.
"""

import numpy as np

from .._status import Status, status_label
from ..footprint import containment_contours, footprint_statistics, impact_grid

CROSS_RANGE_NOTE = (
    "planar (downrange-altitude) model: impacts lie on the ground track, so the safety area is "
    "a downrange interval only; cross-range is not available"
)
BANDS = ("extent_m", "three_sigma_m", "containment_m", "envelope_m")
"""The downrange intervals [low, high] reported per class, failure time and overall."""


def class_footprint(x, *, containment, bootstrap, confidence, seed) -> dict:
    """Statistics of the module docstring for impact points `x` (n,) [m]; the intervals are
    None when fewer than 2 samples reached the ground."""
    x = np.asarray(x, dtype=float)
    if x.size < 2:
        return {"impacts": int(x.size), **dict.fromkeys(("x_mean_m", "x_std_m", *BANDS))}
    stats = footprint_statistics(
        x, sigmas=(3.0,), n_bootstrap=bootstrap, level=confidence, seed=seed
    )
    low, high = stats.extents_low, stats.extents_high
    if np.ptp(x) == 0.0:
        intervals = [[float(x[0]), float(x[0])]]
    else:
        region = containment_contours(impact_grid(x), levels=(containment,))[0]
        intervals = [[float(line[0, 0]), float(line[-1, 0])] for line in region.lines]
    hull = [min(i[0] for i in intervals), max(i[1] for i in intervals)]
    three_sigma = [float(stats.extents.x_min), float(stats.extents.x_max)]
    return {
        "impacts": int(x.size),
        "x_mean_m": float(stats.mean[0]),
        "x_std_m": float(np.sqrt(stats.covariance[0, 0])),
        "extent_m": [float(x.min()), float(x.max())],
        "three_sigma_m": three_sigma,
        "three_sigma_ci_m": [
            [float(low.x_min), float(high.x_min)],
            [float(low.x_max), float(high.x_max)],
        ],
        "containment_m": hull,
        "containment_intervals_m": intervals,
        "envelope_m": [min(three_sigma[0], hull[0]), max(three_sigma[1], hull[1])],
    }


def hull(rows: list[dict]) -> dict:
    """{band: [min of lows, max of highs]} of `BANDS` over rows (None where no row has one)."""
    out = {}
    for band in BANDS:
        intervals = [row[band] for row in rows if row.get(band) is not None]
        out[band] = (
            [min(i[0] for i in intervals), max(i[1] for i in intervals)] if intervals else None
        )
    return out


def failures(status) -> dict[str, int]:
    """{status label: count} of the samples that did not reach the ground."""
    status = np.asarray(status)
    codes, counts = np.unique(status[status != Status.IMPACT], return_counts=True)
    return {status_label(code): int(n) for code, n in zip(codes, counts, strict=True)}


def safety_summary(config, run) -> dict:
    """The content of safety_area.json: per failure time its nominal state, each class's
    footprint and the hull over classes; `overall` the hull over failure times."""
    from .. import __version__

    times = []
    for f, time in enumerate(run.failure_times):
        classes = []
        for c, fragment in enumerate(config.fragments):
            status = run.impacts[f][c]["status"]
            seed = int(np.random.SeedSequence([run.seed, f, fragment.stream]).generate_state(1)[0])
            footprint = class_footprint(
                run.impact_x(f, c),
                containment=config.containment,
                bootstrap=config.bootstrap,
                confidence=config.confidence,
                seed=seed,
            )
            fails = failures(status)
            row = {
                "name": fragment.name,
                "count": fragment.count,
                "solver": run.solvers[c],
                "samples": int(status.size),
            }
            classes.append({**row, "failed": sum(fails.values()), "failures": fails, **footprint})
        nominal = {k: float(v[f]) for k, v in run.nominal.items()}
        times.append(
            {
                "failure_time_s": float(time),
                "nominal": {
                    "x_m": nominal["x"],
                    "altitude_m": nominal["altitude"],
                    "speed_mps": nominal["speed"],
                    "flight_path_angle_deg": float(np.degrees(nominal["flight_path_angle"])),
                },
                "failed": sum(row["failed"] for row in classes),
                "classes": classes,
                **hull(classes),
            }
        )
    return {
        "name": config.name,
        "samples_per_class": run.samples,
        "seed": run.seed,
        "containment": config.containment,
        "confidence": config.confidence,
        "cross_range_m": None,
        "cross_range_note": CROSS_RANGE_NOTE,
        "failure_times": times,
        "overall": {"failed": sum(t["failed"] for t in times), **hull(times)},
        "debrisjax_version": __version__,
        "config": config.resolved,
    }
