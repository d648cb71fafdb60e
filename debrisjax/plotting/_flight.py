"""Figures of one simulated fall, drawn with matplotlib's Agg canvas (no pyplot state)."""

import pathlib

import numpy as np
from matplotlib.figure import Figure

from ._save import save_png

_PANELS = [
    ([("alpha", "unwrapped"), ("alpha_wrapped", "wrapped to (-180, 180]")], True, "α [deg]"),
    ([("alpha_dot", None)], True, "α' [deg/s]"),
    ([("alpha_ddot", None)], True, "α'' [deg/s²]"),
    ([("alpha_dddot", None)], True, "α''' [deg/s³]"),
    ([("gamma", None)], True, "flight-path angle γ [deg]"),
    ([("gamma_dot", None)], True, "γ' [deg/s]"),
    ([("q", None)], True, "pitch rate q [deg/s]"),
    ([("airspeed", None)], False, "airspeed V [m/s]"),
    ([("density", None)], False, "air density ρ [kg/m³]"),
]
"""Time-history panels: (columns and legends, in degrees?, axis label)."""


def _margins(figure: Figure, left, right, bottom, top, wspace=0.0, hspace=0.0) -> None:
    """Fixed subplot margins and gaps [inches]. The default `simulate` figures are laid out
    by hand: matplotlib's constrained layout doubled their drawing time (0.35 vs 0.19 s for
    the time histories), a third of a warm `debrisjax simulate`'s budget."""
    width, height = figure.get_size_inches()
    figure.subplots_adjust(
        left=left / width,
        right=1 - right / width,
        bottom=bottom / height,
        top=1 - top / height,
        wspace=wspace,
        hspace=hspace,
    )


def _trajectory_figure(c: dict) -> Figure:
    """Altitude z [km] against downrange x [km], release and impact marked."""
    figure = Figure(figsize=(7, 5))
    _margins(figure, left=0.75, right=0.2, bottom=0.6, top=0.4)
    ax = figure.add_subplot()
    x, z = c["x"] / 1e3, c["z"] / 1e3
    ax.plot(x, z, color="C0", label="trajectory")
    ax.plot(x[:1], z[:1], "o", color="C2", label="release")
    ax.plot(
        x[-1:],
        z[-1:],
        "X",
        color="C3",
        markersize=9,
        label=f"impact ({x[-1]:.3f} km, t = {c['t'][-1]:.2f} s)",
    )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("downrange x [km]")
    ax.set_ylabel("altitude z [km]")
    ax.set_title("Trajectory")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    return figure


def _time_histories_figure(c: dict) -> Figure:
    """A grid of the panels of `_PANELS` whose columns are in `c`, against time t [s]."""
    panels = [p for p in _PANELS if all(name in c for name, _ in p[0])]
    rows = (len(panels) + 1) // 2
    figure = Figure(figsize=(12, 2.3 * rows + 1))
    _margins(figure, left=0.9, right=0.25, bottom=0.6, top=0.6, wspace=0.22, hspace=0.12)
    axes = figure.subplots(rows, 2, sharex=True, squeeze=False).T.ravel()
    t = c["t"]
    for ax, (lines, degrees, label) in zip(axes, panels, strict=False):
        for name, legend in lines:
            ax.plot(t, np.degrees(c[name]) if degrees else c[name], label=legend, linewidth=1.0)
        if len(lines) > 1:
            ax.legend(loc="best", fontsize="small")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    for ax in axes[len(panels) :]:
        ax.set_visible(False)
    for ax in (axes[rows - 1], axes[len(panels) - 1]):  # the lowest panel of each column
        ax.set_xlabel("time t [s]")
        ax.xaxis.set_tick_params(labelbottom=True)
    figure.suptitle("Time histories")
    return figure


def write_flight_figures(columns: dict, out_dir) -> list[pathlib.Path]:
    """Write `trajectory.png` and `time_histories.png` of `Trajectory.columns` into `out_dir`
    (created if needed); returns their paths. Needs NumPy and matplotlib only, not JAX."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [
        save_png(_trajectory_figure(columns), out_dir / "trajectory.png"),
        save_png(_time_histories_figure(columns), out_dir / "time_histories.png"),
    ]


def plot_flight(trajectory, out_dir, derivatives: dict | None = None) -> list[pathlib.Path]:
    """Write `trajectory.png` and `time_histories.png` for one (unbatched) `Trajectory` into
    `out_dir` (created if needed); returns their paths. `derivatives`: arrays of
    `debrisjax.trajectory_derivatives` (alpha', alpha'', alpha''', gamma') to plot as well."""
    return write_flight_figures(trajectory.columns(derivatives), out_dir)
