"""Normalised residuals of a track against the simulated fall, as a pure JAX function of the
fitted keys' values (docs/calibration.md, "Residuals")."""

from collections.abc import Mapping, Sequence

import diffrax
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from ..scenario import build_case, fixed_solver, parameters, simulate_case
from ._track import TRACK_COLUMNS, Track

T0 = "track.t0"
"""The fit key of the release time in the track's clock [s] (0 when not fitted)."""
RATES = {"x": "u", "z": "w", "theta": "q"}
"""The time derivative of each observable among the `Trajectory` fields."""


def wrap_turns(angle):
    """`angle` [rad] minus whole turns, in (-pi, pi] (the derivative is 1: ceil is flat)."""
    return angle - 2.0 * jnp.pi * jnp.ceil((angle - jnp.pi) / (2.0 * jnp.pi))


def known_keys(scenario) -> tuple[str, ...]:
    """Every key `fit` accepts: the scenario's continuous parameters and `T0`."""
    return (*parameters(scenario), T0)


def check_keys(scenario, keys: Sequence[str]) -> tuple[str, ...]:
    """`keys` as a tuple; ValueError for none, a repeated key or an unknown one."""
    keys = tuple(keys)
    known = known_keys(scenario)
    if not keys:
        raise ValueError(f"fit: no key given; choose from {', '.join(known)}")
    repeated = sorted({key for key in keys if keys.count(key) > 1})
    if repeated:
        raise ValueError(f"fit: {', '.join(repeated)} given more than once in {list(keys)}")
    unknown = [key for key in keys if key not in known]
    if unknown:
        raise ValueError(
            f"fit: unknown key(s) {', '.join(unknown)}; known keys: {', '.join(known)}"
        )
    return keys


def start_values(scenario, keys: Sequence[str]) -> np.ndarray:
    """The config's values (k,) [SI] of `keys` (T0: 0)."""
    nominal = parameters(scenario)
    return np.array([0.0 if key == T0 else nominal[key] for key in keys])


class TrackData(eqx.Module):
    """A track as arrays: times `t` (n,) [s], `observed` (3, n) and `sigma` (3, n) [SI] of
    the `TRACK_COLUMNS`; a column the track lacks has sigma = inf (its normalised residuals
    are 0). An argument of the compiled residuals, so that one program serves every track
    with the same number of points."""

    t: jax.Array
    observed: jax.Array
    sigma: jax.Array


def track_data(track: Track, sigma: Mapping[str, object]) -> TrackData:
    """`track` with each column's sigma: `sigma[column]` (a scalar or (n,) [SI]) where the
    track has none per point."""
    shape = track.t.shape
    observed, spread = [], []
    for c in TRACK_COLUMNS:
        observed.append(track.values.get(c, np.zeros(shape)))
        given = track.sigma.get(c)
        common = sigma.get(c, np.inf) if c in track.values else np.inf
        spread.append(given if given is not None else np.broadcast_to(common, shape))
    return TrackData(
        jnp.asarray(track.t), jnp.asarray(np.stack(observed)), jnp.asarray(np.stack(spread))
    )


class Simulated(eqx.Module):
    """The simulated observables at the track's times: `values` (c, n) [SI], the fall's
    `impact_time` [s] (simulated clock), `status` (a `Status` code) and `t0` [s]."""

    values: jax.Array
    impact_time: jax.Array
    status: jax.Array
    t0: jax.Array


def simulate_track(scenario, keys, solver, p, t, adjoint) -> Simulated:
    """The observables `TRACK_COLUMNS` at track times `t` (n,) [s] for key values `p` (k,) [SI].

    Simulated time tau = t - t0. The fall is sampled at tau held constant
    (`stop_gradient`, clipped into [0, impact]); each sample y is then carried to tau along
    its rate, y + (tau - tau_s) dy/dt, which has the value y and the exact derivative with
    respect to t0. A time after impact continues the impact state linearly along its rates
    (a time before release likewise from the release state): defined and differentiable."""
    values = {key: p[i] for i, key in enumerate(keys) if key != T0}
    t0 = p[keys.index(T0)] if T0 in keys else jnp.zeros(())
    tau = t - t0
    held = jax.lax.stop_gradient(tau)
    case = build_case(scenario, values)
    flight = simulate_case(
        scenario, case, saveat=jnp.maximum(held, 0.0), solver=solver, adjoint=adjoint
    )
    trajectory, impact = flight.trajectory, flight.impact
    at = jnp.clip(held, 0.0, impact.time)
    count = t.shape[0]
    rows = [
        getattr(trajectory, c)[:count] + (tau - at) * getattr(trajectory, RATES[c])[:count]
        for c in TRACK_COLUMNS
    ]
    return Simulated(jnp.stack(rows), impact.time, impact.status, t0)


def raw_residuals(values, observed):
    """simulated - observed (3, n) [SI] of the `TRACK_COLUMNS`, theta's wrapped to
    (-pi, pi]."""
    rows = [
        wrap_turns(values[i] - observed[i]) if c == "theta" else values[i] - observed[i]
        for i, c in enumerate(TRACK_COLUMNS)
    ]
    return jnp.stack(rows)


def residual_function(scenario, keys: tuple, adjoint_kind: str = "forward"):
    """The pure function (p (k,) [SI], data: TrackData) -> (r (3 n,), Simulated) of the
    normalised residuals r = (simulated - observed) / sigma, column by column
    (`TRACK_COLUMNS` order; 0 for a column the track lacks). `adjoint_kind`
    "forward" (`diffrax.ForwardMode`, for `jax.jacfwd`/`jax.linearize`) or "reverse"
    (`diffrax.RecursiveCheckpointAdjoint`, for `jax.grad`)."""
    solver = fixed_solver(scenario)
    adjoint = (
        diffrax.ForwardMode() if adjoint_kind == "forward" else diffrax.RecursiveCheckpointAdjoint()
    )

    def residuals(p, data: TrackData):
        simulated = simulate_track(scenario, keys, solver, p, data.t, adjoint)
        r = raw_residuals(simulated.values, data.observed) / data.sigma
        return r.reshape(-1), simulated

    return residuals
