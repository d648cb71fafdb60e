"""6-DOF configs (`[simulation] model = "sixdof"`) -> `SixDofScenario`.

    [site]        latitude, longitude (required over the WGS-84 Earth, default 0 over the flat
                  one), altitude (the ground's; default simulation.ground_altitude, else 0),
                  heading = 0 (azimuth of the downrange axis from north, clockwise; `azimuth`
                  is the planar spelling of the same key)
    [earth]       model = "wgs84" (default: J2 gravity, rotating) | "flat" (non-rotating, the
                  [simulation] gravity model)
    [initial]     altitude (geodetic altitude of the release); the velocity: speed and
                  flight_path_angle (+ heading, default site.heading), AIR-relative as in the
                  planar model, or velocity_ned = [n, e, d] (Earth-relative); the attitude:
                  euler = [yaw, pitch, roll] or quaternion = [w, x, y, z] (body vs local NED),
                  default (heading, flight_path_angle + angle_of_attack, 0); body rates
                  rates = [p, q, r] vs inertial space, default (0, pitch_rate, 0); x: only 0
                  (the release is above the site; downrange is measured from it)
    [body]        mass, length, radius, reference_area (default pi r^2), inertia tensor or
                  Ixx ... Iyz (`debrisjax.io._sixdof_body`), span and chord (default length)
    [body.aero]   a planar model (full_circle | linear | table, + Clp) -> AxisymmetricAero
                  (chord: the reference length of all its moments, CM_alpha = -CL_alpha d / c);
                  "constant" (CD, CY, CL, Cl, Cm, Cn, Clp, Clr, Cmq, Cnp, Cnr) -> ConstantAero;
                  "daveml" (file) -> DaveMLAero (with `debrisjax.io.load_daveml`)
    [atmosphere]  as for planar
    [wind]        one of: constant north, east, down [m/s]; speed (+ direction_from, the
                  azimuth the wind blows from; default: blowing along the heading, as the
                  planar wind); a profile altitude = [...] with arrays north, east, down
                  (default zeros); file (CSV: altitude, north, east, down, units in brackets)
    [simulation]  model = "sixdof", solver, rtol, atol, max_time, output_step, max_steps;
                  gravity (flat Earth only), ground_altitude (= site.altitude)

    [dispersion]  as for planar configs, over the keys of `debrisjax.scenario.sixdof_parameters`
                  (e.g. initial.velocity_east, initial.yaw, wind.speed_factor, wind.rotation)

[calibration] and [[body]] batches are planar-only.
"""

import dataclasses

from .._config_error import ConfigError, core_errors
from ..scenario import GRAVITY_MODELS, SIXDOF_PARAMETER_UNITS, SixDofScenario
from ..sixdof import FlatEarth, SixDofEnvironment, WGS84Earth
from ._dispersion import read_dispersion
from ._schema import Reader
from ._sections import check_altitudes, read_atmosphere, with_preset
from ._sixdof_body import read_rigid_body
from ._sixdof_sections import read_sixdof_initial, read_sixdof_site, read_wind_ned

SIXDOF_TOP_KEYS = (
    "name",
    "body",
    "initial",
    "atmosphere",
    "wind",
    "simulation",
    "site",
    "earth",
    "dispersion",
)
EARTH_MODELS = ("wgs84", "flat")
_PLANAR_ONLY = {"calibration": "[calibration]"}
_INERTIA_GIVEN = ("inertia", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")


_SETTINGS = ("solver", "rtol", "atol", "max_time", "output_step", "max_steps")
"""The [simulation] keys that are fields of `SixDofScenario`."""


def sixdof_scenario(reader: Reader, data: dict, sim: dict, default_name: str) -> SixDofScenario:
    """The `SixDofScenario` of a parsed 6-DOF config whose [simulation] table `sim` is read
    (`read_simulation`)."""
    _check_top_level(reader, data)
    earth_table = reader.table(data.get("earth", {}), "earth", ("model",))
    earth_model = reader.choice(earth_table, "earth", "model", EARTH_MODELS, "wgs84")
    site = read_sixdof_site(reader, data.get("site", {}), earth_model)
    site["altitude"] = _ground_altitude(data["simulation"], sim, site["altitude"])
    for key in site:
        reader.units[f"site.{key}"] = "m" if key == "altitude" else "rad"
    sim = _simulation(data["simulation"], sim, earth_model, site["altitude"])
    atmosphere, atmosphere_resolved = read_atmosphere(reader, data.get("atmosphere", {}))
    wind, wind_resolved = read_wind_ned(reader, data.get("wind", {}), site["heading"])
    body, body_resolved = read_rigid_body(reader, data["body"])
    initial, initial_resolved = read_sixdof_initial(reader, data["initial"], site, wind)
    with core_errors("simulation"):
        earth = _earth(earth_model, sim, site)
        environment = SixDofEnvironment(earth, atmosphere, wind, site["altitude"])
    check_altitudes(atmosphere, initial_resolved["altitude"], site["altitude"], environment)
    named = "name" in data["body"] or "preset" in data["body"]
    name = reader.string(data, "", "name", body_resolved["name"] if named else default_name)
    resolved = {
        "name": name,
        "site": site,
        "earth": {"model": earth_model},
        "body": body_resolved,
        "initial": initial_resolved,
        "atmosphere": atmosphere_resolved,
        "wind": wind_resolved,
        "simulation": sim,
    }
    body_table = with_preset(data["body"]) if "preset" in data["body"] else data["body"]
    scenario = SixDofScenario(
        name=name,
        body=body,
        initial=initial,
        environment=environment,
        **{key: sim[key] for key in _SETTINGS},
        resolved=resolved,
        units={**reader.units, **SIXDOF_PARAMETER_UNITS},
        site=site,
        derived=frozenset() if set(_INERTIA_GIVEN) & set(body_table) else {"body.inertia"},
    )
    if "dispersion" not in data:
        return scenario
    dispersion, resolved["dispersion"] = read_dispersion(scenario, data["dispersion"])
    return dataclasses.replace(scenario, dispersion=dispersion)


def _check_top_level(reader: Reader, data: dict) -> None:
    """The top-level tables of a 6-DOF config: known, body and initial given, no planar-only
    table, one [body]."""
    for key, table in _PLANAR_ONLY.items():
        if key in data:
            raise ConfigError(
                f"{key}: {table} is not supported for simulation.model = 'sixdof' (planar "
                "models only)",
                key=key,
            )
    reader.table(data, "", SIXDOF_TOP_KEYS, required=("body", "initial"), context=" for sixdof")
    if isinstance(data["body"], list):
        raise ConfigError(
            "body: [[body]] batches are not supported for simulation.model = 'sixdof'; give one "
            "[body] table",
            key="body",
        )


def _ground_altitude(table: dict, sim: dict, site_altitude) -> float:
    """The ground altitude [m]: site.altitude, else simulation.ground_altitude (both given:
    they must agree)."""
    if site_altitude is None:
        return sim["ground_altitude"]
    if "ground_altitude" in table and sim["ground_altitude"] != site_altitude:
        raise ConfigError(
            f"site.altitude = {site_altitude!r} m and simulation.ground_altitude = "
            f"{sim['ground_altitude']!r} m differ: for sixdof the ground is at the site's "
            "altitude; give one of them",
            key="site.altitude",
        )
    return site_altitude


def _simulation(table: dict, sim: dict, earth_model: str, ground: float) -> dict:
    """The resolved [simulation] of a 6-DOF config: a named solver, gravity only over the flat
    Earth, the ground at the site's altitude."""
    if sim["solver"] == "auto":
        raise ConfigError(
            "simulation.solver = 'auto': the automatic choice is for the planar models; "
            "name a solver for sixdof (e.g. 'tsit5')",
            key="simulation.solver",
        )
    if earth_model == "wgs84" and "gravity" in table:
        raise ConfigError(
            f"simulation.gravity = {table['gravity']!r}: only for [earth] model = 'flat' "
            "(the WGS-84 Earth has its own J2 gravity)",
            key="simulation.gravity",
        )
    kept = {key: value for key, value in sim.items() if key != "gravity" or earth_model == "flat"}
    return {**kept, "ground_altitude": ground}


def _earth(model: str, sim: dict, site: dict):
    """The Earth of [earth] `model`: WGS-84, or flat with the [simulation] gravity model."""
    if model == "wgs84":
        return WGS84Earth()
    gravity = GRAVITY_MODELS[sim["gravity"]]()
    return FlatEarth(gravity=gravity, latitude=site["latitude"], longitude=site["longitude"])
