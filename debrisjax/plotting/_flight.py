"""Figures of one simulated fall, drawn with matplotlib's Agg canvas (no pyplot state)."""

import os
import pathlib
import tempfile

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

_UMASK = os.umask(0)
os.umask(_UMASK)


def _save(figure: Figure, path: pathlib.Path) -> pathlib.Path:
    """Save as PNG atomically (temporary file in the same folder, then `os.replace`)."""
    FigureCanvasAgg(figure)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".png")
    os.close(fd)
    try:
        os.chmod(tmp, 0o666 & ~_UMASK)
        figure.savefig(tmp, format="png", dpi=120)
        os.replace(tmp, path)
    except BaseException:
        pathlib.Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _trajectory_figure(c: dict) -> Figure:
    """Altitude z [km] against downrange x [km], release and impact marked."""
    figure = Figure(figsize=(7, 5), layout="constrained")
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
    """Angle of attack, flight-path angle, airspeed, pitch rate and density against time."""
    panels = [
        (
            [("alpha", "unwrapped"), ("alpha_wrapped", "wrapped to (-180, 180]")],
            np.degrees,
            "angle of attack α [deg]",
        ),
        ([("gamma", None)], np.degrees, "flight-path angle γ [deg]"),
        ([("airspeed", None)], None, "airspeed V [m/s]"),
        ([("q", None)], np.degrees, "pitch rate q [deg/s]"),
        ([("density", None)], None, "air density ρ [kg/m³]"),
    ]
    figure = Figure(figsize=(8, 11), layout="constrained")
    axes = figure.subplots(len(panels), 1, sharex=True)
    t = c["t"]
    for ax, (lines, convert, label) in zip(axes, panels, strict=True):
        for name, legend in lines:
            values = c[name] if convert is None else convert(c[name])
            ax.plot(t, values, label=legend, linewidth=1.0)
        if len(lines) > 1:
            ax.legend(loc="best", fontsize="small")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time t [s]")
    figure.suptitle("Time histories")
    return figure


def plot_flight(trajectory, out_dir) -> list[pathlib.Path]:
    """Write `trajectory.png` and `time_histories.png` for one (unbatched) `Trajectory` into
    `out_dir` (created if needed); returns their paths."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    columns = trajectory.columns()
    return [
        _save(_trajectory_figure(columns), out_dir / "trajectory.png"),
        _save(_time_histories_figure(columns), out_dir / "time_histories.png"),
    ]
