"""The 6-DOF safety-area Monte Carlo: every fragment class at every failure time, released in
3-D (docs/safety_area.md, "2-D safety areas").

Keys as the planar run (`sample_keys`: fold_in(fold_in(fold_in(key(seed), f), stream(c)), i)).
Sample i of class c at failure f draws its class dispersion (which holds the config's shared
[dispersion], e.g. wind.speed_factor, wind.rotation) and its release draws
(`_release_3d.release_draws`: breakup increment isotropic in 3-D, attitude uniform on SO(3)).
It is released at the nominal trajectory point: downrange x along the launch azimuth from the
site (Vincenty's direct formula), at the nominal altitude, with the nominal ground velocity
along the geodesic's forward azimuth there plus the increment. Its body rates come from the
class (dispersion or [fragment.initial]; default 0). The solves run in blocks of `lanes`
(`montecarlo.ChunkSolver` of the class's `SixDofScenario`): results do not depend on it.
"""

import dataclasses

import equinox as eqx
import jax
import numpy as np

from .._status import Status
from ..footprint import LaunchSite, geodetic_to_local, vincenty_direct
from ..montecarlo import ChunkSolver
from ._release_3d import release_draws, release_velocity_ned
from ._run import draw_samples, run_settings, solve_blocks

SIXDOF_RELEASE_KEYS = (
    "site.latitude", "site.longitude", "initial.altitude", "initial.velocity_north",
    "initial.velocity_east", "initial.velocity_down", "initial.yaw", "initial.pitch",
    "initial.roll",
)  # fmt: skip
"""Set per fragment from the nominal trajectory and the release draws: not dispersible."""


@dataclasses.dataclass(frozen=True, eq=False)
class SixDofSafetyRun:
    """Impacts of a 6-DOF run: `impacts[f][c]` holds, for failure time f and class c, columns
    (N,): sample_id, delta_v [m/s], delta_v_north/_east/_down (unit direction), the dispersed
    and release key paths (SI), the `montecarlo.SIXDOF_OUTPUTS` columns, and impact_x,
    impact_y [m] (local frame of `site`; NaN where the fragment did not land). `nominal` maps
    x, altitude, speed, flight_path_angle (SI) and latitude, longitude, azimuth [deg] of the
    release point to (F,) values."""

    failure_times: np.ndarray
    nominal: dict
    classes: tuple[str, ...]
    samples: int
    seed: int
    site: LaunchSite
    impacts: tuple

    def _landed(self, f: int, c: int) -> dict:
        columns = self.impacts[f][c]
        return {k: v[columns["status"] == Status.IMPACT] for k, v in columns.items()}

    def impact_local(self, f: int, c: int) -> tuple[np.ndarray, np.ndarray]:
        """x, y [m] (n,) of the samples of class c at failure f that reached the ground."""
        landed = self._landed(f, c)
        return landed["impact_x"], landed["impact_y"]

    def impact_geodetic(self, f: int, c: int) -> tuple[np.ndarray, np.ndarray]:
        """Latitude, longitude [deg] (n,) of the samples that reached the ground."""
        landed = self._landed(f, c)
        return np.degrees(landed["impact_latitude"]), np.degrees(landed["impact_longitude"])


def nominal_release(site, trajectory, times) -> dict[str, np.ndarray]:
    """The nominal state at `times` (F,) [s]: `trajectory.state_at` plus the release point's
    latitude, longitude and the geodesic's forward azimuth there [deg]."""
    state = trajectory.state_at(times)
    latitude, longitude, azimuth = vincenty_direct(
        site.latitude, site.longitude, site.azimuth, state["x"]
    )
    return {**state, "latitude": latitude, "longitude": longitude, "azimuth": azimuth}


@eqx.filter_jit
def _draw(dispersion, breakup, keys):
    return jax.vmap(lambda key: (dispersion.sample(key), release_draws(breakup, key)))(keys)


def run_sixdof_safety_area(config, *, samples=None, seed=None, lanes=None, progress=None):
    """`run_safety_area` for a 6-DOF `config` (`config.model == "sixdof"`, `config.site` a
    `footprint.LaunchSite`); returns a `SixDofSafetyRun`."""
    samples, seed, lanes = run_settings(config, samples, seed, lanes)
    nominal = nominal_release(config.site, config.trajectory, config.failure_times)
    ids = np.arange(samples)
    impacts = [[None] * len(config.fragments) for _ in config.failure_times]
    for c, fragment in enumerate(config.fragments):
        names = (*fragment.scenario.dispersion.names, *SIXDOF_RELEASE_KEYS)
        solver = ChunkSolver(fragment.scenario, names, lanes)
        for f in range(len(config.failure_times)):
            state = {key: float(values[f]) for key, values in nominal.items()}
            values, draws = draw_samples(fragment, seed, f, ids, draw=_draw)
            inputs = _inputs(state, values, draws)
            outputs = solve_blocks(solver, inputs, progress)
            x, y = _local(config.site, outputs)
            impacts[f][c] = {"sample_id": ids, **inputs, **outputs, "impact_x": x, "impact_y": y}
    return SixDofSafetyRun(
        failure_times=np.asarray(config.failure_times),
        nominal=nominal,
        classes=tuple(f.name for f in config.fragments),
        samples=samples,
        seed=seed,
        site=config.site,
        impacts=tuple(tuple(row) for row in impacts),
    )


def _inputs(state: dict, values: dict, draws: dict) -> dict[str, np.ndarray]:
    """Every input (k,) of one class at one failure time: delta_v and its direction, the
    dispersed `values` and the `SIXDOF_RELEASE_KEYS` (SI) from the nominal `state`."""
    count = len(draws["delta_v"])
    velocity = release_velocity_ned(
        state["speed"],
        state["flight_path_angle"],
        np.radians(state["azimuth"]),
        draws["delta_v"],
        draws["direction"],
    )
    full = lambda value: np.full(count, value)  # noqa: E731
    return {
        "delta_v": np.asarray(draws["delta_v"]),
        **{f"delta_v_{axis}": np.asarray(draws["direction"])[:, i]
           for i, axis in enumerate(("north", "east", "down"))},
        **{k: np.asarray(v) for k, v in values.items()},
        "site.latitude": full(np.radians(state["latitude"])),
        "site.longitude": full(np.radians(state["longitude"])),
        "initial.altitude": full(state["altitude"]),
        "initial.velocity_north": velocity[:, 0],
        "initial.velocity_east": velocity[:, 1],
        "initial.velocity_down": velocity[:, 2],
        **{f"initial.{name}": np.asarray(draws["euler"])[:, i]
           for i, name in enumerate(("yaw", "pitch", "roll"))},
    }  # fmt: skip


def _local(site, outputs: dict) -> tuple[np.ndarray, np.ndarray]:
    """Local x, y [m] of the impacts (NaN where the fragment did not land)."""
    landed = outputs["status"] == Status.IMPACT
    x, y = np.full(landed.shape, np.nan), np.full(landed.shape, np.nan)
    if np.any(landed):
        latitude = np.degrees(outputs["impact_latitude"][landed])
        longitude = np.degrees(outputs["impact_longitude"][landed])
        x[landed], y[landed] = geodetic_to_local(site, latitude, longitude)
    return x, y
