"""Priors of the posterior: the default, flat in SI over each key's valid range, and stated
ones {key: ("normal", mean, std) | ("uniform", low, high)} [SI] (docs/calibration.md,
"Posterior")."""

from collections.abc import Mapping, Sequence

import jax.numpy as jnp

from ._transforms import valid_bounds

PRIOR_KINDS = ("normal", "uniform")
"""The stated priors: ("normal", mean, std) and ("uniform", low, high), in SI."""


def check_priors(keys: Sequence[str], priors: Mapping[str, Sequence] | None) -> dict:
    """`priors` as {key: (kind, a, b)} for the keys it names; ValueError for a key not
    fitted, an unknown kind, a std <= 0, or a uniform interval that is empty or leaves the
    key's valid range."""
    out = {}
    for key, prior in dict(priors or {}).items():
        if key not in keys:
            raise ValueError(f"posterior: prior for {key!r}, not a fitted key ({', '.join(keys)})")
        if len(prior) != 3 or prior[0] not in PRIOR_KINDS:
            raise ValueError(
                f"posterior: prior {key} = {prior!r}; expected ('normal', mean, std) or "
                "('uniform', low, high) in SI"
            )
        kind, a, b = prior[0], float(prior[1]), float(prior[2])
        low, high = valid_bounds(key)
        if kind == "normal" and not b > 0.0:
            raise ValueError(f"posterior: prior {key} = {prior!r}: std must be > 0")
        if kind == "uniform" and not low <= a < b <= high:
            raise ValueError(
                f"posterior: prior {key} = {prior!r}: need low < high inside the valid range "
                f"[{low:g}, {high:g}]"
            )
        out[key] = (kind, a, b)
    return out


def prior_bounds(keys: Sequence[str], priors: dict) -> tuple[tuple[float, float], ...]:
    """The bounds of each key's transform: a uniform prior's interval, else the valid range."""
    return tuple(
        priors[key][1:] if priors.get(key, ("",))[0] == "uniform" else valid_bounds(key)
        for key in keys
    )


def log_prior(keys: Sequence[str], priors: dict, p):
    """log prior density at p (k,) [SI], up to a constant: the normal priors' log densities
    (the flat and uniform ones are constant inside their bounds, which the transform keeps)."""
    total = jnp.zeros(())
    for i, key in enumerate(keys):
        kind, mean, std = priors.get(key, ("flat", 0.0, 1.0))
        if kind == "normal":
            total = total - 0.5 * ((p[i] - mean) / std) ** 2
    return total


def describe(keys: Sequence[str], priors: dict) -> dict[str, tuple]:
    """{key: the prior used}, the default written ("uniform", low, high) of the valid range."""
    return {key: priors.get(key, ("uniform", *valid_bounds(key))) for key in keys}
