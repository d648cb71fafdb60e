"""The solves of a sweep in memory bounded by the work, not by the number of values: the
impact of every value in fixed-width compiled blocks, one chunk of values at a time, and
trajectories only of the values asked for, each sampled up to its own impact
(docs/model.md section 8)."""

import dataclasses
import pathlib

import numpy as np

from debrisjax import Impact, impact_summary

from ._sweep import sweep_scenarios

CHUNK = 4096
"""Values solved per step; their rows are written before the next step starts."""
PLOTTED = 10
"""Values whose trajectories are drawn: evenly spaced over the sweep, first and last included."""
BYTES_PER_VALUE = 1024
"""Memory kept per swept value [bytes], an upper bound: its text and SI value, the metrics of
the figure and the rows of one chunk (benchmarks/sweep_memory.py)."""
BASE_BYTES = 0.75 * 2**30
"""Memory of the process before the first value [bytes]: JAX, the compiled solve, one chunk."""
IMPACT_FIELDS = {
    field.name: ("", lambda impact, name=field.name: getattr(impact, name))
    for field in dataclasses.fields(Impact)
}
"""Every field of `debrisjax.Impact`, as `ChunkSolver` outputs."""


@dataclasses.dataclass(frozen=True)
class Sweep:
    """The values of key `param` of the config at `config`: as given (`values`) and in SI
    (`si`, shape (n,)); `nominal` is the scenario of the first value."""

    config: pathlib.Path
    param: str
    values: list
    si: np.ndarray
    nominal: object

    def scenarios(self, indices) -> list:
        """The scenarios of the values at `indices`, through the config loader."""
        return sweep_scenarios(self.config, self.param, [self.values[i] for i in indices])


def plan_sweep(config, param: str, values: list) -> Sweep:
    """Check the sweep and convert its values to SI without building one scenario per value.

    The first value's scenario gives the key's unit; every value is converted as the config
    loader converts it (`parse_quantity`), and the smallest and the largest go through the
    whole loader: a field's valid range is an interval, so every value between is valid too."""
    from debrisjax.io import parameter_dimension, parse_quantity

    config = pathlib.Path(config)
    nominal = sweep_scenarios(config, param, values[:1])[0]
    dimension = parameter_dimension(nominal, param)
    si = np.array([parse_quantity(value, dimension, param) for value in values], dtype=float)
    sweep = Sweep(config, param, list(values), si, nominal)
    sweep.scenarios(sorted({int(np.argmin(si)), int(np.argmax(si))}))
    return sweep


def sweep_impacts(sweep: Sweep, chunk: int = CHUNK):
    """Yield (first index, {Impact field: (k,) values}) for each chunk of `chunk` values.

    A continuous parameter (`Scenario.parameters`) is solved vmapped in compiled blocks
    (`debrisjax.montecarlo.ChunkSolver`, one compile for the whole sweep); any other numeric
    key (a tolerance, max_time, ...) one value at a time."""
    from debrisjax.montecarlo import ChunkSolver
    from debrisjax.scenario import build_case, simulate_case

    count = len(sweep.values)
    if sweep.param in sweep.nominal.parameters():
        solver = ChunkSolver(sweep.nominal, (sweep.param,), outputs=IMPACT_FIELDS)
        for start in range(0, count, chunk):
            yield start, solver({sweep.param: sweep.si[start : start + chunk]})
        return
    for start in range(0, count, chunk):
        scenarios = sweep.scenarios(range(start, min(start + chunk, count)))
        impacts = [simulate_case(s, build_case(s)).impact for s in scenarios]
        yield start, {name: np.array([getattr(i, name) for i in impacts]) for name in IMPACT_FIELDS}


def impact_rows(columns: dict) -> list[dict]:
    """`debrisjax.impact_summary` of each element of Impact columns {field: (k,)}."""
    count = len(columns["time"])
    return [impact_summary(Impact(**{k: v[i] for k, v in columns.items()})) for i in range(count)]


def plotted_indices(count: int, plotted: int = PLOTTED) -> list[int]:
    """`plotted` indices evenly spaced over [0, count), first and last included."""
    return sorted({round(i) for i in np.linspace(0, count - 1, min(count, plotted))})


def sized_trajectories(sweep: Sweep, indices, impact_times, *, held: bool = False):
    """Yield the trajectory of the values at `indices`, sampled every output_step up to its
    impact (time in `impact_times` [s]), not up to max_time (`debrisjax.io.output_times`); `held`:
    the caller keeps them all (else one at a time), for the memory check."""
    from debrisjax.io import output_times
    from debrisjax.scenario import build_case, simulate_case

    scenarios = sweep.scenarios(indices)
    times = output_times(scenarios, impact_times, held=len(scenarios) if held else 1)
    for scenario, saveat in zip(scenarios, times, strict=True):
        yield simulate_case(scenario, build_case(scenario), saveat=saveat).trajectory
