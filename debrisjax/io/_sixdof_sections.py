"""[site], [initial] and [wind] of a 6-DOF config -> the core objects and resolved tables, SI.

[initial] speed, flight_path_angle and heading keep their planar meaning: the AIR-RELATIVE
velocity at release (the wind at the release altitude is added to give the Earth-relative
`velocity_ned`); `velocity_ned = [n, e, d]` is the Earth-relative velocity itself.
"""

import math

import jax.numpy as jnp
import numpy as np

from .._config_error import ConfigError, core_errors
from ..sixdof import SixDofInitial, WindNED, euler_angles, rotation_matrix
from ._checked import checked, range_checked, vector
from ._schema import Reader
from ._unit_csv import read_columns
from ._units import DIMENSIONS, parse_quantity

SITE_KEYS = ("latitude", "longitude", "altitude", "heading", "azimuth")
INITIAL_SCALARS = {
    "x": "length",
    "altitude": "length",
    "speed": "speed",
    "flight_path_angle": "angle",
    "heading": "angle",
    "angle_of_attack": "angle",
    "pitch_rate": "angular_rate",
}
INITIAL_VECTORS = {
    "velocity_ned": ("speed", 3),
    "euler": ("angle", 3),
    "quaternion": ("dimensionless", 4),
    "rates": ("angular_rate", 3),
}
WIND_KEYS = ("north", "east", "down", "speed", "direction_from", "altitude", "file")
_AXES = ("north", "east", "down")


def read_sixdof_site(reader: Reader, data, earth_model: str) -> dict:
    """[site] -> latitude, longitude [rad], altitude [m] or None, heading [rad] (the azimuth
    of the downrange axis; `azimuth` is its planar spelling). Latitude and longitude are
    required over the WGS-84 Earth, default 0 over the flat one."""
    required = ("latitude", "longitude") if earth_model == "wgs84" else ()
    t = reader.table(
        data, "site", SITE_KEYS, required=required, context=f" ([earth] model '{earth_model}')"
    )
    if "heading" in t and "azimuth" in t:
        raise ConfigError(
            "site: give site.heading or site.azimuth (the same angle), not both", key="site.azimuth"
        )
    name = "azimuth" if "azimuth" in t else "heading"
    heading = reader.quantity(t, "site", name, "angle", 0.0)
    return {
        "latitude": checked(reader, t, "site", "latitude", "angle", 0.0),
        "longitude": checked(reader, t, "site", "longitude", "angle", 0.0),
        "altitude": checked(reader, t, "site", "altitude", "length", None),
        "heading": range_checked(f"site.{name}", heading, t.get(name), row="site.heading"),
    }


def read_sixdof_initial(reader: Reader, data, site: dict, wind: WindNED):
    """[initial] -> (`SixDofInitial` at the site, resolved table: altitude, velocity_ned,
    euler, rates)."""
    t = reader.table(data, "initial", (*INITIAL_SCALARS, *INITIAL_VECTORS), required=("altitude",))
    value = {
        key: checked(reader, t, "initial", key, dimension, None)
        for key, dimension in INITIAL_SCALARS.items()
    }
    value |= {
        key: vector(reader, t, "initial", key, dimension, length)
        for key, (dimension, length) in INITIAL_VECTORS.items()
    }
    if value["x"]:
        raise ConfigError(
            f"initial.x = {t['x']!r}: a 6-DOF release is at the site ([site] latitude, "
            "longitude); leave initial.x out (downrange is measured from the release)",
            key="initial.x",
        )
    air = np.asarray(wind(value["altitude"]), float)
    velocity_ned, gamma, heading = _release_velocity(t, value, site["heading"], air)
    euler = _attitude(t, value, gamma, heading)
    rates = _rates(t, value)
    with core_errors("initial"):
        initial = SixDofInitial(
            site["latitude"], site["longitude"], value["altitude"], velocity_ned, euler, rates,
            heading=site["heading"],
        )  # fmt: skip
    for key, unit in (("velocity_ned", "m/s"), ("euler", "rad"), ("rates", "rad/s")):
        reader.units[f"initial.{key}"] = unit
    resolved = {
        "altitude": value["altitude"],
        "velocity_ned": velocity_ned.tolist(),
        "euler": [float(angle) for angle in euler],
        "rates": rates.tolist(),
    }
    return initial, resolved


def _release_velocity(t: dict, value: dict, site_heading: float, air: np.ndarray):
    """(Earth-relative velocity_ned (3,) [m/s], air-relative flight-path angle [rad], heading
    [rad]) from velocity_ned, or from speed, flight_path_angle and heading (air-relative)."""
    polar = [key for key in ("speed", "flight_path_angle", "heading") if key in t]
    if value["velocity_ned"] is not None:
        if polar:
            raise ConfigError(
                f"initial.{polar[0]} and initial.velocity_ned are both given: give the "
                "velocity as velocity_ned or as speed and flight_path_angle (+ heading)",
                key=f"initial.{polar[0]}",
            )
        relative = value["velocity_ned"] - air
        horizontal = math.hypot(relative[0], relative[1])
        heading = math.atan2(relative[1], relative[0]) if horizontal > 0.0 else site_heading
        return value["velocity_ned"], math.atan2(-relative[2], horizontal), heading
    for key in ("speed", "flight_path_angle"):
        if key not in t:
            raise ConfigError(
                f"initial.{key} is missing: give speed and flight_path_angle (air-relative, "
                "+ heading), or velocity_ned = [north, east, down] (Earth-relative)",
                key=f"initial.{key}",
            )
    speed, gamma = value["speed"], value["flight_path_angle"]
    heading = site_heading if value["heading"] is None else value["heading"]
    direction = [math.cos(gamma) * math.cos(heading), math.cos(gamma) * math.sin(heading)]
    return speed * np.array([*direction, -math.sin(gamma)]) + air, gamma, heading


def _attitude(t: dict, value: dict, gamma: float, heading: float) -> np.ndarray:
    """(yaw, pitch, roll) [rad] of the body vs local NED: `euler`, from `quaternion`, or
    (heading, flight_path_angle + angle_of_attack, 0)."""
    given = [key for key in ("euler", "quaternion") if key in t]
    if len(given) == 2:
        raise ConfigError(
            "initial.euler and initial.quaternion are both given: give one attitude",
            key="initial.quaternion",
        )
    if given and "angle_of_attack" in t:
        raise ConfigError(
            f"initial.angle_of_attack and initial.{given[0]} are both given: angle_of_attack "
            "sets the default attitude (pitch = flight_path_angle + angle_of_attack) only",
            key="initial.angle_of_attack",
        )
    if "euler" in t:
        return value["euler"]
    if "quaternion" in t:
        q = value["quaternion"]
        norm = float(np.linalg.norm(q))
        if norm < 1e-6:
            raise ConfigError(
                f"initial.quaternion = {t['quaternion']!r}: norm {norm:.3g}, must be > 1e-06 "
                "(it is normalised)",
                key="initial.quaternion",
            )
        return np.asarray(euler_angles(rotation_matrix(jnp.asarray(q / norm))))
    alpha = value["angle_of_attack"] or 0.0
    return np.array([heading, gamma + alpha, 0.0])


def _rates(t: dict, value: dict) -> np.ndarray:
    """Body rates (p, q, r) vs inertial space [rad/s]: `rates`, else (0, pitch_rate, 0)."""
    if value["rates"] is not None:
        if "pitch_rate" in t:
            raise ConfigError(
                "initial.pitch_rate and initial.rates are both given: give rates = [p, q, r] "
                "or pitch_rate (then p = r = 0)",
                key="initial.pitch_rate",
            )
        return value["rates"]
    return np.array([0.0, value["pitch_rate"] or 0.0, 0.0])


def read_wind_ned(reader: Reader, data, heading: float) -> tuple[WindNED, dict]:
    """[wind] (default: still air) -> (`WindNED`, resolved table). One of: constant `north`,
    `east`, `down`; `speed` [+ `direction_from`, default: blowing along the downrange
    `heading`, as the planar wind]; a profile `altitude = [...]` with arrays `north`, `east`,
    `down` (each default zeros); `file` (CSV columns altitude, north, east, down, units in
    brackets)."""
    t = reader.table(data, "wind", WIND_KEYS)
    starts = {"file": ("file",), "profile": ("altitude",), "speed": ("speed", "direction_from")}
    forms = [form for form, keys in starts.items() if any(key in t for key in keys)]
    if "profile" not in forms and any(axis in t for axis in _AXES):
        forms.append("north/east/down")
    if len(forms) > 1:
        raise ConfigError(
            f"wind: give one form of wind ({' or '.join(forms)}), not several", key="wind"
        )
    if "file" in forms:
        path = reader.file(t, "wind", "file")
        dims = {"altitude": "length", **{axis: "speed" for axis in _AXES}}
        columns = read_columns(path, dims, "wind.file")
        return _profile(columns, "wind.file"), {"file": str(path)}
    if "profile" in forms:
        columns = _profile_arrays(reader, t)
        return _profile(columns, "wind"), {key: columns[key].tolist() for key in columns}
    if "speed" in forms:
        speed = checked(reader, t, "wind", "speed", "speed")
        source = checked(
            reader, t, "wind", "direction_from", "angle", (heading + math.pi) % (2 * math.pi)
        )
        ned = {"north": -speed * math.cos(source), "east": -speed * math.sin(source), "down": 0.0}
    else:
        ned = {axis: _constant(reader, t, axis) for axis in _AXES}
    for axis in _AXES:
        reader.units[f"wind.{axis}"] = "m/s"
    with core_errors("wind"):
        return WindNED.constant(**ned), ned


def _constant(reader: Reader, t: dict, axis: str) -> float:
    """wind.`axis` [m/s] (default 0), checked against the range of wind.speed."""
    value = reader.quantity(t, "wind", axis, "speed", 0.0)
    return range_checked(f"wind.{axis}", value, t.get(axis), row="wind.speed")


def _profile_arrays(reader: Reader, t: dict) -> dict[str, np.ndarray]:
    """The arrays of an inline profile (altitude [m]; north, east, down [m/s], default 0)."""
    raw = t["altitude"]
    if not isinstance(raw, list) or not raw:
        raise ConfigError(
            f"wind.altitude = {raw!r}: expected an array of altitudes", key="wind.altitude"
        )
    columns = {}
    for key in ("altitude", *_AXES):
        items = t.get(key, [0.0] * len(raw))
        if not isinstance(items, list) or len(items) != len(raw):
            raise ConfigError(
                f"wind.{key} = {items!r}: expected an array of {len(raw)} values (one per "
                "wind.altitude)",
                key=f"wind.{key}",
            )
        dimension = "length" if key == "altitude" else "speed"
        columns[key] = np.array(
            [parse_quantity(v, dimension, f"wind.{key}[{i}]") for i, v in enumerate(items)]
        )
        reader.units[f"wind.{key}"] = DIMENSIONS[dimension].si
    return columns


def _profile(columns: dict[str, np.ndarray], key: str) -> WindNED:
    """`WindNED` of profile columns, each checked against its wind.profile.* range and the
    altitudes strictly increasing."""
    for name, values in columns.items():
        label = f"wind.{name}" if key == "wind" else f"{key} column {name}"
        row = "wind.profile.altitude" if name == "altitude" else "wind.profile.speed"
        range_checked(label, values, row=row)
    steps = np.diff(columns["altitude"])
    if np.any(steps <= 0.0):
        raise ConfigError(
            f"{key}: the altitudes must increase strictly (row {int(np.argmax(steps <= 0.0)) + 2} "
            f"does not: {columns['altitude'][:6].tolist()}...)",
            key=key,
        )
    with core_errors(key):
        return WindNED(*(np.asarray(columns[name]) for name in ("altitude", *_AXES)))
