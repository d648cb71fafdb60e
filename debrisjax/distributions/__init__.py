"""Probability distributions of uncertain inputs, sampled with JAX keys (pure, vmappable)."""

from ._dispersion import Dispersion as Dispersion
from ._dispersion import no_dispersion as no_dispersion
from ._distributions import AbstractDistribution as AbstractDistribution
from ._distributions import Choice as Choice
from ._distributions import Empirical as Empirical
from ._distributions import LogNormal as LogNormal
from ._distributions import MultivariateNormal as MultivariateNormal
from ._distributions import Normal as Normal
from ._distributions import TruncatedNormal as TruncatedNormal
from ._distributions import Uniform as Uniform
