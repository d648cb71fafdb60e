"""Safety areas: gravity-turn ascent, release states, vacuum impacts, envelope, expected
casualties, reproducibility, per-class solvers, config errors and the `safety-area` command."""

import copy
import dataclasses
import json
import math
import pathlib

import jax
import numpy as np
import pytest

from debrisjax._constants import G0
from debrisjax._status import Status
from debrisjax.cli import main
from debrisjax.io import (
    ConfigError,
    load_safety_config,
    read_nominal_trajectory,
    safety_config_from_dict,
)
from debrisjax.safety import (
    GravityTurn,
    PopulationStrip,
    expected_casualties,
    run_safety_area,
    safety_summary,
    sample_keys,
)

EXAMPLE = pathlib.Path(__file__).parents[1] / "debrisjax" / "examples" / "safety_area.toml"
TRAJECTORY = """# a made-up nominal trajectory, units in the header
time [s],x [km],altitude [km],speed [m/s],flight_path_angle [deg]
0,0,1,200,60
10,1,2.5,180,50
20,2,3.5,160,40
"""
BRICK = {
    "mass": "50 kg",
    "length": "1 m",
    "radius": "0.2 m",
    "aero": {"model": "constant", "CD": 1.0},
}
ASCENT = dict(
    mass=12000.0, thrust=250e3, propellant_mass=9000.0, burn_time=70.0, reference_area=1.13,
    drag_coefficient=0.3, pitch_time=8.0, pitch_kick=math.radians(5.0),
)  # fmt: skip


def vacuum_data(tmp_path) -> dict:
    """Two classes in vacuum: 'still' keeps the vehicle's velocity, 'thrown' gets a Maxwellian
    increment; failures at 5 s (interpolated) and 20 s (a table row). The wind changes the
    air-relative release state but, in vacuum, not the ground-relative motion."""
    (tmp_path / "trajectory.csv").write_text(TRAJECTORY)
    return {
        "launch": {"trajectory": "trajectory.csv"},
        "failure": {"times": ["5 s", "20 s"], "probabilities": [0.01, 0.02]},
        "breakup": {"delta_v": {"dist": "maxwell", "sigma": "30 m/s"}},
        "fragment": [
            {
                "name": "still",
                "count": 3,
                "casualty_area": "2 m^2",
                "body": copy.deepcopy(BRICK),
                "delta_v": {"dist": "fixed", "value": 0.0},
            },
            {
                "name": "thrown",
                "count": 1,
                "casualty_area": "0.5 m^2",
                "body": copy.deepcopy(BRICK),
            },
        ],
        "atmosphere": {"model": "constant", "density": 0.0},
        "wind": {"speed": "-12 m/s"},
        "simulation": {"rtol": 1e-10, "atol": 1e-10},
        "safety": {"samples": 8, "lanes": 8, "bootstrap": 200},
    }


@pytest.fixture(scope="module")
def vacuum(tmp_path_factory):
    folder = tmp_path_factory.mktemp("vacuum")
    config = safety_config_from_dict(vacuum_data(folder), folder)
    return config, run_safety_area(config)


def drag_data() -> dict:
    """The example's gravity-turn ascent, USSA76, two cheap classes (one tumbling, dispersed)."""
    stage = {
        "mass": "20 kg", "length": "1 m", "radius": "0.2 m", "cp_cm_distance": "0.05 m",
        "aero": {"model": "full_circle", "CD0": 0.8, "CL_alpha": 2.0, "CW": 3.8, "CMq": -5.0},
    }  # fmt: skip
    spread = {
        "initial.angle_of_attack": {"dist": "uniform", "low": "0 deg", "high": "360 deg"},
        "body.aero.CD0": {"dist": "normal", "std": 0.08},
    }
    return {
        "launch": {"gravity_turn": {**ASCENT, "pitch_kick": "5 deg"}},
        "failure": {"times": ["15 s", "30 s"]},
        "breakup": {"delta_v": {"dist": "maxwell", "sigma": "15 m/s"}},
        "fragment": [
            {
                "name": "tube",
                "count": 2,
                "casualty_area": "3 m^2",
                "body": stage,
                "dispersion": spread,
            },
            {"name": "ball", "count": 1, "casualty_area": "1 m^2", "body": {"preset": "sphere"}},
        ],
        "simulation": {"rtol": 1e-6, "atol": 1e-9},
        "safety": {"samples": 16, "lanes": 8, "bootstrap": 100},
    }


@pytest.fixture(scope="module")
def drag():
    config = safety_config_from_dict(drag_data())
    run = run_safety_area(config)
    return config, run, safety_summary(config, run)


def vacuum_impact_x(x0, z0, u, w):
    """Range of the vacuum parabola from (x0, z0) with velocity (u, w) to z = 0."""
    t = (w + np.sqrt(w**2 + 2.0 * G0 * z0)) / G0
    return x0 + u * t


# --- nominal trajectory -------------------------------------------------------------------


def test_ballistic_without_thrust_or_drag_is_a_parabola():
    ascent = GravityTurn(
        **{**ASCENT, "thrust": 0.0, "drag_coefficient": 0.0, "pitch_time": 0.0},
        altitude=1000.0, initial_speed=300.0, step=0.1,
    )  # fmt: skip
    trajectory = ascent.simulate(20.0)
    t, kick = trajectory.time, math.radians(5.0)
    u, w = 300.0 * math.sin(kick), 300.0 * math.cos(kick)
    np.testing.assert_allclose(trajectory.x, u * t, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(trajectory.altitude, 1000.0 + w * t - 0.5 * G0 * t**2, rtol=1e-12)
    np.testing.assert_allclose(trajectory.speed, np.hypot(u, w - G0 * t), rtol=1e-12)


def test_vertical_rise_in_vacuum_follows_tsiolkovsky():
    ascent = GravityTurn(**{**ASCENT, "drag_coefficient": 0.0, "pitch_kick": 0.0}, step=0.1)
    trajectory = ascent.simulate(60.0)
    t = trajectory.time
    q, m0, ve = 9000.0 / 70.0, 12000.0, 250e3 / (9000.0 / 70.0)
    m = m0 - q * t
    speed = ve * np.log(m0 / m) - G0 * t
    altitude = ve * (t * np.log(m0) + t + (m * np.log(m) - m0 * np.log(m0)) / q) - 0.5 * G0 * t**2
    np.testing.assert_allclose(trajectory.speed, speed, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(trajectory.altitude, altitude, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(trajectory.x, 0.0, atol=1e-12)
    np.testing.assert_allclose(trajectory.flight_path_angle, np.pi / 2)


def test_gravity_turn_energy_balance_in_vacuum():
    """d(V^2 / 2 + g z)/dt = T V / m: the work of the thrust, through the kick and burn-out."""
    ascent = GravityTurn(**{**ASCENT, "drag_coefficient": 0.0}, step=0.02)
    trajectory = ascent.simulate(90.0)
    t, v = trajectory.time, trajectory.speed
    energy = 0.5 * v**2 + G0 * trajectory.altitude
    mass = 12000.0 - 9000.0 / 70.0 * np.minimum(t, 70.0)
    burn = t <= 70.0  # a node lies at burn-out
    power = 250e3 * v[burn] / mass[burn]
    work = np.sum(np.diff(t[burn]) * 0.5 * (power[1:] + power[:-1]))
    assert energy[burn][-1] - energy[0] == pytest.approx(work, rel=1e-6)
    np.testing.assert_allclose(energy[~burn], energy[burn][-1], rtol=1e-12)  # coast
    gamma = np.degrees(trajectory.flight_path_angle)
    assert gamma[t < 8.0] == pytest.approx(90.0) and 84.0 < gamma[t > 8.0][0] < 85.01
    assert np.all(np.diff(gamma[t > 8.0]) < 0)  # gravity turn: the path bends over


def test_drag_slows_the_ascent_and_csv_matches_the_example():
    vacuum = GravityTurn(**{**ASCENT, "drag_coefficient": 0.0}).simulate(70.0)
    dragged = GravityTurn(**ASCENT).simulate(70.0)
    assert dragged.speed[-1] < vacuum.speed[-1] and dragged.altitude[-1] < vacuum.altitude[-1]
    table = read_nominal_trajectory(EXAMPLE.parent / "launch_trajectory.csv")
    times = np.r_[1.0, 5.3, np.arange(10.0, 70.0, 3.7)]  # not beside the kick (8 s): a jump
    a, b = table.state_at(times), dragged.state_at(times)
    for key, tolerance in [
        ("x", 2.0),
        ("altitude", 2.0),
        ("speed", 0.5),
        ("flight_path_angle", 1e-3),
    ]:
        np.testing.assert_allclose(a[key], b[key], atol=tolerance)


# --- release states and vacuum impacts -----------------------------------------------------


def test_vacuum_impacts_are_parabolas_from_the_release_state(vacuum):
    config, run = vacuum
    nominal = {"x": [500.0, 2000.0], "altitude": [1750.0, 3500.0], "speed": [190.0, 160.0],
               "flight_path_angle": np.radians([55.0, 40.0])}  # fmt: skip
    for key, values in nominal.items():
        np.testing.assert_allclose(run.nominal[key], values, rtol=1e-12)
    for f in range(2):
        still, thrown = run.impacts[f]
        v, gamma = nominal["speed"][f], nominal["flight_path_angle"][f]
        x0, z0 = nominal["x"][f], nominal["altitude"][f]
        expected = vacuum_impact_x(x0, z0, v * np.cos(gamma), v * np.sin(gamma))
        np.testing.assert_allclose(still["impact_x"], expected, rtol=1e-8)
        assert np.all(still["status"] == 0) and np.all(still["delta_v"] == 0.0)
        u = v * np.cos(gamma) + thrown["delta_v"] * np.cos(thrown["delta_v_direction"])
        w = v * np.sin(gamma) + thrown["delta_v"] * np.sin(thrown["delta_v_direction"])
        air = u + 12.0  # air-relative: less the wind of -12 m/s
        np.testing.assert_allclose(thrown["initial.speed"], np.hypot(air, w), rtol=1e-12)
        np.testing.assert_allclose(thrown["initial.flight_path_angle"], np.arctan2(w, air))
        np.testing.assert_allclose(thrown["impact_x"], vacuum_impact_x(x0, z0, u, w), rtol=1e-8)
        assert np.ptp(thrown["impact_x"]) > 100.0


def test_sample_keys_are_the_documented_fold_in_chain(vacuum):
    config, run = vacuum
    thrown = config.fragments[1]
    key = jax.random.fold_in(jax.random.fold_in(jax.random.key(0), 1), thrown.stream)
    for i in (0, 5):
        dv, direction = thrown.breakup.sample(jax.random.fold_in(key, i))
        assert float(dv) == run.impacts[1][1]["delta_v"][i]
        assert float(direction) == run.impacts[1][1]["delta_v_direction"][i]
    keys = sample_keys(0, 1, thrown.stream, [5])
    assert float(thrown.breakup.sample(keys[0])[0]) == run.impacts[1][1]["delta_v"][5]


# --- expected casualties -------------------------------------------------------------------


def test_uniform_population_gives_the_hand_computed_ec(vacuum):
    config, run = vacuum
    rho = 100e-6  # 100 people per km^2
    strip = PopulationStrip([-1e6], [1e6], [rho])
    result = expected_casualties(dataclasses.replace(config, population=strip), run)
    hand = (3 * 2.0 + 1 * 0.5) * rho  # every fragment lands in the strip
    for row in result["failure_times"]:
        assert row["ec"] == pytest.approx(hand, rel=1e-12)
        assert row["ec_interval"] == pytest.approx([hand, hand], rel=1e-12)
        assert [c["hits"] for c in row["classes"]] == [8, 8]
    assert result["total"]["ec"] == pytest.approx(0.03 * hand, rel=1e-12)
    assert result["total"]["failure_probability"] == pytest.approx(0.03)


def test_partial_strip_counts_only_the_fragments_landing_in_it(vacuum):
    config, run = vacuum
    thrown = run.impact_x(0, 1)
    edge = float(np.median(thrown))
    strip = PopulationStrip([edge, edge + 1e6], [edge + 1e6, edge + 2e6], [2e-4, 0.0])
    result = expected_casualties(dataclasses.replace(config, population=strip), run)
    row = result["failure_times"][0]
    still = run.impact_x(0, 0)[0]
    hand = 3 * 2.0 * 2e-4 * (still >= edge) + 0.5 * 2e-4 * np.mean(thrown >= edge)
    assert row["ec"] == pytest.approx(hand, rel=1e-12)
    low, high = row["ec_interval"]
    assert low <= row["ec"] <= high and high > low
    assert row["classes"][1]["hits"] == np.count_nonzero(thrown >= edge)
    assert strip.density_at([edge - 1.0, edge, edge + 1e6, edge + 3e6]).tolist() == [0, 2e-4, 0, 0]


# --- envelope and reproducibility ----------------------------------------------------------


def test_envelope_contains_every_footprint(drag):
    config, run, summary = drag
    inside = lambda inner, outer: outer[0] <= inner[0] and inner[1] <= outer[1]  # noqa: E731
    overall = summary["overall"]
    assert summary["cross_range_m"] is None and "cross-range" in summary["cross_range_note"]
    for f, row in enumerate(summary["failure_times"]):
        assert inside(row["envelope_m"], overall["envelope_m"])
        for c, cls in enumerate(row["classes"]):
            x = run.impact_x(f, c)
            assert cls["impacts"] == x.size == 16 and cls["failed"] == 0
            assert cls["extent_m"] == [x.min(), x.max()]
            assert cls["three_sigma_m"] == pytest.approx(
                [x.mean() - 3 * x.std(ddof=1), x.mean() + 3 * x.std(ddof=1)], rel=1e-9
            )
            for band in ("three_sigma_m", "containment_m"):
                assert inside(cls[band], cls["envelope_m"])
            for band in ("extent_m", "three_sigma_m", "containment_m", "envelope_m"):
                assert inside(cls[band], row[band]) and inside(cls[band], overall[band])
    json.dumps(summary, allow_nan=False)


def test_same_seed_same_draws_whatever_the_class_order_or_sample_count(drag):
    config, run, _ = drag
    data = drag_data()
    data["fragment"] = data["fragment"][::-1]
    reordered = safety_config_from_dict(data)
    other = run_safety_area(reordered, samples=8)
    for f in range(2):
        for c, name in enumerate(run.classes):
            mine, theirs = run.impacts[f][c], other.impacts[f][other.classes.index(name)]
            for key, values in theirs.items():
                np.testing.assert_array_equal(values, mine[key][:8], err_msg=f"{name} {key}")
    reseeded = sample_keys(1, 0, config.fragments[0].stream, [0])
    assert (
        float(config.fragments[0].breakup.sample(reseeded[0])[0]) != run.impacts[0][0]["delta_v"][0]
    )


# --- per-class solver settings -------------------------------------------------------------

DAMPED = {  # light and strongly pitch-damped: a stiff fall (eigenvalue ~ -300 1/s)
    "mass": "0.5 kg", "length": "0.3 m", "radius": "0.05 m", "inertia": "0.0041 kg*m^2",
    "aero": {"model": "full_circle", "CD0": 0.8, "CL_alpha": 1.0, "CW": 1.5, "CM_alpha": -0.3,
             "CMq": -200.0},
}  # fmt: skip


@pytest.mark.slow  # 46 s (a stiff class under tsit5 runs out of steps): CI step 2
def test_a_class_solver_overrides_the_shared_one(tmp_path):
    """Under the shared tsit5 the stiff class runs out of steps (it needs thousands); with its
    own solver = "auto" (rodas5p, decided from its nominal body: hundreds of steps) it lands,
    and the other class keeps the shared solver and its impacts."""
    data = vacuum_data(tmp_path)
    del data["atmosphere"]  # USSA76
    data["fragment"][1]["body"] = DAMPED
    data["simulation"] = {"solver": "tsit5", "rtol": 1e-6, "atol": 1e-9, "max_steps": 1000}
    shared = run_safety_area(safety_config_from_dict(data, tmp_path), samples=2)
    data["fragment"][1]["solver"] = "auto"
    config = safety_config_from_dict(data, tmp_path)
    own = run_safety_area(config, samples=2)
    assert shared.solvers == ("tsit5", "tsit5") and own.solvers == ("tsit5", "rodas5p")
    for f in range(2):
        assert np.all(shared.impacts[f][1]["status"] == Status.MAX_STEPS)
        assert np.all(own.impacts[f][1]["status"] == Status.IMPACT)
        np.testing.assert_array_equal(
            own.impacts[f][0]["impact_x"], shared.impacts[f][0]["impact_x"]
        )
    assert config.resolved["simulation"]["solver"] == "tsit5"
    assert config.resolved["fragment"][1]["solver"] == "auto"
    assert "solver" not in config.resolved["fragment"][0]
    classes = safety_summary(config, own)["failure_times"][0]["classes"]
    assert [c["solver"] for c in classes] == ["tsit5", "rodas5p"]


# --- config errors --------------------------------------------------------------------------


def _set(data: dict, path: list, value):
    table = data
    for key in path[:-1]:
        table = table[key]
    if value is None:
        del table[path[-1]]
    else:
        table[path[-1]] = value


@pytest.mark.parametrize(
    "path, value, key, words",
    [
        (["fragment", 1, "body", "mass"], "-1 kg", "fragment[1].body.mass", "thrown"),
        (["fragment", 0, "count"], 0, "fragment[0].count", "integer >= 1"),
        (["fragment", 0, "casualty_area"], "2 m", "fragment[0].casualty_area", "area"),
        (["fragment", 1, "name"], "still", "fragment[1].name", "distinct"),
        (["fragment", 0, "dispersion"], {"initial.speed": {"dist": "normal", "std": 1.0}},
         'fragment[0].dispersion."initial.speed"', "breakup"),
        (["fragment", 0, "dispersion"], {"body.mas": {"dist": "normal", "std": 1.0}},
         "fragment[0].dispersion.body.mas", "did you mean 'body.mass'"),
        (["failure", "times"], ["20 s", "5 s"], "failure.times[1]", "strictly increasing"),
        (["failure", "times"], ["5 s", "30 s"], "failure.times", "[0, 20] s"),
        (["failure", "probabilities"], [0.7, 0.6], "failure.probabilities", "sum 1.3 > 1"),
        (["failure", "probabilities"], [0.1], "failure.probabilities", "2 numbers"),
        (["breakup", "delta_v"], {"dist": "maxwel", "sigma": 1.0}, "breakup.delta_v.dist",
         "did you mean 'maxwell'"),
        (["breakup", "delta_v"], {"dist": "maxwell", "sigma": "-1 m/s"},
         "breakup.delta_v.sigma", "> 0"),
        (["breakup", "delta_v", "sigma"], "1 m", "breakup.delta_v.sigma", "a speed"),
        (["safety", "containment"], 1.5, "safety.containment", "(0, 1)"),
        (["safety", "sample"], 3, "safety.sample", "did you mean 'samples'"),
        (["launch", "gravity_turn"], {}, "launch", "exactly one"),
        (["population"], {"strip": "nowhere.csv"}, "population.strip", "not found"),
        (["simulation", "rtol"], 2.0, "simulation.rtol", "[1e-14, 0.01]"),
        (["fragment", 1, "solver"], "rodas", "fragment[1].solver",
         "= 'rodas': expected one of 'tsit5', 'dopri5', 'dopri8', 'kvaerno3', 'kvaerno4', "
         "'kvaerno5', 'ros23', 'rodas5p', 'auto' (did you mean 'rodas5p'?)"),
        (["fragment", 0, "rtol"], 0.0, "fragment[0].rtol", "[1e-14, 0.01]"),
        (["fragment", 0, "atol"], "1 m", "fragment[0].atol", "dimensionless"),
        (["fragment", 0, "max_steps"], 0, "fragment[0].max_steps", "integer >= 1"),
    ],
)  # fmt: skip
def test_config_errors_name_the_key(tmp_path, path, value, key, words):
    data = vacuum_data(tmp_path)
    data["fragment"][0]["dispersion"] = {}
    _set(data, path, value)
    with pytest.raises(ConfigError) as error:
        safety_config_from_dict(data, tmp_path)
    assert error.value.key == key
    assert key.split(".")[0] in str(error.value) and words in str(error.value)


def test_gravity_turn_and_csv_errors(tmp_path):
    data = vacuum_data(tmp_path)
    data["launch"] = {"gravity_turn": {**ASCENT, "thrust": "100 kN"}}
    with pytest.raises(ConfigError, match="lift-off weight") as error:
        safety_config_from_dict(data, tmp_path)
    assert error.value.key == "launch.gravity_turn.thrust"
    data["launch"] = {"gravity_turn": {**ASCENT, "propellant_mass": "13 t"}}
    with pytest.raises(ConfigError, match=r"propellant_mass = 13000.0: must be in \[0, mass"):
        safety_config_from_dict(data, tmp_path)
    (tmp_path / "bad.csv").write_text(TRAJECTORY.replace("speed [m/s]", "speed [m]"))
    data["launch"] = {"trajectory": "bad.csv"}
    with pytest.raises(ConfigError, match=r"'speed \[m\]': \[m\] is not a unit of speed"):
        safety_config_from_dict(data, tmp_path)
    (tmp_path / "strip.csv").write_text("x_min,x_max,density\n0,10,1\n5,20,1\n")
    data = vacuum_data(tmp_path)
    data["population"] = {"strip": "strip.csv"}
    with pytest.raises(ConfigError, match=r"x_min\[1\] = 5.0: cells must be sorted"):
        safety_config_from_dict(data, tmp_path)


def test_example_config_loads():
    config = load_safety_config(EXAMPLE)
    assert [f.name for f in config.fragments] == ["interstage", "pressure tank", "nose cone"]
    assert config.population is not None and config.probabilities.sum() == pytest.approx(0.02)
    assert config.failure_times.tolist() == [10.0, 20.0, 30.0, 40.0, 50.0, 60.0]


# --- command line ---------------------------------------------------------------------------

CLI_CONFIG = """
[launch]
trajectory = "trajectory.csv"
[failure]
times = ["5 s", "20 s"]
[breakup]
delta_v = { dist = "fixed", value = 0 }
[[fragment]]
name = "still"
count = 3
casualty_area = "2 m^2"
[fragment.body]
mass = "50 kg"
length = "1 m"
radius = "0.2 m"
[fragment.body.aero]
model = "constant"
CD = 1.0
[population]
strip = "strip.csv"
[safety]
lanes = 8
[atmosphere]
model = "constant"
density = 0
[simulation]
rtol = 1e-10
atol = 1e-10
"""


def test_cli_writes_the_results_and_exit_codes(tmp_path):
    (tmp_path / "trajectory.csv").write_text(TRAJECTORY)
    (tmp_path / "strip.csv").write_text("x_min [km],x_max [km],density [1/km^2]\n-1000,1000,50\n")
    config = tmp_path / "safety.toml"
    config.write_text(CLI_CONFIG)
    out = tmp_path / "out"
    assert (
        main(["safety-area", str(config), "--out", str(out), "--samples", "3", "--seed", "4"]) == 0
    )
    summary = json.loads((out / "safety_area.json").read_text())
    assert summary["samples_per_class"] == 3 and summary["seed"] == 4
    x = vacuum_impact_x(
        500.0, 1750.0, 190.0 * np.cos(np.radians(55.0)), 190.0 * np.sin(np.radians(55.0))
    )
    assert summary["failure_times"][0]["extent_m"] == pytest.approx([x, x], rel=1e-8)
    casualties = json.loads((out / "casualties.json").read_text())
    assert casualties["failure_times"][1]["ec"] == pytest.approx(3 * 2.0 * 50e-6)
    assert casualties["total"] is None  # no failure probabilities given
    rows = (out / "safety_area.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 2 + 1 and rows[-1].startswith(",overall,")
    assert len((out / "impacts.csv").read_text().splitlines()) == 1 + 2 * 3
    assert (out / "envelope.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    config.write_text(CLI_CONFIG + "max_steps = 2\n")
    assert main(["safety-area", str(config), "--out", str(out), "--samples", "2"]) == 1
    summary = json.loads((out / "safety_area.json").read_text())
    assert summary["overall"]["failed"] == 4 and summary["overall"]["envelope_m"] is None
    assert "max_steps" in (out / "impacts.csv").read_text()

    config.write_text(CLI_CONFIG.replace("count = 3", 'count = "three"'))
    assert main(["safety-area", str(config), "--out", str(out)]) == 2
    assert main(["safety-area", str(config), "--out", str(out), "--samples", "1"]) == 2
