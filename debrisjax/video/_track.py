"""Tracking a dark body over a static background: centroid and pitch per frame.

Each frame's difference from the background (the per-pixel median of up to
`BACKGROUND_FRAMES` frames), smoothed, is thresholded; the largest blob (connected component,
OpenCV) is the body. Its centre and axis come from image moments weighted by the grey-level
difference (not a binary mask), normalised by the local contrast of the body against the
background (`_coverage`), over the blob grown by `GROW` px, so that antialiased or blurred
edges count by their darkness: the tracked point is the intensity centroid of the silhouette,
which `render_frames` puts at the body's centre of mass. The axis angle (second moments) is
resolved to the nose's direction by continuity from frame to frame and, for the whole track,
by the sign of the third moment along the axis (the tapered nose), then unwrapped over full
turns. A frame is lost, and left out, when it has no blob, its blob touches the border, or
the blob's area is more than `AREA_RATIO` times from the median area.
"""

import dataclasses

import cv2
import numpy as np

from ..calibration import Track
from ._camera import Camera

BACKGROUND_FRAMES = 31
"""Most frames (evenly spaced) whose per-pixel median is the background."""
MIN_THRESHOLD = 12.0
"""Least grey-level difference from the background that counts as body."""
NOISE_THRESHOLD = 5.0
"""The threshold is at least this many standard deviations of the frame's noise."""
SMOOTHING = 1.0
"""Sigma [px] of the Gaussian smoothing of the difference before the threshold (the blob is
found in the smoothed difference, the moments are taken from the unsmoothed one)."""
GROW = 1
"""Pixels by which the blob is grown (dilated) to hold the weights of its soft edges (the
smoothed threshold reaches beyond them already; a wider margin adds noise and the ringing of
H.264 around a thin body)."""
AREA_RATIO = 2.0
"""A blob more than this factor larger or smaller than the median blob area is lost."""


@dataclasses.dataclass(frozen=True)
class TrackedPath:
    """The tracked frames of a video: `frame` (n,) frame numbers (from 0), `t` (n,) [s] =
    frame / fps, `x`, `z` (n,) [m] the body's centroid, `theta` (n,) [rad] its pitch above
    the horizontal (nose direction, unwrapped over full turns), `area` (n,) [px] the blob's
    pixel count; `lost` {frame number: reason} the frames left out; `frames` the video's
    frame count, `camera` the camera used."""

    frame: np.ndarray
    t: np.ndarray
    x: np.ndarray
    z: np.ndarray
    theta: np.ndarray
    area: np.ndarray
    lost: dict[int, str]
    frames: int
    camera: Camera

    def as_track(self) -> Track:
        """The tracked frames as a `debrisjax.calibration.Track` (x, z, theta; no sigma)."""
        return Track(self.t, {"x": self.x, "z": self.z, "theta": self.theta})

    def report(self) -> dict:
        """The content of the lost-frames JSON written beside the track."""
        return {
            "frames": self.frames,
            "tracked": int(self.frame.size),
            "lost": len(self.lost),
            "lost_frames": [{"frame": k, "reason": v} for k, v in sorted(self.lost.items())],
            "camera": self.camera.as_dict(),
        }


@dataclasses.dataclass(frozen=True)
class _Blob:
    """One frame's body: centroid (px, py) [px], axis angle [rad] above the image's
    horizontal (z up, in (-pi/2, pi/2]), `skew` the third moment along that axis, `area`."""

    px: float
    py: float
    axis: float
    skew: float
    area: int


def static_background(frames: np.ndarray) -> np.ndarray:
    """(height, width) float per-pixel median of up to `BACKGROUND_FRAMES` evenly spaced
    `frames` (n, height, width): the scene without the moving body (a pixel the body covers
    in more than half of those frames counts as background)."""
    pick = np.unique(np.linspace(0, len(frames) - 1, BACKGROUND_FRAMES).round().astype(int))
    return np.median(frames[pick], axis=0)


def _threshold(difference: np.ndarray) -> float:
    """The body threshold of one frame's `difference` from the background: `NOISE_THRESHOLD`
    robust standard deviations (median absolute deviation), at least `MIN_THRESHOLD`."""
    sample = difference[::4, ::4]
    sigma = 1.4826 * np.median(np.abs(sample - np.median(sample)))
    return max(MIN_THRESHOLD, NOISE_THRESHOLD * sigma)


def _blob(scene: np.ndarray, frame: np.ndarray) -> _Blob | str:
    """The body in `frame` over the background `scene` (grey levels), or the reason it is
    lost."""
    difference = scene - frame
    smooth = cv2.GaussianBlur(difference, (0, 0), SMOOTHING)
    mask = (smooth > _threshold(smooth)).astype(np.uint8)
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    if count < 2:
        return "no body"
    k = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
    col, row, w, h, area = stats[k]
    height, width = difference.shape
    if col == 0 or row == 0 or col + w == width or row + h == height:
        return "touches the border"
    r0, c0 = max(row - GROW, 0), max(col - GROW, 0)
    r1, c1 = min(row + h + GROW, height), min(col + w + GROW, width)
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * GROW + 1, 2 * GROW + 1))
    region = cv2.dilate((labels[r0:r1, c0:c1] == k).astype(np.uint8), kernel) > 0
    weight = np.where(region, _coverage(scene[r0:r1, c0:c1], frame[r0:r1, c0:c1], region), 0.0)
    return _moments(weight, r0, c0, int(area))


def _moments(weight: np.ndarray, row: int, col: int, area: int) -> _Blob:
    """The `_Blob` of the pixel weights `weight` (h, w) whose top-left pixel is (`row`,
    `col`): centroid (first moments), axis (second central moments), third central moment
    along the axis."""
    rows, cols = np.mgrid[row : row + weight.shape[0], col : col + weight.shape[1]]
    total = weight.sum()
    px, py = (weight * cols).sum() / total, (weight * rows).sum() / total
    u, v = cols - px, py - rows  # z up
    axis = 0.5 * np.arctan2(
        2.0 * (weight * u * v).sum(), (weight * u * u).sum() - (weight * v * v).sum()
    )
    along = u * np.cos(axis) + v * np.sin(axis)
    skew = (weight * along**3).sum() / total
    return _Blob(float(px), float(py), float(axis), float(skew), area)


def _coverage(scene: np.ndarray, frame: np.ndarray, region: np.ndarray) -> np.ndarray:
    """The fraction of each pixel the body covers, (scene - frame) / (scene - body level) and
    at least 0, the body's level being the darkest grey (1st percentile) of `frame` within
    `region`: moment weights that do not depend on the background's brightness behind the
    body (a body across the horizon keeps its centroid), without the negative weights of
    compression ringing."""
    level = np.percentile(frame[region], 1.0)
    contrast = np.maximum(scene - level, MIN_THRESHOLD)
    return np.maximum((scene - frame) / contrast, 0.0)


def _pointing(axis: np.ndarray, skew: np.ndarray) -> np.ndarray:
    """Nose directions [rad] from axis angles `axis` (n,) (defined modulo pi) and third
    moments `skew` (n,) (positive when the nose points along the axis angle): continuous
    from frame to frame, half a turn added to all when most frames' nose points the other
    way, the first in [-pi, pi)."""
    continuous = np.unwrap(axis, period=np.pi)
    flipped = np.round((continuous - axis) / np.pi) % 2 == 1
    votes = np.sign(np.where(flipped, -skew, skew)).sum()
    theta = continuous + (np.pi if votes < 0 else 0.0)
    return theta - 2.0 * np.pi * np.floor((theta[0] + np.pi) / (2.0 * np.pi))


def track_frames(frames: np.ndarray, camera: Camera) -> TrackedPath:
    """Track the body through `frames` (n, height, width) uint8 grey levels seen by `camera`
    (its scale, origin and fps convert pixels and frame numbers to metres and seconds)."""
    frames = np.asarray(frames)
    if frames.ndim != 3 or frames.shape[0] < 1:
        raise ValueError(f"frames: expected (n, height, width) grey frames, got {frames.shape}")
    scene = static_background(frames)
    found, lost = {}, {}
    for index, frame in enumerate(frames):
        blob = _blob(scene, frame)
        (lost if isinstance(blob, str) else found)[index] = blob
    if found:
        median = np.median([b.area for b in found.values()])
        for index, blob in list(found.items()):
            if not median / AREA_RATIO <= blob.area <= median * AREA_RATIO:
                lost[index] = f"area {blob.area} px, median {median:g} px"
                del found[index]
    index = np.array(sorted(found), dtype=int)
    blobs = [found[i] for i in index]
    px, py = np.array([b.px for b in blobs]), np.array([b.py for b in blobs])
    x, z = camera.metres(px, py)
    theta = (
        _pointing(np.array([b.axis for b in blobs]), np.array([b.skew for b in blobs]))
        if blobs
        else np.zeros(0)
    )
    return TrackedPath(
        frame=index,
        t=index / camera.fps,
        x=np.asarray(x, float),
        z=np.asarray(z, float),
        theta=theta,
        area=np.array([b.area for b in blobs], dtype=int),
        lost=dict(sorted(lost.items())),
        frames=len(frames),
        camera=camera,
    )
