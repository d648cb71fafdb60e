"""`posterior`: NUTS samples (blackjax, window adaptation) of the fitted keys given a track,
in the unbounded coordinates of the fit, whitened by its Gauss-Newton covariance
(docs/calibration.md, "Posterior")."""

import functools
from collections.abc import Mapping, Sequence

import blackjax
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from ._calibration import Calibration
from ._diagnostics import effective_size, split_rhat
from ._priors import check_priors, describe, prior_bounds
from ._residuals import TrackData, residual_function, track_data
from ._track import Track
from ._transforms import Coordinates, key_scale

MODES = ("forward", "reverse")
"""How the gradient of the log density is taken: "forward" (`jax.jacfwd` through
`diffrax.ForwardMode`, one solve carrying k tangents, behind a `jax.custom_vjp`) or
"reverse" (`jax.grad` through `diffrax.RecursiveCheckpointAdjoint`)."""
RHAT_WARNING = 1.01
"""A posterior warns about each key whose R-hat exceeds this."""


class Setup(eqx.Module):
    """The data of the log density: the keys' `coordinates` z -> p, the `whitening` L
    (z = L w), the track `data`, and the normal priors' `prior_mean` (k,) [SI] and
    `prior_precision` (k,) = 1 / std (0 for a flat or uniform prior)."""

    coordinates: Coordinates
    whitening: jax.Array
    data: TrackData
    prior_mean: jax.Array
    prior_precision: jax.Array


def log_density_function(scenario, keys: tuple, mode: str):
    """(w (k,), Setup) -> log posterior density up to a constant: -0.5 sum r^2 (the
    Gaussian likelihood with the fit's sigma) + log prior(p) + log |det dp/dz|."""
    residuals = residual_function(scenario, keys, mode)

    def log_density(w, setup: Setup):
        z = setup.whitening @ w
        p = setup.coordinates.values(z)
        r, _ = residuals(p, setup.data)
        prior = -0.5 * jnp.sum(((p - setup.prior_mean) * setup.prior_precision) ** 2)
        return -0.5 * jnp.sum(r**2) + prior + setup.coordinates.log_jacobian(z)

    if mode == "reverse":
        return log_density

    @jax.custom_vjp
    def forward(w, setup):
        return log_density(w, setup)

    def forward_fwd(w, setup):
        gradient, value = jax.jacfwd(lambda v: (log_density(v, setup),) * 2, has_aux=True)(w)
        return value, (gradient, setup)

    def forward_bwd(residual, cotangent):
        gradient, setup = residual
        return cotangent * gradient, jax.tree_util.tree_map(jnp.zeros_like, setup)

    forward.defvjp(forward_fwd, forward_bwd)
    return forward


@functools.lru_cache(maxsize=8)
def sampler(scenario, keys: tuple, mode: str, num_warmup: int, num_samples: int):
    """The jitted (rng key, w0 (chains, k), Setup) -> (w draws (chains, n, k), divergent
    (chains, n), acceptance rate (chains, n)) of NUTS chains after window adaptation,
    vmapped over chains. Cached per scenario object and arguments."""
    log_density = log_density_function(scenario, keys, mode)

    def chain(key, w0, setup):
        density = functools.partial(log_density, setup=setup)
        warm_key, draw_key = jax.random.split(key)
        warmup = blackjax.window_adaptation(blackjax.nuts, density)
        (state, parameters), _ = warmup.run(warm_key, w0, num_steps=num_warmup)
        kernel = blackjax.nuts(density, **parameters)

        def one(state, step_key):
            state, info = kernel.step(step_key, state)
            return state, (state.position, info.is_divergent, info.acceptance_rate)

        _, out = jax.lax.scan(one, state, jax.random.split(draw_key, num_samples))
        return out

    return jax.jit(jax.vmap(chain, in_axes=(0, 0, None)))


class Posterior(eqx.Module):
    """NUTS draws of the fitted keys: `samples` {key: (chains, draws)} [SI]; per key `mean`,
    `std` [SI], `rhat` (split, rank-normalised) and `ess` (effective sample size over all
    chains); `divergences` (count), `acceptance_rate` (mean), `priors` {key: the prior
    used}, `num_warmup`, `mode` of the gradient and `warnings`."""

    keys: tuple[str, ...]
    samples: dict[str, np.ndarray]
    mean: dict[str, float]
    std: dict[str, float]
    rhat: dict[str, float]
    ess: dict[str, float]
    divergences: int
    acceptance_rate: float
    priors: dict[str, tuple]
    num_warmup: int
    mode: str
    warnings: tuple[str, ...]

    def as_columns(self) -> dict[str, np.ndarray]:
        """{"chain", "draw", key...}: one 1-D array each, one row per draw (posterior.parquet)."""
        chains, draws = next(iter(self.samples.values())).shape
        columns = {
            "chain": np.repeat(np.arange(chains), draws),
            "draw": np.tile(np.arange(draws), chains),
        }
        return columns | {key: np.asarray(v).reshape(-1) for key, v in self.samples.items()}


def whitening(calibration: Calibration) -> np.ndarray:
    """L with L L^T the Gauss-Newton covariance in z at the optimum (dp/dz = the key
    scales there), or the identity where that covariance is not positive definite."""
    scale = np.array([key_scale(v) for v in calibration.value])
    cov = np.asarray(calibration.covariance) / np.outer(scale, scale)
    try:
        return np.linalg.cholesky(cov)
    except np.linalg.LinAlgError:
        return np.eye(len(scale))


def posterior(
    scenario,
    track: Track,
    calibration: Calibration,
    *,
    num_samples: int,
    num_chains: int = 4,
    num_warmup: int | None = None,
    priors: Mapping[str, Sequence] | None = None,
    seed: int = 0,
    mode: str = "forward",
) -> Posterior:
    """Posterior draws of `calibration.keys` given `track` by NUTS.

    The likelihood is Gaussian with the sigma of the fit (`calibration.sigma`, per point
    where the track gives it); `priors` {key: ("normal", mean, std) | ("uniform", low,
    high)} [SI], the default flat over the key's valid range. Each of `num_chains` chains
    starts at a draw from the Gauss-Newton approximation, adapts its step size and diagonal
    mass matrix over `num_warmup` steps (default `num_samples`), then draws `num_samples`.
    `mode`: see `MODES`. Raises `ValueError` for bad priors or counts."""
    keys = tuple(calibration.keys)
    priors = check_priors(keys, priors)
    if mode not in MODES:
        raise ValueError(f"posterior: mode = {mode!r}; expected one of {', '.join(MODES)}")
    num_warmup = num_samples if num_warmup is None else num_warmup
    for name, count in (("num_samples", num_samples), ("num_chains", num_chains)):
        if int(count) != count or count < 1:
            raise ValueError(f"posterior: {name} = {count!r} must be a whole number >= 1")
    if int(num_warmup) != num_warmup or num_warmup < 0:
        raise ValueError(f"posterior: num_warmup = {num_warmup!r} must be a whole number >= 0")
    coordinates = Coordinates(keys, calibration.value, prior_bounds(keys, priors))
    normal = [priors.get(key, ("flat", 0.0, np.inf)) for key in keys]
    setup = Setup(
        coordinates,
        jnp.asarray(whitening(calibration)),
        track_data(track, {c: s for c, s in calibration.sigma.items() if s is not None}),
        jnp.asarray([m if kind == "normal" else 0.0 for kind, m, _ in normal]),
        jnp.asarray([1.0 / s if kind == "normal" else 0.0 for kind, _, s in normal]),
    )
    key = jax.random.PRNGKey(seed)
    start_key, chain_key = jax.random.split(key)
    w0 = jax.random.normal(start_key, (int(num_chains), len(keys)))
    run = sampler(scenario, keys, mode, int(num_warmup), int(num_samples))
    with jax.numpy_dtype_promotion("standard"):  # blackjax's warm-up schedule mixes bool, int
        w, divergent, acceptance = run(jax.random.split(chain_key, int(num_chains)), w0, setup)
    p = jax.vmap(jax.vmap(lambda v: coordinates.values(setup.whitening @ v)))(w)
    samples = {key: np.asarray(p[..., i]) for i, key in enumerate(keys)}
    return summary(keys, samples, divergent, acceptance, describe(keys, priors), num_warmup, mode)


def summary(keys, samples, divergent, acceptance, priors, num_warmup, mode) -> Posterior:
    """The `Posterior` of the draws, with its diagnostics and warnings."""
    rhat = {key: split_rhat(samples[key]) for key in keys}
    divergences = int(np.sum(divergent))
    warnings = [
        f"R-hat of {key} is {value:.3f} > {RHAT_WARNING}: the chains have not mixed"
        for key, value in rhat.items()
        if not value <= RHAT_WARNING
    ]
    if divergences:
        warnings.append(f"{divergences} divergent transition(s): the draws may be biased")
    return Posterior(
        keys=keys,
        samples=samples,
        mean={key: float(np.mean(samples[key])) for key in keys},
        std={key: float(np.std(samples[key], ddof=1)) for key in keys},
        rhat=rhat,
        ess={key: effective_size(samples[key]) for key in keys},
        divergences=divergences,
        acceptance_rate=float(np.mean(acceptance)),
        priors=priors,
        num_warmup=int(num_warmup),
        mode=mode,
        warnings=tuple(warnings),
    )
