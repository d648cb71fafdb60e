"""Synthetic frames of a fall: the body's silhouette, dark on a lit, textured background seen
by a fixed `Camera`, antialiased by supersampling, with optional Gaussian blur and noise."""

from collections.abc import Iterator

import cv2
import numpy as np

from ._camera import Camera
from ._silhouette import outline, placed

BODY_LEVEL = 35.0
"""Grey level (0-255) of the body's silhouette."""
SKY_LEVELS = (228.0, 188.0)
"""Grey levels of the sky at the top of the frame and at the horizon (a linear gradient)."""
GROUND_LEVEL = 130.0
"""Mean grey level of the ground strip below the ground altitude."""
SUPERSAMPLING = 8
"""Samples per pixel along each axis of the silhouette's coverage (8 x 8 = 64 per pixel)."""


def background(camera: Camera, ground: float, seed: int) -> np.ndarray:
    """(height, width) float grey levels of the static scene: a sky gradient with soft clouds
    and fine texture above the ground altitude `ground` [m], a textured ground strip below it.
    The same for the same `camera`, `ground` and `seed`."""
    width, height = camera.size
    rng = np.random.default_rng([seed, 0])
    rows = np.arange(height, dtype=float)[:, None]
    cols = np.arange(width, dtype=float)[None, :]
    horizon = camera.pixels(0.0, ground)[1]
    depth = np.clip(rows / max(horizon, 1.0), 0.0, 1.0)
    image = np.repeat(SKY_LEVELS[0] + (SKY_LEVELS[1] - SKY_LEVELS[0]) * depth, width, axis=1)
    for _ in range(8):  # clouds: soft Gaussian blobs a tenth of the frame across
        cx, cy = rng.uniform(0, width), rng.uniform(0, height)
        spread = rng.uniform(0.04, 0.12) * max(width, height)
        image += rng.uniform(-14.0, 10.0) * np.exp(
            -((cols - cx) ** 2 + (rows - cy) ** 2) / (2.0 * spread**2)
        )
    texture = cv2.GaussianBlur(rng.normal(0.0, 4.0, (height, width)), (0, 0), 1.5)
    image += texture
    below = rows > horizon
    stripes = GROUND_LEVEL + 12.0 * np.sin(cols / 9.0 + 0.3 * rows) + 3.0 * texture
    return np.where(below, stripes, image)


def coverage(points: np.ndarray, shape: tuple[int, int]) -> tuple[np.ndarray, tuple[int, int]]:
    """The fraction of each pixel covered by the convex polygon `points` (m, 2) [px], over the
    polygon's bounding box clipped to an image of `shape` (height, width): (box, (row0, col0))
    with `box` (h, w) in [0, 1] and its top-left pixel; an empty box when outside the image."""
    height, width = shape
    col0 = max(int(np.floor(points[:, 0].min())) - 1, 0)
    row0 = max(int(np.floor(points[:, 1].min())) - 1, 0)
    col1 = min(int(np.ceil(points[:, 0].max())) + 2, width)
    row1 = min(int(np.ceil(points[:, 1].max())) + 2, height)
    if col1 <= col0 or row1 <= row0:
        return np.zeros((0, 0)), (0, 0)
    k = SUPERSAMPLING
    offsets = (np.arange(k) + 0.5) / k - 0.5  # sample positions within a pixel [px]
    px = (np.arange(col0, col1)[:, None] + offsets).ravel()
    py = (np.arange(row0, row1)[:, None] + offsets).ravel()
    gx, gy = np.meshgrid(px, py)
    start, edge = points, np.roll(points, -1, axis=0) - points
    cross = edge[:, 0, None, None] * (gy - start[:, 1, None, None]) - edge[:, 1, None, None] * (
        gx - start[:, 0, None, None]
    )
    inside = np.all(cross >= 0, axis=0) | np.all(cross <= 0, axis=0)
    box = inside.reshape(row1 - row0, k, col1 - col0, k).mean(axis=(1, 3))
    return box, (row0, col0)


def render_frames(
    x,
    z,
    theta,
    camera: Camera,
    *,
    length: float,
    radius: float,
    ground: float = 0.0,
    noise: float = 0.0,
    blur: float = 0.0,
    seed: int = 0,
) -> Iterator[np.ndarray]:
    """(height, width) uint8 grey frames of the body (`length`, `radius` [m]) at centres
    `x`, `z` [m] and pitch `theta` [rad] (1-D, one per frame), over `background` (ground
    altitude `ground` [m]); then Gaussian blur of `blur` px (sigma) and Gaussian noise of
    `noise` grey levels (sigma), reproducible for a given `seed`. The silhouette's area
    centroid is at (x, z) (`outline`)."""
    if not noise >= 0.0:
        raise ValueError(f"noise = {noise!r}: must be a grey-level sigma >= 0")
    if not blur >= 0.0:
        raise ValueError(f"blur = {blur!r}: must be a sigma >= 0 [px]")
    x, z, theta = (np.asarray(a, float) for a in (x, z, theta))
    shape = camera.size[::-1]
    scene = background(camera, ground, seed).astype(np.float32)
    rng = np.random.default_rng([seed, 1])
    body = outline(length, radius)
    for xi, zi, ti in zip(x, z, theta, strict=True):
        world = placed(body, xi, zi, ti)
        points = np.column_stack(camera.pixels(world[:, 0], world[:, 1]))
        box, (row, col) = coverage(points, shape)
        frame = scene.copy()
        patch = frame[row : row + box.shape[0], col : col + box.shape[1]]
        patch += (BODY_LEVEL - patch) * box
        if blur > 0.0:
            frame = cv2.GaussianBlur(frame, (0, 0), blur)
        if noise > 0.0:
            frame += np.float32(noise) * rng.standard_normal(shape, dtype=np.float32)
        yield np.clip(np.rint(frame), 0, 255, out=frame).astype(np.uint8)
