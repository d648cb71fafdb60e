"""The calibration fit (docs/calibration.md) against the truth of synthetic tracks: the drop-test
example simulated with known CD0 and CM_alpha, sampled at 30 Hz, with Gaussian noise of 5 cm in
x and z and 1 deg in theta; its exact Jacobian against central differences."""

import dataclasses
import json
import re

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from debrisjax.calibration import (
    CORRELATION_WARNING,
    DEFAULT_NOISE,
    T0,
    Track,
    fit,
    synthetic_track,
)
from debrisjax.calibration._covariance import covariance, identifiability_warnings
from debrisjax.calibration._residuals import residual_function, track_data
from debrisjax.calibration._transforms import Coordinates
from debrisjax.io import default_config_path, load_scenario

KEYS = ("body.aero.CD0", "body.aero.CM_alpha")
TRUTH = {"body.aero.CD0": 0.6, "body.aero.CM_alpha": -0.7}
"""The truth of the synthetic tracks; the example's config values (0.5, -0.5) are the start."""


@pytest.fixture(scope="module")
def drop_test():
    return load_scenario(default_config_path().parent / "drop_test.toml")


def track_of(scenario, seed, **kwargs):
    return synthetic_track(scenario, TRUTH, seed=seed, **kwargs)


def fit_of(scenario, track, **kwargs):
    return fit(scenario, track, KEYS, sigma=DEFAULT_NOISE, **kwargs)


@pytest.mark.slow  # 60 s; one fit's recovery and the exact Jacobian stay in the default suite
def test_fit_recovers_the_truth_over_twenty_seeds(drop_test):
    """CD0 and CM_alpha within two reported standard errors in at least 90 % of 20 seeds
    (measured: 95 %, 95 %); the reported standard errors within 30 % of the spread of the
    fitted values over the seeds (measured: 0.90, 0.86)."""
    truth = np.array([TRUTH[k] for k in KEYS])
    fits = [fit_of(drop_test, track_of(drop_test, seed)) for seed in range(20)]
    assert all(c.converged and c.warnings == () for c in fits)
    assert all(c.chi2_per_dof == pytest.approx(1.0, abs=0.3) for c in fits)
    values = np.array([c.value for c in fits])
    std = np.array([c.std for c in fits])
    inside = np.abs(values - truth) < 2.0 * std
    assert np.mean(inside, axis=0).min() >= 0.9
    ratio = std.mean(axis=0) / values.std(axis=0, ddof=1)
    assert np.all(np.abs(ratio - 1.0) < 0.3), ratio


def test_jacobian_matches_central_differences(drop_test):
    """Every column of dr/dp (normalised residuals, SI keys) within 1e-5 of its central
    difference, relative in the column's 2-norm; with t0 fitted and set so that the
    simulated fall lands before the last tracked points (their residuals continue the impact
    state) and an initial.* key."""
    scenario = dataclasses.replace(drop_test, rtol=1e-12, atol=1e-12)
    keys = (*KEYS, T0, "initial.angle_of_attack")
    track = track_of(scenario, 0, t0=0.2)
    data = track_data(track, DEFAULT_NOISE)
    residuals = residual_function(scenario, keys)
    r = jax.jit(lambda p: residuals(p, data)[0])
    p = jnp.array([0.6, -0.7, 0.17, np.radians(40.0)])
    exact = jax.jit(jax.jacfwd(r))(p)
    steps = 1e-4 * np.maximum(np.abs(np.asarray(p)), 1.0)
    for j, h in enumerate(steps):
        e = jnp.zeros(4).at[j].set(h)
        central = (r(p + e) - r(p - e)) / (2.0 * h)
        error = np.linalg.norm(exact[:, j] - central) / np.linalg.norm(central)
        assert error < 1e-5, (keys[j], error)
    simulated = residuals(p, data)[1]
    assert float(simulated.impact_time) + 0.17 < track.t[-1]  # points after the impact


def test_theta_residuals_are_compared_modulo_full_turns(drop_test):
    theta = track_of(drop_test, 0).values["theta"]
    t = track_of(drop_test, 0).t
    residuals = jax.jit(residual_function(drop_test, KEYS))
    p = jnp.array([0.6, -0.7])
    sigma = {"theta": DEFAULT_NOISE["theta"]}
    plain = residuals(p, track_data(Track(t, {"theta": theta}), sigma))[0]
    turned = residuals(p, track_data(Track(t, {"theta": theta - 4.0 * np.pi}), sigma))[0]
    np.testing.assert_allclose(turned, plain, atol=1e-9)
    assert 0.0 < np.max(np.abs(plain)) < 5.0


def test_estimated_sigma_matches_the_noise(drop_test):
    track = track_of(drop_test, 1)
    c = fit(drop_test, track, KEYS)
    assert c.sigma_estimated == ("x", "z", "theta")
    for column, sigma in DEFAULT_NOISE.items():
        assert c.sigma[column] == pytest.approx(sigma, rel=0.2)
    assert c.chi2_per_dof == pytest.approx(1.0, abs=0.05)
    assert any("estimated" in w for w in c.warnings)


def test_robust_loss_ignores_gross_outliers(drop_test):
    track = track_of(drop_test, 2)
    x = track.values["x"].copy()
    x[[60, 75, 90]] += 3.0  # three 60-sigma outliers
    spoilt = Track(track.t, {**track.values, "x": x})
    truth = np.array([TRUTH[k] for k in KEYS])
    clean = fit_of(drop_test, track)
    linear = fit_of(drop_test, spoilt)
    huber = fit_of(drop_test, spoilt, loss="huber", loss_scale=2.0)
    cauchy = fit_of(drop_test, spoilt, loss="cauchy", loss_scale=2.0)
    assert np.any(np.abs(linear.value - truth) > 3.0 * clean.std)  # biased
    for robust in (huber, cauchy):
        assert np.all(np.abs(robust.value - clean.value) < 0.5 * clean.std), robust.loss


def test_covariance_of_two_nearly_collinear_columns():
    """J = [a, a cos(phi) + b sin(phi)] with orthonormal a, b: corr = -cos(phi) and the
    condition number of the column-scaled J^T J is (1 + cos(phi)) / (1 - cos(phi))."""
    a, b = np.eye(5)[0], np.eye(5)[1]
    for phi, warned in ((0.05, True), (1.0, False)):
        jac = np.stack([2.0 * a, 0.01 * (a * np.cos(phi) + b * np.sin(phi))], 1)
        cov, std, corr, condition = covariance(jac)
        np.testing.assert_allclose(cov, np.linalg.inv(jac.T @ jac), rtol=1e-10)
        assert corr[0, 1] == pytest.approx(-np.cos(phi), rel=1e-10)
        assert condition == pytest.approx((1 + np.cos(phi)) / (1 - np.cos(phi)), rel=1e-8)
        found = identifiability_warnings(("k1", "k2"), corr, condition)
        assert bool(found) == warned and all("k1 and k2 are not separable" in w for w in found)


@pytest.mark.slow
def test_identifiability_warning_names_the_pair(drop_test):
    """Mass and reference area enter the drop test only as S / m (the default inertia is
    proportional to the mass): not separable. CD0 and CM_alpha are."""
    track = track_of(drop_test, 0)
    c = fit(drop_test, track, ("body.mass", "body.reference_area"), sigma=DEFAULT_NOISE)
    pair = [w for w in c.warnings if "not separable" in w]
    assert pair and "body.mass and body.reference_area" in pair[0]
    assert abs(c.correlation[0, 1]) > CORRELATION_WARNING
    assert any("ill-conditioned" in w for w in c.warnings)
    well = fit_of(drop_test, track)
    assert not any("separable" in w or "ill-conditioned" in w for w in well.warnings)


def test_starts_callback_log_and_json(drop_test):
    track = track_of(drop_test, 3)
    seen = []
    c = fit_of(drop_test, track, starts=3, seed=5, callback=lambda i, cost, r: seen.append(r))
    assert len(c.starts) == 3 and min(c.starts) == pytest.approx(
        0.5 * np.sum(c.residual_table["normalised"] ** 2)
    )
    assert seen == list(c.log) and {r["start"] for r in c.log} == {0, 1, 2}
    assert [r["cost"] for r in c.log if r["start"] == 0][0] > min(c.starts)
    summary = json.loads(json.dumps(c.as_dict()))
    assert set(summary["parameters"]) == set(KEYS)
    assert summary["parameters"]["body.aero.CD0"]["initial"] == 0.5
    assert c.residual_table["t"].size == 3 * track.t.size


def test_landing_before_the_last_tracked_point_is_reported(drop_test):
    track = track_of(drop_test, 0)
    late = Track(
        np.append(track.t, track.t[-1] + 0.3),
        {c: np.append(v, v[-1]) for c, v in track.values.items()},
    )
    c = fit_of(drop_test, late, max_iterations=3)
    assert any("lands at" in w and "before the last tracked point" in w for w in c.warnings)
    assert np.all(np.isfinite(c.residual_table["normalised"]))


@pytest.mark.parametrize(
    ("keys", "kwargs", "message"),
    [
        (("body.aero.CDX",), {}, "unknown key(s) body.aero.CDX; known keys: body.mass"),
        (("body.aero.CD0", "body.aero.CD0"), {}, "body.aero.CD0 given more than once"),
        ((), {}, "no key given"),
        (KEYS, {"loss": "l1"}, "loss = 'l1'"),
        (KEYS, {"sigma": {"y": 1.0}}, "sigma given for 'y'"),
        (KEYS, {"sigma": {"x": -1.0}}, "sigma['x'] = -1.0"),
        (KEYS, {"starts": 0}, "starts = 0"),
    ],
)
def test_bad_inputs_are_refused(drop_test, keys, kwargs, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        fit(drop_test, track_of(drop_test, 0), keys, **kwargs)


def test_too_few_observations_are_refused(drop_test):
    track = Track([0.1, 0.2], {"x": [1.0, 2.0]})
    keys = (*KEYS, T0)
    with pytest.raises(
        ValueError,
        match=r"2 observations \(2 points x 1 columns\), not more "
        r"than the 3 fitted keys",
    ):
        fit(drop_test, track, keys)


def test_a_start_on_the_bound_is_refused():
    with pytest.raises(ValueError, match=r"body.aero.CMq = 0.0 starts on or outside"):
        Coordinates(("body.aero.CMq",), [0.0])
