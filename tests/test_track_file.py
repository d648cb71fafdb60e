"""Track files (`debrisjax.io.load_track`): units, unwrapping, a simulated trajectory.csv as a
track, and every bad file an error naming its line and column."""

import csv
import math

import numpy as np
import pytest

import debrisjax as dj
from debrisjax.cli import main
from debrisjax.io import ConfigError, load_track

DROP_TEST = dj.io.default_config_path().with_name("drop_test.toml")


def _write(tmp_path, text: str, name: str = "track.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_trajectory_csv_of_simulate_loads_as_a_track(tmp_path):
    assert main(["simulate", str(DROP_TEST), "--out", str(tmp_path), "--no-plots"]) == 0
    with open(tmp_path / "trajectory.csv", newline="") as f:
        rows = list(csv.reader(f))
    table = {name.split(" [")[0]: np.array([float(r[i]) for r in rows[1:]]) for i, name in
             enumerate(rows[0])}  # fmt: skip
    track = load_track(tmp_path / "trajectory.csv")
    assert track.columns == ("x", "z", "theta")
    assert track.sigma == {"x": None, "z": None, "theta": None}
    np.testing.assert_array_equal(track.t, table["t"])
    for name in track.columns:
        np.testing.assert_array_equal(track.values[name], table[name])
    # the drop test's pitch goes from +40 deg to about -58 deg (docs of the example)
    assert math.degrees(track.values["theta"][0]) == pytest.approx(40.0)
    assert -70.0 < math.degrees(track.values["theta"][-1]) < -50.0


def test_units_convert_to_the_same_track(tmp_path):
    t = [0.0, 0.25, 0.5, 0.75]
    x = [0.0, 3.0, 5.5, 7.25]
    theta = [0.7, 0.2, -0.4, -1.0]
    si = _write(
        tmp_path,
        "t [s],x [m],theta [rad],sigma_x [m]\n"
        + "".join(f"{a!r},{b!r},{c!r},0.05\n" for a, b, c in zip(t, x, theta, strict=True)),
        "si.csv",
    )
    other = _write(
        tmp_path,
        "t [ms], x [ft], theta [deg], sigma_x [cm]\n"
        + "".join(
            f"{a * 1e3!r},{b / 0.3048!r},{math.degrees(c)!r},5\n"
            for a, b, c in zip(t, x, theta, strict=True)
        ),
        "other.csv",
    )
    a, b = load_track(si), load_track(other)
    np.testing.assert_allclose(b.t, t, rtol=1e-14)
    for name in ("x", "theta"):
        np.testing.assert_allclose(b.values[name], a.values[name], rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(b.sigma["x"], 0.05, rtol=1e-14)
    assert a.sigma["theta"] is None


def test_theta_is_unwrapped_over_full_turns(tmp_path):
    """A steady pitch-down through -180 deg, written wrapped to (-180, 180]: the track holds the
    continuous angle it was made from."""
    truth = np.linspace(-150.0, -250.0, 6)
    wrapped = (truth + 180.0) % 360.0 - 180.0
    assert np.ptp(wrapped) > 180.0  # the file has the jump
    path = _write(
        tmp_path, "t [s],theta [deg]\n" + "".join(f"{i},{v}\n" for i, v in enumerate(wrapped))
    )
    np.testing.assert_allclose(np.degrees(load_track(path).values["theta"]), truth, atol=1e-12)


def test_ignored_columns_and_comments(tmp_path):
    path = _write(
        tmp_path,
        "# a comment line\n\nt [s],u [m/s],z [km],alpha [deg]\n0,1,0.040,5\n0.1,1,0.039,6\n",
    )
    track = load_track(path)
    assert track.columns == ("z",)
    np.testing.assert_allclose(track.values["z"], [40.0, 39.0])


GOOD = "t [s],x [m],theta [deg]\n0,0,40\n0.1,1,30\n0.2,2,20\n"


@pytest.mark.parametrize(
    ("text", "needles"),
    [
        ("t [s],x [m]\n0,0\n0.2,1\n0.1,2\n", ["line 4, column 1 (t)", "not after"]),
        ("t [s],x [m]\n0,0\n0.1,1\n0.1,2\n", ["line 4, column 1 (t)"]),
        ("t [s],x [m]\n0,0\n0.1,nan\n0.2,2\n", ["line 3, column 2 (x)", "finite"]),
        ("t [s],x [m]\n0,0\n0.1,inf\n", ["line 3, column 2 (x)", "finite"]),
        ("t [s],x [m]\n0,0\n0.1,abc\n", ["line 3, column 2 (x)", "not a number"]),
        ("t [s],x [m]\n0,0\n0.1\n", ["line 3, column 2 (x)", "missing"]),
        ("t [s],x [furlongs_per_fortnight]\n0,0\n0.1,1\n", ["line 1, column 2", "unit of length"]),
        ("t [s],x [kg]\n0,0\n0.1,1\n", ["line 1, column 2", "unit of length"]),
        ("t [m],x [m]\n0,0\n0.1,1\n", ["line 1, column 1", "unit of time"]),
        ("t [s],theta [m]\n0,0\n0.1,1\n", ["line 1, column 2", "unit of angle"]),
        ("t [s],y [m]\n0,0\n0.1,1\n", ["line 1, column 2", "unknown column 'y'", "theta"]),
        ("t [s],x [m],sigma_z [m]\n0,0,1\n0.1,1,1\n", ["column 3 (sigma_z)", "without"]),
        ("t [s],x [m],sigma_x [m]\n0,0,1\n0.1,1,0\n", ["line 3, column 3 (sigma_x)", "positive"]),
        ("t [s],x [m],x [ft]\n0,0,1\n0.1,1,1\n", ["line 1, column 3", "twice"]),
        ("t [s],x [m]\n0,0\n", ["1 data row", "at least 2"]),
        ("t [s],u [m/s]\n0,0\n0.1,1\n", ["no observed column", "x [m]"]),
        ("x [m],z [m]\n0,0\n0.1,1\n", ["line 1", "no time column"]),
        ("t [s],x [m\n0,0\n0.1,1\n", ["line 1, column 2", "name [unit]"]),
        ("", ["empty"]),
    ],
)
def test_bad_track_names_the_line_and_column(tmp_path, text, needles):
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError) as error:
        load_track(path)
    for needle in (str(path), *needles):
        assert needle in str(error.value)


def test_a_good_track_loads(tmp_path):
    track = load_track(_write(tmp_path, GOOD))
    assert track.size == 6 and track.columns == ("x", "theta")
