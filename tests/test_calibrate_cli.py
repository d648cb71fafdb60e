"""`debrisjax calibrate`: bad tracks and options exit 2 with one error line naming the row and
column or the option; end to end on a synthetic track of the drop test, the fit recovers the
truth it was made from and writes every file (calibration.json read back equal)."""

import csv
import json

import jax
import numpy as np
import pyarrow.parquet as pq
import pytest

import debrisjax as dj
from debrisjax.calibration import T0, synthetic_track
from debrisjax.cli import main
from debrisjax.io import load_calibration, load_scenario
from debrisjax.scenario import parameters

DROP_TEST = dj.io.default_config_path().with_name("drop_test.toml")
TRUTH = {"body.aero.CD0": 0.6, "body.aero.CM_alpha": -0.7}  # the config's: 0.5 and -0.5
SIGMA = {"x": 0.02, "z": 0.02, "theta": np.radians(1.0)}
POINTS = 34  # at 10 Hz from 0.1 s to the last frame before the impact (3.45 s)


def _synthetic_track(path, seed: int = 0):
    """The drop test with `TRUTH` seen at 10 Hz with Gaussian noise of `SIGMA`
    (`debrisjax.calibration.synthetic_track`), written with x in cm and theta in deg."""
    track = synthetic_track(load_scenario(DROP_TEST), TRUTH, rate=10.0, noise=SIGMA, seed=seed)
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["t [s]", "x [cm]", "z [m]", "theta [deg]"])
        x, z, theta = (track.values[name] for name in ("x", "z", "theta"))
        for row in zip(track.t, 100.0 * x, z, np.degrees(theta), strict=True):
            writer.writerow([repr(float(v)) for v in row])
    return path


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory):
    """One calibrate run of CD0, CM_alpha and track.t0 on the synthetic track."""
    folder = tmp_path_factory.mktemp("calibrate")
    track = _synthetic_track(folder / "track.csv")
    out = folder / "out"
    code = main(
        ["calibrate", str(DROP_TEST), str(track), "--fit", ",".join([*TRUTH, T0]), "--sigma",
         "x=2cm,z=2cm,theta=1deg", "--out", str(out)]
    )  # fmt: skip
    return code, out


def test_fit_recovers_the_truth_and_writes_every_file(calibrated):
    code, out = calibrated
    assert code == 0
    data = json.loads((out / "calibration.json").read_text())
    assert data["converged"]
    assert data["units"] == {"body.aero.CD0": "", "body.aero.CM_alpha": "1/rad", T0: "s"}
    for key, truth in {**TRUTH, T0: 0.0}.items():
        entry = data["parameters"][key]
        assert abs(entry["value"] - truth) < 4.0 * entry["std"], (key, entry)  # 4 sigma: 6e-5
        assert entry["initial"] == parameters(load_scenario(DROP_TEST)).get(key, 0.0)
    assert 0.5 < data["chi2_per_dof"] < 1.6  # 102 - 3 degrees of freedom: 1 +- 0.14
    for name in ("calibration_fit.png", "calibration_residuals.png"):
        assert (out / name).read_bytes()[:4] == b"\x89PNG"
    with open(out / "residuals.csv") as f:
        rows = [row for row in csv.reader(f) if not row[0].startswith("#")]
    assert rows[0][:2] == ["t [s]", "column"] and len(rows) == 1 + 3 * POINTS
    with open(out / "convergence.csv") as f:
        assert len(list(csv.DictReader(f))) >= data["iterations"]


def test_calibration_json_round_trip(calibrated):
    _, out = calibrated
    data = json.loads((out / "calibration.json").read_text())
    fit = load_calibration(out / "calibration.json")
    keys = (*TRUTH, T0)
    assert fit.keys == keys
    np.testing.assert_array_equal(fit.values, [data["parameters"][k]["value"] for k in keys])
    np.testing.assert_array_equal(fit.covariance, data["covariance"])
    std = [data["parameters"][k]["std"] for k in keys]
    np.testing.assert_allclose(np.sqrt(np.diag(fit.covariance)), std, rtol=1e-12)


def test_footprint_of_the_calibration(calibrated, tmp_path, capsys):
    """`footprint --calibration` of the fit: CD0 and CM_alpha drawn around the fitted values
    (track.t0 is no scenario parameter: left out)."""
    _, out = calibrated
    fit = load_calibration(out / "calibration.json")
    code = main(
        ["footprint", str(DROP_TEST), "--samples", "64", "--chunk", "64", "--out",
         str(tmp_path), "--calibration", str(out / "calibration.json"), "--no-plots"]
    )  # fmt: skip
    assert code == 0, capsys.readouterr().err
    table = dj.io.read_samples(tmp_path).to_pydict()
    assert T0 not in table
    for i, key in enumerate(fit.keys[:2]):  # 64 draws: means within 4.5 standard errors
        std = np.sqrt(fit.covariance[i, i])
        assert abs(np.mean(table[key]) - fit.values[i]) < 4.5 * std / 8.0


def test_calibrated_toml_holds_the_fitted_values(calibrated):
    _, out = calibrated
    fit = load_calibration(out / "calibration.json")
    nominal = parameters(load_scenario(out / "calibrated.toml"))
    for key, value in zip(fit.keys[:2], fit.values[:2], strict=True):
        assert nominal[key] == pytest.approx(value, rel=1e-15)
    text = (out / "calibrated.toml").read_text()
    assert "# zero-lift drag coefficient, referred to S" in text  # the user's comments stay


def test_posterior_parquet_round_trip(tmp_path):
    """posterior.parquet holds the draws of a `Posterior` (chain-major rows) and its
    diagnostics; the calibrated footprint reads the same draws back."""
    from debrisjax.calibration import Posterior
    from debrisjax.io import write_posterior_parquet
    from debrisjax.io._calibration_files import read_posterior_draws

    rng = np.random.default_rng(0)
    samples = {key: rng.normal(size=(2, 5)) for key in (*TRUTH, T0)}
    per_key = lambda value: dict.fromkeys(samples, value)  # noqa: E731
    posterior = Posterior(
        keys=tuple(samples),
        samples=samples,
        mean=per_key(0.0),
        std=per_key(1.0),
        rhat=per_key(1.01),
        ess=per_key(9.0),
        divergences=0,
        acceptance_rate=0.8,
        priors=per_key(("uniform", -1.0, 1.0)),
        num_warmup=5,
        mode="forward",
        warnings=(),
    )
    path = write_posterior_parquet(tmp_path / "posterior.parquet", posterior, {T0: "ignored"})
    table = pq.read_table(path)
    assert table.column_names == ["chain", "draw", *samples]
    meta = json.loads(table.schema.metadata[b"debrisjax.posterior"])
    assert meta["rhat"] == per_key(1.01) and meta["units"][T0] == "s"
    np.testing.assert_array_equal(table.column("chain").to_numpy(), np.repeat([0, 1], 5))
    draws = read_posterior_draws(path, list(TRUTH))
    expected = np.column_stack([samples[k].reshape(-1) for k in TRUTH])
    np.testing.assert_array_equal(draws, expected)


@pytest.mark.slow  # a fit and NUTS through the solver: about 40 s
def test_posterior_end_to_end(tmp_path, capsys):
    track = _synthetic_track(tmp_path / "track.csv")
    out = tmp_path / "out"
    # as the command runs (standard promotion): blackjax's warm-up schedule is an array of
    # (int, bool) pairs, which the suite's strict promotion refuses
    with jax.numpy_dtype_promotion("standard"):
        code = main(
            ["calibrate", str(DROP_TEST), str(track), "--fit", ",".join(TRUTH), "--sigma",
             "x=2cm,z=2cm,theta=1deg", "--posterior", "30", "--chains", "2", "--out", str(out),
             "--no-plots"]
        )  # fmt: skip
    assert code == 0
    assert "R-hat" in capsys.readouterr().out
    table = pq.read_table(out / "posterior.parquet")
    assert table.num_rows == 60 and set(TRUTH) <= set(table.column_names)
    config = tmp_path / "calibrated_footprint.toml"
    config.write_text(
        DROP_TEST.read_text() + '[calibration]\nfile = "out/calibration.json"\nuse = "posterior"\n'
    )
    draws = load_scenario(config).dispersion.distributions[-1].samples
    np.testing.assert_array_equal(draws[:, 0], table.column("body.aero.CD0").to_numpy())


@pytest.mark.slow  # a second fit: 17-30 s
def test_a_fit_that_does_not_converge_exits_1(tmp_path, capsys):
    track = _synthetic_track(tmp_path / "track.csv")
    code = main(
        ["calibrate", str(DROP_TEST), str(track), "--fit", ",".join(TRUTH), "--max-iterations",
         "1", "--out", str(tmp_path / "out"), "--no-plots"]
    )  # fmt: skip
    assert code == 1
    assert "did not converge" in capsys.readouterr().err
    assert not json.loads((tmp_path / "out" / "calibration.json").read_text())["converged"]


GOOD = "t [s],x [m]\n0,0\n0.1,1.2\n0.2,2.4\n0.3,3.5\n"


@pytest.mark.parametrize(
    ("track", "arguments", "needles"),
    [
        ("t [s],x [m]\n0,0\n0.2,1\n0.1,2\n", [], ["line 4, column 1 (t)"]),
        ("t [s],x [m]\n0,0\n0.1,nan\n0.2,2\n", [], ["line 3, column 2 (x)", "finite"]),
        ("t [s],x [parsec^2]\n0,0\n0.1,1\n", [], ["line 1, column 2", "unit of length"]),
        ("t [s],x [m],v [m]\n0,0,0\n0.1,1,0\n", [], ["line 1, column 3", "unknown column 'v'"]),
        ("t [s],x [m]\n0,0\n0.1,1\n", ["--fit", "body.aero.CD0,track.t0"],
         ["2 rows x 1 column(s)", "2 observations for 2 fitted keys"]),
        (GOOD, ["--fit", "body.aero.CD1"], ["--fit", "'body.aero.CD1'", "did you mean"]),
        (GOOD, ["--fit", "body.aero.CD0,body.aero.CD0"], ["more than once"]),
        (GOOD, ["--sigma", "theta=1deg"], ["--sigma theta", "no theta column"]),
        (GOOD, ["--sigma", "x=5kg"], ["--sigma x"]),
        (GOOD, ["--sigma", "x=-1cm"], ["must be positive"]),
        (GOOD, ["--sigma", "x"], ["COLUMN=VALUE"]),
        (GOOD, ["--starts", "0"], ["--starts 0"]),
        (GOOD, ["--chains", "0"], ["--chains 0"]),
        (GOOD, ["--loss", "l1"], ["--loss"]),
    ],
)  # fmt: skip
def test_bad_track_or_option_exits_2_naming_it(tmp_path, capsys, track, arguments, needles):
    path = tmp_path / "track.csv"
    path.write_text(track)
    arguments = arguments if "--fit" in arguments else ["--fit", "body.aero.CD0", *arguments]
    code = main(["calibrate", str(DROP_TEST), str(path), *arguments, "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.startswith("error:")]
    assert code == 2 and len(lines) == 1, err
    for needle in needles:
        assert needle in lines[0]
    assert not (tmp_path / "o" / "calibration.json").exists()
