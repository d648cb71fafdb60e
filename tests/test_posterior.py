"""The NUTS posterior of a calibration (docs/calibration.md, "Posterior") on a nearly linear
case, the drop-test example with 5 cm / 1 deg noise, where the posterior must be the Gaussian
of the Gauss-Newton fit (and, with a normal prior, that Gaussian updated exactly)."""

import numpy as np
import pytest

from debrisjax.calibration import DEFAULT_NOISE, fit, posterior, synthetic_track
from debrisjax.io import default_config_path, load_scenario

KEYS = ("body.aero.CD0", "body.aero.CM_alpha")
TRUTH = {"body.aero.CD0": 0.6, "body.aero.CM_alpha": -0.7}
DRAWS = dict(num_samples=500, num_chains=4, num_warmup=300)


@pytest.fixture(scope="module")
def calibrated():
    scenario = load_scenario(default_config_path().parent / "drop_test.toml")
    track = synthetic_track(scenario, TRUTH, seed=0)
    return scenario, track, fit(scenario, track, KEYS, sigma=DEFAULT_NOISE)


def check_gaussian(post, mean, cov):
    """Posterior means within 0.1 standard deviations, standard deviations within 10 %."""
    std = np.sqrt(np.diag(cov))
    for i, key in enumerate(KEYS):
        assert abs(post.mean[key] - mean[i]) < 0.1 * std[i], key
        assert post.std[key] == pytest.approx(std[i], rel=0.1), key
        assert post.rhat[key] < 1.01 and post.ess[key] > 400, key
    assert post.divergences == 0 and post.warnings == ()


@pytest.mark.slow  # 78 s from a cold cache; notebook 07 checks the same claim in the default suite
def test_posterior_matches_the_gauss_newton_fit(calibrated):
    scenario, track, c = calibrated
    post = posterior(scenario, track, c, seed=0, **DRAWS)
    check_gaussian(post, c.value, c.covariance)
    columns = post.as_columns()
    assert set(columns) == {"chain", "draw", *KEYS}
    assert all(v.shape == (2000,) for v in columns.values())
    assert post.priors["body.aero.CD0"] == ("uniform", 0.0, 1e3)


@pytest.mark.slow
def test_a_normal_prior_updates_the_gaussian_exactly(calibrated):
    scenario, track, c = calibrated
    prior_mean, prior_std = c.value[0] + 2.0 * c.std[0], c.std[0]
    precision = np.linalg.inv(c.covariance) + np.diag([1.0 / prior_std**2, 0.0])
    cov = np.linalg.inv(precision)
    mean = cov @ (np.linalg.solve(c.covariance, c.value) + [prior_mean / prior_std**2, 0.0])
    priors = {"body.aero.CD0": ("normal", prior_mean, prior_std)}
    post = posterior(scenario, track, c, priors=priors, seed=1, **DRAWS)
    check_gaussian(post, mean, cov)


@pytest.mark.parametrize(
    ("priors", "message"),
    [
        ({"body.mass": ("normal", 1.0, 0.1)}, "not a fitted key"),
        ({"body.aero.CD0": ("lognormal", 1.0, 0.1)}, "expected \\('normal', mean, std\\)"),
        ({"body.aero.CD0": ("normal", 1.0, 0.0)}, "std must be > 0"),
        ({"body.aero.CD0": ("uniform", -1.0, 2.0)}, "inside the valid range \\[0, 1000\\]"),
    ],
)
def test_bad_priors_are_refused(calibrated, priors, message):
    scenario, track, c = calibrated
    with pytest.raises(ValueError, match=message):
        posterior(scenario, track, c, num_samples=10, priors=priors)
