"""Monte Carlo runs of dispersed scenarios: reproducible draws, fixed-width vmapped solves, and
chunked, distributable runs whose chunks go to a `ChunkSink` (the resumable Parquet folder of
`debrisjax.io.run_footprint`)."""

from ._chunk import STATUS_CODE as STATUS_CODE
from ._chunk import ChunkJob as ChunkJob
from ._chunk import output_columns as output_columns
from ._engine import DEFAULT_LANES as DEFAULT_LANES
from ._engine import OUTPUTS as OUTPUTS
from ._engine import SIXDOF_OUTPUTS as SIXDOF_OUTPUTS
from ._engine import ChunkSolver as ChunkSolver
from ._engine import draw_samples as draw_samples
from ._engine import expected_flight_time as expected_flight_time
from ._engine import model_outputs as model_outputs
from ._engine import sample_keys as sample_keys
from ._engine import use_every_core as use_every_core
from ._failures import failure_causes as failure_causes
from ._identity import config_hash as config_hash
from ._identity import run_identity as run_identity
from ._run import ChunkSink as ChunkSink
from ._run import check_run_arguments as check_run_arguments
from ._run import dask_cluster as dask_cluster
from ._run import execution_label as execution_label
from ._run import solve_chunks as solve_chunks
