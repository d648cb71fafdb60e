"""Trajectories sized by the fall, not by max_time: the output times of a scenario up to its
impact, found by a first solve without saved samples (docs/model.md section 8)."""

import math

import numpy as np

from ._memory import check_fits

SAMPLE_BYTES = 8 * 64
"""Memory of one trajectory sample [bytes] while it is solved and written (64 float64s)."""


def sample_count(scenarios, impact_times) -> int:
    """Output samples that cover the longest of these falls (`impact_times` [s]) at each
    scenario's output_step: rounded up to a power of 2 (few compiled sizes), at most
    max_time / output_step + 1."""
    count = 1
    for scenario, time in zip(scenarios, impact_times, strict=True):
        step = scenario.output_step
        most = math.floor(scenario.max_time / step + 1e-9) + 1
        needed = math.floor(time / step) + 2 if math.isfinite(time) else 1
        count = max(count, min(2 ** math.ceil(math.log2(needed)), most))
    return count


def output_times(scenarios, impact_times, *, held: int) -> list[np.ndarray]:
    """The output times [s] of each scenario, every output_step up to the longest of the falls
    (`sample_count`). Refuses (`ConfigError` naming simulation.output_step) if `held` such
    trajectories, the most the caller keeps at once, cannot fit in memory."""
    count = sample_count(scenarios, impact_times)
    check_fits(
        f"{held} trajectories of {count} samples",
        held * count * SAMPLE_BYTES,
        "simulation.output_step",
        "choose a larger output_step (or leave out the figures)",
    )
    return [np.arange(count) * scenario.output_step for scenario in scenarios]
