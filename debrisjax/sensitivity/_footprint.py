"""Gradients of footprint statistics with respect to the parameters of the dispersion.

An ensemble of k falls is drawn with fixed sample keys (`montecarlo.sample_keys(seed, 0..k-1)`,
the draws of a Monte Carlo run of the same seed). The distributions sample by
reparameterisation (a normal draw is loc + scale z with z fixed by the key), so the ensemble
statistic is a differentiable function of every distribution parameter at fixed random
numbers: e.g. d mean impact range / d mean CD0 is the gradient with respect to the `loc` of the
CD0 distribution. Its finite difference with the same keys (common random numbers) converges to
it; both estimate the derivative of the exact statistic with a sampling error of order
std / sqrt(k).
"""

import dataclasses
import functools

import diffrax
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .._status import Status
from ..montecarlo import sample_keys
from ..scenario import build_case, fixed_solver, simulate_case
from ._functions import choose_mode
from ._metrics import METRICS, check_metrics

STATISTICS = ("mean", "std")
"""Ensemble statistics of `footprint_gradient` (std: the sample standard deviation, ddof 1)."""


class FootprintGradient(eqx.Module):
    """An ensemble statistic of a metric and its gradient.

    `value` [SI of the metric]; `gradient`: {group: {field: d value / d field}} for every
    distribution of the dispersion (group: its key path, or the key paths joined by ',' for a
    multivariate normal; fields as in `debrisjax.distributions`, e.g. `loc`, `scale`); the
    entries of `Choice.weights` are 0 (a discrete draw has no derivative). `samples`: falls
    that reached the ground (the statistic is taken over them), of `requested`."""

    metric: str = eqx.field(static=True)
    statistic: str = eqx.field(static=True)
    value: float
    gradient: dict
    requested: int
    samples: int


@functools.lru_cache(maxsize=16)
def _compiled(scenario, metric: str, statistic: str, kind: str):
    """A jitted (dispersion, keys (k,)) -> (d statistic / d dispersion, (statistic, count))."""
    solver = fixed_solver(scenario)
    adjoint = diffrax.ForwardMode() if kind == "forward" else diffrax.RecursiveCheckpointAdjoint()
    function = METRICS[metric].function

    def one(dispersion, key):
        case = build_case(scenario, dispersion.sample(key))
        flight = simulate_case(scenario, case, solver=solver, adjoint=adjoint)
        return function(flight, case), flight.impact.status == Status.IMPACT

    def ensemble(dispersion, keys):
        values, ok = jax.vmap(one, in_axes=(None, 0))(dispersion, keys)
        count = jnp.sum(ok).astype(values.dtype)
        mean = jnp.sum(jnp.where(ok, values, 0.0)) / count
        if statistic == "mean":
            out = mean
        else:
            out = jnp.sqrt(jnp.sum(jnp.where(ok, (values - mean) ** 2, 0.0)) / (count - 1))
        return out, (out, count)

    derivative = eqx.filter_jacfwd if kind == "forward" else eqx.filter_jacrev
    return eqx.filter_jit(derivative(ensemble, has_aux=True))


def footprint_gradient(
    scenario,
    metric: str = "impact_range",
    statistic: str = "mean",
    *,
    samples: int = 256,
    seed: int = 0,
    dispersion=None,
    mode: str = "auto",
) -> FootprintGradient:
    """The ensemble `statistic` ("mean" or "std") of `metric` over `samples` falls of
    `dispersion` (default `scenario.dispersion`) and its gradient with respect to every
    distribution parameter, through one vmapped, differentiated ensemble (`mode` as in
    `jacobian`; "auto": forward while the distribution parameters are few). Falls that did not
    reach the ground are left out of the statistic (in reverse mode their NaN outputs can still
    make the gradient NaN: prefer forward mode when some fail)."""
    (metric,) = check_metrics([metric], "metric")
    if METRICS[metric].trajectory:
        raise ValueError(
            f"footprint_gradient: metric {metric!r} needs the trajectory; use one of "
            f"{', '.join(k for k, m in METRICS.items() if not m.trajectory)}"
        )
    if statistic not in STATISTICS:
        raise ValueError(f"statistic = {statistic!r}: expected one of {', '.join(STATISTICS)}")
    if samples < 2:
        raise ValueError(f"samples = {samples!r}: need at least 2")
    dispersion = scenario.dispersion if dispersion is None else dispersion
    if dispersion.empty():
        raise ValueError(f"{scenario.name}: nothing is dispersed; add a [dispersion] table")
    dispersion = jax.tree_util.tree_map(lambda x: jnp.asarray(x, float), dispersion)
    size = sum(x.size for x in jax.tree_util.tree_leaves(dispersion))
    function = _compiled(scenario, metric, statistic, choose_mode(mode, size, 1))
    grad, (value, count) = function(dispersion, sample_keys(seed, np.arange(samples)))
    gradient = {
        ",".join(group): {f.name: _plain(getattr(dist, f.name)) for f in dataclasses.fields(dist)}
        for group, dist in zip(dispersion.groups, grad.distributions, strict=True)
    }
    return FootprintGradient(
        metric=metric,
        statistic=statistic,
        value=float(value),
        gradient=gradient,
        requested=int(samples),
        samples=int(count),
    )


def _plain(x):
    """A gradient leaf as a float (scalar) or a NumPy array."""
    x = np.asarray(x)
    return float(x) if x.size == 1 else x
