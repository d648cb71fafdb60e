"""A Monte Carlo run's computation: every pending chunk of a dispersed scenario solved, in this
process or on a Dask cluster, and handed to a `ChunkSink` that stores it (the Parquet folder of
`debrisjax.io.run_footprint`, or any other)."""

import contextlib
import time
from typing import Protocol

import numpy as np

from .._config_error import ConfigError
from ._chunk import ChunkJob, output_columns

MAX_SAMPLES = 2**32
"""Sample ids are folded into the seed's key as 32-bit integers."""


class ChunkSink(Protocol):
    """Where a run's chunks go: it knows which are done, and stores each one solved."""

    def pending(self, count: int) -> list[int]:
        """Indices in [0, count) of the chunks still to compute, in order."""

    def write(self, index: int, columns: dict[str, np.ndarray], units: dict[str, str]) -> None:
        """Store chunk `index`: {name: (k,) values} of its samples, SI unit of each column."""


def solve_chunks(
    scenario, sink: ChunkSink, identity: dict, *, progress: bool = True, client=None
) -> tuple[int, float]:
    """Solve every chunk `sink` lacks of the run `identity` (`run_identity`) and write it to
    `sink`: (samples computed, elapsed [s]). `client`: a Dask client (`dask_cluster`), or
    `None` for this process. `progress`: a tqdm bar (samples/s, ETA) on stderr when it is a
    terminal."""
    from tqdm.auto import tqdm  # imported where used: `debrisjax.io` starts every command

    seed, samples, chunk, lanes = (identity[k] for k in ("seed", "samples", "chunk", "lanes"))
    job = ChunkJob(scenario, seed, samples, chunk, lanes, identity["config_hash"])
    pending = sink.pending(job.count)
    names = scenario.dispersion.names
    units = {**{name: scenario.units.get(name, "") for name in names}, **output_columns(scenario)}
    computed = sum(len(job.ids(index)) for index in pending)
    start = time.perf_counter()
    with tqdm(
        total=samples,
        initial=samples - computed,
        unit=" samples",
        desc="footprint",
        disable=None if progress else True,  # None: only on a terminal
    ) as bar:
        for index, columns in _solved_chunks(job, pending, client):
            sink.write(index, columns, units)
            bar.update(len(columns["sample_id"]))
    return computed, time.perf_counter() - start


@contextlib.contextmanager
def dask_cluster(workers: int | None = None, scheduler: str | None = None):
    """A Dask client of local workers or of a scheduler, or `None` (this process)."""
    if workers is None and scheduler is None:
        yield None
        return
    from ._distributed import dask_client

    with dask_client(workers, scheduler) as client:
        yield client


def _solved_chunks(job: ChunkJob, pending: list[int], client):
    """(index, columns) of every pending chunk, in this process or on the Dask `client`."""
    if client is None:
        solver = job.solver() if pending else None
        for index in pending:
            yield index, job.solve(index, solver)
        return
    from ._distributed import solve_distributed

    yield from solve_distributed(client, job, pending)


def execution_label(workers: int | None = None, scheduler: str | None = None) -> str:
    """Where `dask_cluster(workers, scheduler)` runs the chunks, in words."""
    if scheduler is not None:
        return f"dask scheduler {scheduler}"
    if workers is not None:
        return f"{workers} local dask workers"
    return "single process"


def check_run_arguments(samples, seed, chunk, lanes, workers=None, scheduler=None) -> None:
    """`ConfigError` for a sample count, seed, chunk size, lanes or worker count out of range,
    or both `workers` and `scheduler` given."""
    for name, value, low, high in [
        ("samples", samples, 1, MAX_SAMPLES),
        ("seed", seed, 0, 2**63 - 1),
        ("chunk", chunk, 1, MAX_SAMPLES),
        ("lanes", lanes, 1, 65536),
        ("workers", 1 if workers is None else workers, 1, 4096),
    ]:
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            raise ConfigError(f"{name} = {value!r}: must be an integer in [{low}, {high}]", name)
    if workers is not None and scheduler is not None:
        raise ConfigError(
            f"workers = {workers!r} and scheduler = {scheduler!r}: give one or the other "
            "(a local cluster or an existing one)",
            key="workers",
        )
