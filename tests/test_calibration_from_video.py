"""End to end on the command line: `render` the built-in drop test as an H.264 video with pixel
noise and blur, `track` it, `calibrate` CD0, CM_alpha and the release time from a wrong start,
and check the fit against the truth the video was made from."""

import json

import numpy as np
import pytest

from debrisjax.cli import main
from debrisjax.io import default_config_path, load_scenario, load_track

pytest.importorskip("av")
pytest.importorskip("cv2")
pytestmark = pytest.mark.slow  # 50 s from a cold cache: CI step 2; notebook 07 runs the same
# chain (render, track, fit, with the same recovery checks) in the default suite

TRUTH = {"body.aero.CD0": 0.5, "body.aero.CM_alpha": -0.5, "track.t0": 0.0}
"""The drop test's own values (its CM_alpha = -CL_alpha d / l = -2 x 0.3 / 1.2)."""
START = {"body.aero.CD0": 0.6, "body.aero.CM_alpha": -0.4}
RECOVERY_STDS = 4.0
"""Each fitted key within this many of its reported standard errors of the truth: a wrong
model of the tracker's errors (biased, correlated) shows as errors of many standard errors."""
RECOVERY_RELATIVE = 0.01
"""And within 1 % of the truth (CD0, CM_alpha): the accuracy a drop test is filmed for."""


@pytest.fixture(scope="module")
def drop_test_fit(tmp_path_factory):
    folder = tmp_path_factory.mktemp("video")
    drop_test = default_config_path().with_name("drop_test.toml")
    truth = load_scenario(drop_test)
    assert truth.parameters()["body.aero.CM_alpha"] == pytest.approx(TRUTH["body.aero.CM_alpha"])
    guess = folder / "guess.toml"
    guess.write_text(
        drop_test.read_text()
        .replace("CD0 = 0.5 ", f"CD0 = {START['body.aero.CD0']} ")
        .replace("# CM_alpha left out", f"CM_alpha = {START['body.aero.CM_alpha']}  # was left out")
    )
    video = folder / "video.mp4"
    assert main(["render", str(drop_test), "--out", str(video), "--noise", "4", "--blur", "1"]) == 0
    track = folder / "track.csv"
    camera = folder / "video_camera.json"
    assert main(["track", str(video), "--camera", str(camera), "--out", str(track)]) == 0
    out = folder / "fit"
    keys = ",".join(TRUTH)
    assert main(["calibrate", str(guess), str(track), "--fit", keys, "--out", str(out)]) == 0
    return json.loads((out / "calibration.json").read_text()), folder


def test_render_track_calibrate_recovers_cd0_and_cm_alpha(drop_test_fit):
    calibration, _ = drop_test_fit
    assert calibration["converged"]
    for key, truth in TRUTH.items():
        fitted = calibration["parameters"][key]
        assert fitted["initial"] == START.get(key, 0.0)
        assert abs(fitted["value"] - truth) < RECOVERY_STDS * fitted["std"], (key, fitted)
        if truth:
            assert abs(fitted["value"] / truth - 1.0) < RECOVERY_RELATIVE, (key, fitted)
    assert not any("not separable" in warning for warning in calibration["warnings"])


def test_tracked_frames_match_the_truth_to_a_pixel(drop_test_fit):
    _, folder = drop_test_fit
    report = json.loads((folder / "track_report.json").read_text())
    assert report["lost"] == 0
    scale = json.loads((folder / "video_camera.json").read_text())["scale_m_per_px"]
    tracked = load_track(folder / "track.csv")
    truth = load_track(folder / "video_truth.csv")
    np.testing.assert_array_equal(tracked.t, truth.t)
    error = {column: tracked.values[column] - truth.values[column] for column in ("x", "z")}
    centroid = np.hypot(error["x"], error["z"]) / scale
    angle = np.degrees(np.abs(tracked.values["theta"] - truth.values["theta"]))
    assert centroid.max() < 1.0
    assert angle.max() < 2.0
