"""Synthetic videos of the drop test and their tracking (`debrisjax.video`, `render`, `track`).

The oracle is the truth each video is made from: the simulated centre of mass and pitch at the
frame times. Centroid errors are in pixels (RMS and maximum over the tracked frames), angle
errors in degrees (maximum)."""

import csv
import json
import pathlib
import sys

import av
import numpy as np
import pytest

import debrisjax.video as video
from debrisjax.cli import main
from debrisjax.io import load_scenario
from debrisjax.video._render import SUPERSAMPLING, coverage
from debrisjax.video._silhouette import placed, polygon_centroid

DROP_TEST = "debrisjax/examples/drop_test.toml"
FPS = 30.0
DURATION = 1.2
"""Seconds of the drop test filmed in the fast tests (37 frames)."""
SIZE = (320, 240)
"""Frame size of the fast tests [px]: the body is about 20 px long, 2 px wide."""


@pytest.fixture(scope="module")
def fall():
    return video.filmed_fall(load_scenario(_path(DROP_TEST)), FPS, DURATION)


def _path(relative: str) -> pathlib.Path:
    return pathlib.Path(__file__).resolve().parents[1] / relative


def _frames(fall, camera, **options) -> list[np.ndarray]:
    body = {"length": fall.length, "radius": fall.radius, "ground": fall.ground}
    return list(video.render_frames(fall.x, fall.z, fall.theta, camera, **body, **options))


def _write(path: pathlib.Path, frames) -> int:
    """Encode `frames` at `FPS` into the MP4 file `path`; the number of frames."""
    data, count = video.encode_video(frames, FPS)
    path.write_bytes(data)
    return count


def _errors(fall, tracked) -> tuple[float, float, float]:
    """(RMS, max) centroid error [px] and max angle error [deg] of `tracked` against `fall`."""
    camera = tracked.camera
    true = np.array(camera.pixels(fall.x[tracked.frame], fall.z[tracked.frame]))
    found = np.array(camera.pixels(tracked.x, tracked.z))
    distance = np.hypot(*(found - true))
    angle = np.degrees(np.abs(tracked.theta - fall.theta[tracked.frame]))
    return float(np.sqrt(np.mean(distance**2))), float(distance.max()), float(angle.max())


def test_the_silhouette_centroid_is_the_centre_of_mass():
    """The rasterised coverage's centroid against the placed centre (within half the sample
    spacing, the sampling's quantisation of an edge), and the shoelace centroid of the outline
    against the origin."""
    body = video.outline(1.2, 0.06)
    assert np.allclose(polygon_centroid(body), 0.0, atol=1e-12)
    camera = video.Camera(scale=0.01, origin=(100.3, 100.7), size=(200, 200), fps=FPS)
    for theta in (0.0, 0.7, 2.5, -1.9):
        world = placed(body, 0.11, -0.05, theta)
        box, (row, col) = coverage(np.column_stack(camera.pixels(*world.T)), (200, 200))
        rows, cols = np.mgrid[row : row + box.shape[0], col : col + box.shape[1]]
        centre = np.array([(box * cols).sum(), (box * rows).sum()]) / box.sum()
        assert np.allclose(centre, camera.pixels(0.11, -0.05), atol=0.5 / SUPERSAMPLING)
        assert box.sum() * camera.scale**2 == pytest.approx(1.75 * 1.2 * 0.06, rel=1e-3)


def test_the_default_camera_frames_the_fall_with_its_margins(fall):
    """Every centre, the body's half-length around it, lies within the 8 % margins; the fall
    fills the frame between them along one axis (the scale is the smallest that fits), and is
    centred along the other."""
    reach = 0.5 * fall.length
    camera = video.framing_camera(fall.x, fall.z, reach, FPS)
    width, height = camera.size
    assert (width, height) == (1280, 720)  # the filmed 1.2 s are wider than tall
    px, py = camera.pixels(fall.x, fall.z)
    left, right = px.min() - reach / camera.scale, px.max() + reach / camera.scale
    top, bottom = py.min() - reach / camera.scale, py.max() + reach / camera.scale
    assert left == pytest.approx(0.08 * width - 0.5) and right == pytest.approx(0.92 * width - 0.5)
    assert top > 0.08 * height - 0.5 and bottom < 0.92 * height - 0.5
    assert top + bottom == pytest.approx(height - 1.0)
    assert np.allclose(camera.metres(px, py), (fall.x, fall.z))


def test_the_noise_is_reproducible(fall):
    camera = video.framing_camera(fall.x[:3], fall.z[:3], 1.0, FPS, SIZE)
    first, again = (
        _frames(fall, camera, noise=5.0, seed=3)[:3],
        _frames(fall, camera, noise=5.0, seed=3)[:3],
    )
    other = _frames(fall, camera, noise=5.0, seed=4)[:3]
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))
    assert not np.array_equal(first[2], other[2])


@pytest.mark.parametrize(("noise", "blur"), [(0.0, 0.0), (4.0, 1.0)])
def test_tracking_a_rendered_fall(fall, tmp_path, noise, blur):
    camera = video.framing_camera(fall.x, fall.z, 0.5 * fall.length, FPS, SIZE)
    path = tmp_path / "fall.mp4"
    assert _write(path, _frames(fall, camera, noise=noise, blur=blur)) == fall.t.size
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        assert (stream.codec_context.name, stream.format.name) == ("h264", "yuv420p")
    frames, rate = video.read_video(path)
    tracked = video.track_frames(frames, camera)
    rms, worst, angle = _errors(fall, tracked)
    print(f"noise {noise}, blur {blur}: centroid RMS {rms:.3f} px, max {worst:.3f} px; ", end="")
    print(f"angle max {angle:.3f} deg")
    assert rate == FPS and not tracked.lost
    assert np.array_equal(tracked.t, fall.t)
    track = tracked.as_track()
    assert track.columns == ("x", "z", "theta") and np.array_equal(track.values["z"], tracked.z)
    assert rms < 0.5 and worst < 1.0 and angle < 2.0


@pytest.mark.parametrize("turns_per_second", [1.2, -0.9])
def test_a_tumbling_body_is_unwrapped_over_full_turns(tmp_path, turns_per_second):
    """A body turning 1.2 (or -0.9) turns a second along a parabola, 45 frames: the pitch
    tracked over more than a full turn, nose end resolved, no jump of a half or full turn."""
    t = np.arange(45) / FPS
    spin = video.FilmedFall(
        t=t, x=8.0 * t, z=20.0 - 4.9 * t**2, theta=0.4 + 2.0 * np.pi * turns_per_second * t,
        length=1.2, radius=0.06, ground=0.0,
    )  # fmt: skip
    camera = video.framing_camera(spin.x, spin.z, 0.6, FPS, SIZE)
    _write(tmp_path / "spin.mp4", _frames(spin, camera, noise=2.0, blur=0.5))
    tracked = video.track_frames(video.read_video(tmp_path / "spin.mp4")[0], camera)
    rms, worst, angle = _errors(spin, tracked)
    assert not tracked.lost and worst < 1.0 and angle < 2.0
    assert abs(spin.theta[-1] - spin.theta[0]) > 2.0 * np.pi


def _run(capsys, *argv) -> tuple[int, str]:
    """The exit code and stderr of the command line with `argv`."""
    code = main([str(a) for a in argv])
    return code, capsys.readouterr().err


def test_lost_frames_are_reported_and_left_out(fall, tmp_path, capsys):
    """The camera frames the first half of the clip: the body then leaves it (to the right);
    frames 3 and 4 are blank, frame 8 holds a large dark patch. The frames whose silhouette
    lies 2 px inside the frame are tracked (within a pixel), those whose centre is outside
    are lost; none is interpolated."""
    half = fall.t.size // 2
    camera = video.framing_camera(fall.x[:half], fall.z[:half], 0.5 * fall.length, FPS, SIZE)
    frames = _frames(fall, camera)
    blank = np.rint(video.background(camera, fall.ground, 0)).astype(np.uint8)
    frames[3] = frames[4] = blank
    frames[8] = frames[8].copy()
    frames[8][20:60, 200:240] = 40  # the largest blob, 5 times the body's area
    path = tmp_path / "leaving.mp4"
    _write(path, frames)
    origin = f"{camera.origin[0]},{camera.origin[1]}"
    out = tmp_path / "t.csv"
    code, err = _run(
        capsys, "track", path, "--scale", camera.scale, "--origin", origin, "--out", out
    )
    report = json.loads((tmp_path / "t_report.json").read_text())
    lost = {row["frame"]: row["reason"] for row in report["lost_frames"]}
    body = video.outline(fall.length, fall.radius)
    states = zip(fall.x, fall.z, fall.theta, strict=True)
    right = np.array([camera.pixels(*placed(body, *state).T)[0].max() for state in states])
    outside = np.flatnonzero(camera.pixels(fall.x, fall.z)[0] > SIZE[0] - 0.5)
    assert code == 0 and lost[3] == lost[4] == "no body" and lost[8].startswith("area ")
    assert outside.size > 5 and set(outside) <= set(lost)
    assert set(lost) - {3, 4, 8} == set(range(min(set(lost) - {3, 4, 8}), fall.t.size))
    tracked = set(range(fall.t.size)) - set(lost)
    assert set(np.flatnonzero(right < SIZE[0] - 3.0)) - {3, 4, 8} <= tracked
    assert tracked <= set(np.flatnonzero(right < SIZE[0] - 0.5))
    assert f"lost {len(lost)} of {fall.t.size} frames: 3, 4, 8, " in err
    with open(tmp_path / "t.csv") as f:
        rows = list(csv.DictReader(f))
    frame = np.rint(np.array([float(r["t [s]"]) for r in rows]) * FPS).astype(int)
    assert list(frame) == sorted(tracked)
    x = np.array([float(r["x [m]"]) for r in rows])
    assert np.max(np.abs(x - fall.x[frame])) / camera.scale < 1.0


def test_a_video_without_the_body_exits_1(fall, tmp_path, capsys):
    camera = video.framing_camera(fall.x, fall.z, 0.5 * fall.length, FPS, SIZE)
    blank = np.rint(video.background(camera, fall.ground, 0)).astype(np.uint8)
    _write(tmp_path / "empty.mp4", [blank] * 4)
    out = tmp_path / "t.csv"
    code, err = _run(capsys, "track", tmp_path / "empty.mp4", "--scale", 0.01, "--out", out)
    report = json.loads((tmp_path / "t_report.json").read_text())
    assert code == 1 and "lost 4 of 4 frames: 0, 1, 2, 3" in err and "tracking failed" in err
    assert report["tracked"] == 0 and not out.exists()


def test_render_then_track_on_the_command_line(fall, tmp_path, capsys):
    """`render` the first 1.2 s of the built-in drop test, `track` it with the camera file:
    the CSV of the one against the truth CSV of the other."""
    out = tmp_path / "drop.mp4"
    options = ["--size", "320x240", "--duration", DURATION, "--noise", 3, "--blur", 0.8]
    code, _ = _run(capsys, "render", "--out", out, *options, "--seed", 7)
    assert code == 0
    camera = json.loads((tmp_path / "drop_camera.json").read_text())
    assert camera["frames"] == fall.t.size and camera["size_px"] == list(SIZE)
    camera_file = tmp_path / "drop_camera.json"
    code, _ = _run(capsys, "track", out, "--camera", camera_file, "--out", tmp_path / "track.csv")
    assert code == 0
    truth, track = (
        np.genfromtxt(tmp_path / name, delimiter=",", names=True)
        for name in ("drop_truth.csv", "track.csv")
    )
    header = (tmp_path / "track.csv").read_text().splitlines()[0]
    assert header == (tmp_path / "drop_truth.csv").read_text().splitlines()[0]
    assert header == "t [s],x [m],z [m],theta [deg]"
    assert np.allclose(truth["t_s"], fall.t) and np.array_equal(track["t_s"], truth["t_s"])
    error = np.hypot(track["x_m"] - truth["x_m"], track["z_m"] - truth["z_m"])
    assert np.max(error) / camera["scale_m_per_px"] < 1.0
    assert np.max(np.abs(track["theta_deg"] - truth["theta_deg"])) < 2.0


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["render", "--fps", "0"], "--fps 0.0"),
        (["render", "--fps", "-30"], "--fps -30.0"),
        (["render", "--noise", "-1"], "--noise -1.0"),
        (["render", "--blur", "-0.5"], "--blur -0.5"),
        (["render", "--fps", "inf"], "--fps inf"),
        (["render", "--fps", "5000"], "--fps 5000.0"),
        (["render", "--noise", "nan"], "--noise nan"),
        (["render", "--size", "15x16"], "--size '15x16'"),
        (["render", "--size", "wide"], "--size 'wide'"),
        (["render", "--crf", "52"], "--crf 52"),
        (["render", "--duration", "0"], "--duration 0.0"),
        (["track", "v.mp4", "--scale", "0"], "--scale 0.0"),
        (["track", "v.mp4", "--scale", "-0.01"], "--scale -0.01"),
        (["track", "v.mp4"], "--scale"),
        (["track", "v.mp4", "--scale", "0.01", "--fps", "0"], "--fps 0.0"),
        (["track", "v.mp4", "--scale", "inf"], "--scale inf"),
        (["track", "v.mp4", "--scale", "0.01", "--origin", "3"], "--origin '3'"),
        (["track", "v.mp4", "--scale", "0.01", "--origin", "nan,2"], "--origin 'nan,2'"),
        (["track", "no_such.mp4", "--scale", "0.01"], "no_such.mp4"),
        (["track", "not_a_video.mp4", "--scale", "0.01"], "not a readable video"),
        (["track", "v.mp4", "--camera", "not_a_video.mp4"], "--camera"),
    ],
)
def test_bad_options_exit_2_naming_the_option(argv, named, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "not_a_video.mp4").write_text("t [s],x [m]\n0,1\n")
    code, err = _run(capsys, *argv, "--out", tmp_path / "out.mp4")
    assert code == 2 and err.count("error:") == 1 and named in err, err
    assert not (tmp_path / "out.mp4").exists()


def test_an_unwritable_out_fails_before_the_work(tmp_path, capsys, monkeypatch):
    def started(*args, **kwargs):
        raise AssertionError("the work started before --out was checked")

    monkeypatch.setattr(video, "filmed_fall", started)
    monkeypatch.setattr(video, "read_video", started)
    (tmp_path / "file").write_text("")
    below_a_file = tmp_path / "file" / "out"
    code, err = _run(capsys, "render", "--out", below_a_file / "v.mp4")
    assert code == 2 and err.startswith(f"error: --out {below_a_file}: cannot write")
    code, err = _run(capsys, "track", "v.mp4", "--scale", 0.01, "--out", below_a_file / "t.csv")
    assert code == 2 and err.startswith(f"error: --out {below_a_file}: cannot write")


def test_the_parser_states_the_default_crf():
    from debrisjax.cli import _video

    assert _video.DEFAULT_CRF == video.DEFAULT_CRF


def test_without_the_video_extra_the_commands_name_it(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "cv2", None)  # `import cv2` raises ImportError
    for name in [name for name in sys.modules if name.startswith("debrisjax.video")]:
        monkeypatch.delitem(sys.modules, name)
    code, err = _run(capsys, "track", "v.mp4", "--scale", 0.01, "--out", tmp_path / "t.csv")
    assert code == 2
    assert err.splitlines() == [
        'error: render and track need cv2, which is not installed: pip install "debrisjax[video]"'
    ]


@pytest.mark.slow
def test_tracking_the_whole_fall_at_the_default_size(tmp_path):
    """The whole drop test (112 frames, the body about 24 px long), noise and blur, over the
    horizon at the end: the claim of the fast tests at the default frame size."""
    whole = video.filmed_fall(load_scenario(_path(DROP_TEST)), FPS)
    camera = video.framing_camera(whole.x, whole.z, 0.5 * whole.length, FPS)
    assert camera.size == (720, 960)
    path = tmp_path / "whole.mp4"
    _write(path, _frames(whole, camera, noise=4.0, blur=1.0))
    tracked = video.track_frames(video.read_video(path)[0], camera)
    rms, worst, angle = _errors(whole, tracked)
    print(f"whole fall: centroid RMS {rms:.3f} px, max {worst:.3f} px; angle max {angle:.3f} deg")
    assert not tracked.lost and rms < 0.5 and worst < 1.0 and angle < 2.0
