"""Scenarios from TOML config files: every value checked, units converted to SI, defaults filled.

Schema (a plain number is SI; a string carries units, e.g. "10 km", "30 deg"):

    name                      optional; default body.name, else the file's stem
    [body]        preset (a name of `debrisjax presets`: its keys, overridden by those given),
                  name, mass, length, radius, reference_area (default pi r^2), inertia (default
                  solid cylinder), cp_cm_distance d [m] (default 0)
    [[body]]      instead of [body]: a batch, one array element per body (each like [body], its
                  aero as [body.aero] after it, names distinct) sharing the other tables
    [body.aero]   model = "full_circle" (CD0, CL_alpha, CW, CM_alpha, CMq = 0)
                        | "linear" (CD0, CL_alpha, CM_alpha, CMq = 0)
                        | "table" (table: CSV path relative to the config's folder, covering
                          0-360 deg; symmetry = "none" | "mirror": 0-180 deg of an axisymmetric
                          body, CL and CM odd, CD even; CMq = 0)
                        | "constant" (CD)
                  CL_alpha, CM_alpha per radian (or with units: "0.035 /deg"); CM_alpha may be
                  left out when body.cp_cm_distance is given: CM_alpha = -CL_alpha d / l
    [initial]     x = 0, altitude, speed, flight_path_angle, angle_of_attack, pitch_rate = 0
    [atmosphere]  model = "ussa76" (default) | "constant" (density)
                        | "exponential" (density at z = 0, scale_height);
                  density_scale = 1 multiplies the model's density (all models)
    [wind]        speed (constant, default 0) or profile (CSV: altitude [m], speed [m/s])
    [simulation]  model = "planar" | "freefall" | "freefall_third_order" (branch = "physical"
                  | "plus" | "minus", third order only) | "sixdof" (a `SixDofScenario`; its
                  keys, [earth] among them: `debrisjax.io._sixdof_config`), solver = "tsit5",
                  rtol = 1e-8, atol = 1e-8, max_time = "1 h", output_step = "0.1 s",
                  gravity = "constant" | "inverse_square", ground_altitude = 0,
                  max_steps = 65536
    [site]        latitude, longitude, azimuth = 0 (of the downrange axis, from north,
                  clockwise): places impact points on the WGS84 ellipsoid
    [dispersion]  a distribution for any key of `Scenario.parameters()`: see
                  `debrisjax.io._dispersion`
    [calibration] file (a calibration.json of `debrisjax calibrate`, relative to the config's
                  folder), use = "covariance" | "posterior": the fitted keys at their fitted
                  values, dispersed by the fit; see `debrisjax.io._calibration_config`
"""

import dataclasses
import importlib.resources
import math
import pathlib
import tomllib

from .. import SOLVERS
from .._config_error import ConfigError, core_errors
from .._ranges import check
from ..scenario import (
    BRANCHES,
    GRAVITY_MODELS,
    MODELS,
    SIXDOF_MODEL,
    Scenario,
    SixDofScenario,
    check_parameter_keys,
)
from ._calibration_config import read_calibration, with_fitted_dispersion, with_values
from ._dispersion import read_dispersion
from ._files import read_text
from ._model_choice import is_sixdof
from ._schema import MAX_DEPTH, Reader, check_depth
from ._sections import check_altitudes, read_atmosphere, read_body, read_initial, read_wind

TOP_KEYS = (
    "name",
    "body",
    "initial",
    "atmosphere",
    "wind",
    "simulation",
    "dispersion",
    "site",
    "calibration",
)
SIMULATION_KEYS = (
    "model",
    "branch",
    "solver",
    "rtol",
    "atol",
    "max_time",
    "output_step",
    "gravity",
    "ground_altitude",
    "max_steps",
)
MAX_OUTPUT_SAMPLES = 1_000_000
"""Most output times (max_time / output_step + 1) a scenario may request."""


def default_config_path() -> pathlib.Path:
    """The built-in example: a tumbling sounding-rocket upper stage released at 10 km."""
    return pathlib.Path(str(importlib.resources.files("debrisjax") / "examples" / "default.toml"))


def load_scenario(path=None, calibration=None) -> Scenario:
    """A `Scenario` from a TOML file (`None`: the built-in default example); `calibration`:
    the path of a calibration.json to use as the config's [calibration] file. Raises
    `ConfigError` for a missing file, TOML syntax errors and every invalid value."""
    path = default_config_path() if path is None else pathlib.Path(path)
    data = read_toml(path)
    if calibration is not None:
        table = data.get("calibration")
        table = table if isinstance(table, dict) else {}
        data["calibration"] = {**table, "file": str(pathlib.Path(calibration).resolve())}
    return scenario_from_dict(data, path.resolve().parent, default_name=path.stem)


def read_toml(path: pathlib.Path) -> dict:
    """The parsed TOML file (a regular file of at most `MAX_TEXT_BYTES`, nested at most
    `MAX_DEPTH` deep), every failure a `ConfigError` naming the file."""
    text = read_text(path, str(path))
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: invalid TOML: {exc}") from None
    except RecursionError:  # tomllib parses nested arrays and inline tables recursively
        raise ConfigError(
            f"{path}: invalid config: arrays or inline tables nested more than {MAX_DEPTH} "
            "levels deep"
        ) from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise ConfigError(f"{path}: invalid TOML: {exc}") from None
    check_depth(data, str(path))
    return data


def scenario_from_dict(
    data: dict, base_dir=".", *, default_name: str = "scenario"
) -> Scenario | SixDofScenario:
    """A `Scenario` from a parsed config (a `SixDofScenario` for `[simulation] model =
    "sixdof"`); relative file paths are taken from `base_dir`."""
    reader = Reader(pathlib.Path(base_dir))
    check_depth(data, "config")
    if is_sixdof(data):
        from ._sixdof_config import sixdof_scenario  # the 6-DOF core on first use

        sim = read_simulation(reader, data["simulation"])
        return sixdof_scenario(reader, data, sim, default_name)
    if "calibration" in data:
        return _calibrated_scenario(reader, data, default_name)
    reader.table(data, "", TOP_KEYS, required=("body", "initial"))
    if isinstance(data["body"], list):
        raise ConfigError(
            f"body: the config holds a batch of {len(data['body'])} [[body]] tables, and this "
            "needs a single [body] table: run a batch with `debrisjax simulate` (Python: "
            "debrisjax.io.load_scenarios), or give each body its own config",
            key="body",
        )
    body, body_resolved = read_body(reader, data["body"])
    initial, initial_resolved = read_initial(reader, data["initial"])
    atmosphere, atmosphere_resolved = read_atmosphere(reader, data.get("atmosphere", {}))
    wind, wind_resolved = read_wind(reader, data.get("wind", {}))
    sim = read_simulation(reader, data.get("simulation", {}))
    check_altitudes(atmosphere, initial.altitude, sim["ground_altitude"])
    body_name = (
        body_resolved["name"]
        if "name" in data["body"] or "preset" in data["body"]
        else default_name
    )
    name = reader.string(data, "", "name", body_name)
    resolved = {
        "name": name,
        "body": body_resolved,
        "initial": initial_resolved,
        "atmosphere": atmosphere_resolved,
        "wind": wind_resolved,
        "simulation": sim,
    }
    scenario = Scenario(
        name=name,
        body=body,
        initial=initial,
        atmosphere=atmosphere,
        wind=wind,
        gravity=GRAVITY_MODELS[sim["gravity"]](),
        ground_altitude=sim["ground_altitude"],
        solver=sim["solver"],
        rtol=sim["rtol"],
        atol=sim["atol"],
        max_time=sim["max_time"],
        output_step=sim["output_step"],
        model=sim["model"],
        max_steps=sim["max_steps"],
        resolved=resolved,
        units=dict(reader.units),
        branch=sim.get("branch"),
        derived=frozenset(reader.derived),
    )
    with core_errors("simulation.model"):  # as `simulate` does: e.g. third order needs
        scenario.dynamics().check_environment(scenario.environment())  # constant density
    site = _read_site(reader, data["site"]) if "site" in data else None
    if site is not None:
        resolved["site"] = site
    if "dispersion" not in data:
        return dataclasses.replace(scenario, site=site)
    dispersion, dispersion_resolved = read_dispersion(scenario, data["dispersion"])
    resolved["dispersion"] = dispersion_resolved
    return dataclasses.replace(scenario, dispersion=dispersion, site=site)


def _calibrated_scenario(reader: Reader, data: dict, default_name: str) -> Scenario:
    """The scenario of a config with [calibration]: its fitted keys (checked to be parameters
    of the config's scenario) at their fitted values, dispersed by the fit."""
    fitted = read_calibration(reader, data["calibration"])
    plain = {key: value for key, value in data.items() if key != "calibration"}
    check_parameter_keys(
        scenario_from_dict(plain, reader.base_dir, default_name=default_name),
        list(fitted.values),
        "calibration.file",
    )
    scenario = scenario_from_dict(
        with_values(plain, fitted.values), reader.base_dir, default_name=default_name
    )
    return with_fitted_dispersion(scenario, fitted)


def _read_site(reader: Reader, data) -> dict:
    """[site] -> latitude, longitude, azimuth [rad], each range-checked."""
    t = reader.table(
        data, "site", ("latitude", "longitude", "azimuth"), required=("latitude", "longitude")
    )
    site = {
        "latitude": reader.quantity(t, "site", "latitude", "angle"),
        "longitude": reader.quantity(t, "site", "longitude", "angle"),
        "azimuth": reader.quantity(t, "site", "azimuth", "angle", 0.0),
    }
    limits = {"latitude": 90.0, "longitude": 180.0, "azimuth": 360.0}
    for key, limit in limits.items():
        low = 0.0 if key == "azimuth" else -limit
        if not math.radians(low) <= site[key] <= math.radians(limit):
            raise ConfigError(
                f"site.{key} = {math.degrees(site[key]):.6g} deg: must be in "
                f"[{low:g}, {limit:g}] deg",
                key=f"site.{key}",
            )
    return site


def read_simulation(reader: Reader, data, where: str = "simulation") -> dict:
    """[simulation] -> its resolved table; errors name the keys under `where`."""
    t = reader.table(data, where, SIMULATION_KEYS)
    p = where
    sim = {
        "model": reader.choice(t, p, "model", (*MODELS, SIXDOF_MODEL), "planar"),
        **_read_branch(reader, t),
        "solver": reader.choice(t, p, "solver", (*SOLVERS, "auto"), "tsit5"),
        "rtol": reader.quantity(t, p, "rtol", "dimensionless", 1e-8),
        "atol": reader.quantity(t, p, "atol", "dimensionless", 1e-8),
        "max_time": reader.quantity(t, p, "max_time", "time", 3600.0),
        "output_step": reader.quantity(t, p, "output_step", "time", 0.1),
        "gravity": reader.choice(t, p, "gravity", tuple(GRAVITY_MODELS), "constant"),
        "ground_altitude": reader.quantity(t, p, "ground_altitude", "length", 0.0),
        "max_steps": reader.integer(t, p, "max_steps", 65536),
    }
    for key in ("rtol", "atol", "max_time", "output_step"):
        try:
            check(f"simulation.{key}", sim[key])
        except ValueError as exc:
            message = str(exc).replace("simulation.", f"{p}.", 1)
            raise ConfigError(message, key=f"{p}.{key}") from None
    if sim["max_time"] / sim["output_step"] + 1 > MAX_OUTPUT_SAMPLES:
        raise ConfigError(
            f"simulation.output_step = {sim['output_step']!r} s: gives more than "
            f"{MAX_OUTPUT_SAMPLES} samples over max_time = {sim['max_time']!r} s; "
            "raise output_step or lower max_time",
            key="simulation.output_step",
        )
    return sim


def _read_branch(reader: Reader, t: dict) -> dict:
    """{"branch": ...} for the third-order model (default "physical"), else {}."""
    if t.get("model") == "freefall_third_order":
        return {"branch": reader.choice(t, "simulation", "branch", BRANCHES, "physical")}
    if "branch" in t:
        raise ConfigError(
            f"simulation.branch = {t['branch']!r}: only for model = 'freefall_third_order' "
            f"(model is {t.get('model', 'planar')!r})",
            key="simulation.branch",
        )
    return {}
