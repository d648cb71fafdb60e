"""`debrisjax render [CONFIG] --out video.mp4` and `debrisjax track VIDEO --scale M --out
track.csv`: a synthetic H.264 video of a simulated fall with its true track and camera, and
the track of a body filmed by a fixed camera.

`render` writes VIDEO, `<stem>_truth.csv` (t [s], x [m], z [m], theta [deg] of the simulated
centre of mass at the frame times) and `<stem>_camera.json` (scale, origin, size, fps, frame
count) beside it. `track` writes the CSV of the tracked frames and `<stem>_report.json` (the
lost frames and why, the camera) beside it. Exit codes: 0, 1 no frame tracked, 2 config or
usage error (also: the `video` extra is not installed).
"""

import json
import math
import pathlib
import sys

EXTRA = 'pip install "debrisjax[video]"'
"""How to install what `render` and `track` need (PyAV and OpenCV)."""
DEFAULT_CRF = 18
"""Default H.264 constant rate factor of `render` (`debrisjax.video.DEFAULT_CRF`, not imported
here: the parser imports neither PyAV nor NumPy)."""
MAX_FPS = 1000.0
"""Highest frame rate of `render` [1/s]."""
TRACK_HEADER = ("t [s]", "x [m]", "z [m]", "theta [deg]")
"""The columns of a track CSV (the calibration's track loader reads them)."""


def register(commands) -> None:
    """Add the `render` and `track` sub-commands."""
    render = commands.add_parser("render", help="a synthetic video of a simulated fall")
    render.add_argument(
        "config",
        nargs="?",
        type=pathlib.Path,
        help="TOML scenario file (default: the built-in drop test, examples/drop_test.toml)",
    )
    render.add_argument(
        "--out",
        type=pathlib.Path,
        default=pathlib.Path("video.mp4"),
        metavar="VIDEO",
        help="output video (default: %(default)s)",
    )
    render.add_argument("--fps", type=float, default=30.0, help="frame rate (default: 30)")
    render.add_argument(
        "--noise",
        type=float,
        default=0.0,
        metavar="SIGMA",
        help="Gaussian pixel noise, grey levels 0-255 (default: 0)",
    )
    render.add_argument(
        "--blur",
        type=float,
        default=0.0,
        metavar="PX",
        help="Gaussian blur sigma in pixels (default: 0)",
    )
    render.add_argument("--seed", type=int, default=0, help="seed of the noise and scene")
    render.add_argument(
        "--size", metavar="WxH", help="frame size (default: 720x960 or 1280x720 by the fall)"
    )
    render.add_argument(
        "--crf",
        type=int,
        default=DEFAULT_CRF,
        metavar="N",
        help="H.264 constant rate factor, 0 (lossless) to 51 (default: %(default)s)",
    )
    render.add_argument(
        "--duration",
        type=float,
        default=None,
        metavar="S",
        help="film only the first S seconds (default: to the impact)",
    )
    render.set_defaults(run=_render)

    track = commands.add_parser("track", help="the track of a falling body in a video")
    track.add_argument("video", type=pathlib.Path, help="video file (any FFmpeg can read)")
    track.add_argument(
        "--camera",
        type=pathlib.Path,
        metavar="JSON",
        help="camera file of `render` (scale, origin, fps); options given override it",
    )
    track.add_argument("--scale", type=float, metavar="M_PER_PIXEL", help="metres per pixel")
    track.add_argument(
        "--origin",
        metavar="PX,PY",
        help="pixel of x = z = 0 (default: the centre of the bottom-left pixel)",
    )
    track.add_argument("--fps", type=float, help="frame rate (default: the container's)")
    track.add_argument(
        "--out",
        type=pathlib.Path,
        default=pathlib.Path("track.csv"),
        metavar="CSV",
        help="output track (default: %(default)s)",
    )
    track.set_defaults(run=_track)


def _video_package():
    """`debrisjax.video`, or a ConfigError naming the extra to install."""
    from debrisjax.io import ConfigError

    try:
        import debrisjax.video
    except ImportError as exc:
        raise ConfigError(
            f"render and track need {exc.name or 'PyAV and OpenCV'}, which is not installed: "
            f"{EXTRA}"
        ) from None
    return debrisjax.video


def _require(option: str, value, ok: bool, allowed: str) -> None:
    """Raise ConfigError naming `option` and `value` unless `ok`; `allowed` says what is."""
    from debrisjax.io import ConfigError

    if not ok:
        raise ConfigError(f"{option} {value!r}: must be {allowed}", key=option)


def _pair(option: str, text: str, separator: str, kind=float) -> tuple:
    """The two finite numbers of `text` ('A<separator>B'), or a ConfigError naming `option`."""
    try:
        first, second = (kind(part) for part in text.split(separator))
    except ValueError:
        first = second = math.nan
    _require(
        option,
        text,
        math.isfinite(first) and math.isfinite(second),
        f"two numbers separated by {separator!r}",
    )
    return first, second


def _render_size(args) -> tuple[int, int] | None:
    """The checked options of `render`; the frame size (width, height) [px] or None."""
    _require("--fps", args.fps, 0 < args.fps <= MAX_FPS, f"a frame rate in (0, {MAX_FPS:g}]")
    duration = args.duration
    _require("--duration", duration, duration is None or 0 < duration < math.inf, "a time > 0 [s]")
    for option, value in (("--noise", args.noise), ("--blur", args.blur)):
        _require(option, value, 0 <= value < math.inf, "a finite sigma >= 0")
    _require("--crf", args.crf, 0 <= args.crf <= 51, "an integer in [0, 51]")
    if args.size is None:
        return None
    width, height = _pair("--size", args.size.lower(), "x", int)
    _require(
        "--size",
        args.size,
        min(width, height) >= 16 and width % 2 == height % 2 == 0,
        "WxH, both even and at least 16",
    )
    return width, height


def _track_rows(t, x, z, theta):
    import numpy as np

    for row in zip(t, x, z, np.degrees(theta), strict=True):
        yield dict(zip(TRACK_HEADER, (float(v) for v in row), strict=True))


def _sibling(path: pathlib.Path, suffix: str) -> pathlib.Path:
    return path.with_name(f"{path.stem}{suffix}")


def _render(args) -> int:
    size = _render_size(args)
    video = _video_package()
    from importlib import resources

    from debrisjax.io import (
        atomic_write,
        load_scenario,
        planar_only,
        writable_folder,
        write_json,
        write_summary_csv,
    )

    config = args.config or pathlib.Path(
        str(resources.files("debrisjax") / "examples" / "drop_test.toml")
    )
    scenario = planar_only(load_scenario(config), "render")
    writable_folder(args.out.parent, "--out")
    fall = video.filmed_fall(scenario, args.fps, args.duration)
    camera = video.framing_camera(fall.x, fall.z, 0.5 * fall.length, args.fps, size)
    frames = video.render_frames(
        fall.x,
        fall.z,
        fall.theta,
        camera,
        length=fall.length,
        radius=fall.radius,
        ground=fall.ground,
        noise=args.noise,
        blur=args.blur,
        seed=args.seed,
    )
    data, count = video.encode_video(frames, args.fps, args.crf)
    settings = {"noise": args.noise, "blur_px": args.blur, "seed": args.seed, "crf": args.crf}
    paths = [
        atomic_write(args.out, data),
        write_summary_csv(
            _sibling(args.out, "_truth.csv"), _track_rows(fall.t, fall.x, fall.z, fall.theta)
        ),
        write_json(
            _sibling(args.out, "_camera.json"),
            {**camera.as_dict(), "frames": count, "config": str(config), **settings},
        ),
    ]
    print(
        f"{scenario.name}: {count} frames of {camera.size[0]}x{camera.size[1]} px at "
        f"{args.fps:g} fps ({fall.t[-1]:.3f} s), {camera.scale:.5g} m/px, H.264 crf {args.crf}"
    )
    print("wrote:")
    for path in paths:
        print(f"  {path}")
    return 0


def _camera_file(path: pathlib.Path | None) -> dict:
    """{"scale", "origin", "fps"} of the camera file at `path` (`render`'s), {} for None."""
    from debrisjax.io import ConfigError, read_text

    if path is None:
        return {}
    text = read_text(path, f"--camera {path}", "--camera")
    try:
        data = json.loads(text)
        scale, fps = float(data["scale_m_per_px"]), float(data["fps"])
        origin_x, origin_y = (float(v) for v in data["origin_px"])
    except (ValueError, KeyError, TypeError) as exc:
        raise ConfigError(
            f"--camera {path}: not a camera file of `debrisjax render` ({exc!r})", "--camera"
        ) from None
    return {"scale": scale, "origin": (origin_x, origin_y), "fps": fps}


def _track(args) -> int:
    from debrisjax.io import ConfigError

    camera = _camera_file(args.camera)
    scale = args.scale if args.scale is not None else camera.get("scale")
    if scale is None:
        raise ConfigError("--scale: required (metres per pixel), or give --camera", "--scale")
    _require("--scale", scale, 0 < scale < math.inf, "a finite number > 0 [m/px]")
    fps = args.fps
    _require("--fps", fps, fps is None or 0 < fps <= MAX_FPS, f"a frame rate in (0, {MAX_FPS:g}]")
    origin = camera.get("origin") if args.origin is None else _pair("--origin", args.origin, ",")
    video = _video_package()
    from debrisjax.io import writable_folder, write_json, write_summary_csv

    writable_folder(args.out.parent, "--out")
    frames, rate = video.read_video(args.video)
    fps = fps or camera.get("fps") or rate
    if not fps > 0:  # also NaN: the container states no rate
        raise ConfigError(f"{args.video}: the video states no frame rate; give --fps", "--fps")
    height, width = frames.shape[1:]
    view = video.Camera(scale, origin or (0.0, height - 1.0), (width, height), fps)
    tracked = video.track_frames(frames, view)
    report = write_json(_sibling(args.out, "_report.json"), tracked.report())
    if tracked.lost:
        numbers = ", ".join(str(k) for k in tracked.lost)
        print(f"lost {len(tracked.lost)} of {tracked.frames} frames: {numbers}", file=sys.stderr)
    if not tracked.frame.size:
        print(f"tracking failed: no frame tracked (report: {report})", file=sys.stderr)
        return 1
    path = write_summary_csv(args.out, _track_rows(tracked.t, tracked.x, tracked.z, tracked.theta))
    print(
        f"{args.video}: tracked {tracked.frame.size} of {tracked.frames} frames at {fps:g} fps, "
        f"{scale:.5g} m/px"
    )
    print(f"wrote:\n  {path}\n  {report}")
    return 0
