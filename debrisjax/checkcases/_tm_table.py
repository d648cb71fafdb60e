"""The TM's output columns (names and English units) from a 6-DOF trajectory, and the largest
deviations from a reference table."""

import numpy as np

from ..sixdof import SixDofTrajectory
from ._units import DEGREE, FOOT, POUND_FORCE, RANKINE, SLUG

_PER_FOOT = 1.0 / FOOT
_PSF = FOOT**2 / POUND_FORCE  # Pa -> lbf/ft^2
TM_COLUMNS: dict[str, tuple[str, float]] = {
    **{f"eiPosition_ft_{a}": (f"position_{a.lower()}", _PER_FOOT) for a in "XYZ"},
    **{f"eiVelocity_ft_s_{a}": (f"velocity_{a.lower()}", _PER_FOOT) for a in "XYZ"},
    "feVelocity_ft_s_X": ("velocity_north", _PER_FOOT),
    "feVelocity_ft_s_Y": ("velocity_east", _PER_FOOT),
    "feVelocity_ft_s_Z": ("velocity_down", _PER_FOOT),
    "altitudeMsl_ft": ("altitude", _PER_FOOT),
    "longitude_deg": ("longitude", 1.0 / DEGREE),
    "latitude_deg": ("latitude", 1.0 / DEGREE),
    "localGravity_ft_s2": ("local_gravity", _PER_FOOT),
    "eulerAngle_deg_Yaw": ("yaw", 1.0 / DEGREE),
    "eulerAngle_deg_Pitch": ("pitch", 1.0 / DEGREE),
    "eulerAngle_deg_Roll": ("roll", 1.0 / DEGREE),
    "bodyAngularRateWrtEi_deg_s_Roll": ("roll_rate", 1.0 / DEGREE),
    "bodyAngularRateWrtEi_deg_s_Pitch": ("pitch_rate", 1.0 / DEGREE),
    "bodyAngularRateWrtEi_deg_s_Yaw": ("yaw_rate", 1.0 / DEGREE),
    "speedOfSound_ft_s": ("speed_of_sound", _PER_FOOT),
    "airDensity_slug_ft3": ("density", FOOT**3 / SLUG),
    "ambientPressure_lbf_ft2": ("pressure", _PSF),
    "ambientTemperature_dgR": ("temperature", 1.0 / RANKINE),
    **{f"aero_bodyForce_lbf_{a}": (f"force_{a.lower()}", 1.0 / POUND_FORCE) for a in "XYZ"},
    **{
        f"aero_bodyMoment_ftlbf_{a}": (f"moment_{a.lower()}", 1.0 / (FOOT * POUND_FORCE))
        for a in "LMN"
    },
    "mach": ("mach", 1.0),
    "dynamicPressure_lbf_ft2": ("dynamic_pressure", _PSF),
}
"""TM column -> (our observable, factor from its SI unit to the TM's unit), in the TM's order
(after `time`)."""
ANGLE_COLUMNS = (
    "longitude_deg",
    "eulerAngle_deg_Yaw",
    "eulerAngle_deg_Pitch",
    "eulerAngle_deg_Roll",
)
"""Columns compared modulo 360 deg."""


def tm_table(trajectory: SixDofTrajectory) -> dict[str, np.ndarray]:
    """{TM column: values in the TM's units}, `time` [s] first."""
    columns = {name: np.asarray(v) for name, v in trajectory.columns.items()}
    table = {"time": np.asarray(trajectory.t)}
    for tm_name, (name, factor) in TM_COLUMNS.items():
        table[tm_name] = columns[name] * factor
    return table


def deviations(table: dict[str, np.ndarray], reference: dict[str, np.ndarray]) -> dict[str, dict]:
    """For every column of `reference` also in `table` (rows matched by time to 1e-9 s): the
    largest absolute deviation (angles modulo 360 deg) and that as a percentage of the
    largest |reference| value (the TM's measure; `None` where the reference is all zero)."""
    times, ref_times = np.asarray(table["time"]), np.asarray(reference["time"])
    rows = [int(np.argmin(np.abs(times - t))) for t in ref_times]
    if np.max(np.abs(times[rows] - ref_times)) > 1e-9:
        raise ValueError("the reference's output times are not the run's")
    result = {}
    for name, ref in reference.items():
        if name == "time" or name not in table:
            continue
        difference = table[name][rows] - ref
        if name in ANGLE_COLUMNS:
            difference = (difference + 180.0) % 360.0 - 180.0
        largest, scale = float(np.max(np.abs(difference))), float(np.max(np.abs(ref)))
        result[name] = {
            "max_abs_deviation": largest,
            "percent_of_max_reference": 100.0 * largest / scale if scale > 0 else None,
        }
    return result
