"""Accuracy and wall times of `debrisjax.video`: render the built-in drop test (112 frames at
30 fps, the whole fall framed by the default camera rule), encode it (H.264, crf 18), decode and
track it, and compare with the simulated truth. Rows: frame sizes x (noise, blur). Errors:
centroid RMS and max [px], angle RMS and max [deg] over the tracked frames; times: render
(frames and H.264 encoding), decode, track [s].
Usage: python benchmarks/video_tracking.py [--quick]
"""

import argparse
import pathlib
import tempfile
import time

import numpy as np
from _machine import machine_info, write_result

import debrisjax as dj  # noqa: F401, I001  (enables float64 before jax is used)
from debrisjax import video
from debrisjax.io import load_scenario

DROP_TEST = pathlib.Path(dj.io.default_config_path()).parent / "drop_test.toml"
SIZES = [(360, 480), (480, 640), (720, 960)]
NOISE_BLUR = [(0.0, 0.0), (4.0, 1.0), (8.0, 1.5)]


def _row(fall, size, noise, blur, folder) -> dict:
    camera = video.framing_camera(fall.x, fall.z, 0.5 * fall.length, 30.0, size)
    body = {"length": fall.length, "radius": fall.radius, "ground": fall.ground}
    path = folder / "fall.mp4"
    start = time.perf_counter()
    frames = video.render_frames(fall.x, fall.z, fall.theta, camera, **body, noise=noise, blur=blur)
    path.write_bytes(video.encode_video(frames, 30.0)[0])
    rendered = time.perf_counter()
    decoded, _ = video.read_video(path)
    read = time.perf_counter()
    tracked = video.track_frames(decoded, camera)
    done = time.perf_counter()
    true = np.array(camera.pixels(fall.x[tracked.frame], fall.z[tracked.frame]))
    distance = np.hypot(*(np.array(camera.pixels(tracked.x, tracked.z)) - true))
    angle = np.degrees(np.abs(tracked.theta - fall.theta[tracked.frame]))
    return {
        "size": list(size),
        "body_length_px": fall.length / camera.scale,
        "noise": noise,
        "blur_px": blur,
        "frames": int(tracked.frames),
        "lost": len(tracked.lost),
        "centroid_rms_px": float(np.sqrt(np.mean(distance**2))),
        "centroid_max_px": float(distance.max()),
        "angle_rms_deg": float(np.sqrt(np.mean(angle**2))),
        "angle_max_deg": float(angle.max()),
        "render_s": rendered - start,
        "decode_s": read - rendered,
        "track_s": done - read,
        "mp4_bytes": path.stat().st_size,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="the smallest frame size only")
    args = parser.parse_args()
    print(machine_info())
    fall = video.filmed_fall(load_scenario(DROP_TEST), 30.0)
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for size in SIZES[:1] if args.quick else SIZES:
            for noise, blur in NOISE_BLUR:
                row = _row(fall, size, noise, blur, pathlib.Path(folder))
                rows.append(row)
                print(
                    f"{size[0]}x{size[1]} (body {row['body_length_px']:.1f} px) noise {noise:g} "
                    f"blur {blur:g}: lost {row['lost']}, centroid RMS "
                    f"{row['centroid_rms_px']:.3f} max {row['centroid_max_px']:.3f} px, angle RMS "
                    f"{row['angle_rms_deg']:.3f} max {row['angle_max_deg']:.3f} deg; render "
                    f"{row['render_s']:.2f} s, decode {row['decode_s']:.2f} s, track "
                    f"{row['track_s']:.2f} s"
                )
    print(write_result("video_tracking_quick" if args.quick else "video_tracking", {"rows": rows}))


if __name__ == "__main__":
    main()
