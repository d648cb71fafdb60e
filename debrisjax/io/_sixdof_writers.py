"""Result files of a 6-DOF fall: `summary.json` (the impact, SI units and degrees, and the
resolved config) and `trajectory.csv` (the `debrisjax.sixdof.OBSERVABLES`, SI)."""

import pathlib
import typing

import numpy as np

from .._status import status_label
from ._writers import write_columns_csv, write_json

if typing.TYPE_CHECKING:  # the 6-DOF core is imported on first use: planar runs start faster
    from ..sixdof import SixDofFlight, SixDofTrajectory


def trajectory_columns() -> dict[str, str]:
    """The columns of a 6-DOF trajectory.csv and their SI units: time, then
    `debrisjax.sixdof.OBSERVABLES`."""
    from ..sixdof import OBSERVABLES

    return {"t": "s", **{name: unit for name, (unit, _) in OBSERVABLES.items()}}


def sixdof_columns(trajectory: "SixDofTrajectory") -> dict[str, np.ndarray]:
    """The rows of one unbatched trajectory up to and with the impact: `t` and every
    observable (`SixDofTrajectory.rows`)."""
    return trajectory.rows()


def sixdof_summary_dict(flight: "SixDofFlight", scenario) -> dict:
    """The content of a 6-DOF `summary.json`: the impact (each key names its unit), the
    solver's step count, `debrisjax_version` and `config` (the resolved config)."""
    from .. import __version__

    impact = flight.impact
    value = lambda field: float(np.asarray(getattr(impact, field)))  # noqa: E731
    vector = lambda field: np.asarray(getattr(impact, field), float).tolist()  # noqa: E731
    return {
        "name": scenario.name,
        "model": scenario.model,
        "status": status_label(impact.status),
        "impact_time_s": value("time"),
        "impact_latitude_deg": float(np.degrees(value("latitude"))),
        "impact_longitude_deg": float(np.degrees(value("longitude"))),
        "impact_altitude_m": value("altitude"),
        "impact_downrange_m": value("downrange"),
        "impact_crossrange_m": value("crossrange"),
        "impact_speed_mps": value("speed"),
        "impact_airspeed_mps": value("airspeed"),
        "impact_velocity_ned_mps": vector("velocity_ned"),
        "impact_euler_deg": np.degrees(vector("euler")).tolist(),
        "impact_rates_deg_per_s": np.degrees(vector("rates")).tolist(),
        "impact_kinetic_energy_j": value("kinetic_energy"),
        "solver_steps": int(np.asarray(impact.num_steps)),
        "debrisjax_version": __version__,
        "config": scenario.resolved,
    }


def write_sixdof_results(out_dir, flight: "SixDofFlight", scenario) -> list[pathlib.Path]:
    """Write `summary.json` and `trajectory.csv` of one 6-DOF fall into `out_dir`."""
    out_dir = pathlib.Path(out_dir)
    return [
        write_json(out_dir / "summary.json", sixdof_summary_dict(flight, scenario)),
        write_columns_csv(
            out_dir / "trajectory.csv", sixdof_columns(flight.trajectory), trajectory_columns()
        ),
    ]
