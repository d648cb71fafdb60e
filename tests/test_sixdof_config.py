"""6-DOF configs (`[simulation] model = "sixdof"`): keys, units, defaults, the resolved table,
and a refusal naming the key, the value and the valid range for each kind of bad value."""

import copy
import json
import math
import tomllib

import numpy as np
import pytest

import debrisjax as dj
from debrisjax.cli import main
from debrisjax.io import ConfigError, load_scenario, scenario_from_dict
from debrisjax.scenario import SixDofScenario
from debrisjax.sixdof import AxisymmetricAero, ConstantAero, DaveMLAero, FlatEarth, WGS84Earth

EXAMPLE = dj.io.default_config_path().with_name("sixdof.toml")
BASE = """
[site]
latitude = "5.236 deg"
longitude = "-52.775 deg"
altitude = "0 m"
heading = "93 deg"

[body]
name = "finned motor case"
mass = "40 kg"
length = "1.6 m"
radius = "0.12 m"
Ixx = "0.55 kg*m^2"
Iyy = "8.8 kg*m^2"
Izz = "8.8 kg*m^2"
Ixz = "0.04 kg*m^2"
cp_cm_distance = "0.05 m"

[body.aero]
model = "full_circle"
CD0 = 0.5
CL_alpha = 3.0
CW = 10.2
CMq = -30.0
Clp = -0.4

[initial]
altitude = "20 km"
speed = "600 m/s"
flight_path_angle = "25 deg"
angle_of_attack = "20 deg"
rates = ["20 deg/s", "60 deg/s", "-15 deg/s"]

[wind]
altitude = ["0 km", "2 km", "10 km", "16 km", "25 km"]
north = ["-2 m/s", "-3 m/s", "-4 m/s", "-3 m/s", "-1 m/s"]
east = ["-6 m/s", "-9 m/s", "-12 m/s", "-18 m/s", "-8 m/s"]

[simulation]
model = "sixdof"
"""
"""A finned body: the planar full-circle aero as `AxisymmetricAero`, the default attitude."""
DATA = tomllib.loads(BASE)
SCENARIO = scenario_from_dict(DATA, EXAMPLE.parent, default_name="base")


def _config(**changes) -> dict:
    """The example's parsed config with `changes` {"table.key": value (None: removed)}."""
    data = copy.deepcopy(DATA)
    for path, value in changes.items():
        *tables, key = path.split(".")
        target = data
        for table in tables:
            target = target.setdefault(table, {})
        if value is None:
            target.pop(key, None)
        else:
            target[key] = value
    return data


def _load(**changes):
    return scenario_from_dict(_config(**changes), EXAMPLE.parent)


def test_the_example_panel():
    s = load_scenario(EXAMPLE)
    assert isinstance(s, SixDofScenario) and isinstance(s.body.aero, ConstantAero)
    assert s.name == "interstage-panel" and float(s.body.aero.CD) == 1.0
    np.testing.assert_array_equal(
        np.asarray(s.body.inertia), [[4.8, 0.0, -0.08], [0.0, 2.14, 0.0], [-0.08, 0.0, 6.85]]
    )
    np.testing.assert_allclose(s.resolved["initial"]["euler"], np.radians([93, 40, 5]))
    assert (s.resolved["body"]["span"], s.resolved["body"]["chord"]) == (1.2, 0.8)


def test_base_resolves_units_and_defaults():
    s, r = SCENARIO, SCENARIO.resolved
    assert isinstance(s, SixDofScenario) and s.model == "sixdof"
    assert isinstance(s.environment.earth, WGS84Earth)
    assert isinstance(s.body.aero, AxisymmetricAero) and float(s.body.aero.Clp) == -0.4
    assert r["site"]["latitude"] == pytest.approx(math.radians(5.236), rel=1e-15)
    assert r["site"]["heading"] == pytest.approx(math.radians(93), rel=1e-15)
    np.testing.assert_array_equal(
        np.asarray(s.body.inertia), [[0.55, 0.0, -0.04], [0.0, 8.8, 0.0], [-0.04, 0.0, 8.8]]
    )
    assert r["body"]["span"] == r["body"]["chord"] == 1.6
    assert r["body"]["aero"]["CM_alpha"] == pytest.approx(-3.0 * 0.05 / 1.6)
    # default attitude: yaw = heading, pitch = flight_path_angle + angle_of_attack, roll 0
    np.testing.assert_allclose(r["initial"]["euler"], np.radians([93, 45, 0]), rtol=1e-15)
    np.testing.assert_allclose(r["initial"]["rates"], np.radians([20, 60, -15]), rtol=1e-15)
    assert r["simulation"]["ground_altitude"] == 0.0 and "gravity" not in r["simulation"]
    assert s.units["body.inertia"] == "kg m^2" and s.units["initial.rates"] == "rad/s"
    json.dumps(r)


def test_release_velocity_is_air_relative_plus_the_wind():
    """speed, flight_path_angle and heading give the air-relative velocity (the planar
    meaning); velocity_ned adds the wind at the release altitude (20 km: the profile's
    linear interpolation between 16 km (-3, -18) and 25 km (-1, -8) m/s)."""
    v, gamma, psi = 600.0, math.radians(25), math.radians(93)
    w = np.array([-3.0, -18.0, 0.0]) + 4.0 / 9.0 * np.array([2.0, 10.0, 0.0])
    expected = v * np.array(
        [math.cos(gamma) * math.cos(psi), math.cos(gamma) * math.sin(psi), -math.sin(gamma)]
    )
    np.testing.assert_allclose(
        SCENARIO.resolved["initial"]["velocity_ned"], expected + w, rtol=1e-14
    )


def test_resolved_is_a_valid_config():
    again = scenario_from_dict(json.loads(json.dumps(SCENARIO.resolved)), EXAMPLE.parent)
    assert again.resolved == SCENARIO.resolved


def test_the_chord_is_the_moment_reference_length_of_a_planar_aero_model():
    """AxisymmetricAero refers every moment to the chord: CM_alpha from cp_cm_distance d is
    -CL_alpha d / chord, not / length."""
    s = _load(**{"body.chord": "0.8 m"})
    assert s.resolved["body"]["aero"]["CM_alpha"] == pytest.approx(-3.0 * 0.05 / 0.8)


def test_default_inertia_is_the_planar_solid_cylinder():
    s = _load(**{f"body.{k}": None for k in ("Ixx", "Iyy", "Izz", "Ixz")})
    m, l, r = 40.0, 1.6, 0.12
    transverse = m * (3 * r * r + l * l) / 12
    np.testing.assert_allclose(
        np.asarray(s.body.inertia), np.diag([m * r * r / 2, transverse, transverse]), rtol=1e-15
    )
    scalar = _load(**{f"body.{k}": None for k in ("Iyy", "Izz", "Ixz")}, **{"body.inertia": 7.0})
    np.testing.assert_allclose(np.diag(np.asarray(scalar.body.inertia)), [0.55, 7.0, 7.0])


def test_inertia_tensor_and_products():
    tensor = [[1.0, -0.1, 0.2], [-0.1, 8.0, 0.0], [0.2, 0.0, 8.5]]
    keys = {f"body.{k}": None for k in ("Ixx", "Iyy", "Izz", "Ixz")}
    s = _load(**keys, **{"body.inertia": tensor})
    np.testing.assert_array_equal(np.asarray(s.body.inertia), tensor)
    components = _load(
        **{"body.Ixx": 1.0, "body.Iyy": 8.0, "body.Izz": 8.5, "body.Ixy": 0.1, "body.Ixz": -0.2}
    )
    np.testing.assert_array_equal(np.asarray(components.body.inertia), tensor)


def test_attitude_from_a_quaternion():
    """The quaternion of yaw 30, pitch 20, roll 10 deg (3-2-1, scalar first) gives those
    Euler angles."""
    yaw, pitch, roll = np.radians([30.0, 20.0, 10.0]) / 2
    cy, sy, cp, sp, cr, sr = (
        np.cos(yaw),
        np.sin(yaw),
        np.cos(pitch),
        np.sin(pitch),
        np.cos(roll),
        np.sin(roll),
    )
    q = [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]
    s = _load(**{"initial.angle_of_attack": None, "initial.quaternion": [2 * x for x in q]})
    np.testing.assert_allclose(s.resolved["initial"]["euler"], np.radians([30, 20, 10]), rtol=1e-12)


def test_wind_forms():
    still = {"wind": {}}
    north = scenario_from_dict(
        {**_config(), **still, "wind": {"speed": "10 m/s", "direction_from": "0 deg"}},
        EXAMPLE.parent,
    )
    assert north.resolved["wind"] == pytest.approx({"north": -10.0, "east": 0.0, "down": 0.0})
    downrange = scenario_from_dict({**_config(), "wind": {"speed": 4.0}}, EXAMPLE.parent)
    heading = math.radians(93)
    assert downrange.resolved["wind"] == pytest.approx(
        {"north": 4 * math.cos(heading), "east": 4 * math.sin(heading), "down": 0.0}, abs=1e-12
    )
    constant = scenario_from_dict({**_config(), "wind": {"east": "10 kt"}}, EXAMPLE.parent)
    assert constant.resolved["wind"]["east"] == pytest.approx(10 * 1852 / 3600)


def test_wind_file_with_units(tmp_path):
    (tmp_path / "wind.csv").write_text(
        "# NED wind\naltitude [km],north [kt],east [m/s],down [m/s]\n0,10,1,0\n5,20,2,0.5\n"
    )
    s = scenario_from_dict({**_config(), "wind": {"file": "wind.csv"}}, tmp_path)
    np.testing.assert_allclose(
        np.asarray(s.environment.wind(2500.0)), [15 * 1852 / 3600, 1.5, 0.25]
    )


def test_flat_earth_takes_the_planar_gravity_and_site_defaults():
    s = _load(
        **{
            "earth.model": "flat",
            "simulation.gravity": "inverse_square",
            "site.latitude": None,
            "site.longitude": None,
        }
    )
    assert isinstance(s.environment.earth, FlatEarth)
    assert type(s.environment.earth.gravity).__name__ == "InverseSquareGravity"
    assert s.resolved["site"]["latitude"] == 0.0


def test_constant_aero():
    aero = {"model": "constant", "CD": 0.8, "Cmq": "-3", "Clr": 0.1}
    s = scenario_from_dict({**_config(), "body": {**DATA["body"], "aero": aero}}, EXAMPLE.parent)
    assert isinstance(s.body.aero, ConstantAero)
    assert s.resolved["body"]["aero"] == {
        "model": "constant",
        "CD": 0.8,
        "CY": 0.0,
        "CL": 0.0,
        "Cl": 0.0,
        "Cm": 0.0,
        "Cn": 0.0,
        "Clp": 0.0,
        "Clr": 0.1,
        "Cmq": -3.0,
        "Cnp": 0.0,
        "Cnr": 0.0,
    }


_TRIANGLE = {"body.Ixx": "20 kg*m^2", "body.Ixz": None}
_NOT_DEFINITE = {"body.Ixz": "5 kg*m^2"}
REFUSALS = [
    (
        {"site.latitude": "95 deg"},
        "site.latitude",
        ["1.658062789", "[-1.5708, 1.5708] rad", "'95 deg'"],
    ),
    ({"site.longitude": None}, "site.longitude", ["missing"]),
    ({"site.heading": "1e5 deg"}, "site.heading", ["[-1000, 1000] rad", "'1e5 deg'"]),
    ({"site.azimuth": "10 deg"}, "site.azimuth", ["not both"]),
    ({"site.altitude": 5.0, "simulation.ground_altitude": 10.0}, "site.altitude", ["differ"]),
    ({"earth.model": "round"}, "earth.model", ["'wgs84', 'flat'"]),
    ({"body.Ixx": "-1 kg*m^2"}, "body.Ixx", ["-1.0 kg m^2", "[1e-18, 1e+16] kg m^2"]),
    ({"body.Ixy": "1e17 kg*m^2"}, "body.Ixy", ["[-1e+16, 1e+16] kg m^2"]),
    (_TRIANGLE, "body.inertia", ["A + B >= C", "principal moments [8.8, 8.8, 20.0]"]),
    (_NOT_DEFINITE, "body.inertia", ["positive definite", "principal moments [-1.80694"]),
    ({"body.inertia": [[1, 0, 0], [0.5, 1, 0], [0, 0, 1]]}, "body.Ixx", ["not both"]),
    ({"body.span": "0 m"}, "body.span", ["[0.0001, 1000] m"]),
    (
        {"body.radius": None, "body.Ixx": None, "body.reference_area": 0.05},
        "body.radius",
        ["body.Ixx", "m r^2 / 2"],
    ),
    ({"body.aero.Clp": 0.5}, "body.aero.Clp", ["[-10000, 0]"]),
    ({"body.aero.Cnr": -1}, "body.aero.Cnr", ["not a known key", "full_circle"]),
    ({"body.aero.model": "daveml2"}, "body.aero.model", ["'daveml'"]),
    ({"initial.x": "10 m"}, "initial.x", ["leave initial.x out"]),
    ({"initial.velocity_ned": [1, 2, 3]}, "initial.speed", ["velocity_ned"]),
    ({"initial.speed": None}, "initial.speed", ["missing", "velocity_ned"]),
    ({"initial.euler": [0, 1]}, "initial.euler", ["array of 3"]),
    ({"initial.euler": [0, 0, 0]}, "initial.angle_of_attack", ["both given"]),
    ({"initial.rates": ["1e5 rad/s", 0, 0]}, "initial.rates", ["[-10000, 10000] rad/s"]),
    ({"initial.pitch_rate": "1 deg/s"}, "initial.pitch_rate", ["both given"]),
    (
        {"initial.angle_of_attack": None, "initial.quaternion": [0, 0, 0, 0]},
        "initial.quaternion",
        ["norm"],
    ),
    ({"initial.heading": "1e5 deg"}, "initial.heading", ["[-1000, 1000] rad"]),
    ({"wind.speed": 3.0}, "wind", ["one form"]),
    ({"wind.north": [1, 2]}, "wind.north", ["array of 5"]),
    ({"wind.altitude": [0, 2000, 2000, 16000, 25000]}, "wind", ["increase strictly"]),
    ({"wind.east": [0, 0, 0, 0, "3000 m/s"]}, "wind.east", ["[-1000, 1000] m/s"]),
    ({"simulation.gravity": "constant"}, "simulation.gravity", ["flat"]),
    ({"simulation.solver": "auto"}, "simulation.solver", ["name a solver"]),
    ({"simulation.rtol": 1.0}, "simulation.rtol", ["[1e-14, 0.01]"]),
    ({"calibration.track": "t.csv"}, "calibration", ["planar models only"]),
]


@pytest.mark.parametrize("changes, key, fragments", REFUSALS, ids=[r[1] for r in REFUSALS])
def test_refusals_name_the_key_value_and_range(changes, key, fragments):
    with pytest.raises(ConfigError) as info:
        _load(**changes)
    assert info.value.key == key, str(info.value)
    message = str(info.value)
    assert key in message
    for fragment in fragments:
        assert fragment in message, message


def test_daveml_aero_from_a_file():
    """`model = "daveml"` reads the file with `debrisjax.io.load_daveml` (the check cases'
    brick, relative to the config's folder); a missing file is refused by key."""
    data = dj.checkcases.__path__[0] + "/data"
    body = {**DATA["body"], "aero": {"model": "daveml", "file": "brick_aero.dml"}}
    s = scenario_from_dict({**_config(), "body": body}, data)
    assert isinstance(s.body.aero, DaveMLAero)
    assert s.resolved["body"]["aero"]["file"].endswith("brick_aero.dml")
    with pytest.raises(ConfigError, match="body.aero.file = 'none.dml': file not found"):
        scenario_from_dict(
            {**_config(), "body": {**body, "aero": {"model": "daveml", "file": "none.dml"}}}, data
        )


@pytest.mark.parametrize(
    "command, options",
    [
        ("analytic", []),
        ("sweep", ["--param", "body.mass", "--values", "1,2", "--out", "OUT"]),
        ("sensitivity", ["--out", "OUT"]),
        ("render", ["--out", "OUT/fall.mp4"]),
    ],
)
def test_planar_commands_refuse_sixdof_configs(command, options, tmp_path, capsys):
    options = [option.replace("OUT", str(tmp_path)) for option in options]
    assert main([command, str(EXAMPLE), *options]) == 2
    assert f"`debrisjax {command}` runs the planar models only" in capsys.readouterr().err
