"""Animation of one fall: the body at its pitch attitude moving along the trajectory."""

import pathlib
import shutil

import numpy as np
from matplotlib import animation
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image

from ._save import atomic_path

MAX_FRAMES = 200
"""Most frames of an animation: the samples are subsampled evenly to at most this many."""


def frame_indices(count: int, max_frames: int = MAX_FRAMES) -> np.ndarray:
    """Evenly spaced sample indices, first and last included, at most `max_frames` of them."""
    return np.unique(np.linspace(0, count - 1, min(count, max_frames)).round().astype(int))


def animate_flight(
    trajectory,
    body_length: float,
    out_dir,
    *,
    stem: str = "flight",
    max_frames: int = MAX_FRAMES,
    fps: int = 20,
) -> list[pathlib.Path]:
    """Write `<stem>.gif` (and `<stem>.mp4` when ffmpeg is on the PATH) into `out_dir`: the
    body as a bar at pitch angle theta, enlarged to be visible (the factor is in the title),
    moving along z(x) [km], with the air-relative velocity direction. Returns the paths."""
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    c = trajectory.columns()
    frames = frame_indices(len(c["t"]), max_frames)
    x, z = c["x"] / 1e3, c["z"] / 1e3
    extent = max(np.ptp(x), np.ptp(z), 1e-3)
    drawn = 0.06 * extent  # drawn body length [km]
    scale = drawn * 1e3 / body_length

    figure = Figure(figsize=(6.4, 5.6), dpi=80)  # fixed layout: no re-layout per frame
    FigureCanvasAgg(figure)
    trail, bar, nose, flow, label = _fall_axes(figure, x, z, drawn, scale)

    def draw(k):
        i = frames[k]
        axis = 0.5 * drawn * np.array([np.cos(c["theta"][i]), np.sin(c["theta"][i])])
        velocity = drawn * np.array([np.cos(c["gamma"][i]), np.sin(c["gamma"][i])])
        trail.set_data(x[: i + 1], z[: i + 1])
        bar.set_data([x[i] - axis[0], x[i] + axis[0]], [z[i] - axis[1], z[i] + axis[1]])
        nose.set_data([x[i] + axis[0]], [z[i] + axis[1]])
        flow.set_data([x[i], x[i] + velocity[0]], [z[i], z[i] + velocity[1]])
        label.set_text(
            f"t = {c['t'][i]:7.2f} s   V = {c['airspeed'][i]:6.1f} m/s   "
            f"α = {np.degrees(c['alpha_wrapped'][i]):6.1f}°"
        )
        return trail, bar, nose, flow, label

    paths = [out_dir / f"{stem}.gif"]
    _write_gif(_blitted_frames(figure, draw, len(frames)), paths[0], fps)
    if shutil.which("ffmpeg"):
        paths.append(out_dir / f"{stem}.mp4")
        _write_mp4(figure, draw, len(frames), paths[1], fps)
    return paths


def _fall_axes(figure, x, z, drawn: float, scale: float):
    """The static plot of the path z(x) [km], and its moving artists (trail, bar, nose, flow
    direction, text label), empty; `drawn` [km] is the drawn body length, `scale` its
    enlargement."""
    ax = figure.add_subplot()
    figure.subplots_adjust(left=0.13, right=0.97, bottom=0.1, top=0.93)
    ax.plot(x, z, color="0.8", linewidth=1.0)
    ax.set_xlim(x.min() - drawn, x.max() + drawn)
    ax.set_ylim(z.min() - drawn, z.max() + drawn)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("downrange x [km]")
    ax.set_ylabel("altitude z [km]")
    ax.set_title(f"Fall (body drawn {scale:.0f}x enlarged)")
    ax.grid(True, alpha=0.3)
    (trail,) = ax.plot([], [], color="C0", linewidth=1.2)
    (bar,) = ax.plot([], [], color="C3", linewidth=5, solid_capstyle="butt")
    (nose,) = ax.plot([], [], "o", color="k", markersize=4)
    (flow,) = ax.plot([], [], color="C2", linewidth=1.0, label="air-relative velocity")
    label = ax.text(0.02, 0.02, "", transform=ax.transAxes, family="monospace")
    ax.legend(loc="upper right", fontsize="small")
    return trail, bar, nose, flow, label


def _blitted_frames(figure, draw, count: int) -> list[Image.Image]:
    """The `count` frames of `draw(k)` (which updates and returns the moving artists), each
    blitted onto the static background drawn once."""
    for artist in draw(0):
        artist.set_animated(True)
    canvas = figure.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(figure.bbox)

    def frame(k) -> Image.Image:
        canvas.restore_region(background)
        for artist in draw(k):
            figure.draw_artist(artist)
        return Image.fromarray(np.asarray(canvas.buffer_rgba())[..., :3].copy())

    return [frame(k) for k in range(count)]


def _write_gif(images: list[Image.Image], path: pathlib.Path, fps: int) -> None:
    with atomic_path(path) as tmp:
        images[0].save(
            tmp, format="GIF", save_all=True, append_images=images[1:], duration=1000 / fps, loop=0
        )


def _write_mp4(figure, draw, count: int, path: pathlib.Path, fps: int) -> None:
    """The `count` frames of `draw(k)` as an MP4 by ffmpeg (full redraws, not blitted)."""
    writer = animation.FFMpegWriter(fps=fps)
    with atomic_path(path) as tmp, writer.saving(figure, tmp, dpi=figure.dpi):
        for artist in draw(0):
            artist.set_animated(False)
        for k in range(count):
            draw(k)
            writer.grab_frame()
