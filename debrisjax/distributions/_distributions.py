"""Distributions of one or several scalar parameters, in SI units.

Each `sample(key)` returns shape (n,) for its n parameters, by reparameterisation where it
exists (mean + std z), so that samples are differentiable in the distribution's own
parameters (e.g. d sample / d mean = 1). `mean()` (n,) and `covariance()` (n, n) are exact.
"""

import abc
import math

import equinox as eqx
import jax
import jax.numpy as jnp
from jax.scipy.special import ndtr
from jaxtyping import Array, Float, PRNGKeyArray

_SQRT_2PI = math.sqrt(2.0 * math.pi)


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
    """Gaussian N(loc, scale^2) restricted to [low, high] (low < high; either may be infinite)."""

    loc: float | Array
    scale: float | Array
    low: float | Array
    high: float | Array

    def _bounds(self):
        return (self.low - self.loc) / self.scale, (self.high - self.loc) / self.scale

    def sample(self, key):
        a, b = self._bounds()
        z = jax.random.truncated_normal(key, a, b, (), dtype=float)
        return jnp.reshape(self.loc + self.scale * z, (1,))

    def _moments(self):
        a, b = self._bounds()
        pdf = lambda x: jnp.where(jnp.isfinite(x), jnp.exp(-0.5 * x**2) / _SQRT_2PI, 0.0)  # noqa: E731
        finite = lambda x: jnp.where(jnp.isfinite(x), x, 0.0)  # noqa: E731
        mass = ndtr(b) - ndtr(a)
        shift = (pdf(a) - pdf(b)) / mass
        spread = 1.0 + (finite(a) * pdf(a) - finite(b) * pdf(b)) / mass - shift**2
        return shift, spread

    def mean(self):
        shift, _ = self._moments()
        return jnp.reshape(self.loc + self.scale * shift, (1,))

    def variance(self):
        _, spread = self._moments()
        return self.scale**2 * spread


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
