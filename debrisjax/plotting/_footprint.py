"""Figure of an impact footprint (matplotlib, bare `Figure`, no pyplot state)."""

import numpy as np
from matplotlib.figure import Figure

from ..footprint import Contour, FootprintStatistics, impact_points


def plot_footprint(
    statistics: FootprintStatistics,
    x,
    y=None,
    *,
    contours: tuple[Contour, ...] = (),
    max_points: int = 20_000,
    seed: int = 0,
) -> Figure:
    """The footprint of impacts x, y [m] over the ground, in km: a scatter of at most
    `max_points` impacts (a seeded random subset), the sigma ellipses and containment contours
    of `statistics` and `contours`, and the mean. A planar run (y None or constant) is drawn as
    a histogram along downrange with the sigma intervals and contour intervals."""
    x, y = impact_points(x, y)
    figure = Figure(figsize=(8, 6), layout="constrained")
    ax = figure.add_subplot()
    if np.ptp(y) == 0:
        _planar(ax, statistics, x, contours)
    else:
        _ground(ax, statistics, x, y, contours, max_points, seed)
    ax.set_xlabel("downrange x [km]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return figure


def _ellipse_label(ellipse) -> str:
    return (
        f"{ellipse.sigma:g}σ: Gaussian {100 * ellipse.probability:.1f} %, "
        f"samples {100 * ellipse.fraction:.1f} %"
    )


def _ground(ax, statistics, x, y, contours, max_points, seed) -> None:
    drawn = np.arange(x.size)
    if x.size > max_points:
        drawn = np.sort(np.random.default_rng(seed).choice(x.size, max_points, replace=False))
    ax.scatter(
        x[drawn] / 1e3,
        y[drawn] / 1e3,
        s=2,
        alpha=0.3,
        color="C0",
        linewidths=0,
        rasterized=True,
        label=f"impacts ({drawn.size} of {x.size} drawn)",
    )
    for i, ellipse in enumerate(statistics.ellipses):
        boundary = ellipse.boundary / 1e3
        ax.plot(boundary[:, 0], boundary[:, 1], color=f"C{i + 1}", label=_ellipse_label(ellipse))
    for i, contour in enumerate(contours):
        for k, line in enumerate(contour.lines):
            label = f"{100 * contour.probability:g} % highest-density contour" if k == 0 else None
            ax.plot(line[:, 0] / 1e3, line[:, 1] / 1e3, "--", color=f"C{i + 5}", label=label)
    ax.plot(*statistics.mean / 1e3, "X", color="k", markersize=9, label="mean")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_ylabel("cross-range y [km] (left of the launch azimuth)")
    ax.set_title(f"Impact footprint ({x.size} impacts)")


def _planar(ax, statistics, x, contours) -> None:
    ax.hist(x / 1e3, bins=min(100, max(10, x.size // 20)), color="C0", alpha=0.6, label="impacts")
    for i, ellipse in enumerate(statistics.ellipses):
        low, high = ellipse.boundary[:, 0].min() / 1e3, ellipse.boundary[:, 0].max() / 1e3
        ax.axvspan(low, high, color=f"C{i + 1}", alpha=0.12, label=_ellipse_label(ellipse))
    for i, contour in enumerate(contours):
        for k, line in enumerate(contour.lines):
            label = f"{100 * contour.probability:g} % highest-density interval" if k == 0 else None
            for end in line[:, 0] / 1e3:
                ax.axvline(end, linestyle="--", color=f"C{i + 5}", label=label)
                label = None
    ax.axvline(statistics.mean[0] / 1e3, color="k", label="mean")
    ax.set_ylabel("impacts per bin")
    ax.set_title(f"Impact footprint along downrange ({x.size} impacts, planar)")
