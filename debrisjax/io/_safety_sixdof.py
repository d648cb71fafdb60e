"""The 6-DOF part of a safety-area config ([simulation] model = "sixdof"):

    [site]        latitude, longitude, azimuth (required: the launch site and the azimuth of
                  the nominal trajectory's downrange x, clockwise from north), altitude (the
                  ground; default simulation.ground_altitude)
    [earth]       model = "wgs84" | "flat", as a 6-DOF scenario
    [wind]        6-DOF syntax (north/east/down, speed + direction_from, a profile or a file)
    [dispersion]  optional, like [dispersion], added to every class's [fragment.dispersion]
                  (e.g. "wind.speed_factor", "wind.rotation"); a key in both is an error
    [[fragment]]  body and aero in 6-DOF syntax; [fragment.initial] rates = [p, q, r] (default
                  0, dispersible as initial.roll_rate, pitch_rate, yaw_rate)

Each class's scenario is a `SixDofScenario` whose [initial] is a placeholder (the release at
the first failure time, level attitude): every sample's release state replaces it
(`debrisjax.safety.run_sixdof_safety_area`).
"""

import dataclasses

import numpy as np

from .._config_error import ConfigError
from ..footprint import LaunchSite
from ._fragment_catalog import SIXDOF_FRAGMENTS
from ._schema import Reader

SIXDOF_KEYS = ("site", "earth", "dispersion")
"""Top-level tables of 6-DOF safety configs only."""
SITE_KEYS = ("latitude", "longitude", "azimuth", "altitude")


def check_planar_tables(data: dict) -> None:
    """ConfigError for a 6-DOF-only table in a planar safety config."""
    for key in SIXDOF_KEYS:
        if key in data:
            raise ConfigError(
                f"{key}: [{key}] is read by 6-DOF safety configs only ([simulation] model = "
                "'sixdof'); a planar class disperses in its [fragment.dispersion]",
                key=key,
            )


def read_launch_site(reader: Reader, data) -> LaunchSite:
    """[site] -> `LaunchSite` [deg] (latitude, longitude, azimuth required)."""
    t = reader.table(data, "site", SITE_KEYS, required=("latitude", "longitude", "azimuth"))
    values = {k: np.degrees(reader.quantity(t, "site", k, "angle")) for k in SITE_KEYS[:3]}
    values["longitude"] = (values["longitude"] + 180.0) % 360.0 - 180.0
    try:
        return LaunchSite(**{k: float(v) for k, v in values.items()})
    except ValueError as exc:
        key = str(exc).split(" = ")[0]
        raise ConfigError(str(exc), key=key) from None


def sixdof_fragments(reader: Reader, data: dict, first: dict, read_fragments):
    """(classes, `LaunchSite`, resolved {site, earth}) of a 6-DOF safety config (the shared
    [dispersion] is resolved, in SI, in each class's dispersion);
    `first` is the nominal state at the first failure time (the placeholder release),
    `read_fragments(reader, data, placeholder, model, shared_keys)` reads the catalog."""
    if "site" not in data:
        raise ConfigError(
            "site is missing: a 6-DOF safety config needs [site] latitude, longitude, azimuth "
            "(the launch site and the azimuth of the trajectory's downrange x)",
            key="site",
        )
    site = read_launch_site(reader, data["site"])
    shared = data.get("dispersion")
    if shared is not None and not isinstance(shared, dict):
        raise ConfigError(f"dispersion = {shared!r}: expected a table", key="dispersion")
    speed, gamma = first["speed"], first["flight_path_angle"]
    placeholder = {
        "altitude": first["altitude"],
        "velocity_ned": [speed * np.cos(gamma), 0.0, -speed * np.sin(gamma)],
        "euler": [0.0, 0.0, 0.0],
    }
    model = dataclasses.replace(SIXDOF_FRAGMENTS, shared_dispersion=shared)
    fragments = read_fragments(reader, data, placeholder, model, ("site", "earth"))
    resolved = {
        "site": dataclasses.asdict(site),
        "earth": fragments[0].scenario.resolved["earth"],
    }
    return fragments, site, resolved
