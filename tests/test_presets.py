"""Body presets: `[body] preset = NAME`, overrides, sources, `debrisjax presets`, and falls
that behave as the real bodies do (terminal speeds, trim, no gliding)."""

import functools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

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
    stage = _scenario({"preset": "sounding_rocket_stage"}).resolved["body"]
    l, r = stage["length"], stage["radius"]
    assert stage["aero"]["CW"] == pytest.approx(1.2 * 2 * l * r / (math.pi * r**2), rel=0.01)


def test_overrides():
    body = _scenario({"preset": "nose_cone", "mass": "30 kg", "aero": {"CMq": -1.0}})
    resolved = body.resolved["body"]
    assert resolved["mass"] == 30.0 and resolved["aero"]["CMq"] == -1.0
    assert resolved["aero"]["CD0"] == 0.5  # other aero keys kept
    replaced = _scenario({"preset": "nose_cone", "aero": {"model": "constant", "CD": 1.0}})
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


# ---------------------------------------------------------------- plausible falls
G0 = 9.80665  # [m/s^2]
RHO0 = 1.2250  # USSA76 sea-level density [kg/m^3] (NOAA-S/T 76-1562, table I)
DROP = {
    "altitude": "10 km",
    "speed": "30 m/s",
    "flight_path_angle": "-80 deg",
    "angle_of_attack": "20 deg",
}
"""A vertical-ish release from 10 km, 20 deg off the body's axis."""


def _bluff_drag_coefficient(name, body) -> float:
    """The effective C_D of a bluff preset, from its geometry and the handbook coefficients
    (Hoerner 1965) rather than from the library: the sphere's 0.47, the tube's cross-flow drag
    averaged over a uniform end-over-end tumble (<|sin|^3> = <|cos|^3> = 4 / (3 pi)), the plate
    broadside (0.02 + 1.2, the closed form of examples/flat_plate_aero.csv)."""
    l, r, S = body["length"], body["radius"], body["reference_area"]
    return {
        "sphere": 0.47,
        "cylinder_section": 4 / (3 * math.pi) * (1.2 * 2 * r * l + 0.82 * math.pi * r**2) / S,
        "fin_plate": 1.22,
    }[name]


@functools.cache
def _drop(name):
    scenario = scenario_from_dict(
        {"body": {"preset": name}, "initial": DROP, "simulation": {"output_step": "1 s"}}
    )
    return scenario, scenario.simulate()


@pytest.mark.parametrize("name", ["sphere", "cylinder_section", "fin_plate"])
def test_bluff_presets_land_at_their_terminal_speed(name):
    scenario, flight = _drop(name)
    body = scenario.resolved["body"]
    CD = _bluff_drag_coefficient(name, body)
    terminal = math.sqrt(2 * body["mass"] * G0 / (RHO0 * body["reference_area"] * CD))
    assert int(flight.impact.status) == 0
    assert float(flight.impact.speed) == pytest.approx(terminal, rel=0.01)
    # near terminal speed: drag balances weight over the last 10 s, up to the deceleration
    # d(v_t)/dt = v_t^2 / (2 H) ~ 1 % of g that follows the denser air (H ~ 10 km)
    t = flight.trajectory
    valid = np.asarray(t.valid)
    rho, speed = np.asarray(t.density)[valid][-11:], np.asarray(t.airspeed)[valid][-11:]
    drag_over_weight = rho * body["reference_area"] * CD * speed**2 / (2 * body["mass"] * G0)
    np.testing.assert_allclose(drag_over_weight, 1.0, atol=0.02)


def _point_mass_impact_speed(scenario) -> float:
    """Impact speed of a point mass with the body's zero-angle drag C_D0, dropped as DROP is
    (scipy's RK45 at rtol 1e-10 through the USSA76 density)."""
    body, initial = scenario.resolved["body"], scenario.resolved["initial"]
    k = body["reference_area"] * body["aero"]["CD0"] / (2 * body["mass"])
    rho = scenario.atmosphere.density
    gamma = initial["flight_path_angle"]
    y0 = [initial["speed"] * math.cos(gamma), initial["speed"] * math.sin(gamma)]

    def rhs(_, y):
        u, w, z = y
        drag = k * float(rho(max(z, 0.0))) * math.hypot(u, w)
        return [-drag * u, -drag * w - G0, w]

    ground = lambda _, y: y[2]  # noqa: E731
    ground.terminal = True
    sol = solve_ivp(rhs, (0, 1e4), [*y0, initial["altitude"]], events=ground, rtol=1e-10)
    return math.hypot(*sol.y_events[0][0][:2])


@pytest.mark.parametrize("name", ["sounding_rocket_stage", "nose_cone"])
def test_slender_presets_trim_nose_first(name):
    scenario, flight = _drop(name)
    impact = flight.impact
    alpha = float(impact.pitch_angle - impact.flight_path_angle)
    assert abs(math.remainder(alpha, 2 * math.pi)) < math.radians(1.0)
    expected = _point_mass_impact_speed(scenario)  # trimmed at alpha = 0: C_D = CD0, no lift
    assert float(impact.speed) == pytest.approx(expected, rel=0.01)


@pytest.mark.parametrize("name", preset_names())
def test_no_preset_glides(name):
    scenario, flight = _drop(name)
    impact = flight.impact
    drop = scenario.resolved["initial"]["altitude"]
    assert int(impact.status) == 0
    assert abs(float(impact.x)) < 0.05 * drop  # a few percent: the release's own drift
    assert float(impact.flight_path_angle) < math.radians(-85.0)
