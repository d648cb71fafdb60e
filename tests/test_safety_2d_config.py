"""6-DOF safety-area configs: the tables they add and the refusals (every error names its key)."""

import copy
import pathlib
import tomllib

import pytest

from debrisjax.io import ConfigError, safety_config_from_dict

EXAMPLES = pathlib.Path(__file__).parent.parent / "debrisjax" / "examples"
EXAMPLE = tomllib.loads((EXAMPLES / "safety_area_2d.toml").read_text())
PLANAR = tomllib.loads((EXAMPLES / "safety_area.toml").read_text())


def _load(data):
    return safety_config_from_dict(copy.deepcopy(data), EXAMPLES)


@pytest.mark.parametrize("table", ["site", "earth", "dispersion"])
def test_planar_configs_refuse_sixdof_tables(table):
    with pytest.raises(ConfigError, match=rf"^{table}: \[{table}\] is read by 6-DOF safety"):
        _load({**PLANAR, table: EXAMPLE.get(table, {})})


def test_sixdof_config_needs_the_site():
    data = {k: v for k, v in EXAMPLE.items() if k != "site"}
    with pytest.raises(ConfigError, match="site is missing: a 6-DOF safety config needs"):
        _load(data)


@pytest.mark.parametrize(
    ("site", "message"),
    [
        ({"latitude": "5 deg", "longitude": "-52 deg"}, "azimuth"),
        ({"latitude": "95 deg", "longitude": "0 deg", "azimuth": "0 deg"}, "site.latitude"),
        ({"latitude": "5 deg", "longitude": "0 deg", "azimuth": "1 m"}, "site.azimuth"),
    ],
)
def test_site_errors_name_the_key(site, message):
    with pytest.raises(ConfigError, match=message):
        _load({**EXAMPLE, "site": site})


def test_failures_below_the_sites_ground_are_refused():
    """The ground of a 6-DOF safety config is site.altitude: a failure below it is refused."""
    site = {**EXAMPLE["site"], "altitude": "100 km"}
    with pytest.raises(ConfigError, match=r"not above site.altitude = 100000.0 m") as info:
        _load({**EXAMPLE, "site": site})
    assert info.value.key == "failure.times[0]"


def test_a_key_in_both_dispersions_is_refused():
    data = copy.deepcopy(EXAMPLE)
    data["fragment"][0]["dispersion"]["wind.rotation"] = {"dist": "normal", "std": 0.1}
    with pytest.raises(ConfigError, match=r'fragment\[0\]\.dispersion\."wind\.rotation": also in'):
        _load(data)


def test_planar_population_is_a_strip_sixdof_a_grid():
    with pytest.raises(ConfigError, match="population.grid"):
        _load({**PLANAR, "population": {"grid": "population_grid.csv"}})
    with pytest.raises(ConfigError, match="population.strip"):
        _load({**EXAMPLE, "population": {"strip": "population_strip.csv"}})


def _one_class_example(folder: pathlib.Path) -> pathlib.Path:
    """The 2-D example with its second class only (one compiled solve: a fast CLI test)."""
    text = (EXAMPLES / "safety_area_2d.toml").read_text()
    first = text.index("[[fragment]]")
    text = text[:first] + text[text.index("[[fragment]]", first + 1) :]
    for name in ("launch_trajectory.csv", "population_grid.csv"):
        text = text.replace(f'"{name}"', f'"{EXAMPLES / name}"')
    path = folder / "one_class.toml"
    path.write_text(text)
    return path


def test_cli_runs_the_2d_example(tmp_path, capsys):
    import json

    from debrisjax.cli import main

    config = _one_class_example(tmp_path)
    code = main(["safety-area", str(config), "--samples", "6", "--out", str(tmp_path / "out")])
    out = capsys.readouterr().out
    assert code == 0 and "safety area:" in out and "Ec per launch" in out
    for name in ("safety_area.json", "safety_area.geojson", "safety_area.kml", "impacts.csv",
                 "casualties.json", "envelope.png", "safety_area.html"):  # fmt: skip
        assert (tmp_path / "out" / name).is_file(), name
    summary = json.loads((tmp_path / "out" / "safety_area.json").read_text())
    assert summary["model"] == "sixdof" and len(summary["failure_times"]) == 3
    assert [c["name"] for c in summary["failure_times"][0]["classes"]] == ["pressure tank"]
    casualties = json.loads((tmp_path / "out" / "casualties.json").read_text())
    assert casualties["population"].endswith("population_grid.csv")


def test_real_6dof_samples_do_not_depend_on_the_sample_count():
    import dataclasses

    import numpy as np

    from debrisjax._status import Status
    from debrisjax.safety import run_sixdof_safety_area

    config = _load(EXAMPLE)
    config = dataclasses.replace(
        config, fragments=config.fragments[1:], failure_times=config.failure_times[:1]
    )
    few = run_sixdof_safety_area(config, samples=3, lanes=4).impacts[0][0]
    more = run_sixdof_safety_area(config, samples=6, lanes=4).impacts[0][0]
    for key, column in few.items():  # bitwise: the keys, draws and solves are per sample
        assert np.array_equal(column, more[key][:3], equal_nan=True), key
    assert np.all(few["status"] == Status.IMPACT) and np.all(np.isfinite(few["impact_x"]))
    # the shared [dispersion] reaches the class: the wind draws differ per sample
    assert np.unique(more["wind.rotation"]).size == 6
