"""Body presets: `[body] preset = NAME`, overrides, sources, `debrisjax presets`."""

import math

import pytest

import debrisjax as dj
from debrisjax.cli import main
from debrisjax.io import ConfigError, scenario_from_dict
from debrisjax.presets import preset_body, preset_info, preset_names

INITIAL = {"altitude": "5 km", "speed": "100 m/s", "flight_path_angle": 0, "angle_of_attack": 0}


def _scenario(body: dict):
    return scenario_from_dict({"body": body, "initial": INITIAL})


@pytest.mark.parametrize("name", preset_names())
def test_every_preset_loads_and_cites(name):
    scenario = _scenario({"preset": name})
    assert scenario.resolved["body"]["preset"] == name
    assert scenario.name == preset_body(name)["name"]
    assert len(preset_info(name)["source"]) > 20
    again = scenario_from_dict(scenario.resolved)  # the resolved table is a valid config
    assert again.resolved == scenario.resolved


def test_library_values():
    assert set(preset_names()) >= {
        "sounding_rocket_stage", "nose_cone", "fin_plate", "sphere", "cylinder_section"
    }  # fmt: skip
    assert _scenario({"preset": "sphere"}).body.aero.CD == 0.47
    assert isinstance(_scenario({"preset": "fin_plate"}).body.aero, dj.TabulatedAero)
    cylinder = _scenario({"preset": "cylinder_section"}).resolved["body"]
    l, r = cylinder["length"], cylinder["radius"]
    assert cylinder["aero"]["CW"] == pytest.approx(1.2 * 2 * l * r / (math.pi * r**2), rel=1e-3)


def test_overrides():
    body = _scenario({"preset": "cylinder_section", "mass": "30 kg", "aero": {"CMq": -1.0}})
    resolved = body.resolved["body"]
    assert resolved["mass"] == 30.0 and resolved["aero"]["CMq"] == -1.0
    assert resolved["aero"]["CD0"] == 0.82  # other aero keys kept
    replaced = _scenario({"preset": "cylinder_section", "aero": {"model": "constant", "CD": 1.0}})
    assert replaced.resolved["body"]["aero"] == {"model": "constant", "CD": 1.0}


def test_unknown_preset_suggests():
    with pytest.raises(ConfigError, match="did you mean 'sphere'") as info:
        _scenario({"preset": "sphera"})
    assert info.value.key == "body.preset"


def test_presets_command(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    for name in preset_names():
        assert name in out
    assert "Hoerner" in out and "full_circle" in out
