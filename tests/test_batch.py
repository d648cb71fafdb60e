"""Batch configs ([[body]]) and `simulate_batch`: vmapped results equal single runs."""

import csv
import json

import jax
import numpy as np
import pytest

import debrisjax as dj
from debrisjax._ensemble import simulate_batch
from debrisjax.cli import main
from debrisjax.io import ConfigError, load_scenario, load_scenarios
from debrisjax.scenario import simulate_keywords

BATCH = """
[[body]]
preset = "sounding_rocket_stage"
[[body]]
preset = "nose_cone"
[[body]]
preset = "sphere"
name = "tank/1"

[initial]
altitude = "10 km"
speed = "300 m/s"
flight_path_angle = "30 deg"
angle_of_attack = "10 deg"
"""


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    """One `debrisjax simulate` of a three-body batch (two aero model types)."""
    folder = tmp_path_factory.mktemp("batch")
    path = folder / "batch.toml"
    path.write_text(BATCH)
    code = main(["simulate", str(path), "--out", str(folder / "out")])
    return code, path, folder / "out"


def _assert_flights_equal(a, b):
    for x, y in zip(jax.tree_util.tree_leaves(a), jax.tree_util.tree_leaves(b), strict=True):
        np.testing.assert_allclose(
            np.asarray(x, float),
            np.asarray(y, float),
            rtol=1e-10,
            atol=1e-7,  # m: ground located to ~1e-9 m
        )


def test_batch_equals_single_runs(batch):
    code, path, out = batch
    assert code == 0
    scenarios = load_scenarios(path)
    assert [s.name for s in scenarios] == ["sounding rocket stage", "nose cone", "tank/1"]
    assert [s.batch_index for s in scenarios] == [0, 1, 2]
    with open(out / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [row["name"] for row in rows] == [s.name for s in scenarios]
    for scenario, row, stem in zip(
        scenarios, rows, ["sounding_rocket_stage", "nose_cone", "tank_1"], strict=True
    ):
        single = scenario.simulate()
        summary = dj.impact_summary(single.impact)
        assert float(row["impact_x_m"]) == pytest.approx(summary["impact_x_m"], rel=1e-10)
        assert row["status"] == "impact"
        saved = json.loads((out / f"summary_{stem}.json").read_text())
        assert saved["impact_time_s"] == pytest.approx(summary["impact_time_s"], rel=1e-10)
        assert saved["config"]["body"]["preset"] == scenario.resolved["body"]["preset"]
        table = np.loadtxt(out / f"trajectory_{stem}.csv", delimiter=",", skiprows=1)
        np.testing.assert_allclose(
            table[:, 1], single.trajectory.columns()["x"], rtol=1e-10, atol=1e-8
        )
    for name in ("trajectories.png", "time_histories.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulate_batch_api_in_input_order(batch):
    _, path, _ = batch
    scenarios = load_scenarios(path)
    order = [2, 0, 1]  # interleaved aero model types come back in input order
    first = scenarios[0]
    kwargs = simulate_keywords(first, saveat=first.output_step, solver=first.solver)
    bodies = [scenarios[i].body for i in order]
    flights = simulate_batch(bodies, first.initial, environment=first.environment(), **kwargs)
    for i, flight in zip(order, flights, strict=True):
        _assert_flights_equal(flight, scenarios[i].simulate())


def test_batch_config_errors(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(BATCH.replace('name = "tank/1"', 'name = "nose cone"'))
    with pytest.raises(ConfigError, match="distinct") as info:
        load_scenarios(path)
    assert info.value.key == "body[2].name"
    path.write_text(BATCH.replace('name = "tank/1"', 'mass = "-1 kg"'))
    with pytest.raises(ConfigError, match=r"^body\[2\]\.mass") as info:
        load_scenarios(path)
    assert info.value.key == "body[2].mass"
    with pytest.raises(ConfigError, match="load_scenarios"):
        load_scenario(path)
    assert main(["validate", str(path)]) == 2


def test_single_body_config_is_one_scenario():
    (scenario,) = load_scenarios(None)
    assert scenario.batch_index is None and scenario.name == load_scenario(None).name
