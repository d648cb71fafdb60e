"""Distributions of one or several scalar parameters, in SI units.

Each `sample(key)` returns shape (n,) for its n parameters, by reparameterisation where it
exists (mean + std z), so that samples are differentiable in the distribution's own
parameters (e.g. d sample / d mean = 1). `mean()` (n,) and `covariance()` (n, n) are exact.
"""

import abc

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, Float, PRNGKeyArray

from .._validation import is_concrete
from . import _normal_tails

_MAX_SCALES = 1e150
"""Farthest finite bound from loc, in scales: beyond it (x / 2)^2 overflows in the tails."""


class AbstractDistribution(eqx.Module):
    """A distribution over `size` scalar parameters."""

    @property
    @abc.abstractmethod
    def size(self) -> int:
        """Number of parameters n."""

    @abc.abstractmethod
    def sample(self, key: PRNGKeyArray) -> Float[Array, " n"]:
        """One draw, shape (n,)."""

    @abc.abstractmethod
    def mean(self) -> Float[Array, " n"]:
        """Expected value, shape (n,)."""

    @abc.abstractmethod
    def covariance(self) -> Float[Array, "n n"]:
        """Covariance matrix, shape (n, n)."""


class _Scalar(AbstractDistribution):
    """A distribution of one parameter: `variance()` gives the 1x1 covariance."""

    @property
    def size(self) -> int:
        return 1

    @abc.abstractmethod
    def variance(self) -> Float[Array, ""]:
        """Variance of the parameter."""

    def covariance(self) -> Float[Array, "1 1"]:
        return jnp.reshape(self.variance(), (1, 1))


class Normal(_Scalar):
    """Gaussian with `loc` (the mean) and standard deviation `scale` > 0."""

    loc: float | Array
    scale: float | Array

    def sample(self, key):
        return jnp.reshape(self.loc + self.scale * jax.random.normal(key, ()), (1,))

    def mean(self):
        return jnp.reshape(jnp.asarray(self.loc, float), (1,))

    def variance(self):
        return jnp.asarray(self.scale, float) ** 2


class TruncatedNormal(_Scalar):
    """Gaussian N(loc, scale^2) restricted to [low, high] (low < high; either may be infinite;
    the interval may lie in either tail, e.g. 37 to 38 scales from `loc`). Sampled by the
    inverse CDF, moments exact to round-off (`_normal_tails`, docs/model.md section 7)."""

    loc: float | Array
    scale: float | Array
    low: float | Array
    high: float | Array

    def __check_init__(self):
        _check_truncated_normal(self.loc, self.scale, self.low, self.high)

    def _bounds(self):
        def standardise(bound):  # +-inf stays +-inf, with no inf * 0 in the derivatives
            finite = jnp.isfinite(bound)
            z = (jnp.where(finite, bound, 0.0) - self.loc) / self.scale
            return jnp.where(finite, z, bound)

        return standardise(jnp.asarray(self.low, float)), standardise(jnp.asarray(self.high, float))

    def sample(self, key):
        a, b = self._bounds()
        u = jax.random.uniform(key, (), dtype=float, minval=jnp.finfo(float).tiny)
        return jnp.reshape(self.loc + self.scale * _normal_tails.quantile(a, b, u), (1,))

    def mean(self):
        shift, _ = _normal_tails.moments(*self._bounds())
        return jnp.reshape(self.loc + self.scale * shift, (1,))

    def variance(self):
        _, spread = _normal_tails.moments(*self._bounds())
        return self.scale**2 * spread


def _check_truncated_normal(loc, scale, low, high) -> None:
    """Concrete parameters must be a finite loc, a finite scale > 0 and low < high, each bound
    infinite or within `_MAX_SCALES` scales of loc; traced ones are not checked."""
    if not is_concrete((loc, scale, low, high)):
        return
    loc, scale, low, high = (np.asarray(v, float) for v in (loc, scale, low, high))
    reach = f"within {_MAX_SCALES:g} scales of loc"
    with np.errstate(all="ignore"):
        near = lambda bound: np.abs(bound - loc) <= _MAX_SCALES * scale  # noqa: E731
        checks = (
            ("loc", loc, np.isfinite(loc), "must be finite"),
            ("scale", scale, np.isfinite(scale) & (scale > 0), "must be in (0, inf)"),
            ("low", low, np.isneginf(low) | near(low), f"must be -inf or {reach}"),
            ("high", high, np.isposinf(high) | near(high), f"must be inf or {reach}"),
            ("high", high, high > low, f"must be above low = {low.tolist()!r}"),
        )
    for name, value, ok, requirement in checks:
        if not np.all(ok):
            raise ValueError(
                f"TruncatedNormal {name} = {value.tolist()!r} is not valid: {requirement}"
            )


class Uniform(_Scalar):
    """Uniform on [low, high)."""

    low: float | Array
    high: float | Array

    def sample(self, key):
        u = jax.random.uniform(key, (), dtype=float)
        return jnp.reshape(self.low + (self.high - self.low) * u, (1,))

    def mean(self):
        return jnp.reshape(0.5 * (self.low + self.high), (1,))

    def variance(self):
        return (jnp.asarray(self.high, float) - self.low) ** 2 / 12.0


class LogNormal(_Scalar):
    """exp(N(log median, sigma^2)): positive, with median `median` > 0 and log-space standard
    deviation `sigma` > 0 (dimensionless)."""

    median: float | Array
    sigma: float | Array

    def sample(self, key):
        return jnp.reshape(self.median * jnp.exp(self.sigma * jax.random.normal(key, ())), (1,))

    def mean(self):
        return jnp.reshape(self.median * jnp.exp(0.5 * self.sigma**2), (1,))

    def variance(self):
        s2 = jnp.asarray(self.sigma, float) ** 2
        return self.median**2 * jnp.exp(s2) * jnp.expm1(s2)


class Choice(_Scalar):
    """One of `values` (m,), drawn with probabilities `weights` (m,) (normalised here)."""

    values: Float[Array, " m"]
    weights: Float[Array, " m"]

    def __init__(self, values, weights=None):
        self.values = jnp.asarray(values, float)
        w = jnp.ones_like(self.values) if weights is None else jnp.asarray(weights, float)
        self.weights = w / jnp.sum(w)

    def sample(self, key):
        index = jax.random.choice(key, self.values.shape[0], p=self.weights)
        return jnp.reshape(self.values[index], (1,))

    def mean(self):
        return jnp.reshape(jnp.sum(self.weights * self.values), (1,))

    def variance(self):
        return jnp.sum(self.weights * (self.values - self.mean()[0]) ** 2)


class MultivariateNormal(AbstractDistribution):
    """Gaussian over n parameters: mean `loc` (n,), covariance from standard deviations
    `scale` (n,) and a correlation matrix `correlation` (n, n), symmetric positive definite."""

    loc: Float[Array, " n"]
    scale: Float[Array, " n"]
    correlation: Float[Array, "n n"]

    @property
    def size(self) -> int:
        return self.loc.shape[0]

    def sample(self, key):
        cholesky = jnp.linalg.cholesky(self.correlation)
        z = jax.random.normal(key, (self.size,), dtype=float)
        return self.loc + self.scale * (cholesky @ z)

    def mean(self):
        return self.loc

    def covariance(self):
        return self.correlation * jnp.outer(self.scale, self.scale)


class Empirical(AbstractDistribution):
    """The empirical distribution of `samples` (m, n): each draw is one of the m rows, chosen
    uniformly (e.g. the draws of a posterior). `mean()` and `covariance()` are those of the
    rows (the covariance with divisor m: the distribution's own, not an unbiased estimate)."""

    samples: Float[Array, "m n"]

    def __init__(self, samples):
        self.samples = jnp.asarray(samples, float)

    def __check_init__(self):
        if self.samples.ndim != 2 or self.samples.shape[0] < 1:
            raise ValueError(
                f"Empirical samples must have shape (m, n) with m >= 1 rows, got "
                f"{self.samples.shape}"
            )
        if is_concrete(self.samples) and not np.all(np.isfinite(np.asarray(self.samples))):
            raise ValueError("Empirical samples must be finite")

    @property
    def size(self) -> int:
        return self.samples.shape[1]

    def sample(self, key):
        return self.samples[jax.random.randint(key, (), 0, self.samples.shape[0])]

    def mean(self):
        return jnp.mean(self.samples, axis=0)

    def covariance(self):
        centred = self.samples - self.mean()[None, :]
        return centred.T @ centred / float(self.samples.shape[0])
