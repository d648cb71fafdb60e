"""TruncatedNormal in both far tails and in ordinary cases, against scipy.stats.truncnorm and
direct quadrature of the density; the [dispersion] checks of its config keys."""

import copy
import math
import tomllib

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy import integrate, stats

from debrisjax.distributions import TruncatedNormal
from debrisjax.distributions._normal_tails import quantile
from debrisjax.io import ConfigError, default_config_path, scenario_from_dict

FAR = [(8.0, 9.0), (10.0, 11.0), (20.0, 21.0), (37.0, 38.0)]
TAILS = FAR + [(-b, -a) for a, b in FAR]
ORDINARY = [(-0.5, 1.0), (0.5, math.inf), (-math.inf, -0.5), (-2.0, 40.0), (-3.0, 2.0), (0.0, 1.0)]
"""Standardised bounds (a, b) = ((low - loc) / scale, (high - loc) / scale)."""
NARROW = [(0.0, 1e-3), (-1e-3, 2e-3), (20.0, 20.01), (-37.001, -37.0), (1e-8, 2e-8)]
LOC, SCALE = 100.0, 5.0
N = 20_000
KEYS = jax.random.split(jax.random.key(11), N)
QUANTILES = jax.jit(jax.vmap(quantile, (None, None, 0)))
DIFFERENTIATED = {
    name: (jax.jit(f), jax.jit(jax.grad(f)))
    for name, f in {
        "sample": lambda p: TruncatedNormal(*p).sample(jax.random.key(5))[0],
        "mean": lambda p: TruncatedNormal(*p).mean()[0],
        "variance": lambda p: TruncatedNormal(*p).variance(),
    }.items()
}
"""name -> (f, grad f) of the parameters (loc, scale, low, high)."""


def _dist(a, b):
    return TruncatedNormal(LOC, SCALE, LOC + SCALE * a, LOC + SCALE * b)


def _quadrature_moments(a, b):
    """(mean, std) of N(0, 1) on [a, b] by adaptive quadrature in two passes, in the excess
    s = x - c over the bound c nearest the mean (c = 0 across it): weight exp(-c s - s^2 / 2)."""
    c = a if a >= 0 else b if b <= 0 else 0.0

    def integral(f):
        weighted = lambda s: f(s) * math.exp(-c * s - 0.5 * s * s)  # noqa: E731
        return integrate.quad(weighted, a - c, b - c, epsabs=0, epsrel=1e-12, limit=200)[0]

    mass = integral(lambda s: 1.0)
    s_mean = integral(lambda s: s) / mass
    return c + s_mean, math.sqrt(integral(lambda s: (s - s_mean) ** 2) / mass)


def test_quadrature_oracle_matches_scipy_where_scipy_is_exact():
    mean, std = _quadrature_moments(-0.5, 1.0)
    oracle = stats.truncnorm(-0.5, 1.0)
    assert mean == pytest.approx(oracle.mean(), rel=1e-13)
    assert std == pytest.approx(oracle.std(), rel=1e-13)


@pytest.mark.parametrize("a, b", TAILS + ORDINARY)
def test_mean_and_std_to_1e_10(a, b):
    dist = _dist(a, b)
    mean, std = _quadrature_moments(a, b)
    shift = (float(dist.mean()[0]) - LOC) / SCALE
    assert shift == pytest.approx(mean, rel=1e-10, abs=1e-12)
    assert shift == pytest.approx(stats.truncnorm(a, b).mean(), rel=1e-10, abs=1e-12)
    assert math.sqrt(float(dist.variance())) / SCALE == pytest.approx(std, rel=1e-10)


@pytest.mark.parametrize("a, b", NARROW)
def test_narrow_interval_mean_and_std_to_1e_10(a, b):
    dist = TruncatedNormal(0.0, 1.0, a, b)  # scipy's std is off by up to 8e-7 here
    mean, std = _quadrature_moments(a, b)
    assert float(dist.mean()[0]) == pytest.approx(mean, rel=1e-10)
    assert math.sqrt(float(dist.variance())) == pytest.approx(std, rel=1e-10)


@pytest.mark.parametrize("a, b", TAILS + ORDINARY)
def test_samples_inside_distinct_and_distributed_as_truncnorm(a, b):
    dist = _dist(a, b)
    draws = np.asarray(jax.jit(jax.vmap(dist.sample))(KEYS))[:, 0]
    assert np.all((draws >= float(dist.low)) & (draws <= float(dist.high)))
    assert len(np.unique(draws)) > 0.99 * N
    oracle = stats.truncnorm(a, b, loc=LOC, scale=SCALE)
    assert stats.kstest(draws, oracle.cdf).pvalue > 1e-3


@pytest.mark.parametrize("a, b", TAILS + ORDINARY)
def test_quantile_matches_truncnorm_ppf(a, b):
    u = np.array([1e-12, 1e-3, 0.1, 0.5, 0.9, 1 - 1e-3])
    x = np.asarray(QUANTILES(a, b, u))
    np.testing.assert_allclose(x, stats.truncnorm(a, b).ppf(u), rtol=1e-12, atol=1e-14)
    # near u = 1 (where scipy's ppf rounds Phi(x) to 1 for [-2, 40]) by the mirror image
    u = 2.0**-40
    mirrored = -stats.truncnorm(-b, -a).ppf(u)
    assert float(QUANTILES(a, b, np.array([1 - u]))[0]) == pytest.approx(mirrored, rel=1e-12)


@pytest.mark.parametrize(
    "a, b", [(20.0, 21.0), (-38.0, -37.0), (37.0, math.inf), (0.5, math.inf), (20.0, 20.01)]
)
def test_sample_mean_and_variance_are_differentiable(a, b):
    params = np.array([LOC, SCALE, LOC + SCALE * a, LOC + SCALE * b])
    for name, (f, grad_f) in DIFFERENTIATED.items():
        grad = np.asarray(grad_f(params))
        for i in range(4):
            step = np.zeros(4)
            step[i] = 1e-4 * SCALE
            if np.isfinite(params[i]):
                central = (f(params + step) - f(params - step)) / (2 * step[i])
                assert grad[i] == pytest.approx(float(central), rel=1e-6, abs=1e-8), (name, i)
            else:
                assert grad[i] == 0.0, (name, i)


def test_draws_of_ordinary_bounds_are_those_of_jax_random_truncated_normal():
    dist = TruncatedNormal(1.0, 2.0, 0.0, 3.0)
    keys = KEYS[:1000]
    draws = jax.jit(jax.vmap(dist.sample))(keys)[:, 0]
    before = jax.jit(jax.vmap(lambda k: 1.0 + 2.0 * jax.random.truncated_normal(k, -0.5, 1.0, ())))
    np.testing.assert_allclose(draws, before(keys), rtol=1e-13)


@pytest.mark.parametrize(
    "args, words",
    [
        ((0.0, 1.0, 2.0, 1.0), "high = 1.0 is not valid: must be above low = 2.0"),
        ((0.0, 1.0, 1.0, 1.0), "high = 1.0 is not valid: must be above low = 1.0"),
        ((0.0, 0.0, 1.0, 2.0), "scale = 0.0 is not valid: must be in (0, inf)"),
        ((0.0, 1.0, math.nan, 2.0), "low = nan is not valid"),
        ((0.0, 1.0, math.inf, math.inf), "low = inf is not valid"),
        ((math.nan, 1.0, 0.0, 1.0), "loc = nan is not valid: must be finite"),
        ((100.0, 1e-300, 80.0, 90.0), "low = 80.0 is not valid: must be -inf or within 1e+150"),
    ],
)
def test_constructor_refuses_bad_parameters(args, words):
    with pytest.raises(ValueError) as info:
        TruncatedNormal(*args)
    assert words in str(info.value)


def test_constructor_checks_skip_tracers():
    sample = jax.jit(jax.vmap(lambda low: TruncatedNormal(0.0, 1.0, low, low + 1).sample(KEYS[0])))
    assert np.all(np.isfinite(sample(jnp.array([8.0, 20.0, 37.0]))))


def _config(spec):
    data = tomllib.loads(default_config_path().read_text())
    data["dispersion"] = {"body.mass": copy.deepcopy(spec)}
    return scenario_from_dict(data)


@pytest.mark.parametrize(
    "change, words",
    [
        ({"low": "120 kg", "high": "80 kg"}, "\"body.mass\".high = '80 kg': must be above low"),
        ({"low": "80 kg", "high": "80 kg"}, "\"body.mass\".high = '80 kg': must be above low"),
        ({"low": math.nan}, '"body.mass".low = nan: must be finite'),
        ({"high": math.inf}, '"body.mass".high = inf: must be finite'),
        ({"std": "0 kg"}, "\"body.mass\".std = '0 kg': must be positive"),
        ({"std": "1e-300 kg"}, '"body.mass": TruncatedNormal low = 80.0 is not valid'),
    ],
)
def test_config_refuses_bad_bounds_naming_the_key(change, words):
    spec = {"dist": "truncated_normal", "std": "5 kg", "low": "80 kg", "high": "120 kg"}
    with pytest.raises(ConfigError) as info:
        _config({**spec, **change})
    assert words in str(info.value)


def test_config_far_tail_bounds_are_sampled_in_range():
    spec = {"dist": "truncated_normal", "std": "1 kg", "low": "120 kg", "high": "121 kg"}
    dist = _config(spec).dispersion.distributions[0]
    draws = np.asarray(jax.jit(jax.vmap(dist.sample))(KEYS[:1000]))[:, 0]
    assert np.all((draws >= 120.0) & (draws <= 121.0)) and len(np.unique(draws)) == 1000
