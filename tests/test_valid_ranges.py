"""One table of valid ranges (`debrisjax._ranges`): concrete checks and traced statuses agree."""

import copy
import math
import operator
import pathlib
import re

import diffrax
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import debrisjax as dj
from debrisjax._ranges import CONFIG_ONLY_KEYS, INPUT_KEYS, RANGES, Checked, check, under
from debrisjax.dynamics import AbstractModel, PlanarModel
from debrisjax.io import ConfigError, load_scenario, scenario_from_dict

_RELEASE = dj.InitialConditions(
    altitude=1500.0, speed=80.0, flight_path_angle=0.2, angle_of_attack=0.3
)
_FLAT = np.array(
    [
        [a, 0.4 * math.sin(2 * math.radians(a)), 0.5 + math.sin(math.radians(a)) ** 2, 0.0]
        for a in range(0, 360, 30)
    ]
)
_TABLE = dj.TabulatedAero(*(jnp.asarray(c) for c in _FLAT.T), CMq=-1.0)

CASES = {
    "full_circle": (
        dj.Body(50.0, 1.5, 0.2, dj.FullCircleAero(0.4, 2.0, 5.0, -0.2, CMq=-5.0)),
        dj.Environment(dj.ConstantDensity(1.2), dj.ConstantWind(3.0), dj.ConstantGravity()),
    ),
    "constant": (
        dj.Body(50.0, 1.5, 0.2, dj.ConstantDragAero(0.8)),
        dj.Environment(
            dj.Exponential(1.2, 8500.0),
            dj.ProfileWind(jnp.array([0.0, 5000.0]), jnp.array([1.0, 10.0])),
            dj.InverseSquareGravity(),
        ),
    ),
    "table": (
        dj.Body(50.0, 1.5, 0.2, _TABLE),
        dj.Environment(dj.ScaledAtmosphere(dj.USSA76(), 1.1), ground_altitude=100.0),
    ),
    "linear": (dj.Body(50.0, 1.5, 0.2, dj.LinearAero(0.4, 2.0, -0.2, CMq=-5.0)), dj.Environment()),
}


class _Inputs(eqx.Module):
    body: dj.Body
    initial: dj.InitialConditions
    env: dj.Environment
    rtol: jax.Array
    atol: jax.Array
    max_time: jax.Array


def _traced(case):
    body, env = CASES[case]
    inputs = _Inputs(body, _RELEASE, env, 1e-6, 1e-8, 600.0)
    return jax.tree_util.tree_map(lambda leaf: jnp.asarray(leaf, float), inputs)


def _fields(inputs):
    release = inputs.env.release_range()
    return (
        under("body", inputs.body.checked_fields())
        + under("initial", inputs.initial.checked_fields())
        + under("env", inputs.env.checked_fields())
        + tuple(Checked(f"simulation.{name}", name) for name in ("rtol", "atol", "max_time"))
        + (
            Checked("simulation.ground_altitude", "env.ground_altitude", inputs.env.ground_range()),
            Checked("initial.altitude", "initial.altitude", release),
        )
    )


@eqx.filter_jit
def _solve(inputs):
    return dj.simulate(
        inputs.body,
        inputs.initial,
        inputs.env,
        stepsize_controller=diffrax.PIDController(rtol=inputs.rtol, atol=inputs.atol),
        max_time=inputs.max_time,
    ).impact


def _outside(valid):
    """Values just outside the range on each finite side (by 1e-12 relative, at least 1e-300:
    XLA on CPU flushes subnormal numbers to zero), and NaN."""
    out = [math.nan]
    low, high = float(valid.low), float(valid.high)
    step = lambda x: max(abs(x) * 1e-12, 1e-300)  # noqa: E731
    if math.isfinite(low):
        out.append(low - step(low) if valid.low_inclusive else low)
    if math.isfinite(high):
        out.append(high + step(high) if valid.high_inclusive else high)
    return out


def _set(inputs, path, value):
    get = operator.attrgetter(path)
    old = jnp.asarray(get(inputs))
    new = jnp.full_like(old, value) if old.ndim == 0 else old.at[(0,) * old.ndim].set(value)
    return eqx.tree_at(get, inputs, new)


def test_every_key_in_the_table_is_walked():
    from test_sixdof_ranges import sixdof_keys

    walked = {f.key for case in CASES for f in _fields(_traced(case))} | sixdof_keys()
    untraced = {"simulation.output_step", *CONFIG_ONLY_KEYS}  # output times, config-only keys
    assert walked == set(RANGES) - untraced


@pytest.mark.parametrize("case", list(CASES))
def test_traced_out_of_range_values_are_non_physical(case):
    """Each field just outside its range, all in one vmapped batch beside the nominal fall."""
    nominal = _traced(case)
    variants = [(f, v) for f in _fields(nominal) for v in _outside(f.range)]
    batch = [nominal] + [_set(nominal, f.path, v) for f, v in variants]
    impact = jax.vmap(_solve)(jax.tree_util.tree_map(lambda *x: jnp.stack(x), *batch))
    assert int(impact.status[0]) == dj.Status.IMPACT
    for lane, (field, value) in enumerate(variants, start=1):
        assert int(impact.status[lane]) == dj.Status.NON_PHYSICAL, (field.key, value)
        assert INPUT_KEYS[int(impact.invalid_input[lane])] == field.key, (field.key, value)
        # ... and the concrete check refuses the same value, naming the key
        with pytest.raises(ValueError, match=re.escape(field.key)):
            check(field.key, value, field.valid)


@pytest.mark.parametrize("example", ["default.toml", "footprint.toml"])
def test_config_refuses_what_the_solver_calls_non_physical(example):
    """Every continuous parameter of a config, set just outside its range, is refused by the
    config reader with a message naming that key."""
    examples = pathlib.Path(dj.__file__).parent / "examples"
    scenario = load_scenario(examples / example)
    for key in scenario.parameters():
        if key in scenario.derived:
            continue
        for bad in _outside(RANGES[key]):
            config = copy.deepcopy(scenario.resolved)
            config.pop("dispersion", None)
            *tables, name = key.split(".")
            target = config
            for part in tables:
                target = target[part]
            target[name] = bad
            with pytest.raises(ConfigError, match=re.escape(key)):
                scenario_from_dict(config, examples)


def test_infinite_drag_is_non_physical_not_max_steps():
    impact = _solve(_set(_traced("full_circle"), "body.aero.CD0", math.inf))
    assert int(impact.status) == dj.Status.NON_PHYSICAL
    assert INPUT_KEYS[int(impact.invalid_input)] == "body.aero.CD0"


@pytest.mark.slow  # 52 s (reverse mode under vmap, three configurations): CI step 2
def test_vmapped_gradient_survives_bad_lanes():
    """A lane with mass 1e-300 or NaN is non_physical; the other lanes' gradients, and the
    gradient of a shared parameter over the masked batch, are those of the good lanes alone."""
    body, env = CASES["full_circle"]

    def impact_x(cd0, mass):
        aero = dj.FullCircleAero(cd0, 2.0, 5.0, -0.2, CMq=-5.0)
        impact = dj.simulate(
            dj.Body(mass, 1.5, 0.2, aero), _RELEASE, dj.Environment(atmosphere=env.atmosphere)
        )
        return impact.impact.x, impact.impact.status

    masses = jnp.array([50.0, 1e-300, jnp.nan, 80.0])
    x, status = jax.vmap(impact_x, in_axes=(None, 0))(0.4, masses)
    assert list(np.asarray(status)) == [0, 4, 4, 0]
    lanes = jax.vmap(jax.grad(lambda c, m: impact_x(c, m)[0]), in_axes=(None, 0))(0.4, masses)
    assert np.all(np.isfinite(lanes)) and lanes[1] == 0.0 and lanes[2] == 0.0

    def masked_total(cd0):
        x, status = jax.vmap(impact_x, in_axes=(None, 0))(cd0, masses)
        return jnp.sum(jnp.where(status == 0, x, 0.0))

    shared = jax.grad(masked_total)(0.4)
    np.testing.assert_allclose(shared, lanes[0] + lanes[3], rtol=1e-12)
    h = 1e-5
    fd = (masked_total(0.4 + h) - masked_total(0.4 - h)) / (2 * h)
    np.testing.assert_allclose(shared, fd, rtol=1e-4)


class _Runaway(AbstractModel):
    """The planar model plus a forward push du/dt = u^2 / (100 m): u blows up in finite time
    (u0 / 100 m)^-1 s, the oracle of a diverged solve."""

    planar: PlanarModel = PlanarModel()

    def initial_state(self, body, initial, env):
        return self.planar.initial_state(body, initial, env)

    def vector_field(self, t, state, body, env):
        rates = self.planar.vector_field(t, state, body, env)
        return eqx.tree_at(lambda r: r.u, rates, rates.u + state.u**2 / 100.0)

    def observables(self, t, state, body, env):
        return self.planar.observables(t, state, body, env)

    def altitude(self, t, state):
        return self.planar.altitude(t, state)

    def vertical_speed(self, t, state, body, env):
        return self.planar.vertical_speed(t, state, body, env)

    def check_environment(self, env):
        self.planar.check_environment(env)

    def extra_event(self, body, env):
        return self.planar.extra_event(body, env)


def test_diverged_solve_is_a_solver_failure():
    body, _ = CASES["full_circle"]
    impact = dj.simulate(body, _RELEASE, model=_Runaway(), max_steps=4096).impact
    assert int(impact.status) == dj.Status.SOLVER_FAILURE
    assert -1 <= int(impact.full_rotations) < 2**31


def test_tolerances_are_bounded():
    body, _ = CASES["full_circle"]
    for key, value in [("rtol", 1.0), ("atol", 1.0), ("rtol", 0.0), ("atol", -1e-9)]:
        controller = diffrax.PIDController(**{"rtol": 1e-8, "atol": 1e-8, key: value})
        with pytest.raises(ValueError, match=f"simulation.{key} = "):
            dj.simulate(body, _RELEASE, stepsize_controller=controller)


def test_a_controller_without_tolerances_is_refused():
    body, _ = CASES["full_circle"]
    with pytest.raises(ValueError, match="stepsize_controller with rtol and atol"):
        dj.simulate(body, _RELEASE, stepsize_controller=diffrax.ConstantStepSize())
    with pytest.raises(ValueError, match="ConstantStepSize"):
        dj.check_inputs(_RELEASE, stepsize_controller=diffrax.ConstantStepSize())


@pytest.mark.parametrize(
    ("gravity", "speed", "apogee"),
    [
        (dj.ConstantGravity(), 2000.0, 990e3 + 2000.0**2 / (2 * 9.80665)),
        (dj.InverseSquareGravity(), 2000.0, None),
        (dj.InverseSquareGravity(), 12_000.0, math.inf),
    ],
)
def test_leaving_the_atmosphere_is_out_of_atmosphere_with_the_true_apogee(gravity, speed, apogee):
    """Released upward at 990 km, still climbing above the model's 1000 km top at max_time:
    the apogee is the ballistic one (energy conservation in vacuum), not the release."""
    body, _ = CASES["full_circle"]
    up = dj.InitialConditions(altitude=990e3, speed=speed, flight_path_angle=math.pi / 2)
    impact = dj.simulate(
        body, up, dj.Environment(gravity=gravity), max_time=60.0, solver="dopri8"
    ).impact
    assert int(impact.status) == dj.Status.OUT_OF_ATMOSPHERE
    if apogee is None:  # 1/(R + z_a) = 1/(R + z0) - v0^2 / (2 g0 R^2)
        radius, g0 = gravity.radius, gravity.g0
        apogee = 1.0 / (1.0 / (radius + 990e3) - speed**2 / (2 * g0 * radius**2)) - radius
    if math.isinf(apogee):
        assert math.isinf(float(impact.apogee))
    else:
        assert float(impact.apogee) == pytest.approx(apogee, rel=1e-6)


def test_footprint_draws_outside_the_ranges_are_non_physical():
    """The issue's case: CD0 ~ N(0.4, 0.5), release speed and altitude drawn across zero.
    No draw below a bound is counted as an impact; its failure names the key and the range."""
    from debrisjax.montecarlo import ChunkJob

    examples = pathlib.Path(dj.__file__).parent / "examples"
    config = copy.deepcopy(load_scenario(examples / "footprint.toml").resolved)
    config["dispersion"] = {
        "body.aero.CD0": {"dist": "normal", "std": 0.5},
        "initial.speed": {"dist": "normal", "std": "400 m/s"},
        "initial.altitude": {"dist": "normal", "std": "8 km"},
    }
    scenario = scenario_from_dict(config, examples)
    job = ChunkJob(scenario, 1, 128, 128, 64, "test")
    columns = job.solve(0, job.solver())
    bad = {
        "body.aero.CD0": columns["body.aero.CD0"] < 0,
        "initial.speed": columns["initial.speed"] < 0,
        "initial.altitude": columns["initial.altitude"] <= 0,
    }
    assert all(mask.any() for mask in bad.values())  # the draw reaches every bound
    for key, mask in bad.items():
        assert np.all(columns["status"][mask] == "non_physical"), key
    first = np.select(list(bad.values()), list(bad), default="")
    for lane in np.flatnonzero(first != ""):
        assert columns["failure"][lane].startswith(f"non_physical: {first[lane]} = ")
        assert "is not valid: must be a finite number in" in columns["failure"][lane]
    good = ~np.any(list(bad.values()), axis=0)
    assert np.all(columns["status"][good] == "impact")
