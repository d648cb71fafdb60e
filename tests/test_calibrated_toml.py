"""`calibrated.toml`: the config's own text with the fitted values in place (comments and
layout kept), read back to the fitted values."""

import json
import tomllib

import pytest

from debrisjax.io import ConfigError, load_scenario, write_calibrated_toml
from debrisjax.io._calibrated_toml import calibrated_text
from debrisjax.scenario import parameters

CONFIG = """# my drop test
[body]
mass = "1.0 kg"   # weighed
length = "1.2 m"
radius = "0.06 m"
cp_cm_distance = "0.3 m"
aero.model = "full_circle"
aero.CD0 = 0.5    # from the wind tunnel
aero.CL_alpha = 2.0
aero.CW = 8.0

[initial]
altitude = "40 m"
speed = "12 m/s"
flight_path_angle = 0.0
angle_of_attack = "40 deg"

[atmosphere]
model = "constant"
density = "1.225 kg/m^3"

[[dispersion.multivariate_normal]]
keys = ["initial.altitude", "initial.angle_of_attack"]
std = ["1 cm", "0.5 deg"]
correlation = [[1, 0], [0, 1]]
"""
UNITS = {"body.aero.CD0": "", "body.aero.CM_alpha": "1/rad", "initial.speed": "m/s"}


def test_values_replaced_in_place_and_a_derived_key_added(tmp_path):
    values = {"body.aero.CD0": 0.6123, "body.aero.CM_alpha": -0.71, "initial.speed": 12.5}
    text = calibrated_text(CONFIG, values, UNITS)
    lines = text.splitlines()
    assert "aero.CD0 = 0.6123 # from the wind tunnel" in lines
    assert 'speed = "12.5 m/s"' in lines
    assert 'aero.CM_alpha = "-0.71 1/rad"  # fitted by debrisjax calibrate' in lines
    assert lines[:3] == CONFIG.splitlines()[:3]  # comments and layout kept
    assert lines.index('aero.CM_alpha = "-0.71 1/rad"  # fitted by debrisjax calibrate') == 10
    assert len(lines) == len(CONFIG.splitlines()) + 1  # after the last key of body.aero
    path = tmp_path / "calibrated.toml"
    path.write_text(text)
    nominal = parameters(load_scenario(path))
    for key, value in values.items():
        assert nominal[key] == pytest.approx(value, rel=1e-15)
    assert tomllib.loads(text)["dispersion"] == tomllib.loads(CONFIG)["dispersion"]


def test_a_key_inside_an_inline_table_is_a_config_error():
    text = '[body]\naero = { model = "constant", CD = 0.5 }\n'
    with pytest.raises(ConfigError, match="body.aero.CD"):
        calibrated_text(text, {"body.aero.CD": 0.6}, {})


def test_a_missing_table_is_appended():
    text = calibrated_text(
        '[initial]\nspeed = "12 m/s"\n', {"wind.speed": 1.5}, {"wind.speed": "m/s"}
    )
    assert text.endswith('\n[wind]\nspeed = "1.5 m/s"  # fitted by debrisjax calibrate\n')


def test_relative_files_are_named_absolutely(tmp_path):
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "wind.csv").write_text("altitude,speed\n0,1\n100,3\n")
    text = CONFIG.replace(
        "[atmosphere]", '[wind]\nprofile = "wind.csv"  # measured\n\n[atmosphere]'
    )
    config = tmp_path / "config" / "drop.toml"
    config.write_text(text)
    out = write_calibrated_toml(
        tmp_path / "fit" / "calibrated.toml", config, {"body.aero.CD0": 0.7}, UNITS
    )
    written = out.read_text()
    absolute = json.dumps(str(tmp_path / "config" / "wind.csv"))
    assert f"profile = {absolute} # measured" in written.splitlines()
    assert load_scenario(out).resolved["wind"] == load_scenario(config).resolved["wind"]
