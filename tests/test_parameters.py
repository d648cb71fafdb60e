"""Config key paths -> traceable cases: `parameters`, `build_case`, `simulate_case`."""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import debrisjax as dj
from debrisjax.io import ConfigError, load_scenario, scenario_from_dict
from debrisjax.scenario import build_case, parameters, simulate_case

DEFAULT = load_scenario()


def _constant_density(extra_body=None, atmosphere=None):
    body = {"mass": 10.0, "length": 1.0, "radius": 0.1, "cp_cm_distance": 0.05}
    body.update(extra_body or {})
    body["aero"] = {"model": "full_circle", "CD0": 0.5, "CL_alpha": 2.0, "CW": 5.0, "CMq": -5.0}
    return scenario_from_dict(
        {
            "body": body,
            "initial": {
                "altitude": 2000.0,
                "speed": 100.0,
                "flight_path_angle": 0.2,
                "angle_of_attack": 0.1,
            },
            "atmosphere": atmosphere or {"model": "constant", "density": 1.2},
            "simulation": {"output_step": 1.0},
        }
    )


def test_parameters_list_every_continuous_key_in_si():
    p = parameters(DEFAULT)
    assert p["initial.altitude"] == 10_000.0
    assert p["initial.flight_path_angle"] == pytest.approx(math.radians(30))
    assert p["body.inertia"] == pytest.approx(100 * (3 * 0.15**2 + 2**2) / 12)
    assert p["atmosphere.density_scale"] == 1.0
    assert set(p) <= set(DEFAULT.units) | {"wind.speed"}
    assert DEFAULT.derived == {"body.inertia", "body.reference_area", "body.aero.CM_alpha"}


def test_nominal_case_reproduces_the_scenario_exactly():
    flight = DEFAULT.simulate()
    impact = simulate_case(DEFAULT, build_case(DEFAULT)).impact
    assert float(impact.x) == float(flight.impact.x)
    assert float(impact.time) == float(flight.impact.time)


def test_derived_keys_follow_their_sources_unless_given():
    case = build_case(DEFAULT, {"body.mass": 200.0, "body.radius": 0.2, "body.aero.CL_alpha": 3.0})
    assert float(case.body.inertia) == pytest.approx(200 * (3 * 0.2**2 + 2**2) / 12, rel=1e-15)
    assert float(case.body.reference_area) == pytest.approx(math.pi * 0.04, rel=1e-15)
    assert float(case.body.aero.CM_alpha) == pytest.approx(-3.0 * 0.1 / 2.0, rel=1e-15)
    given = build_case(DEFAULT, {"body.mass": 200.0, "body.inertia": 5.0})
    assert float(given.body.inertia) == 5.0
    explicit = _constant_density({"inertia": 1.0})
    assert "body.inertia" not in explicit.derived
    assert float(build_case(explicit, {"body.mass": 20.0}).body.inertia) == 1.0


def test_density_scale_equals_a_denser_constant_atmosphere():
    scaled = _constant_density(atmosphere={"model": "constant", "density": 1.2})
    denser = _constant_density(atmosphere={"model": "constant", "density": 1.8})
    a = simulate_case(scaled, build_case(scaled, {"atmosphere.density_scale": 1.5})).impact
    b = simulate_case(denser, build_case(denser)).impact
    np.testing.assert_allclose(
        [a.x, a.time], [b.x, b.time], rtol=1e-10
    )  # 1.2 * 1.5 != 1.8 in binary


def test_scaled_ussa76_multiplies_density_and_pressure_only():
    base, scaled = dj.USSA76(), dj.ScaledAtmosphere(dj.USSA76(), 1.1)
    z = jnp.array([0.0, 11_000.0, 50_000.0])
    np.testing.assert_allclose(scaled.density(z), 1.1 * base.density(z), rtol=1e-15)
    np.testing.assert_allclose(scaled.pressure(z), 1.1 * base.pressure(z), rtol=1e-15)
    np.testing.assert_array_equal(scaled.temperature(z), base.temperature(z))
    with pytest.raises(ValueError, match="atmosphere.density_scale"):
        dj.ScaledAtmosphere(dj.USSA76(), -1.0)


def test_config_density_scale_is_checked():
    with pytest.raises(
        ConfigError,
        match=r"atmosphere.density_scale = 0.0 is not valid: must be a finite number in \(0, ",
    ):
        _constant_density(atmosphere={"model": "constant", "density": 1.2, "density_scale": 0.0})


@pytest.mark.slow  # CI's slow step: the default suite's 15-minute budget
def test_build_case_is_differentiable_and_vmappable():
    s = _constant_density()

    def range_of(cd0):
        return simulate_case(s, build_case(s, {"body.aero.CD0": cd0})).impact.x

    grad = float(jax.grad(range_of)(0.5))
    h = 1e-5
    fd = float((range_of(0.5 + h) - range_of(0.5 - h)) / (2 * h))
    assert grad == pytest.approx(fd, rel=1e-5)
    batch = jax.vmap(range_of)(jnp.array([0.4, 0.5, 0.6]))
    np.testing.assert_allclose(batch[1], range_of(0.5), rtol=1e-12)


def test_unknown_parameter_names_the_key_and_suggests():
    with pytest.raises(ConfigError, match=r"'body.aero.cd0' is not a continuous.*body.aero.CD0"):
        build_case(DEFAULT, {"body.aero.cd0": 0.5})
