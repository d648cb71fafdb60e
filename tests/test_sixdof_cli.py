"""`debrisjax simulate` of 6-DOF configs: the example end to end, and a flat-Earth 6-DOF config
without cross-range motion against the planar model of the same fall (the oracle)."""

import csv
import json

import numpy as np
import pytest

import debrisjax as dj
from debrisjax.cli import main
from debrisjax.sixdof import OBSERVABLES

EXAMPLE = dj.io.default_config_path().with_name("sixdof.toml")

PLANAR = """
[body]
mass = "100 kg"
length = "2 m"
radius = "0.15 m"
cp_cm_distance = "0.1 m"

[body.aero]
model = "full_circle"
CD0 = 0.4
CL_alpha = 2.0
CW = 10.0
CMq = -20.0

[initial]
altitude = "3 km"
speed = "150 m/s"
flight_path_angle = "20 deg"
angle_of_attack = "10 deg"
pitch_rate = "20 deg/s"

[wind]
speed = "5 m/s"

[simulation]
rtol = 1e-11
atol = 1e-11
output_step = "1 s"
"""
SIXDOF = PLANAR.replace("[simulation]", '[simulation]\nmodel = "sixdof"') + (
    '\n[earth]\nmodel = "flat"\n'
)
"""The same fall in 6-DOF: a flat, non-rotating Earth, the downrange axis north (heading 0),
the wind along it, no roll, yaw or lateral rates; Iyy = Izz = the planar pitch inertia."""


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    out = tmp_path_factory.mktemp("sixdof")
    return main(["simulate", str(EXAMPLE), "--out", str(out)]), out


def test_example_writes_summary_trajectory_and_figures(example, capsys):
    code, out = example
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "impact" and summary["model"] == "sixdof"
    for key in (
        "impact_time_s",
        "impact_latitude_deg",
        "impact_longitude_deg",
        "impact_altitude_m",
        "impact_downrange_m",
        "impact_crossrange_m",
        "impact_speed_mps",
        "impact_airspeed_mps",
        "impact_velocity_ned_mps",
        "impact_euler_deg",
        "impact_rates_deg_per_s",
    ):
        assert key in summary
    assert abs(summary["impact_altitude_m"]) < 1e-3
    assert abs(summary["impact_latitude_deg"] - 5.236) < 0.2  # within ~20 km of the site
    assert summary["config"]["site"]["heading"] == pytest.approx(np.radians(93))
    with (out / "trajectory.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t [s]", *(f"{name} [{unit}]" for name, (unit, _) in OBSERVABLES.items())]
    table = np.array(rows[1:], float)
    step = summary["config"]["simulation"]["output_step"]  # samples up to the impact
    assert table[0, 0] == 0.0 and 0 <= summary["impact_time_s"] - table[-1, 0] < step
    assert np.all(np.diff(table[:, 0]) > 0)
    for name in ("track.png", "attitude.png"):
        assert (out / name).stat().st_size > 10_000


def _simulate(text: str, folder) -> dict:
    folder.mkdir()
    (folder / "case.toml").write_text(text)
    assert main(["simulate", str(folder / "case.toml"), "--out", str(folder), "--no-plots"]) == 0
    return json.loads((folder / "summary.json").read_text())


def test_flat_sixdof_reproduces_the_planar_fall(tmp_path):
    """Impact point and time of the planar model (x, t) and of the 6-DOF model over a flat
    Earth (downrange, t) of the same body, release and wind agree to 1e-6; nothing leaves
    the vertical plane."""
    planar = _simulate(PLANAR, tmp_path / "planar")
    sixdof = _simulate(SIXDOF, tmp_path / "sixdof")
    assert sixdof["impact_downrange_m"] == pytest.approx(planar["impact_x_m"], rel=1e-6)
    assert sixdof["impact_time_s"] == pytest.approx(planar["impact_time_s"], rel=1e-6)
    assert sixdof["impact_speed_mps"] == pytest.approx(planar["impact_speed_mps"], rel=1e-6)
    assert abs(sixdof["impact_crossrange_m"]) < 1e-6
    assert planar["impact_x_m"] > 500.0  # a fall that goes somewhere
