"""`run_footprint`: a resumable, distributable Monte Carlo run of a dispersed scenario, stored
in a folder (the `debrisjax.montecarlo` computation wired to the Parquet `SampleStore`)."""

import collections
import json
import pathlib
import warnings

from .._config_error import ConfigError
from ..montecarlo import (
    DEFAULT_LANES,
    check_run_arguments,
    dask_cluster,
    execution_label,
    run_identity,
    solve_chunks,
)
from ._sample_store import SampleStore, read_samples
from ._writers import atomic_write, writable_folder

SUMMARY = "summary.json"
MAX_LISTED_FAILURES = 20
"""Failed samples listed in the summary (all of them are in the `samples` table)."""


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
    manifest (see `debrisjax.io.read_samples`). `resume=True` continues a killed run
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
    check_run_arguments(samples, seed, chunk, lanes, workers, scheduler)
    if scenario.dispersion.empty():
        raise ConfigError(
            "dispersion: no parameter is dispersed; a footprint needs a [dispersion] table "
            '(e.g. "body.aero.CD0" = { dist = "normal", std = 0.05 })',
            key="dispersion",
        )
    out = writable_folder(out, "out")
    # connect first: a bad scheduler writes nothing
    with dask_cluster(workers, scheduler) as client:
        store = SampleStore(out, run_identity(scenario, seed, samples, chunk, lanes), resume=resume)
        for index, reason in store.dropped:
            warnings.warn(f"{out}: chunk {index}: {reason}; recomputing it", stacklevel=2)
        computed, elapsed = solve_chunks(
            scenario, store, store.identity, progress=progress, client=client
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
        "execution": execution_label(workers, scheduler),
        "versions": store.identity["versions"],
    }
    atomic_write(out / SUMMARY, json.dumps(summary, indent=2).encode())
    return summary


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
