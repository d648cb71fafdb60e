"""A fixed camera looking across the plane of the fall: metres <-> pixels.

Pixel coordinates (px, py) are those of OpenCV's moments: pixel (i, j) has its centre at
px = i, py = j, with image y pointing down. A world point (x, z) [m] is at
px = origin_px + x / scale, py = origin_py - z / scale.
"""

import dataclasses
import math

import numpy as np

PORTRAIT = (720, 960)
"""Default frame size (width, height) [px] of a fall taller than it is wide."""
LANDSCAPE = (1280, 720)
"""Default frame size (width, height) [px] of a fall wider than it is tall."""
MARGIN = 0.08
"""Default margin on each side of the framed fall, as a fraction of the frame size."""


@dataclasses.dataclass(frozen=True)
class Camera:
    """`scale` [m/px], `origin` (px, py) [px] of the world point x = z = 0, `size` (width,
    height) [px] of a frame, `fps` [1/s] its frame rate."""

    scale: float
    origin: tuple[float, float]
    size: tuple[int, int]
    fps: float

    def __post_init__(self):
        check_positive("scale", self.scale)
        check_positive("fps", self.fps)
        width, height = self.size
        if not (width >= 1 and height >= 1):
            raise ValueError(f"size = {width}x{height}: width and height must be >= 1 px")
        if not all(math.isfinite(float(v)) for v in self.origin):
            raise ValueError(f"origin = {self.origin}: must be finite pixel coordinates")

    def pixels(self, x, z) -> tuple[np.ndarray, np.ndarray]:
        """Pixel coordinates (px, py) of world points `x`, `z` [m] (any shape)."""
        return (
            self.origin[0] + np.asarray(x) / self.scale,
            self.origin[1] - np.asarray(z) / self.scale,
        )

    def metres(self, px, py) -> tuple[np.ndarray, np.ndarray]:
        """World coordinates (x, z) [m] of pixel coordinates `px`, `py` (any shape)."""
        return (
            (np.asarray(px) - self.origin[0]) * self.scale,
            (self.origin[1] - np.asarray(py)) * self.scale,
        )

    def as_dict(self) -> dict:
        """The content of camera.json (the keys name their units)."""
        return {
            "scale_m_per_px": self.scale,
            "origin_px": list(self.origin),
            "size_px": list(self.size),
            "fps": self.fps,
        }


def check_positive(name: str, value: float) -> None:
    """Raise ValueError naming `name` unless `value` is a finite number > 0."""
    if not (math.isfinite(float(value)) and value > 0):
        raise ValueError(f"{name} = {value!r}: must be a finite number > 0")


def framing_camera(x, z, reach: float, fps: float, size=None, margin: float = MARGIN) -> Camera:
    """The camera that shows the points `x`, `z` [m] (1-D) and `reach` [m] around each (the
    body's half-length) within a frame of `size` (width, height) [px] (default `PORTRAIT` or
    `LANDSCAPE`, by the aspect of the fall), `margin` (a fraction of the frame) on each side.
    The scale is the same in x and z; the fall is centred in the frame."""
    x, z = np.asarray(x, float), np.asarray(z, float)
    if x.size == 0 or not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
        raise ValueError("framing_camera: x and z must be non-empty and finite")
    low = np.array([x.min(), z.min()]) - reach
    high = np.array([x.max(), z.max()]) + reach
    extent = high - low
    if size is None:
        size = PORTRAIT if extent[1] > extent[0] else LANDSCAPE
    if not 0.0 <= margin < 0.5:
        raise ValueError(f"margin = {margin!r}: must be in [0, 0.5)")
    usable = np.array(size, float) * (1.0 - 2.0 * margin)
    scale = float(np.max(extent / usable))
    centre = 0.5 * (low + high)
    origin = (0.5 * (size[0] - 1) - centre[0] / scale, 0.5 * (size[1] - 1) + centre[1] / scale)
    return Camera(
        scale=scale, origin=(float(origin[0]), float(origin[1])), size=tuple(size), fps=fps
    )
