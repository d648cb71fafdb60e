"""`run_footprint`: a resumable, distributable Monte Carlo run of a dispersed scenario."""

import collections
import contextlib
import json
import pathlib
import time
import warnings

from tqdm.auto import tqdm

from .._config_error import ConfigError
from ..io._writers import atomic_write, writable_folder
from ._chunk import ChunkJob, output_columns
from ._engine import DEFAULT_LANES
from ._store import SampleStore, read_samples, run_identity, samples_table

SUMMARY = "summary.json"
MAX_LISTED_FAILURES = 20
"""Failed samples listed in the summary (all of them are in the `samples` table)."""
MAX_SAMPLES = 2**32
"""Sample ids are folded into the seed's key as 32-bit integers."""


def run_footprint(
    scenario,
    samples: int,
    out,
    *,
    seed: int = 0,
    chunk: int = 1024,
    resume: bool = False,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
    lanes: int = DEFAULT_LANES,
) -> dict:
    """Simulate `samples` draws of `scenario.dispersion` and store them in folder `out`.

    Sample `i` draws from `fold_in(key(seed), i)`; chunk `c` holds the samples
    `[c chunk, (c + 1) chunk)`, each chunk solved in compiled blocks of `lanes` fragments in
    order of expected flight time and written as `out/samples/chunk-<c>.parquet` with the
    manifest (see `debrisjax.montecarlo.read_samples`). `resume=True` continues a killed run
    in `out` (it must have the same config, seed, samples, chunk, lanes and versions) and
    recomputes any chunk whose file fails its hash. Failed samples are stored with their
    inputs and cause; the run goes on. `workers=K` runs the chunks as tasks of a local Dask
    cluster of K single-threaded processes, `scheduler="tcp://host:port"` on an existing Dask
    cluster. For one `lanes` (XLA code for another block width may round differently) the
    results are bitwise identical for any chunk size, run split or worker count (workers of
    the same CPU type). `progress`: a tqdm bar (samples/s, ETA) on stderr when it is a
    terminal.

    Returns the summary also written to `out/summary.json`: samples, seed, chunk, lanes,
    config_hash, status_counts {status label: count}, failed (count), failures (the first
    `MAX_LISTED_FAILURES`: sample_id, status, failure), computed (samples solved by this
    call), resumed (samples found done), recomputed_chunks, elapsed_s, samples_per_s
    (computed / elapsed), execution and versions.
    """
    _check_arguments(samples, seed, chunk, lanes, workers, scheduler)
    if scenario.dispersion.empty():
        raise ConfigError(
            "dispersion: no parameter is dispersed; a footprint needs a [dispersion] table "
            '(e.g. "body.aero.CD0" = { dist = "normal", std = 0.05 })',
            key="dispersion",
        )
    out = writable_folder(out, "out")
    with _cluster(workers, scheduler) as client:  # connect first: a bad scheduler writes nothing
        store, computed, elapsed = _run_chunks(
            scenario, out, seed, samples, chunk, lanes, resume, progress, client
        )
    summary = {
        "samples": samples,
        "seed": seed,
        "chunk": chunk,
        "lanes": lanes,
        "config_hash": store.identity["config_hash"],
        **_outcomes(out),
        "computed": computed,
        "resumed": samples - computed,
        "recomputed_chunks": [index for index, _ in store.dropped],
        "elapsed_s": elapsed,
        "samples_per_s": computed / elapsed if elapsed > 0 else 0.0,
        "execution": _execution(workers, scheduler),
        "versions": store.identity["versions"],
    }
    atomic_write(out / SUMMARY, json.dumps(summary, indent=2).encode())
    return summary


def _run_chunks(scenario, out, seed, samples, chunk, lanes, resume, progress, client):
    """Solve and store every chunk not yet stored: (store, samples computed, elapsed [s])."""
    identity = run_identity(scenario, seed, samples, chunk, lanes)
    store = SampleStore(out, identity, resume=resume)
    for index, reason in store.dropped:
        warnings.warn(f"{out}: chunk {index}: {reason}; recomputing it", stacklevel=3)
    job = ChunkJob(scenario, seed, samples, chunk, lanes, identity["config_hash"])
    pending = store.pending(job.count)
    names = scenario.dispersion.names
    units = {**{name: scenario.units.get(name, "") for name in names}, **output_columns()}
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
            store.write(index, samples_table(columns, units))
            bar.update(len(columns["sample_id"]))
    return store, computed, time.perf_counter() - start


@contextlib.contextmanager
def _cluster(workers, scheduler):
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


def _outcomes(out: pathlib.Path) -> dict:
    """status_counts, failed and the first failures of the stored table."""
    table = read_samples(out, columns=["sample_id", "status", "failure"]).to_pydict()
    failed = [i for i, cause in enumerate(table["failure"]) if cause]
    return {
        "status_counts": dict(collections.Counter(table["status"])),
        "failed": len(failed),
        "failures": [
            {key: table[key][i] for key in ("sample_id", "status", "failure")}
            for i in failed[:MAX_LISTED_FAILURES]
        ],
    }


def _execution(workers, scheduler) -> str:
    if scheduler is not None:
        return f"dask scheduler {scheduler}"
    if workers is not None:
        return f"{workers} local dask workers"
    return "single process"


def _check_arguments(samples, seed, chunk, lanes, workers, scheduler) -> None:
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
