"""Impact metrics: scalar functions of one simulated fall that sensitivities are taken of.

Every metric is a smooth function of the inputs wherever the fall keeps its character (same
status, same number of turns relative to the flow). Two need a word:

- `max_abs_alpha` is a SAMPLED maximum: max |alpha(t_k)| over the output times t_k = k dt
  (dt = the scenario's output step unless given) and the impact point, alpha unwrapped. Its
  derivative is that of the sample at the argmax, d alpha(t_k*)/dp, which differs from the
  derivative of the true maximum by O(dt) (at the true maximum alpha' = 0); it jumps where the
  argmax moves to another peak.
- `turns` = alpha_change / (2 pi) is the smooth count of turns relative to the flow (signed);
  `Impact.full_rotations` = floor(|turns|) is an integer and has no useful derivative.
"""

from collections.abc import Callable, Sequence
from typing import NamedTuple

import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, Float


class Metric(NamedTuple):
    """An impact metric: SI `unit`, a `description`, `function(flight, case)` -> scalar, and
    whether it needs the sampled trajectory."""

    unit: str
    description: str
    function: Callable
    trajectory: bool = False


def _max_abs_alpha(flight, case) -> Float[Array, ""]:
    return jnp.max(jnp.abs(flight.trajectory.alpha))


METRICS = {
    "impact_range": Metric(
        "m",
        "impact point minus release point, x_impact - x0",
        lambda f, c: f.impact.x - c.initial.x,
    ),
    "impact_x": Metric("m", "downrange impact point x_impact", lambda f, c: f.impact.x),
    "impact_time": Metric("s", "time of ground impact", lambda f, c: f.impact.time),
    "impact_speed": Metric("m/s", "ground-relative impact speed", lambda f, c: f.impact.speed),
    "impact_flight_path_angle": Metric(
        "rad",
        "flight-path angle of the ground-relative velocity at impact",
        lambda f, c: f.impact.flight_path_angle,
    ),
    "apogee": Metric("m", "highest altitude of the fall", lambda f, c: f.impact.apogee),
    "max_abs_alpha": Metric(
        "rad",
        "maximum of |alpha| over the sampled trajectory (a sampled maximum)",
        _max_abs_alpha,
        trajectory=True,
    ),
    "turns": Metric(
        "",
        "alpha_change / (2 pi): smooth count of turns relative to the flow",
        lambda f, c: f.impact.alpha_change / (2.0 * jnp.pi),
    ),
}
"""Metric name -> `Metric`."""

DEFAULT_METRICS = (
    "impact_range",
    "impact_time",
    "impact_speed",
    "impact_flight_path_angle",
    "apogee",
    "max_abs_alpha",
    "turns",
)
"""The metrics of `jacobian` and of `debrisjax sensitivity` when none are named."""

TIME_BUCKET = 256
"""The sampled trajectory of `max_abs_alpha` has a multiple of this many output times, so that
nearby horizons share one compiled program."""


def check_metrics(metrics: Sequence[str], where: str = "metrics") -> tuple[str, ...]:
    """`metrics` as a tuple, or `ValueError` naming the unknown metric and the known ones."""
    metrics = tuple(metrics)
    if not metrics:
        raise ValueError(f"{where}: no metric given; choose from {', '.join(METRICS)}")
    for name in metrics:
        if name not in METRICS:
            raise ValueError(f"{where}: {name!r} is not a metric; choose from {', '.join(METRICS)}")
    if len(set(metrics)) != len(metrics):
        raise ValueError(f"{where}: {list(metrics)} names a metric more than once")
    return metrics


def needs_trajectory(metrics: Sequence[str]) -> bool:
    """True when a metric of `metrics` is computed from the sampled trajectory."""
    return any(METRICS[name].trajectory for name in metrics)


def output_times(step: float, horizon: float) -> np.ndarray:
    """Output times 0, dt, 2 dt, ... [s] covering [0, `horizon`], their number rounded up to a
    multiple of `TIME_BUCKET`."""
    if not (np.isfinite(step) and step > 0):
        raise ValueError(f"alpha_step = {step!r} s: must be a positive number of seconds")
    count = int(np.ceil(horizon / step)) + 1
    count = TIME_BUCKET * int(np.ceil(count / TIME_BUCKET))
    return np.arange(count) * float(step)
