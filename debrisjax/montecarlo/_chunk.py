"""One chunk of a Monte Carlo run: a fixed range of sample ids, drawn, solved and labelled.

Chunk `c` of a run with chunk size `C` holds the samples `[c C, min((c + 1) C, N))`, so a run
split in any way (killed and resumed, spread over workers) computes every sample exactly once.
"""

import dataclasses

import numpy as np

from .._status import status_label
from ._engine import OUTPUTS, ChunkSolver, draw_samples, expected_flight_time, model_outputs
from ._failures import failure_causes

STATUS_CODE = "status_code"
"""Column of the integer `Status` code; `status` holds its label (e.g. "impact")."""
_solver_cache: dict = {}
"""This process's compiled solver: {(config hash, derived keys, lanes): ChunkSolver}, one."""


def output_columns(scenario=None) -> dict[str, str]:
    """Columns a chunk of `scenario` (default: a planar one) adds after its inputs, in order:
    {name: SI unit}."""
    out = {}
    outputs = OUTPUTS if scenario is None else model_outputs(scenario)
    for column, (unit, _) in outputs.items():
        out[column] = unit
        if column == "status":
            out[STATUS_CODE] = ""
    return {**out, "failure": ""}


@dataclasses.dataclass(frozen=True)
class ChunkJob:
    """Everything needed to compute any chunk of one run, picklable (a Dask task argument).

    `scenario`: the dispersed `Scenario`; `seed`; `samples` N; `chunk` size C; `lanes` per
    compiled block; `config_hash` identifies the scenario (the key of per-worker caches)."""

    scenario: object
    seed: int
    samples: int
    chunk: int
    lanes: int
    config_hash: str

    @property
    def count(self) -> int:
        """Number of chunks, ceil(N / C)."""
        return -(-self.samples // self.chunk)

    def ids(self, index: int) -> np.ndarray:
        """Sample ids of chunk `index`, shape (k,), k <= C."""
        return np.arange(index * self.chunk, min((index + 1) * self.chunk, self.samples))

    def solver(self) -> ChunkSolver:
        """The compiled solver of the scenario's dispersed parameters: made on the first call
        in this process, then reused while the scenario (config and derived keys) and lanes
        stay the same, by later runs and by the chunks a Dask worker is given."""
        key = (self.config_hash, tuple(sorted(self.scenario.derived)), self.lanes)
        if key not in _solver_cache:
            _solver_cache.clear()
            _solver_cache[key] = ChunkSolver(
                self.scenario, self.scenario.dispersion.names, self.lanes
            )
        return _solver_cache[key]

    def solve(self, index: int, solver: ChunkSolver) -> dict[str, np.ndarray]:
        """The columns of chunk `index` in sample-id order: sample_id, every dispersed input
        (SI), then `output_columns(scenario)`; each of shape (k,).

        The samples are solved in order of expected flight time, so that the fragments of one
        compiled block end at about the same time."""
        ids = self.ids(index)
        values = draw_samples(self.scenario.dispersion, self.seed, ids)
        order = np.argsort(expected_flight_time(self.scenario, values), kind="stable")
        solved = solver({name: column[order] for name, column in values.items()})
        outputs = {column: np.empty_like(v) for column, v in solved.items()}
        for column, v in solved.items():
            outputs[column][order] = v
        columns = {"sample_id": ids, **values}
        for column, v in outputs.items():
            if column == "status":
                columns[column] = np.array([status_label(code) for code in v])
                columns[STATUS_CODE] = v
            else:
                columns[column] = v
        columns["failure"] = failure_causes(self.scenario, values, outputs)
        return columns
