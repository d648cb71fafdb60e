"""The safety-area Monte Carlo: every fragment class at every failure time.

Sample i of class c at failure time number f draws from the key

    fold_in(fold_in(fold_in(key(seed), f), stream(c)), i)

with stream(c) the CRC-32 of the class's name (`FragmentClass.stream`): a class's draws do not
depend on the other classes, their order or the sample count. From that key it draws its class
dispersion (as `Dispersion.sample`) and its breakup increment (`Breakup.sample`). Its release
state is the nominal vehicle state at the failure time plus the increment; the solves run in
fixed-width blocks of `lanes` fragments (`debrisjax.montecarlo.ChunkSolver`), so results do not
depend on `lanes` either. Each class runs with its own solver settings (the shared [simulation]
with the class's overrides; "auto" decided once per class by `debrisjax.scenario.fixed_solver`).
"""

import dataclasses

import equinox as eqx
import jax
import numpy as np

from .._status import Status
from ..montecarlo import ChunkSolver
from ..scenario import fixed_solver
from ._breakup import release_velocity
from ._catalog import RELEASE_KEYS

DRAW_BLOCK = 256
"""Samples per compiled draw: draws run in padded blocks of this width, so that no sample
count recompiles them and a sample's values cannot depend on how many are drawn with it."""


@dataclasses.dataclass(frozen=True, eq=False)
class SafetyRun:
    """Impacts of a run: `impacts[f][c]` holds, for failure time f and class c, columns (N,):
    sample_id, delta_v [m/s], delta_v_direction [rad], every dispersed and release key path
    (SI), and the `debrisjax.montecarlo.OUTPUTS` columns (impact_x [m], status, ...).
    `nominal` maps x, altitude, speed, flight_path_angle to (F,) SI values at the failure
    times; `classes` holds the class names and `solvers` the solver each ran with ("auto"
    decided)."""

    failure_times: np.ndarray
    nominal: dict
    classes: tuple[str, ...]
    solvers: tuple[str, ...]
    samples: int
    seed: int
    impacts: tuple

    def impact_x(self, f: int, c: int) -> np.ndarray:
        """Impact points [m] (n,) of the samples of class c at failure time f that reached the
        ground (status impact); the others are counted by `failures`."""
        columns = self.impacts[f][c]
        return columns["impact_x"][columns["status"] == Status.IMPACT]


def sample_keys(seed: int, failure_index: int, stream: int, sample_ids) -> jax.Array:
    """Keys (k,) of the module docstring for the given sample ids."""
    base = jax.random.fold_in(jax.random.fold_in(jax.random.key(seed), failure_index), stream)
    ids = np.asarray(sample_ids, dtype=np.uint32)
    return jax.vmap(jax.random.fold_in, in_axes=(None, 0))(base, ids)


@eqx.filter_jit
def _draw(dispersion, breakup, keys):
    def one(key):
        dv, direction = breakup.sample(key)
        return dispersion.sample(key), dv, direction

    return jax.vmap(one)(keys)


def draw_samples(fragment, seed: int, failure_index: int, ids: np.ndarray, draw=_draw):
    """`draw(dispersion, breakup, keys)` of the keys of samples `ids` of `fragment` at failure
    time number `failure_index`, in padded blocks of `DRAW_BLOCK`: by default (dispersed values
    {key path: (k,)}, delta_v (k,), direction (k,))."""
    padded = np.resize(ids, -(-len(ids) // DRAW_BLOCK) * DRAW_BLOCK)  # repeats ids to fill
    blocks = [
        draw(
            fragment.scenario.dispersion,
            fragment.breakup,
            sample_keys(seed, failure_index, fragment.stream, padded[start : start + DRAW_BLOCK]),
        )
        for start in range(0, len(padded), DRAW_BLOCK)
    ]
    return jax.tree.map(lambda *parts: np.concatenate(parts)[: len(ids)], *blocks)


def run_settings(config, samples, seed, lanes) -> tuple[int, int, int]:
    """(samples, seed, lanes) of a run: the arguments, or `config`'s where None; ValueError
    for fewer than 2 samples or a negative seed."""
    samples = config.samples if samples is None else int(samples)
    seed = config.seed if seed is None else int(seed)
    lanes = config.lanes if lanes is None else int(lanes)
    if samples < 2:
        raise ValueError(f"samples = {samples!r}: must be an integer >= 2")
    if seed < 0:
        raise ValueError(f"seed = {seed!r}: must be an integer >= 0")
    return samples, seed, lanes


def run_safety_area(config, *, samples=None, seed=None, lanes=None, progress=None):
    """Simulate `samples` (default `config.samples`) fragments of every class of
    `config.fragments` at every failure time; `seed` and `lanes` default to `config.seed` and
    `config.lanes`. `progress(n)` is called after each block of n solved fragments. Returns a
    `SafetyRun`."""
    samples, seed, lanes = run_settings(config, samples, seed, lanes)
    nominal = config.trajectory.state_at(config.failure_times)
    ids = np.arange(samples)
    impacts = [[None] * len(config.fragments) for _ in config.failure_times]
    solvers = tuple(fixed_solver(fragment.scenario) for fragment in config.fragments)
    for c, fragment in enumerate(config.fragments):
        scenario = dataclasses.replace(fragment.scenario, solver=solvers[c])
        solver = ChunkSolver(scenario, (*scenario.dispersion.names, *RELEASE_KEYS), lanes)
        for f in range(len(config.failure_times)):
            state = {key: float(values[f]) for key, values in nominal.items()}
            inputs = _inputs(fragment, state, *draw_samples(fragment, seed, f, ids))
            impacts[f][c] = {"sample_id": ids, **inputs, **solve_blocks(solver, inputs, progress)}
    return SafetyRun(
        failure_times=np.asarray(config.failure_times),
        nominal=nominal,
        classes=tuple(f.name for f in config.fragments),
        solvers=solvers,
        samples=samples,
        seed=seed,
        impacts=tuple(tuple(row) for row in impacts),
    )


def solve_blocks(solver, inputs: dict, progress=None) -> dict[str, np.ndarray]:
    """`solver`'s outputs {column: (k,)} for `inputs` {key path: (k,)}, solved in blocks of
    `solver.lanes`, `progress(n)` called after each block of n."""
    count = len(next(iter(inputs.values())))
    blocks = []
    for start in range(0, count, solver.lanes):
        block = {name: inputs[name][start : start + solver.lanes] for name in solver.names}
        blocks.append(solver(block))
        if progress is not None:
            progress(min(solver.lanes, count - start))
    return {k: np.concatenate([b[k] for b in blocks]) for k in blocks[0]}


def _inputs(fragment, state: dict, values: dict, dv, direction) -> dict[str, np.ndarray]:
    """Every input (k,) of samples of one class at one failure time, from their draws (the
    dispersed `values`, `dv` and `direction`, (k,) each) and the vehicle's `state` there
    ({x, altitude, speed, flight_path_angle}: SI): delta_v [m/s], delta_v_direction [rad],
    the dispersed keys and the release keys (SI)."""
    wind = values.get("wind.speed", float(np.asarray(fragment.scenario.wind(state["altitude"]))))
    speed, gamma = release_velocity(state["speed"], state["flight_path_angle"], dv, direction, wind)
    count = len(dv)
    return {
        "delta_v": dv,
        "delta_v_direction": direction,
        **values,
        "initial.x": np.full(count, state["x"]),
        "initial.altitude": np.full(count, state["altitude"]),
        "initial.speed": speed,
        "initial.flight_path_angle": gamma,
    }
