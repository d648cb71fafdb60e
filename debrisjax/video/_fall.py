"""The simulated fall a camera films: the body's state at the frame times."""

import dataclasses
import math

import numpy as np

from ..scenario import build_case, simulate_case
from ._camera import check_positive


@dataclasses.dataclass(frozen=True)
class FilmedFall:
    """The fall at the frame times before impact: `t` (n,) [s] = k / fps, `x`, `z` (n,) [m]
    the centre of mass, `theta` (n,) [rad] the pitch above the horizontal (unwrapped);
    `length`, `radius` [m] the body's; `ground` [m] the ground altitude."""

    t: np.ndarray
    x: np.ndarray
    z: np.ndarray
    theta: np.ndarray
    length: float
    radius: float
    ground: float


def filmed_fall(scenario, fps: float, duration: float | None = None) -> FilmedFall:
    """Simulate `scenario` (a `debrisjax.scenario.Scenario`, its config's values) at the
    frame times k / `fps` [1/s] from the release to the impact, or to `duration` [s] if
    sooner. Raises ValueError when no frame time is before the impact."""
    check_positive("fps", fps)
    end = scenario.max_time if duration is None else min(duration, scenario.max_time)
    check_positive("duration", end)
    times = np.arange(math.floor(end * fps + 1e-9) + 1) / fps
    flight = simulate_case(scenario, build_case(scenario), saveat=times)
    path = flight.trajectory
    keep = np.asarray(path.valid)[: times.size] & (times < float(flight.impact.time))
    if not keep.any():
        raise ValueError(f"fps = {fps!r}: no frame before the impact at {flight.impact.time} s")
    column = lambda values: np.asarray(values)[: times.size][keep]  # noqa: E731
    parameters = scenario.parameters()
    return FilmedFall(
        t=times[keep],
        x=column(path.x),
        z=column(path.z),
        theta=column(path.theta),
        length=parameters["body.length"],
        radius=parameters["body.radius"],
        ground=float(scenario.ground_altitude),
    )
