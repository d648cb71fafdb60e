"""A set of distributions over named parameters: one draw per sample key."""

import zlib

import equinox as eqx
import jax
from jaxtyping import Array, PRNGKeyArray

from ._distributions import AbstractDistribution


def _stream(names: tuple[str, ...]) -> int:
    """A stable 31-bit stream id of a group of parameter names (CRC-32, not Python's hash)."""
    return zlib.crc32("|".join(names).encode()) & 0x7FFFFFFF


class Dispersion(eqx.Module):
    """Independent groups of parameters, each group with one distribution.

    `groups[i]` names the parameters (config key paths) that `distributions[i]` draws, in
    order. Each group draws from its own key, `fold_in(key, crc32(names))`, so adding or
    removing one group leaves the draws of the others unchanged.
    """

    groups: tuple[tuple[str, ...], ...] = eqx.field(static=True)
    distributions: tuple[AbstractDistribution, ...]

    def __check_init__(self):
        names = [name for group in self.groups for name in group]
        if len(names) != len(set(names)):
            repeated = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"dispersion: parameters given more than once: {repeated}")
        for group, dist in zip(self.groups, self.distributions, strict=True):
            if len(group) != dist.size:
                raise ValueError(
                    f"dispersion: {list(group)} names {len(group)} parameters but its "
                    f"distribution draws {dist.size}"
                )

    @property
    def names(self) -> tuple[str, ...]:
        """Every dispersed parameter, in group order."""
        return tuple(name for group in self.groups for name in group)

    def sample(self, key: PRNGKeyArray) -> dict[str, Array]:
        """One draw of every parameter: {name: scalar}."""
        out = {}
        for group, dist in zip(self.groups, self.distributions, strict=True):
            draw = dist.sample(jax.random.fold_in(key, _stream(group)))
            out.update({name: draw[i] for i, name in enumerate(group)})
        return out

    def mean(self) -> dict[str, Array]:
        """Expected value of every parameter: {name: scalar}."""
        out = {}
        for group, dist in zip(self.groups, self.distributions, strict=True):
            out.update({name: dist.mean()[i] for i, name in enumerate(group)})
        return out

    def covariance(self) -> Array:
        """Covariance (p, p) of all parameters in `names` order (block diagonal by group)."""
        return jax.scipy.linalg.block_diag(*[d.covariance() for d in self.distributions])

    def stacked_samples(self, keys: PRNGKeyArray) -> dict[str, Array]:
        """`sample` vmapped over a batch of keys (k,): {name: (k,)}."""
        return jax.vmap(self.sample)(keys)

    def empty(self) -> bool:
        """True when nothing is dispersed."""
        return not self.groups


def no_dispersion() -> Dispersion:
    """A dispersion of no parameters (every sample is the nominal case)."""
    return Dispersion((), ())
