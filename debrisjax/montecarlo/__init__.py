"""Monte Carlo runs of dispersed scenarios: reproducible draws, fixed-width vmapped solves, and
resumable, distributable runs stored as a Parquet `samples` table."""

from ._chunk import STATUS_CODE as STATUS_CODE
from ._chunk import ChunkJob as ChunkJob
from ._chunk import output_columns as output_columns
from ._engine import DEFAULT_LANES as DEFAULT_LANES
from ._engine import OUTPUTS as OUTPUTS
from ._engine import ChunkSolver as ChunkSolver
from ._engine import draw_samples as draw_samples
from ._engine import expected_flight_time as expected_flight_time
from ._engine import sample_keys as sample_keys
from ._engine import use_every_core as use_every_core
from ._failures import failure_causes as failure_causes
from ._run import run_footprint as run_footprint
from ._store import CorruptChunkError as CorruptChunkError
from ._store import config_hash as config_hash
from ._store import read_manifest as read_manifest
from ._store import read_samples as read_samples
