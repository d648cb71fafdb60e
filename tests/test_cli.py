"""The `debrisjax` command line, run in-process (`main([...])`) and once as a subprocess."""

import csv
import json
import os
import subprocess
import sys

import pytest

import debrisjax as dj
from debrisjax.cli import main

REQUIRED_SUMMARY_KEYS = {
    "name",
    "impact_time_s",
    "impact_x_m",
    "impact_speed_mps",
    "impact_flight_path_angle_deg",
    "impact_pitch_deg",
    "impact_kinetic_energy_j",
    "apogee_m",
    "regime",
    "full_rotations",
    "status",
    "config",
    "debrisjax_version",
}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """One `debrisjax simulate` of the built-in example (JIT compile costs seconds)."""
    out = tmp_path_factory.mktemp("out")
    code = main(["simulate", "--out", str(out)])
    return code, out


def test_simulate_default_example(run, capsys):
    code, out = run
    summary = json.loads((out / "summary.json").read_text())
    assert REQUIRED_SUMMARY_KEYS <= set(summary)
    assert summary["status"] == "impact" and code == 0
    assert summary["config"]["initial"]["altitude"] == 10000.0
    assert summary["debrisjax_version"] == dj.__version__
    with open(out / "trajectory.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0][:3] == ["t [s]", "x [m]", "z [m]"]
    assert rows[0][-1] == "density [kg/m^3]"
    assert abs(float(rows[-1][2])) < 1e-6
    assert float(rows[-1][0]) == pytest.approx(summary["impact_time_s"])
    for name in ("trajectory.png", "time_histories.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _config(tmp_path, replace):
    text = dj.io.default_config_path().read_text()
    old, new = replace
    assert old in text
    path = tmp_path / "case.toml"
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize(
    "replace, key",
    [
        (("CD0 = 0.4", "CDO = 0.4"), "body.aero.CDO"),
        (('altitude = "10 km"', 'altitude = "10 kg"'), "initial.altitude"),
        (('solver = "tsit5"', 'solver = "rk4"'), "simulation.solver"),
        (('mass = "100 kg"', 'mass = "-1 kg"'), "body.mass"),
        (("[initial]", "[initial"), "case.toml"),
    ],
)
def test_config_errors_exit_2(tmp_path, capsys, replace, key):
    path = _config(tmp_path, replace)
    assert main(["validate", str(path)]) == 2
    assert main(["simulate", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and key in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_no_impact_exits_1(run, tmp_path, capsys):
    # 36 s / 1 ms gives as many output times as 1 h / 0.1 s: the compiled solve is reused.
    path = _config(tmp_path, ('max_time = "1 h"', 'max_time = "36 s"'))
    path.write_text(path.read_text().replace('output_step = "0.1 s"', 'output_step = "1 ms"'))
    assert main(["simulate", str(path), "--out", str(tmp_path / "out"), "--no-plots"]) == 1
    captured = capsys.readouterr()
    assert "status max_time" in captured.out and "max_time" in captured.err
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["status"] == "max_time"
    assert not (tmp_path / "out" / "trajectory.png").exists()


def test_validate_prints_resolved_values(capsys):
    assert main(["validate", str(dj.io.default_config_path())]) == 0
    out = capsys.readouterr().out
    assert out.startswith("OK: sounding-rocket-upper-stage")
    assert "initial.altitude = 10000.0 m" in out
    assert "initial.flight_path_angle = 0.5235987755982988 rad" in out


def test_version_and_usage(capsys):
    assert main(["--version"]) == 0
    assert dj.__version__ in capsys.readouterr().out
    assert main([]) == 2
    assert main(["validate"]) == 2
    assert main(["simulate", "--bogus"]) == 2


def test_subprocess_missing_key_exit_2(tmp_path):
    path = _config(tmp_path, ('speed = "300 m/s"', ""))
    env = {**os.environ, "DEBRISJAX_CACHE_DIR": str(tmp_path / "cache")}
    result = subprocess.run(
        [sys.executable, "-m", "debrisjax.cli", "validate", str(path)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert result.returncode == 2
    assert result.stderr.startswith("error: initial.speed is missing")
    assert "Traceback" not in result.stderr
