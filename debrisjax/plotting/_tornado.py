"""Tornado plot of elasticities: one panel per metric, parameters ranked by |elasticity|."""

import math
import pathlib

import numpy as np
from matplotlib.figure import Figure

from ._save import save_png


def _tornado_figure(rows: list[dict], top: int) -> Figure:
    metrics = list(dict.fromkeys(row["metric"] for row in rows))
    columns = min(2, len(metrics))
    lines = math.ceil(len(metrics) / columns)
    height = 0.32 * top + 1.2
    figure = Figure(figsize=(6.5 * columns, height * lines), layout="constrained")
    axes = figure.subplots(lines, columns, squeeze=False).ravel()
    for ax, metric in zip(axes, metrics, strict=False):
        entries = [
            r
            for r in rows
            if r["metric"] == metric and np.isfinite(r["elasticity"]) and r["elasticity"] != 0
        ]
        entries = sorted(entries, key=lambda r: -abs(r["elasticity"]))[:top][::-1]
        y = np.arange(len(entries))
        values = np.array([r["elasticity"] for r in entries])
        flagged = np.array([bool(r["flag"]) for r in entries], bool)
        colours = np.where(values >= 0, "C0", "C3")
        ax.barh(y[~flagged], values[~flagged], color=colours[~flagged])
        if flagged.any():
            ax.barh(
                y[flagged],
                values[flagged],
                color="0.8",
                edgecolor="0.3",
                hatch="//",
                label="flagged: local derivative only",
            )
            ax.legend(loc="lower right", fontsize="small")
        labels = [r["parameter"] + (f" ({r['flag']})" if r["flag"] else "") for r in entries]
        ax.set_yticks(y, labels, fontsize="small")
        ax.axvline(0.0, color="k", linewidth=0.8)
        ax.set_title(metric)
        ax.set_xlabel("elasticity (p/m) dm/dp [% per %]")
        ax.grid(True, axis="x", alpha=0.3)
    for ax in axes[len(metrics) :]:
        ax.set_visible(False)
    figure.suptitle("Sensitivities ranked by |elasticity|")
    return figure


def plot_tornado(rows: list[dict], path, *, top: int = 12) -> pathlib.Path:
    """Write a tornado plot of the rows of `debrisjax.sensitivity.ranked_table` (keys metric,
    parameter, elasticity, flag) to the PNG `path`: per metric the `top` parameters by
    |elasticity| (positive blue, negative red, flagged entries hatched grey; zero and NaN
    elasticities left out, e.g. those of parameters whose value is 0); returns `path`."""
    if not rows:
        raise ValueError("plot_tornado: no rows to plot")
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return save_png(_tornado_figure(rows, top), path)
