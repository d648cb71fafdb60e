"""Figures of several falls overlaid (a batch or a sweep), Agg canvas (no pyplot state)."""

import pathlib

import numpy as np
from matplotlib.figure import Figure

from ._save import save_png


def _trajectories_figure(columns: list[dict], labels: list[str]) -> Figure:
    """Altitude z [km] against downrange x [km] of every fall, impacts marked."""
    figure = Figure(figsize=(8, 5.5), layout="constrained")
    ax = figure.add_subplot()
    for i, (c, label) in enumerate(zip(columns, labels, strict=True)):
        ax.plot(c["x"] / 1e3, c["z"] / 1e3, color=f"C{i % 10}", label=label, linewidth=1.2)
        ax.plot(c["x"][-1:] / 1e3, c["z"][-1:] / 1e3, "X", color=f"C{i % 10}")
    ax.set_xlabel("downrange x [km]")
    ax.set_ylabel("altitude z [km]")
    ax.set_title("Trajectories")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return figure


def _histories_figure(columns: list[dict], labels: list[str]) -> Figure:
    """Angle of attack (unwrapped), flight-path angle and airspeed against time, all falls."""
    panels = [
        ("alpha", True, "angle of attack α [deg]"),
        ("gamma", True, "flight-path angle γ [deg]"),
        ("airspeed", False, "airspeed V [m/s]"),
    ]
    figure = Figure(figsize=(9, 9), layout="constrained")
    axes = figure.subplots(len(panels), 1, sharex=True)
    for ax, (name, degrees, label) in zip(axes, panels, strict=True):
        for i, (c, legend) in enumerate(zip(columns, labels, strict=True)):
            values = np.degrees(c[name]) if degrees else c[name]
            ax.plot(c["t"], values, color=f"C{i % 10}", label=legend, linewidth=1.0)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("time t [s]")
    figure.suptitle("Time histories")
    return figure


def write_overlay_figures(columns: list[dict], labels, out_dir) -> list[pathlib.Path]:
    """Write `trajectories.png` (z over x) and `time_histories.png` (alpha, gamma, V over t)
    with one line per `Trajectory.columns` of `columns`, labelled by `labels`, into `out_dir`
    (created if needed); returns the paths. Needs NumPy and matplotlib only, not JAX."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    labels = list(labels)
    return [
        save_png(_trajectories_figure(columns, labels), out_dir / "trajectories.png"),
        save_png(_histories_figure(columns, labels), out_dir / "time_histories.png"),
    ]


def plot_overlay(trajectories, labels, out_dir) -> list[pathlib.Path]:
    """Write `trajectories.png` (z over x) and `time_histories.png` (alpha, gamma, V over t)
    with one line per (unbatched) `Trajectory`, labelled by `labels`; returns the paths."""
    return write_overlay_figures([t.columns() for t in trajectories], labels, out_dir)


def plot_sweep(values, metrics: dict, param: str, unit: str, out_dir) -> pathlib.Path:
    """Write `sweep_metrics.png`: each impact metric (`metrics`: label -> values) against the
    swept parameter `param` [`unit`]; returns its path."""
    figure = Figure(figsize=(8, 2.4 * len(metrics) + 0.8), layout="constrained")
    axes = np.atleast_1d(figure.subplots(len(metrics), 1, sharex=True))
    for ax, (label, ys) in zip(axes, metrics.items(), strict=True):
        ax.plot(values, ys, "o-", linewidth=1.0)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel(f"{param} [{unit}]" if unit else param)
    figure.suptitle(f"Sweep of {param}")
    return save_png(figure, pathlib.Path(out_dir) / "sweep_metrics.png")
