"""Config loading: units, defaults, the resolved table, and one ConfigError per error class."""

import copy
import json
import math

import pytest

import debrisjax as dj
from debrisjax.io import ConfigError, load_scenario, parse_quantity, scenario_from_dict

DEFAULT = load_scenario(None)
EXAMPLES = dj.io.default_config_path().parent


def test_default_example_resolves_units():
    r = DEFAULT.resolved
    assert r["initial"]["altitude"] == 10000.0
    assert r["initial"]["flight_path_angle"] == 0.5235987755982988
    assert r["initial"]["angle_of_attack"] == pytest.approx(math.radians(10), rel=1e-15)
    assert r["body"]["mass"] == 100.0 and r["body"]["radius"] == 0.15
    assert r["body"]["inertia"] == pytest.approx(100 * (3 * 0.15**2 + 2**2) / 12)
    assert r["body"]["reference_area"] == pytest.approx(math.pi * 0.15**2)
    assert r["body"]["aero"]["CM_alpha"] == pytest.approx(-2.0 * 0.1 / 2.0)
    assert r["simulation"] == {
        "model": "planar",
        "solver": "tsit5",
        "rtol": 1e-8,
        "atol": 1e-8,
        "max_time": 3600.0,
        "output_step": 0.1,
        "gravity": "constant",
        "ground_altitude": 0.0,
        "max_steps": 65536,
    }
    assert isinstance(DEFAULT.body.aero, dj.FullCircleAero)
    assert isinstance(DEFAULT.atmosphere, dj.USSA76)
    assert DEFAULT.units["initial.pitch_rate"] == "rad/s"
    json.dumps(r)  # JSON-serialisable


def test_resolved_is_a_valid_config():
    again = scenario_from_dict(json.loads(json.dumps(DEFAULT.resolved)), ".")
    assert again.resolved == DEFAULT.resolved


@pytest.mark.parametrize(
    "value, dimension, expected",
    [
        ("30000 ft", "length", 9144.0),
        ("8 deg/s", "angular_rate", math.radians(8)),
        ("1.2 kg/m^3", "density", 1.2),
        ("50 kg*m^2", "inertia", 50.0),
        ("1 h", "time", 3600.0),
        (7, "speed", 7.0),
        ("0.035 /deg", "per_angle", 0.035 * 180 / math.pi),
    ],
)
def test_parse_quantity(value, dimension, expected):
    assert parse_quantity(value, dimension, "k") == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    "value", ["10 kg", "45", "10 parsecs per fortnight)", True, float("nan"), "inf m", [1]]
)
def test_parse_quantity_rejects(value):
    with pytest.raises(ConfigError, match=r"initial\.altitude = .*expected a length") as info:
        parse_quantity(value, "length", "initial.altitude")
    assert info.value.key == "initial.altitude"


def test_angular_rate_needs_an_angle():
    with pytest.raises(ConfigError, match="angular rate"):
        parse_quantity("1 Hz", "angular_rate", "initial.pitch_rate")


def _raw():
    import tomllib

    return tomllib.loads(dj.io.default_config_path().read_text())


def _edit(path, value):
    """The default config with `path` (dotted) set to `value` (None: deleted)."""
    data = copy.deepcopy(_raw())
    *parents, last = path.split(".")
    table = data
    for key in parents:
        table = table.setdefault(key, {})
    if value is None:
        del table[last]
    else:
        table[last] = value
    return data


@pytest.mark.parametrize(
    "path, value, key, words",
    [
        ("body.aero.CDO", 0.4, "body.aero.CDO", "did you mean 'CD0'"),
        ("initial.altitud", "1 km", "initial.altitud", "did you mean 'altitude'"),
        ("simulaton", {}, "simulaton", "did you mean 'simulation'"),
        ("body.mass", None, "body.mass", "missing"),
        ("initial.altitude", "10 kg", "initial.altitude", "expected a length"),
        ("initial.speed", "fast", "initial.speed", "expected a speed"),
        ("simulation.solver", "rk45", "simulation.solver", "'tsit5'"),
        ("body.aero.model", "fullcircle", "body.aero.model", "did you mean 'full_circle'"),
        ("atmosphere.model", "mars", "atmosphere.model", "'ussa76'"),
        ("body.mass", "-3 kg", "body.mass", "not valid"),
        ("body.aero.CMq", 5.0, "body.aero.CMq", "not valid"),
        ("body.cp_cm_distance", None, "body.aero.CM_alpha", "cp_cm_distance"),
        ("body.name", 3, "body.name", "expected a string"),
        ("body.aero", 3, "body.aero", "expected a table"),
        ("simulation.max_steps", 1.5, "simulation.max_steps", "integer"),
        ("initial.altitude", "-5 m", "initial.altitude", "not valid"),
        ("simulation.ground_altitude", "20 km", "initial.altitude", "above"),
        ("wind.speed", "3 deg", "wind.speed", "expected a speed"),
        ("wind.profile", "nowhere.csv", "wind.profile", "file not found"),
    ],
)
def test_config_errors_name_the_key(path, value, key, words):
    with pytest.raises(ConfigError) as info:
        scenario_from_dict(_edit(path, value), EXAMPLES)
    message = str(info.value)
    assert key in message and words in message, message
    assert info.value.key == key


def test_table_aero_and_missing_csv(tmp_path):
    data = _edit("body.aero", {"model": "table", "table": "flat_plate_aero.csv", "CMq": -1.0})
    scenario = scenario_from_dict(data, EXAMPLES)
    assert isinstance(scenario.body.aero, dj.TabulatedAero)
    assert scenario.resolved["body"]["aero"]["table"] == str(EXAMPLES / "flat_plate_aero.csv")
    data["body"]["aero"]["table"] = "missing.csv"
    with pytest.raises(ConfigError, match=r"body\.aero\.table = 'missing\.csv': file not found"):
        scenario_from_dict(data, tmp_path)


def test_bad_table_csv_names_the_key(tmp_path):
    (tmp_path / "aero.csv").write_text("alpha_deg,CL,CD\n0,0,1\n")
    data = _edit("body.aero", {"model": "table", "table": "aero.csv"})
    with pytest.raises(ConfigError, match=r"body\.aero\.table = 'aero\.csv': .*CM"):
        scenario_from_dict(data, tmp_path)


def test_other_models(tmp_path):
    data = _edit("wind", {"profile": str(EXAMPLES / "wind_profile.csv")})
    data["atmosphere"] = {
        "model": "exponential",
        "density": "1.225 kg/m^3",
        "scale_height": "7.2 km",
    }
    data["body"]["aero"] = {"model": "constant", "CD": 1.1}
    data["simulation"]["gravity"] = "inverse_square"
    scenario = scenario_from_dict(data, tmp_path)
    assert isinstance(scenario.wind, dj.ProfileWind)
    assert float(scenario.wind(5000.0)) == pytest.approx(16.0)
    assert scenario.resolved["atmosphere"]["scale_height"] == 7200.0
    assert isinstance(scenario.gravity, dj.InverseSquareGravity)
    data = _edit("body.aero", {"model": "linear", "CD0": 0.4, "CL_alpha": 2.0})
    assert scenario_from_dict(data, tmp_path).body.aero.CM_alpha == pytest.approx(-0.1)
    with pytest.raises(ConfigError, match="not both"):
        scenario_from_dict(_edit("wind", {"speed": 1.0, "profile": "x.csv"}), tmp_path)
    with pytest.raises(ConfigError, match=r"body\.aero\.CW is not a known key"):
        scenario_from_dict(_edit("body.aero", {"model": "constant", "CD": 1, "CW": 1}), tmp_path)


def test_toml_syntax_error_names_file_and_line(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text('[body]\nmass = "100 kg"\nlength = = 2\n')
    with pytest.raises(ConfigError, match=r"broken\.toml: invalid TOML: .*line 3"):
        load_scenario(path)


def test_missing_config_file(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_scenario(tmp_path / "nope.toml")


def test_relative_paths_from_the_config_folder(tmp_path):
    (tmp_path / "wind.csv").write_text("# comment\naltitude,speed\n0,1\n20000,3\n")
    text = dj.io.default_config_path().read_text() + '\n[wind]\nprofile = "wind.csv"\n'
    (tmp_path / "case.toml").write_text(text)
    scenario = load_scenario(tmp_path / "case.toml")
    assert scenario.resolved["wind"] == {"profile": str((tmp_path / "wind.csv").resolve())}
    assert scenario.name == "sounding-rocket-upper-stage"


def test_simulation_model_and_branch(tmp_path):
    data = copy.deepcopy(DEFAULT.resolved)
    data["simulation"].update(model="freefall_third_order", branch="plus")
    with pytest.raises(ConfigError, match="ConstantDensity only") as info:
        scenario_from_dict(data)  # as `simulate` refuses it
    assert info.value.key == "simulation.model"
    data["atmosphere"] = {"model": "constant", "density": 1.2}
    scenario = scenario_from_dict(data)
    assert scenario.branch == "plus" and scenario.resolved["simulation"]["branch"] == "plus"
    assert isinstance(scenario.dynamics(), dj.ThirdOrderModel)
    data["simulation"].update(model="freefall", branch="plus")
    with pytest.raises(ConfigError, match="only for model") as info:
        scenario_from_dict(data)
    assert info.value.key == "simulation.branch"
    del data["simulation"]["branch"]
    assert isinstance(scenario_from_dict(data).dynamics(), dj.FreefallModel)
    data["simulation"].update(model="freefall_third_order", branch="both")
    with pytest.raises(ConfigError, match="expected one of") as info:
        scenario_from_dict(data)
    assert info.value.key == "simulation.branch"
