"""The envelope figure of a 2-D (6-DOF) safety area: each class's containment region at each
failure time, their union (the safety area) and the nominal ground track, in the launch site's
local plane [km]."""

import numpy as np
import shapely
from matplotlib.figure import Figure


def _rings(geometry):
    """Exterior and interior rings (M, 2) [m] of a shapely (Multi)Polygon."""
    for polygon in shapely.get_parts(geometry):
        yield np.asarray(polygon.exterior.coords)
        for interior in polygon.interiors:
            yield np.asarray(interior.coords)


def plot_safety_area_2d(area, run) -> Figure:
    """Figure of a `safety.SafetyArea2D` of a `safety.SixDofSafetyRun`: x downrange, y
    cross-range (left) [km]; one colour per class, line styles by failure time."""
    figure = Figure(figsize=(8, 6), layout="constrained")
    ax = figure.add_subplot()
    styles = ("-", "--", ":", "-.")
    for f, row in enumerate(area.regions):
        for c, region in enumerate(row):
            if region is None:
                continue
            for k, ring in enumerate(_rings(region)):
                label = None
                if k == 0 and f == 0:
                    label = run.classes[c]
                ax.plot(*ring.T / 1e3, color=f"C{c + 1}", linestyle=styles[f % 4], lw=1.0,
                        label=label)  # fmt: skip
    if area.local is not None:
        for k, ring in enumerate(_rings(area.local)):
            label = "safety area (union)" if k == 0 else None
            ax.fill(*ring.T / 1e3, color="C0", alpha=0.15, label=label)
    for f, time in enumerate(run.failure_times):
        ax.plot(
            [], [], color="0.3", linestyle=styles[f % 4], lw=1.0, label=f"failure t = {time:g} s"
        )
    x = np.asarray(run.nominal["x"]) / 1e3
    ax.plot(x, np.zeros_like(x), "k^", label="release points (failure times)")
    ax.set_xlabel("downrange x [km]")
    ax.set_ylabel("cross-range y (left) [km]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(f"safety area: {area.summary['containment'] * 100:g} % containment regions")
    return figure
