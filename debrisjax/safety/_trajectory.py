"""The nominal launch trajectory: the vehicle's planar state against time, interpolated to the
failure times (read from CSV by `debrisjax.io.read_nominal_trajectory`).
"""

import dataclasses

import numpy as np

TRAJECTORY_COLUMNS = {
    "time": "time",
    "x": "length",
    "altitude": "length",
    "speed": "speed",
    "flight_path_angle": "angle",
}
"""CSV column -> dimension (its SI unit is used when the header gives none)."""


@dataclasses.dataclass(frozen=True, eq=False)
class NominalTrajectory:
    """The vehicle's state at increasing times, each field (n,) with n >= 2: `time` [s],
    downrange `x` [m], `altitude` [m], ground-relative `speed` [m/s] and `flight_path_angle`
    [rad] above the horizontal. `source` says where it came from (a file or 'gravity_turn')."""

    time: np.ndarray
    x: np.ndarray
    altitude: np.ndarray
    speed: np.ndarray
    flight_path_angle: np.ndarray
    source: str = ""

    def __post_init__(self):
        for name in TRAJECTORY_COLUMNS:
            values = np.asarray(getattr(self, name), dtype=float)
            object.__setattr__(self, name, values)
            if values.ndim != 1 or values.shape != np.shape(self.time) or values.size < 2:
                raise ValueError(
                    f"trajectory.{name} has shape {values.shape}: every column must be 1-D with "
                    f"the shape of time {np.shape(self.time)} and at least 2 rows"
                )
            if not np.all(np.isfinite(values)):
                raise ValueError(f"trajectory.{name}: every value must be finite")
        if np.any(np.diff(self.time) <= 0.0):
            row = int(np.flatnonzero(np.diff(self.time) <= 0.0)[0]) + 1
            raise ValueError(
                f"trajectory.time[{row}] = {float(self.time[row])!r} s: times must be strictly "
                "increasing"
            )
        if np.any(self.speed < 0.0):
            row = int(np.flatnonzero(self.speed < 0.0)[0])
            raise ValueError(
                f"trajectory.speed[{row}] = {float(self.speed[row])!r} m/s: must be >= 0"
            )

    def state_at(self, times) -> dict[str, np.ndarray]:
        """{x, altitude, speed, flight_path_angle: (k,) SI} at `times` (k,) [s], linearly
        interpolated between rows. Raises ValueError for a time outside the table."""
        times = np.atleast_1d(np.asarray(times, dtype=float))
        outside = (times < self.time[0]) | (times > self.time[-1])
        if np.any(outside):
            raise ValueError(
                f"failure time {float(times[outside][0])!r} s is outside the nominal trajectory: "
                f"must be in [{self.time[0]:g}, {self.time[-1]:g}] s"
            )
        return {
            name: np.interp(times, self.time, getattr(self, name))
            for name in TRAJECTORY_COLUMNS
            if name != "time"
        }
