"""The compute core of Monte Carlo runs: per-sample draws and fixed-width vmapped solves.

Reproducibility: sample `i` of seed `s` draws its parameters from `fold_in(key(s), i)`, and
every solve runs in blocks of exactly `lanes` fragments (padded with copies of a real
sample, whose results are dropped), so one compiled program serves every chunk and a
sample's result does not depend on the chunk size, the run split or the worker count.
"""

import os

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .._constants import G0
from ..scenario import SIXDOF_MODEL, build_case, fixed_solver, simulate_case

OUTPUTS = {
    "impact_time": ("s", lambda i: i.time),
    "impact_x": ("m", lambda i: i.x),
    "impact_speed": ("m/s", lambda i: i.speed),
    "impact_airspeed": ("m/s", lambda i: i.airspeed),
    "impact_flight_path_angle": ("rad", lambda i: i.flight_path_angle),
    "impact_pitch_angle": ("rad", lambda i: i.pitch_angle),
    "impact_kinetic_energy": ("J", lambda i: i.kinetic_energy),
    "apogee": ("m", lambda i: i.apogee),
    "alpha_change": ("rad", lambda i: i.alpha_change),
    "full_rotations": ("", lambda i: i.full_rotations),
    "status": ("", lambda i: i.status),
    "validity": ("", lambda i: i.validity),
    "num_steps": ("", lambda i: i.num_steps),
}
"""Output column -> (SI unit, field of `debrisjax.Impact`)."""
SIXDOF_OUTPUTS = {
    "impact_time": ("s", lambda i: i.time),
    "impact_latitude": ("rad", lambda i: i.latitude),
    "impact_longitude": ("rad", lambda i: i.longitude),
    "impact_downrange": ("m", lambda i: i.downrange),
    "impact_crossrange": ("m", lambda i: i.crossrange),
    "impact_speed": ("m/s", lambda i: i.speed),
    "impact_airspeed": ("m/s", lambda i: i.airspeed),
    "impact_kinetic_energy": ("J", lambda i: i.kinetic_energy),
    "impact_rotational_energy": ("J", lambda i: i.rotational_energy),
    "status": ("", lambda i: i.status),
    "validity": ("", lambda i: i.invalid_input),
    "num_steps": ("", lambda i: i.num_steps),
}
"""Output column -> (SI unit, field of `debrisjax.sixdof.SixDofImpact`) of 6-DOF runs:
geodetic latitude and longitude of the impact, the simulator's tangent-plane downrange and
cross-range (positive to the right of the heading) from the release point."""


def model_outputs(scenario) -> dict:
    """The output columns of `scenario`'s model: `SIXDOF_OUTPUTS` or `OUTPUTS`."""
    return SIXDOF_OUTPUTS if scenario.model == SIXDOF_MODEL else OUTPUTS


DEFAULT_LANES = 256
"""Fragments per compiled vmapped solve."""

DRAW_BLOCK = 256
"""Samples per compiled draw: every draw runs in blocks of this width, so no sample count
recompiles it and a sample's values do not depend on how many are drawn with it."""


def sample_keys(seed: int, sample_ids) -> jax.Array:
    """The PRNG key of each sample: `fold_in(key(seed), sample_id)`, shape (k,)."""
    ids = jnp.asarray(np.asarray(sample_ids, dtype=np.uint32))
    return jax.vmap(jax.random.fold_in, in_axes=(None, 0))(jax.random.key(seed), ids)


@eqx.filter_jit
def _draw(dispersion, keys):
    return jax.vmap(dispersion.sample)(keys)


def draw_samples(dispersion, seed: int, sample_ids) -> dict[str, np.ndarray]:
    """Every dispersed parameter of the given samples: {key path: (k,) SI values}."""
    ids = np.asarray(sample_ids, dtype=np.int64).reshape(-1)
    count = len(ids)
    if dispersion.empty() or count == 0:
        return {name: np.zeros(0) for name in dispersion.names}
    padded = np.resize(ids, -(-count // DRAW_BLOCK) * DRAW_BLOCK)  # repeats ids to fill
    blocks = [
        _draw(dispersion, sample_keys(seed, padded[start : start + DRAW_BLOCK]))
        for start in range(0, len(padded), DRAW_BLOCK)
    ]
    return {
        name: np.concatenate([np.asarray(b[name]) for b in blocks])[:count]
        for name in dispersion.names
    }


def expected_flight_time(scenario, values: dict[str, np.ndarray]) -> np.ndarray:
    """A cheap estimate of each sample's fall time [s], shape (k,), to group similar samples
    (NaN for a non-physical draw).

    Climb V sin(gamma) / g, then a fall at the terminal speed at mid-height, with the drag
    coefficient averaged over the full circle of angle of attack (a tumbling body)."""
    if scenario.model == SIXDOF_MODEL:
        return _sixdof_flight_time(scenario, values)
    count = len(next(iter(values.values()))) if values else 1
    p = scenario.parameters()
    g = lambda key: np.broadcast_to(np.asarray(values.get(key, p[key]), float), (count,))  # noqa: E731
    nominal = build_case(scenario)
    alphas = jnp.linspace(0.0, 2.0 * np.pi, 16, endpoint=False)
    c_d = float(jnp.mean(nominal.body.aero.coefficients(alphas)[1]))
    if "body.aero.CD0" in values:
        c_d = c_d * g("body.aero.CD0") / max(p["body.aero.CD0"], 1e-12)
    area = (
        g("body.radius") ** 2 * np.pi
        if "body.reference_area" in scenario.derived
        else g("body.reference_area")
    )
    speed, gamma = g("initial.speed"), g("initial.flight_path_angle")
    climb = np.maximum(speed * np.sin(gamma), 0.0) / G0
    top = g("initial.altitude") + 0.5 * np.maximum(speed * np.sin(gamma), 0.0) ** 2 / G0
    height = np.maximum(top - g("simulation.ground_altitude"), 1.0)
    rho = np.asarray(nominal.environment.atmosphere.density(0.5 * height))
    with np.errstate(invalid="ignore"):  # a non-physical draw (mass < 0) gets NaN
        terminal = np.sqrt(2.0 * g("body.mass") * G0 / np.maximum(rho * area * c_d, 1e-12))
    return climb + height / np.maximum(terminal, 1e-3)


def _sixdof_flight_time(scenario, values: dict[str, np.ndarray]) -> np.ndarray:
    """`expected_flight_time` of a 6-DOF scenario: the climb at the release's vertical speed,
    then the fall at the terminal speed at mid-height, with the body's C_D (1 if the aero
    model has no constant C_D)."""
    count = len(next(iter(values.values()))) if values else 1
    p = scenario.parameters()
    g = lambda key: np.broadcast_to(np.asarray(values.get(key, p[key]), float), (count,))  # noqa: E731
    c_d = g("body.aero.CD") if "body.aero.CD" in p else np.ones(count)
    up = np.maximum(-g("initial.velocity_down"), 0.0)
    ground = scenario.environment.ground_altitude
    height = np.maximum(g("initial.altitude") + 0.5 * up**2 / G0 - ground, 1.0)
    rho = np.asarray(scenario.environment.atmosphere.density(ground + 0.5 * height))
    with np.errstate(invalid="ignore"):  # a non-physical draw (mass < 0) gets NaN
        drag = np.maximum(rho * g("body.reference_area") * np.abs(c_d), 1e-12)
        terminal = np.sqrt(2.0 * g("body.mass") * G0 / drag)
    return up / G0 + height / np.maximum(terminal, 1e-3)


class ChunkSolver:
    """Solves batches of samples of one scenario in compiled blocks of `lanes` fragments.

    `solver(values)` takes {key path: (k,) SI values} for any k and returns {output column:
    (k,)} (see `OUTPUTS`). The program is compiled on the first call (or loaded from JAX's
    persistent cache) and reused for every later call. Blocks are dealt round-robin to the
    host `devices` (default: every local device; see `use_every_core`) and run concurrently;
    every block is the same program of width `lanes`, so the results do not depend on the
    number of devices. `outputs` ({column: (unit, field of the `Impact`)}, default
    `model_outputs(scenario)`) chooses the columns. Works for a `Scenario` and a
    `SixDofScenario`."""

    def __init__(
        self,
        scenario,
        names: tuple[str, ...],
        lanes: int = DEFAULT_LANES,
        devices=None,
        outputs: dict | None = None,
    ):
        if lanes < 1:
            raise ValueError(f"lanes = {lanes!r}: must be an integer >= 1")
        self.scenario, self.names, self.lanes = scenario, tuple(names), int(lanes)
        self.devices = tuple(jax.local_devices() if devices is None else devices)
        self.outputs = dict(model_outputs(scenario) if outputs is None else outputs)
        solver = fixed_solver(scenario)

        def one(values):
            impact = simulate_case(scenario, build_case(scenario, values), solver=solver).impact
            return {column: field(impact) for column, (_, field) in self.outputs.items()}

        self._block = jax.jit(jax.vmap(one))

    def __call__(self, values: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        count = len(next(iter(values.values()))) if values else 0
        if not self.names:
            raise ValueError("ChunkSolver needs at least one dispersed parameter")
        blocks = []
        for number, start in enumerate(range(0, count, self.lanes)):
            stop = min(start + self.lanes, count)
            padded = {
                name: np.concatenate(
                    [
                        values[name][start:stop],
                        np.repeat(values[name][start], self.lanes - stop + start),
                    ]
                )
                for name in self.names
            }
            device = self.devices[number % len(self.devices)]
            # dispatched asynchronously: the devices run concurrently while the next is prepared
            blocks.append((stop - start, self._block(jax.device_put(padded, device))))
        if not blocks:
            return {column: np.zeros(0) for column in self.outputs}
        return {
            column: np.concatenate([np.asarray(out[column])[:size] for size, out in blocks])
            for column in self.outputs
        }


def use_every_core() -> None:
    """Ask XLA for one host device per CPU core, so that `ChunkSolver` runs blocks on every
    core. Effective only before JAX's first computation (later it changes nothing) and only
    if XLA_FLAGS does not already set a device count."""
    flags = os.environ.get("XLA_FLAGS", "")
    if "xla_force_host_platform_device_count" not in flags:
        count = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
        os.environ["XLA_FLAGS"] = f"{flags} --xla_force_host_platform_device_count={count}".strip()
