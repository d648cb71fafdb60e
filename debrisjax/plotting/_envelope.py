"""The safety-area envelope against failure time (matplotlib, Agg canvas, no pyplot state)."""

import numpy as np
from matplotlib.figure import Figure


def plot_envelope(summary: dict) -> Figure:
    """Impact-x bands [km] against failure time [s] from a `safety_summary` dict: the envelope
    (hull over classes) shaded, each class's containment interval as a bar, the nominal
    vehicle's downrange position, and the overall safety-area interval."""
    rows = summary["failure_times"]
    t = np.array([row["failure_time_s"] for row in rows])
    figure = Figure(figsize=(8, 5), layout="constrained")
    ax = figure.add_subplot()
    band = [row["envelope_m"] or [np.nan, np.nan] for row in rows]
    low, high = (np.array(side) / 1e3 for side in zip(*band, strict=True))
    ax.fill_between(t, low, high, color="C0", alpha=0.2, label="envelope (hull over classes)")
    ax.plot(t, low, "o-", color="C0", linewidth=1.0, markersize=3)
    ax.plot(t, high, "o-", color="C0", linewidth=1.0, markersize=3)
    spacing = np.min(np.diff(t)) if t.size > 1 else 1.0
    names = [c["name"] for c in rows[0]["classes"]]
    offsets = (np.arange(len(names)) - (len(names) - 1) / 2) * 0.5 * spacing / len(names)
    for k, (name, offset) in enumerate(zip(names, offsets, strict=True)):
        spans = [row["classes"][k]["containment_m"] for row in rows]
        keep = [s is not None for s in spans]
        lo = np.array([s[0] for s in spans if s is not None]) / 1e3
        hi = np.array([s[1] for s in spans if s is not None]) / 1e3
        label = f"{name}: {100.0 * summary['containment']:g} % containment"
        ax.vlines(t[keep] + offset, lo, hi, color=f"C{k + 1}", linewidth=3, label=label)
    nominal = [row["nominal"]["x_m"] / 1e3 for row in rows]
    ax.plot(t, nominal, "k--", linewidth=1.0, label="vehicle downrange x at failure")
    overall = summary["overall"]["envelope_m"]
    if overall is not None:
        for value in overall:
            ax.axhline(value / 1e3, color="C3", linestyle=":", linewidth=1.0)
        ax.plot([], [], color="C3", linestyle=":", label="safety area (overall)")
    ax.set_xlabel("failure time [s]")
    ax.set_ylabel("impact downrange x [km]")
    ax.set_title(
        f"Safety-area envelope (hull of 3-sigma and containment intervals), "
        f"{summary['samples_per_class']} samples per class\nplanar model: downrange only, no "
        "cross-range",
        fontsize="medium",
    )
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return figure
