"""`debrisjax.distributions.Empirical`: uniform resampling of the rows of a sample table."""

import jax
import numpy as np
import pytest

from debrisjax.distributions import Dispersion, Empirical

ROWS = np.array([[1.0, 10.0], [2.0, 30.0], [4.0, 20.0], [8.0, 60.0]])


def test_draws_are_rows_chosen_uniformly():
    n = 40_000
    keys = jax.random.split(jax.random.key(3), n)
    draws = np.asarray(jax.vmap(Empirical(ROWS).sample)(keys))
    index = np.array([np.flatnonzero((ROWS == d).all(axis=1))[0] for d in draws[:2000]])
    np.testing.assert_array_equal(draws[:2000], ROWS[index])  # every draw is one of the rows
    share = np.array([(draws[:, 0] == row[0]).mean() for row in ROWS])
    binomial = np.sqrt(0.25 * 0.75 / n)  # standard error of each share: 0.0022
    np.testing.assert_allclose(share, 0.25, atol=4.5 * binomial)


def test_mean_and_covariance_are_those_of_the_rows():
    dist = Empirical(ROWS)
    assert dist.size == 2
    np.testing.assert_allclose(dist.mean(), ROWS.mean(axis=0), rtol=1e-15)
    np.testing.assert_allclose(dist.covariance(), np.cov(ROWS.T, bias=True), rtol=1e-14)


def test_in_a_dispersion_under_jit():
    dispersion = Dispersion((("a", "b"),), (Empirical(ROWS),))
    draw = jax.jit(lambda key: dispersion.sample(key))(jax.random.key(0))
    assert any(draw["a"] == row[0] and draw["b"] == row[1] for row in ROWS)
    np.testing.assert_allclose(dispersion.covariance(), np.cov(ROWS.T, bias=True), rtol=1e-14)


@pytest.mark.parametrize(
    ("samples", "needle"),
    [(np.ones(3), "shape (m, n)"), (np.ones((0, 2)), "m >= 1"), ([[1.0, np.nan]], "finite")],
)
def test_bad_samples(samples, needle):
    with pytest.raises(ValueError, match=needle.replace("(", r"\(").replace(")", r"\)")):
        Empirical(samples)
