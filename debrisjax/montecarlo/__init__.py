"""Monte Carlo runs of dispersed scenarios: reproducible draws and fixed-width vmapped solves."""

from ._engine import DEFAULT_LANES as DEFAULT_LANES
from ._engine import OUTPUTS as OUTPUTS
from ._engine import ChunkSolver as ChunkSolver
from ._engine import draw_samples as draw_samples
from ._engine import expected_flight_time as expected_flight_time
from ._engine import sample_keys as sample_keys
