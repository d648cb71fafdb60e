"""The body's side view: a cylinder of length `length` and diameter 2 `radius` with a pointed
(conical) nose, placed so that its area centroid is the body's centre of mass."""

import numpy as np

NOSE_FRACTION = 0.25
"""Length of the conical nose as a fraction of the body's length (the asymmetry that tells
the tracker which end is the nose)."""


def outline(length: float, radius: float) -> np.ndarray:
    """(5, 2) vertices [m] of the side view in body axes (along the axis toward the nose,
    normal to it), counter-clockwise: a rectangle with a triangular nose, shifted along the
    axis so that the area centroid of the polygon is at the origin. The origin is the point a
    tracker finds (the centroid of the silhouette) and the point the simulation moves (the
    centre of mass, x and z of `Trajectory`). The polygon is convex."""
    if not (length > 0 and radius > 0):
        raise ValueError(f"outline: length = {length!r}, radius = {radius!r}: must be > 0")
    nose = NOSE_FRACTION * length
    half = 0.5 * length
    vertices = np.array(
        [
            [-half, -radius],
            [half - nose, -radius],
            [half, 0.0],
            [half - nose, radius],
            [-half, radius],
        ]
    )
    return vertices - [polygon_centroid(vertices)[0], 0.0]


def polygon_centroid(vertices: np.ndarray) -> np.ndarray:
    """(2,) area centroid of the simple polygon with `vertices` (m, 2) (shoelace formula)."""
    x, y = vertices[:, 0], vertices[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = 0.5 * cross.sum()
    return np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6.0 * area)


def placed(vertices: np.ndarray, x: float, z: float, theta: float) -> np.ndarray:
    """`vertices` (m, 2) in body axes turned by pitch `theta` [rad] (nose above the
    horizontal for theta > 0) and moved to the centre (x, z) [m]: (m, 2) world points [m]."""
    c, s = np.cos(theta), np.sin(theta)
    along, normal = vertices[:, 0], vertices[:, 1]
    return np.column_stack([x + c * along - s * normal, z + s * along + c * normal])
