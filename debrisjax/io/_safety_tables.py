"""The CSV tables of a safety-area config, read into `debrisjax.safety` objects.

Nominal trajectory (`read_nominal_trajectory`): a header row naming the columns, each optionally
with its unit in brackets (no unit: SI), then one row per time, times strictly increasing:

    time [s], x [km], altitude [km], speed [m/s], flight_path_angle [deg]
    0, 0, 0, 0, 90
    1, 0, 0.0105, 21.1, 90

time: since lift-off; x: downrange distance from the launch point; altitude: above mean sea
level; speed: magnitude of the vehicle's velocity relative to the ground; flight_path_angle:
of that velocity above the horizontal (rad without a unit, or e.g. [deg]). Other columns are
ignored; '#' lines are comments.

Population strip (`read_population_strip`): a header naming the columns, units in brackets (no
unit: SI, people per m^2 for the density), then one row per cell, sorted, not overlapping:

    x_min [km], x_max [km], density [1/km^2]
    -2, 0, 150
    0, 5, 0

Gaps between cells and everything outside them have density 0 (sea, uninhabited land).
"""

import pathlib

from .._config_error import ConfigError
from ..safety import POPULATION_COLUMNS, TRAJECTORY_COLUMNS, NominalTrajectory, PopulationStrip
from ._unit_csv import read_columns


def read_nominal_trajectory(path, key: str = "launch.trajectory") -> NominalTrajectory:
    """The nominal trajectory in the CSV file at `path` (format above); `key` names the file
    in errors (`ConfigError`)."""
    columns = read_columns(pathlib.Path(path), TRAJECTORY_COLUMNS, key)
    try:
        return NominalTrajectory(**columns, source=str(path))
    except ValueError as exc:
        raise ConfigError(f"{key} = {str(path)!r}: {exc}", key=key) from None


def read_population_strip(path, key: str = "population.strip") -> PopulationStrip:
    """The population strip in the CSV file at `path` (format above); `key` names the file in
    errors (`ConfigError`)."""
    columns = read_columns(pathlib.Path(path), POPULATION_COLUMNS, key)
    try:
        return PopulationStrip(**columns, source=str(path))
    except ValueError as exc:
        raise ConfigError(f"{key} = {str(path)!r}: {exc}", key=key) from None
