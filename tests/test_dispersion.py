"""Distributions (against scipy.stats and sampling) and the [dispersion] config table."""

import copy
import math
import tomllib

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy import stats

from debrisjax.distributions import (
    Choice,
    Dispersion,
    LogNormal,
    MultivariateNormal,
    Normal,
    TruncatedNormal,
    Uniform,
)
from debrisjax.io import ConfigError, default_config_path, scenario_from_dict

N = 100_000
KEYS = jax.random.split(jax.random.key(42), N)

CASES = [
    (Normal(2.0, 0.5), stats.norm(2.0, 0.5)),
    (TruncatedNormal(1.0, 2.0, 0.0, 3.0), stats.truncnorm(-0.5, 1.0, loc=1.0, scale=2.0)),
    (TruncatedNormal(0.0, 1.0, 0.5, jnp.inf), stats.truncnorm(0.5, np.inf)),
    (Uniform(-1.0, 5.0), stats.uniform(-1.0, 6.0)),
    (LogNormal(3.0, 0.4), stats.lognorm(0.4, scale=3.0)),
]


@pytest.mark.parametrize("dist, oracle", CASES)
def test_scalar_moments_match_scipy_and_samples(dist, oracle):
    assert float(dist.mean()[0]) == pytest.approx(oracle.mean(), rel=1e-10, abs=1e-12)
    assert float(dist.covariance()[0, 0]) == pytest.approx(oracle.var(), rel=1e-10)
    draws = np.asarray(jax.vmap(dist.sample)(KEYS))[:, 0]
    assert stats.kstest(draws, oracle.cdf).pvalue > 1e-3


def test_choice_frequencies_and_moments():
    dist = Choice([1.0, 2.0, 4.0], [1.0, 1.0, 2.0])
    draws = np.asarray(jax.vmap(dist.sample)(KEYS))[:, 0]
    counts = np.array([(draws == v).sum() for v in (1.0, 2.0, 4.0)])
    expected = N * np.array([0.25, 0.25, 0.5])
    assert stats.chisquare(counts, expected).pvalue > 1e-3
    assert float(dist.mean()[0]) == pytest.approx(2.75)
    assert float(dist.covariance()[0, 0]) == pytest.approx(
        0.25 * 1.75**2 * 1 + 0.25 * 0.75**2 + 0.5 * 1.25**2
    )


def test_multivariate_normal_covariance():
    corr = np.array([[1.0, -0.6], [-0.6, 1.0]])
    dist = MultivariateNormal(jnp.array([1.0, -2.0]), jnp.array([2.0, 0.5]), corr)
    draws = np.asarray(jax.vmap(dist.sample)(KEYS))
    cov = np.asarray(dist.covariance())
    np.testing.assert_allclose(cov, [[4.0, -0.6], [-0.6, 0.25]])
    # sample covariance within 5 standard errors: se(s_ij) ~ sqrt((s_ii s_jj + s_ij^2) / N)
    se = np.sqrt((np.outer(np.diag(cov), np.diag(cov)) + cov**2) / N)
    assert np.all(np.abs(np.cov(draws.T) - cov) < 5 * se)


def test_reparameterised_samples_are_differentiable():
    key = jax.random.key(0)
    assert float(jax.grad(lambda m: Normal(m, 2.0).sample(key)[0])(1.0)) == 1.0
    z = float(jax.random.normal(key, ()))
    assert float(jax.grad(lambda s: Normal(1.0, s).sample(key)[0])(2.0)) == pytest.approx(z)


def test_groups_draw_from_their_own_streams():
    one = Dispersion((("a",),), (Normal(0.0, 1.0),))
    two = Dispersion((("b",), ("a",)), (Uniform(0.0, 1.0), Normal(0.0, 1.0)))
    key = jax.random.key(7)
    assert float(one.sample(key)["a"]) == float(two.sample(key)["a"])
    with pytest.raises(ValueError, match="more than once"):
        Dispersion((("a",), ("a",)), (Normal(0.0, 1.0), Normal(0.0, 1.0)))


def _config(dispersion):
    data = tomllib.loads(default_config_path().read_text())
    data["dispersion"] = copy.deepcopy(dispersion)
    return scenario_from_dict(data)


def test_config_dispersion_units_defaults_and_dotted_keys():
    s = _config(
        {
            "body.aero.CD0": {"dist": "normal", "std": 0.05},
            "initial": {"angle_of_attack": {"dist": "uniform", "low": "0 deg", "high": "360 deg"}},
            "body.mass": {
                "dist": "truncated_normal",
                "std": "5 kg",
                "low": "80 kg",
                "high": "0.12 t",
            },
            "body.aero.CW": {"dist": "lognormal", "sigma": 0.2},
            "body.aero.CMq": {"dist": "choice", "values": [-20, -10], "weights": [3, 1]},
            "multivariate_normal": [
                {
                    "keys": ["initial.speed", "initial.flight_path_angle"],
                    "std": ["10 m/s", "1 deg"],
                    "correlation": [[1, 0.5], [0.5, 1]],
                }
            ],
        }
    )
    r = s.resolved["dispersion"]
    assert r["body.aero.CD0"] == {"dist": "normal", "mean": 0.4, "std": 0.05}
    assert r["initial.angle_of_attack"]["high"] == pytest.approx(2 * math.pi)
    assert r["body.mass"]["high"] == pytest.approx(120.0)
    assert r["body.aero.CW"]["median"] == 10.0
    assert r["multivariate_normal"][0]["mean"] == [300.0, pytest.approx(math.radians(30))]
    assert r["multivariate_normal"][0]["std"][1] == pytest.approx(math.radians(1))
    assert set(s.dispersion.names) == {
        "body.aero.CD0", "initial.angle_of_attack", "body.mass", "body.aero.CW",
        "body.aero.CMq", "initial.speed", "initial.flight_path_angle",
    }  # fmt: skip
    again = scenario_from_dict(copy.deepcopy(s.resolved))
    assert again.resolved["dispersion"] == r


@pytest.mark.parametrize(
    "dispersion, words",
    [
        ({"body.aero.cd0": {"dist": "normal", "std": 1}}, "'body.aero.cd0' is not a continuous"),
        ({"body.aero.CD0": {"dist": "gauss", "std": 1}}, "\"body.aero.CD0\".dist = 'gauss'"),
        ({"body.aero.CD0": {"dist": "normal", "std": -1}}, "std = -1: must be positive"),
        (
            {"body.mass": {"dist": "normal", "std": "5 m"}},
            "\"body.mass\".std = '5 m': expected a mass",
        ),
        ({"body.mass": {"dist": "uniform", "low": 5}}, '"body.mass".high is missing'),
        ({"body.mass": {"dist": "uniform", "low": 5, "high": 4}}, "must be above low"),
        ({"body.mass": {"dist": "normal", "sd": 5}}, "sd is not a key"),
        ({"body.aero.CD0": {"dist": "lognormal", "median": -1, "sigma": 1}}, "must be positive"),
        ({"body.aero.CD0": 0.5}, "expected a table with dist"),
        (
            {
                "multivariate_normal": [
                    {
                        "keys": ["body.mass", "body.length"],
                        "std": [1, 1],
                        "correlation": [[1, 2], [2, 1]],
                    }
                ]
            },
            "positive definite",
        ),
        (
            {"multivariate_normal": [{"keys": ["body.mass"], "std": [1, 2], "correlation": [[1]]}]},
            "expected a list of 1 entries",
        ),
    ],
)
def test_config_dispersion_errors_name_the_key(dispersion, words):
    with pytest.raises(ConfigError) as info:
        _config(dispersion)
    assert words in str(info.value)


def test_site_is_checked():
    data = tomllib.loads(default_config_path().read_text())
    data["site"] = {"latitude": "28.5 deg", "longitude": "-80.6 deg", "azimuth": "90 deg"}
    assert scenario_from_dict(data).site["azimuth"] == pytest.approx(math.pi / 2)
    data["site"]["latitude"] = "95 deg"
    with pytest.raises(ConfigError, match=r"site.latitude = 95 deg: must be in \[-90, 90\] deg"):
        scenario_from_dict(data)
