"""Figures of one 6-DOF fall (matplotlib's Agg canvas, no pyplot state): altitude and ground
track, Euler angles and body rates."""

import pathlib

import numpy as np
from matplotlib.figure import Figure

from ._flight import _margins
from ._save import save_png


def _track_figure(c: dict) -> Figure:
    """Altitude [km] against time, and the ground track (longitude against latitude [deg],
    drawn to scale: one degree of longitude is cos(latitude) of one of latitude)."""
    figure = Figure(figsize=(12, 5))
    _margins(figure, left=0.8, right=0.25, bottom=0.6, top=0.5, wspace=0.3)
    height, track = figure.subplots(1, 2)
    t = c["t"]
    height.plot(t, c["altitude"] / 1e3, color="C0")
    height.set_xlabel("time t [s]")
    height.set_ylabel("geodetic altitude [km]")
    height.set_title("Altitude")
    lat, lon = np.degrees(c["latitude"]), np.degrees(c["longitude"])
    track.plot(lon, lat, color="C0", label="ground track")
    track.plot(lon[:1], lat[:1], "o", color="C2", label="release")
    label = f"end ({lat[-1]:.5f}°, {lon[-1]:.5f}°, t = {t[-1]:.2f} s)"
    track.plot(lon[-1:], lat[-1:], "X", color="C3", markersize=9, label=label)
    track.set_aspect(1.0 / max(np.cos(np.radians(lat[0])), 1e-3), adjustable="datalim")
    track.set_xlabel("longitude [deg]")
    track.set_ylabel("latitude [deg]")
    track.set_title("Ground track")
    track.legend(loc="best", fontsize="small")
    for ax in (height, track):
        ax.grid(True, alpha=0.3)
    return figure


_ATTITUDE_PANELS = [
    (("yaw", "pitch", "roll"), "Euler angles vs local NED [deg]"),
    (("roll_rate", "pitch_rate", "yaw_rate"), "body rates p, q, r vs inertial [deg/s]"),
]


def _unjoined(degrees: np.ndarray) -> np.ndarray:
    """`degrees` with NaN after each wrap of an angle (a jump over 180 deg), so that the line
    is not drawn across the plot at the wrap."""
    out = np.array(degrees, float)
    out[1:][np.abs(np.diff(out)) > 180.0] = np.nan
    return out


def _attitude_figure(c: dict) -> Figure:
    """Euler angles (yaw, pitch, roll) and body rates (p, q, r) [deg, deg/s] against time."""
    figure = Figure(figsize=(12, 6))
    _margins(figure, left=0.9, right=0.25, bottom=0.6, top=0.5, hspace=0.15)
    axes = figure.subplots(2, 1, sharex=True)
    for ax, (names, label) in zip(axes, _ATTITUDE_PANELS, strict=True):
        for name in names:
            ax.plot(c["t"], _unjoined(np.degrees(c[name])), label=name.replace("_", " "), lw=1.0)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("time t [s]")
    figure.suptitle("Attitude")
    return figure


def write_sixdof_figures(columns: dict, out_dir) -> list[pathlib.Path]:
    """Write `track.png` and `attitude.png` of the NumPy columns of one 6-DOF trajectory
    (`t` and `debrisjax.sixdof.OBSERVABLES`, valid rows) into `out_dir` (created if
    needed); returns their paths. Needs NumPy and matplotlib only, not JAX."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    return [
        save_png(_track_figure(columns), out_dir / "track.png"),
        save_png(_attitude_figure(columns), out_dir / "attitude.png"),
    ]


def plot_sixdof_flight(trajectory, out_dir) -> list[pathlib.Path]:
    """`write_sixdof_figures` of one unbatched `debrisjax.sixdof.SixDofTrajectory`."""
    return write_sixdof_figures(trajectory.rows(), out_dir)
