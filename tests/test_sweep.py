"""`debrisjax sweep`: one vmapped run per value, equal to one-by-one runs."""

import csv
import tomllib

import pytest

import debrisjax as dj
from debrisjax.cli import main
from debrisjax.cli._sweep import parse_values, sweep_scenarios
from debrisjax.io import ConfigError, scenario_from_dict

DEFAULT = dj.io.default_config_path()


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    code = main(
        [
            "sweep",
            str(DEFAULT),
            "--param",
            "body.aero.CD0",
            "--values",
            "0.3,0.7",
            "--out",
            str(out),
        ]
    )
    return code, out


def test_sweep_equals_one_by_one(sweep):
    code, out = sweep
    assert code == 0
    with open(out / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [row["value"] for row in rows] == ["0.3", "0.7"]
    data = tomllib.loads(DEFAULT.read_text())
    for row, cd0 in zip(rows, (0.3, 0.7), strict=True):
        assert float(row["body.aero.CD0"]) == cd0
        data["body"]["aero"]["CD0"] = cd0
        single = dj.impact_summary(scenario_from_dict(data, DEFAULT.parent).simulate().impact)
        for key in ("impact_x_m", "impact_time_s", "impact_speed_mps", "apogee_m"):
            assert float(row[key]) == pytest.approx(single[key], rel=1e-10)
    assert float(rows[0]["impact_x_m"]) > float(rows[1]["impact_x_m"])  # more drag, less range
    for name in ("trajectories.png", "time_histories.png", "sweep_metrics.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_values_with_units_and_ranges():
    assert parse_values("0.3, 0.5", None) == [0.3, 0.5]
    assert parse_values("5 km,10 km", None) == ["5 km", "10 km"]
    assert parse_values(None, "1:2:3") == [1.0, 1.5, 2.0]
    scenarios = sweep_scenarios(DEFAULT, "initial.altitude", parse_values(None, "5 km:6 km:3"))
    assert [s.initial.altitude for s in scenarios] == pytest.approx([5000.0, 5500.0, 6000.0])
    with pytest.raises(ConfigError, match="A:B:N"):
        parse_values(None, "1:2")


def test_sweep_errors(tmp_path, capsys):
    out = str(tmp_path)
    assert (
        main(["sweep", str(DEFAULT), "--param", "body.aero.model", "--values", "1", "--out", out])
        == 2
    )
    assert (
        main(
            ["sweep", str(DEFAULT), "--param", "initial.altitude", "--values", "5 kg", "--out", out]
        )
        == 2
    )
    err = capsys.readouterr().err
    assert "initial.altitude" in err and "Traceback" not in err
