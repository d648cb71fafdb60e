"""Calibrated footprints: a config's [calibration] table (or `footprint --calibration`) puts the
fitted keys at their fitted values and disperses them by the fitted covariance or by the
posterior draws, the other keys as [dispersion] says."""

import json

import jax
import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import debrisjax as dj
from debrisjax.cli import main
from debrisjax.io import (
    ConfigError,
    load_calibration,
    load_scenario,
    scenario_from_dict,
)
from debrisjax.scenario import parameters

DROP_TEST = dj.io.default_config_path().with_name("drop_test.toml")
KEYS = ("body.aero.CD0", "body.aero.CM_alpha", "track.t0")
VALUE = np.array([0.55, -0.62, 0.04])
STD = np.array([0.02, 0.05, 0.003])
CORRELATION = np.array([[1.0, -0.6, 0.1], [-0.6, 1.0, 0.0], [0.1, 0.0, 1.0]])
COVARIANCE = CORRELATION * np.outer(STD, STD)


def _calibration_json(folder, covariance=COVARIANCE):
    """A calibration.json as `debrisjax calibrate` writes it (the issue's keys)."""
    folder.mkdir(parents=True, exist_ok=True)
    data = {
        "parameters": {
            key: {"value": v, "std": s, "initial": 0.0}
            for key, v, s in zip(KEYS, VALUE.tolist(), np.sqrt(np.diag(covariance)), strict=True)
        },
        "correlation": CORRELATION.tolist(),
        "covariance": np.asarray(covariance).tolist(),
        "residual_rms": {"x": 0.01},
        "chi2_per_dof": 1.0,
        "iterations": 5,
        "converged": True,
        "condition_number": 10.0,
        "warnings": [],
    }
    path = folder / "calibration.json"
    path.write_text(json.dumps(data))
    return path


def _config(tmp_path, calibration: str = "", dispersion: str = ""):
    path = tmp_path / "drop.toml"
    path.write_text(DROP_TEST.read_text() + calibration + dispersion)
    return path


CALIBRATION = '\n[calibration]\nfile = "fit/calibration.json"\n'
SPEED = '\n[dispersion]\n"initial.speed" = { dist = "normal", std = "0.5 m/s" }\n'


def test_fitted_keys_take_their_fitted_values_and_covariance(tmp_path):
    _calibration_json(tmp_path / "fit")
    scenario = load_scenario(_config(tmp_path, CALIBRATION, SPEED))
    nominal = parameters(scenario)
    assert nominal["body.aero.CD0"] == 0.55 and nominal["body.aero.CM_alpha"] == -0.62
    assert nominal["initial.speed"] == 12.0  # not fitted: the config's value
    assert scenario.dispersion.names == ("initial.speed", "body.aero.CD0", "body.aero.CM_alpha")
    n = 20_000
    draws = scenario.dispersion.stacked_samples(jax.random.split(jax.random.key(1), n))
    fitted = np.column_stack([np.asarray(draws[k]) for k in KEYS[:2]])
    # Monte Carlo error of the sample mean: std / sqrt(n) (0.00014 and 0.00035); of the sample
    # covariance entry ij: sqrt((s_ii s_jj + s_ij^2) / n); both checked at 4.5 standard errors
    assert np.all(np.abs(fitted.mean(axis=0) - VALUE[:2]) < 4.5 * STD[:2] / np.sqrt(n))
    target = COVARIANCE[:2, :2]
    error = np.sqrt((np.outer(np.diag(target), np.diag(target)) + target**2) / n)
    assert np.all(np.abs(np.cov(fitted.T) - target) < 4.5 * error)
    speed = np.asarray(draws["initial.speed"])
    assert abs(speed.mean() - 12.0) < 4.5 * 0.5 / np.sqrt(n)
    assert abs(np.corrcoef(speed, fitted[:, 0])[0, 1]) < 4.5 / np.sqrt(n)  # independent
    recorded = scenario.resolved["calibration"]
    assert recorded["file"] == str(tmp_path / "fit" / "calibration.json")
    assert recorded["use"] == "covariance" and len(recorded["sha256"]) == 64


def test_resolved_config_is_a_valid_config_and_pins_the_file(tmp_path):
    path = _calibration_json(tmp_path / "fit")
    scenario = load_scenario(_config(tmp_path, CALIBRATION, SPEED))
    again = scenario_from_dict(json.loads(json.dumps(scenario.resolved)), tmp_path)
    assert again.resolved == scenario.resolved
    np.testing.assert_array_equal(again.dispersion.covariance(), scenario.dispersion.covariance())
    path.write_text(path.read_text().replace("0.55", "0.56"))
    with pytest.raises(ConfigError, match="calibration.sha256.*has changed"):
        scenario_from_dict(scenario.resolved, tmp_path)


def test_footprint_cli_with_calibration_records_the_file(tmp_path, capsys):
    calibration = _calibration_json(tmp_path / "elsewhere")
    out = tmp_path / "out"
    code = main(
        ["footprint", str(_config(tmp_path)), "--samples", "96", "--chunk", "96", "--out",
         str(out), "--calibration", str(calibration), "--no-plots"]
    )  # fmt: skip
    assert code == 0, capsys.readouterr().err
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["identity"]["config"]["calibration"]["file"] == str(calibration.resolve())
    assert "calibrated by" in capsys.readouterr().out
    table = dj.io.read_samples(out, columns=list(KEYS[:2])).to_pydict()
    stored = np.column_stack([table[k] for k in KEYS[:2]])
    assert stored.shape == (96, 2)  # 96 draws: means within 4.5 standard errors of the fit's
    assert np.all(np.abs(stored.mean(axis=0) - VALUE[:2]) < 4.5 * STD[:2] / np.sqrt(96))


def test_posterior_draws_are_resampled(tmp_path):
    fit = tmp_path / "fit"
    _calibration_json(fit)
    rows = np.array([[0.5, -0.6, 0.0], [0.6, -0.7, 0.01], [0.52, -0.5, 0.02]])
    columns = {"chain": np.zeros(3, int), "draw": np.arange(3)}
    columns |= dict(zip(KEYS, rows.T, strict=True))
    pq.write_table(pa.table(columns), fit / "posterior.parquet")  # as calibrate writes it
    table = CALIBRATION + 'use = "posterior"\n'
    scenario = load_scenario(_config(tmp_path, table))
    draws = scenario.dispersion.stacked_samples(jax.random.split(jax.random.key(0), 300))
    drawn = {(float(a), float(b)) for a, b in zip(*(draws[k] for k in KEYS[:2]), strict=True)}
    assert drawn == {tuple(row[:2]) for row in rows.tolist()}


def test_calibration_json_is_validated(tmp_path):
    path = _calibration_json(tmp_path)
    fit = load_calibration(path)
    assert fit.keys == KEYS and fit.converged
    np.testing.assert_array_equal(fit.covariance, COVARIANCE)
    data = json.loads(path.read_text())
    data["parameters"]["body.aero.CD0"]["std"] = -1.0
    path.write_text(json.dumps(data))
    with pytest.raises(ConfigError, match=r"parameters\.body\.aero\.CD0\.std"):
        load_calibration(path)
    path.write_text("{not json")
    with pytest.raises(ConfigError, match="not a JSON file"):
        load_calibration(path)


@pytest.mark.parametrize(
    ("table", "dispersion", "needle"),
    [
        (CALIBRATION, '\n[dispersion]\n"body.aero.CD0" = { dist = "normal", std = 0.1 }\n',
         'dispersion."body.aero.CD0": is fitted'),
        ('\n[calibration]\nfile = "nowhere.json"\n', "", "calibration.file"),
        (CALIBRATION + 'use = "mean"\n', "", "calibration.use"),
        (CALIBRATION + 'use = "posterior"\n', "", "posterior.parquet"),
        ('\n[calibration]\nuse = "covariance"\n', "", "calibration.file"),
    ],
)  # fmt: skip
def test_bad_calibration_table(tmp_path, table, dispersion, needle):
    _calibration_json(tmp_path / "fit")
    with pytest.raises(ConfigError) as error:
        load_scenario(_config(tmp_path, table, dispersion))
    assert needle in str(error.value)


def test_singular_covariance_and_unknown_key_are_config_errors(tmp_path):
    singular = np.outer(STD, STD)  # correlation 1 everywhere: not positive definite
    _calibration_json(tmp_path / "fit", singular)
    with pytest.raises(ConfigError, match="not positive definite"):
        load_scenario(_config(tmp_path, CALIBRATION))
    path = _calibration_json(tmp_path / "fit")
    data = json.loads(path.read_text())
    data["parameters"] = {"body.aero.CX": data["parameters"]["body.aero.CD0"]}
    data["covariance"] = [[COVARIANCE[0, 0]]]
    path.write_text(json.dumps(data))
    with pytest.raises(ConfigError, match="'body.aero.CX' is not a continuous parameter"):
        load_scenario(_config(tmp_path, CALIBRATION))
