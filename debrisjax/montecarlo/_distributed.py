"""Chunks of a Monte Carlo run as Dask tasks, on a local cluster or an existing scheduler.

Each task computes one chunk with `ChunkJob.solve` and returns its columns; the driver stores
them. A worker process compiles its `ChunkSolver` on its first task and reuses it. Workers
run the same program as a single process (x64 from importing debrisjax, the driver's
EQX_ON_ERROR through a worker plugin), so the results are bitwise identical.
"""

import asyncio
import contextlib
import logging

from dask.distributed import Client, LocalCluster, WorkerPlugin, as_completed

from .._config_error import ConfigError
from ._chunk import ChunkJob

CONNECT_TIMEOUT_S = 10
"""Longest wait for an existing Dask scheduler to answer [s]."""


def runtime_settings() -> dict:
    """The settings of this process that workers must share: equinox's EQX_ON_ERROR (it
    changes the compiled program) and JAX's persistent compilation cache."""
    import equinox._errors as eqx_errors
    import jax

    names = (
        "jax_compilation_cache_dir",
        "jax_persistent_cache_min_compile_time_secs",
        "jax_persistent_cache_min_entry_size_bytes",
    )
    return {"EQX_ON_ERROR": eqx_errors.EQX_ON_ERROR, **{n: getattr(jax.config, n) for n in names}}


class RuntimeSettings(WorkerPlugin):
    """A Dask worker plugin: applies `runtime_settings()` of the driver on every worker
    (including workers that join later) before it runs a task."""

    name = "debrisjax-runtime-settings"

    def __init__(self, settings: dict):
        self.settings = settings

    def setup(self, worker) -> None:
        import equinox._errors as eqx_errors
        import jax

        eqx_errors.EQX_ON_ERROR = self.settings["EQX_ON_ERROR"]
        if self.settings["jax_compilation_cache_dir"]:
            for name, value in self.settings.items():
                if name.startswith("jax_"):
                    jax.config.update(name, value)


def solve_chunk_task(job: ChunkJob, index: int) -> dict:
    """The Dask task: the columns of chunk `index` of `job` (see `ChunkJob.solve`), with the
    worker's cached solver."""
    return job.solve(index, job.solver())


def _handshake_problem(address: str) -> str:
    """Why a Dask comm handshake with `address` does not complete within `CONNECT_TIMEOUT_S`
    ("" if it does). `Client` itself waits for the handshake without a time limit and reads
    any service's first bytes as a frame length: a service that never answers hangs it, one
    that answers garbage makes it allocate exabytes."""
    from distributed.comm import connect

    async def handshake():
        comm = await asyncio.wait_for(
            connect(address, timeout=CONNECT_TIMEOUT_S), CONNECT_TIMEOUT_S
        )
        await comm.close()

    try:
        asyncio.run(handshake())
    except TimeoutError:
        return f"no Dask handshake within {CONNECT_TIMEOUT_S} s"
    except OSError as exc:
        return str(exc)
    except Exception as exc:  # noqa: BLE001  (whatever a non-Dask service makes it raise)
        return f"not a Dask scheduler: {type(exc).__name__}: {exc}"
    return ""


@contextlib.contextmanager
def dask_client(workers: int | None = None, scheduler: str | None = None):
    """A `dask.distributed.Client` of `workers` local worker processes (one thread each) or
    of the scheduler at address `scheduler` ("tcp://host:port"); closed on exit."""
    if scheduler is not None:
        problem = _handshake_problem(scheduler)
        if not problem:
            try:
                client = Client(scheduler, timeout=f"{CONNECT_TIMEOUT_S}s")
            except (OSError, TimeoutError, ValueError) as exc:
                problem = str(exc)
        if problem:
            raise ConfigError(
                f"scheduler = {scheduler!r}: cannot connect to a Dask scheduler there ({problem})",
                key="scheduler",
            )
        with client:
            yield client
        return
    with (
        LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client


def solve_distributed(client, job: ChunkJob, pending: list[int]):
    """Submit every pending chunk as a task; yield (index, columns) as each completes."""
    if not pending:
        return
    client.register_plugin(RuntimeSettings(runtime_settings()))
    shared = client.scatter(job, broadcast=True, hash=False)
    futures = {
        client.submit(solve_chunk_task, shared, index, pure=False): index for index in pending
    }
    for future in as_completed(futures):
        yield futures.pop(future), future.result()
        future.release()
