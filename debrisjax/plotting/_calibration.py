"""Figures of a calibration: the fitted trajectory over the tracked points, and the normalised
residuals against time (matplotlib's Agg canvas, no pyplot state)."""

import pathlib

import numpy as np
from matplotlib.figure import Figure

from ._save import save_png

_TRACK_MARKERS = dict(linestyle="none", marker="o", markersize=3, mfc="none", color="C3")
"""Open circles: the fitted line drawn over them stays visible."""
_AXES = {
    "x": ("downrange x [m]", 1.0),
    "z": ("altitude z [m]", 1.0),
    "theta": ("pitch θ [deg]", 180.0 / np.pi),
}
"""Observed column -> (axis label, factor from SI to the plotted unit)."""


def plot_calibration_fit(track, fitted: dict, sigma: dict | None = None) -> Figure:
    """The tracked points of `track` (a `debrisjax.calibration.Track`; error bars of its
    per-point sigma, else of the common `sigma` {column: SI or None} the fit used) and the
    `fitted` trajectory ({t (m,) [s] in the track's clock, x, z, theta (m,) [SI]}): the x-z
    path (when both are tracked), then each column against time."""
    columns = track.columns
    path = "x" in columns and "z" in columns
    panels = len(columns) + path
    figure = Figure(figsize=(6.5, 2.6 * panels), layout="constrained")
    axes = list(np.atleast_1d(figure.subplots(panels, 1, squeeze=False)[:, 0]))
    if path:
        ax = axes.pop(0)
        ax.plot(fitted["x"], fitted["z"], color="C0", zorder=3, label="fitted model")
        ax.plot(track.values["x"], track.values["z"], **_TRACK_MARKERS, label="track")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(_AXES["x"][0])
        ax.set_ylabel(_AXES["z"][0])
        ax.set_title("Fitted trajectory over the track")
        ax.legend(loc="best", fontsize="small")
        ax.grid(True, alpha=0.3)
    for ax, name in zip(axes, columns, strict=True):
        label, factor = _AXES[name]
        model = factor * np.asarray(fitted[name])
        ax.plot(fitted["t"], model, color="C0", zorder=3, label="fitted model")
        error = track.sigma.get(name)
        error = (sigma or {}).get(name) if error is None else error
        observed = factor * track.values[name]
        if error is not None:
            yerr = factor * np.asarray(error)
            ax.errorbar(track.t, observed, yerr=yerr, fmt="none", ecolor="C3", alpha=0.4)
        ax.plot(track.t, observed, **_TRACK_MARKERS, label="track")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("track time t [s]")
    axes[0].legend(loc="best", fontsize="small")
    return figure


def plot_calibration_residuals(residuals: dict) -> Figure:
    """The normalised residuals (observed - simulated) / sigma of the per-point table
    `residuals` ({t, column, normalised}: (N,) each) against time, one panel per column, with
    the +-2 sigma band."""
    column = np.asarray(residuals["column"])
    names = [name for name in _AXES if np.any(column == name)]
    figure = Figure(figsize=(6.5, 2.2 * len(names) + 0.4), layout="constrained")
    axes = figure.subplots(len(names), 1, sharex=True, squeeze=False)[:, 0]
    t, normalised = np.asarray(residuals["t"]), np.asarray(residuals["normalised"])
    for ax, name in zip(axes, names, strict=True):
        mine = column == name
        ax.axhspan(-2.0, 2.0, color="C2", alpha=0.15, label="±2σ")
        ax.axhline(0.0, color="0.4", linewidth=0.8)
        ax.plot(t[mine], normalised[mine], ".", color="C0")
        ax.set_ylabel(f"{name}: residual / σ")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right", fontsize="small")
    axes[0].set_title("Normalised residuals (observed − simulated) / σ")
    axes[-1].set_xlabel("track time t [s]")
    return figure


def write_calibration_figures(track, fitted: dict, residuals: dict, out_dir, sigma=None) -> list:
    """Write `calibration_fit.png` (`plot_calibration_fit`) and `calibration_residuals.png`
    (`plot_calibration_residuals`) into `out_dir`; returns their paths."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [
        save_png(plot_calibration_fit(track, fitted, sigma), out_dir / "calibration_fit.png"),
        save_png(plot_calibration_residuals(residuals), out_dir / "calibration_residuals.png"),
    ]
