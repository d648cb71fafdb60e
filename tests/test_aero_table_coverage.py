"""Aero tables: full-circle coverage, symmetry = "mirror", C_D >= 0 on the whole spline, and file
errors that name the key and the path without quoting the file (docs/model.md section 4)."""

import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

import debrisjax as dj
from debrisjax.io import ConfigError, scenario_from_dict

EXAMPLES = dj.io.default_config_path().parent
INITIAL = {"altitude": "1 km", "speed": "10 m/s", "flight_path_angle": 0, "angle_of_attack": 0}
BODY = {"name": "plate", "mass": "2 kg", "length": "0.3 m", "radius": "0.05 m"}


def _plate(alpha_deg):
    """The flat plate of examples/flat_plate_aero.csv in closed form: (CL, CD, CM)."""
    a = np.deg2rad(alpha_deg)
    C_N = 1.2 * np.sin(a)
    return C_N * np.cos(a), 0.02 + C_N * np.sin(a), 0.25 * C_N * np.cos(a)


def _write(path, alpha_deg, columns):
    rows = "\n".join(
        ",".join(repr(float(v)) for v in row) for row in zip(alpha_deg, *columns, strict=True)
    )
    path.write_text("alpha_deg,CL,CD,CM\n" + rows + "\n")
    return path


def _scenario(tmp_path, aero):
    return scenario_from_dict(
        {"body": {**BODY, "aero": {"model": "table", **aero}}, "initial": INITIAL}, tmp_path
    )


def test_half_circle_table_refused_naming_the_missing_range(tmp_path):
    half = np.arange(0.0, 181.0, 10.0)
    _write(tmp_path / "half.csv", half, _plate(half))
    with pytest.raises(ConfigError, match=r"from 180 to 360 deg is missing") as info:
        _scenario(tmp_path, {"table": "half.csv"})
    assert info.value.key == "body.aero.table"
    assert "half.csv" in str(info.value) and "symmetry = 'mirror'" in str(info.value)
    with pytest.raises(ValueError, match=r"covers 0 to 180 deg.*gap of 180 deg"):
        dj.TabulatedAero(half, *_plate(half))


def test_gap_as_wide_as_the_largest_spacing_is_accepted():
    alpha = np.array([0.0, 90.0, 180.0, 270.0])  # gap across 360 deg = spacing = 90 deg
    dj.TabulatedAero(alpha, *_plate(alpha))
    with pytest.raises(ValueError, match=r"from 260 to 360 deg is missing.*gap of 100 deg"):
        dj.TabulatedAero(alpha - [0, 0, 0, 10], *_plate(alpha - [0, 0, 0, 10]))


def test_mirror_equals_the_full_circle_table(tmp_path):
    half, full = np.arange(0.0, 181.0, 10.0), np.arange(0.0, 360.0, 10.0)
    _write(tmp_path / "half.csv", half, _plate(half))
    mirrored = _scenario(tmp_path, {"table": "half.csv", "symmetry": "mirror"})
    reference = dj.TabulatedAero(full, *_plate(full))  # the closed form on the full circle
    a = np.deg2rad(np.arange(0.0, 360.0, 0.1))
    got = np.stack(mirrored.body.aero.coefficients(a))
    np.testing.assert_allclose(got, np.stack(reference.coefficients(a)), rtol=0, atol=1e-12)
    back = np.stack(mirrored.body.aero.coefficients(2 * math.pi - a))
    np.testing.assert_allclose(back, got * np.array([[-1.0], [1.0], [-1.0]]), atol=1e-12)
    resolved = mirrored.resolved
    assert resolved["body"]["aero"]["symmetry"] == "mirror"
    assert scenario_from_dict(resolved).resolved == resolved  # round trip
    direct = dj.TabulatedAero.from_csv(tmp_path / "half.csv", symmetry="mirror")
    np.testing.assert_array_equal(direct.coeffs, mirrored.body.aero.coeffs)


@pytest.mark.parametrize(
    ("rows", "pattern"),
    [
        ("0,0,1,0\n90,1,2,0\n200,0,1,0", r"row 3 .*alpha_deg = 200 .*\[0, 180\] deg"),
        ("0,0,1,0\n90,1,2,0\n170,0,1,0", r"run from alpha_deg = 0 to 180 deg"),
        ("0,0.3,1,0\n90,1,2,0\n180,0,1,0", r"row 1 .*CL = 0\.3 at alpha_deg = 0; .*odd"),
        ("0,0,1,0\n90,1,2,0\n180,0,1,-0.1", r"row 3 .*CM = -0\.1 at alpha_deg = 180"),
    ],
)
def test_mirror_errors(tmp_path, rows, pattern):
    (tmp_path / "t.csv").write_text("alpha_deg,CL,CD,CM\n" + rows + "\n")
    with pytest.raises(ConfigError, match=pattern) as info:
        _scenario(tmp_path, {"table": "t.csv", "symmetry": "mirror"})
    assert info.value.key == "body.aero.table"
    assert "(symmetry = 'mirror')" in str(info.value) and "t.csv" in str(info.value)


def test_unknown_symmetry(tmp_path):
    with pytest.raises(ConfigError, match=r"body\.aero\.symmetry = 'mirrored'") as info:
        _scenario(EXAMPLES, {"table": "flat_plate_aero.csv", "symmetry": "mirrored"})
    assert info.value.key == "body.aero.symmetry"
    with pytest.raises(ValueError, match=r"symmetry = 'odd'; expected one of 'none', 'mirror'"):
        dj.TabulatedAero([0, 90, 180, 270], [0] * 4, [1] * 4, [0] * 4, symmetry="odd")


def test_negative_drag_between_rows_refused():
    alpha = np.arange(0.0, 360.0, 30.0)
    CD = np.where(alpha == 90.0, 1.0, 0.0) + np.where(alpha == 120.0, 0.3, 0.0)  # >= 0 at rows
    oracle = CubicSpline(np.append(alpha, 360.0), np.append(CD, CD[0]), bc_type="periodic")
    fine = np.arange(0.0, 360.0, 1e-4)
    i = np.argmin(oracle(fine))
    with pytest.raises(ValueError, match=r"< 0 at alpha") as info:
        dj.TabulatedAero(alpha, np.zeros(12), CD, np.zeros(12))
    found = re.search(r"CD = (-\S+) < 0 at alpha = (\S+) deg", str(info.value))
    value, angle = float(found[1]), float(found[2])
    assert value == pytest.approx(oracle(fine[i]), abs=5e-4)  # the spline's true minimum (3 digits)
    assert angle == pytest.approx(fine[i], abs=0.01)


def test_row_at_360_repeats_the_first():
    alpha = np.arange(0.0, 361.0, 10.0)
    closed = dj.TabulatedAero(alpha, *_plate(alpha))
    assert closed.knots.shape == (36,)
    CL, CD, CM = _plate(alpha)
    with pytest.raises(ValueError, match=r"entry 36: a row at alpha_deg = 360 is the 0 deg row"):
        dj.TabulatedAero(alpha, CL, CD + np.where(alpha == 360.0, 0.1, 0.0), CM)


def test_examples_table_loads():
    aero = _scenario(EXAMPLES, {"table": "flat_plate_aero.csv"}).body.aero
    assert aero.knots.shape == (36,)


def test_file_errors_name_the_path_and_never_quote_it(tmp_path):
    secret = "SECRET_VALUE_4242"
    (tmp_path / "env.csv").write_text(f"TOKEN={secret}\x00HOME=/x\n1,2,3\n")
    (tmp_path / "bin.csv").write_bytes(b"alpha_deg,CL,CD,CM\n\xff\xfe" + secret.encode())
    (tmp_path / "word.csv").write_text(f"alpha_deg,CL,CD,CM\n0,{secret},1,0\n")
    cases = {
        "env.csv": "the header row lacks or repeats the column",
        "bin.csv": "not UTF-8 text",
        "word.csv": r"row 1 \(line 2\): CL \(field 2\) is not a number",
        ".": "is a directory",
    }
    for table, pattern in cases.items():
        with pytest.raises(ConfigError, match=pattern) as info:
            _scenario(tmp_path, {"table": table})
        assert info.value.key == "body.aero.table" and secret not in str(info.value)
        assert str((tmp_path / table).resolve()) in str(info.value)


def test_cli_proc_environ_not_echoed(tmp_path):
    config = tmp_path / "c.toml"
    config.write_text(
        '[body]\nname = "p"\nmass = "2 kg"\nlength = "0.3 m"\nradius = "0.05 m"\n'
        '[body.aero]\nmodel = "table"\ntable = "/proc/self/environ"\n'
        '[initial]\naltitude = "1 km"\nspeed = 1\nflight_path_angle = 0\nangle_of_attack = 0\n'
    )
    env = {**os.environ, "DEBRISJAX_TEST_SECRET": "do-not-print-4242"}
    run = subprocess.run(
        [sys.executable, "-m", "debrisjax.cli", "validate", str(config)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: body.aero.table"), run.stderr
    assert "do-not-print-4242" not in run.stderr + run.stdout


def test_too_many_angles_refused_before_the_dense_solve():
    alpha = np.linspace(0.0, 360.0, 1441, endpoint=False)
    with pytest.raises(ValueError, match=r"1441 angles on the circle.*at most 1440"):
        dj.TabulatedAero(alpha, 0 * alpha, 1 + 0 * alpha, 0 * alpha)
    alpha = np.linspace(0.0, 360.0, 1440, endpoint=False)
    assert dj.TabulatedAero(alpha, 0 * alpha, 1 + 0 * alpha, 0 * alpha).knots.shape == (1440,)


def test_open_quote_names_the_row_not_zip(tmp_path):
    """An unterminated quote is one bad row (csv would otherwise run it into later lines)."""
    path = tmp_path / "quote.csv"
    path.write_text('alpha_deg,CL,CD,CM\n0,0,0.5,0\n"90,0.5,1.0,0.1\n180,0,0.5,0\n270,0,1,0\n')
    with pytest.raises(ValueError, match=r"row 2 \(line 3\) has 1 fields") as info:
        dj.TabulatedAero.from_csv(path)
    assert "zip" not in str(info.value)
