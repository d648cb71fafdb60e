"""`fit`: weighted least squares of scenario parameters to a track, by Levenberg-Marquardt
with the exact Jacobian through the solver (docs/calibration.md)."""

from collections.abc import Callable, Mapping, Sequence

import jax
import jax.numpy as jnp
import numpy as np

from .. import Status, status_label
from ._calibration import Calibration
from ._covariance import covariance, identifiability_warnings
from ._losses import LOSSES, check_loss, robust_residuals
from ._residuals import check_keys, start_values, track_data
from ._solve import Settings, problem, run_start
from ._track import TRACK_COLUMNS, Track
from ._transforms import Coordinates

START_SPREAD = 0.3
"""The standard deviation of the extra starts in z: about 30 % of each start value (0.3 SI
units for a zero value), mapped through the bounds' transform so that every start is valid."""
PROVISIONAL_SIGMA = 1.0
"""The sigma [SI] of a column to be estimated, in the first of the two fits."""


def column_sigma(track: Track, sigma: Mapping[str, float] | None):
    """({column: common sigma [SI] or None where the track gives it per point}, columns to
    estimate, warnings), checking `sigma`."""
    sigma = dict(sigma or {})
    for column, value in sigma.items():
        if column not in track.columns:
            raise ValueError(
                f"fit: sigma given for {column!r}, not a column of the track "
                f"({', '.join(track.columns)})"
            )
        if not (np.ndim(value) == 0 and 0.0 < float(value) < np.inf):
            raise ValueError(f"fit: sigma[{column!r}] = {value!r} must be a positive number [SI]")
    common, estimated, notes = {}, [], []
    for column in track.columns:
        if track.sigma[column] is not None:
            common[column] = None
            if column in sigma:
                notes.append(f"sigma[{column!r}] not used: the track gives sigma_{column}")
        elif column in sigma:
            common[column] = float(sigma[column])
        else:
            common[column] = PROVISIONAL_SIGMA
            estimated.append(column)
    return common, tuple(estimated), notes


def estimated_sigma(table: dict, columns, keys: int, total: int) -> dict[str, float]:
    """sigma_c^2 = SSR_c / (n_c - k n_c / N) of each column c in `columns` from the raw
    residuals of `table` (k keys, N observations)."""
    out = {}
    for column in columns:
        residual = table["residual"][table["column"] == column]
        n = residual.size
        out[column] = float(np.sqrt(np.sum(residual**2) / (n - keys * n / total)))
    return out


def check_settings(track: Track, keys, starts, max_iterations) -> None:
    """ValueError for too few observations, or a bad number of starts or iterations."""
    if track.size <= len(keys):
        raise ValueError(
            f"fit: the track has {track.size} observations ({track.t.size} points x "
            f"{len(track.columns)} columns), not more than the {len(keys)} fitted keys"
        )
    if int(starts) != starts or starts < 1:
        raise ValueError(f"fit: starts = {starts!r} must be a whole number >= 1")
    if int(max_iterations) != max_iterations or max_iterations < 1:
        raise ValueError(f"fit: max_iterations = {max_iterations!r} must be a whole number >= 1")


def fit(
    scenario,
    track: Track,
    keys: Sequence[str],
    *,
    sigma: Mapping[str, float] | None = None,
    loss: str = "linear",
    loss_scale: float = 1.0,
    starts: int = 1,
    seed: int = 0,
    max_iterations: int = 100,
    callback: Callable | None = None,
) -> Calibration:
    """Fit `keys` of `scenario` to `track` by weighted least squares.

    **Arguments:**

    - `scenario`: a `debrisjax.scenario.Scenario`; its values are the start.
    - `track`: a `Track`.
    - `keys`: scenario parameter keys (`scenario.parameters()`) and "track.t0".
    - `sigma`: {column: common sigma [SI]} for columns the track gives no per-point sigma
      for; a column with neither has its sigma estimated (a first fit, then a refit).
    - `loss`: "linear" (least squares), "huber" or "cauchy" (robust), at `loss_scale`
      [sigmas].
    - `starts`: the config's values plus `starts - 1` starts drawn with `seed`
      (`START_SPREAD`); the one of least cost is kept.
    - `max_iterations`: Levenberg-Marquardt iterations per start.
    - `callback(iteration, cost, record)`: called at each iteration of each start; `record`
      is the `Calibration.log` entry (start, iteration, cost, accepted, values).

    **Returns:** a `Calibration`. Raises `ValueError` for an unknown or repeated key, no more
    observations than keys, or a bad setting.
    """
    keys = check_keys(scenario, keys)
    check_loss(loss, loss_scale)
    check_settings(track, keys, starts, max_iterations)
    common, estimated, notes = column_sigma(track, sigma)
    initial = start_values(scenario, keys)
    coordinates = Coordinates(keys, initial)
    prob = problem(scenario, keys)
    code, scale = jnp.asarray(LOSSES.index(loss)), jnp.asarray(float(loss_scale))
    settings = Settings(coordinates, track_data(track, common), code, scale)
    extra = np.random.default_rng(seed).normal(0.0, START_SPREAD, (int(starts) - 1, len(keys)))
    points = np.concatenate([np.zeros((1, len(keys))), extra])
    log = []
    run = dict(keys=keys, max_iterations=int(max_iterations), callback=callback, log=log)
    best, costs = best_start(prob, settings, points, run)
    if estimated:
        table = evaluate(prob, settings, best[1], track)[2]
        common.update(estimated_sigma(table, estimated, len(keys), track.size))
        settings = Settings(coordinates, track_data(track, common), code, scale)
        best = run_start(prob, settings, best[0], start=len(points), **run)
    _, state, _, iterations, converged = best
    out, jacobians, table = evaluate(prob, settings, state, track)
    cov, std, corr, condition = covariance(jacobians[0] if loss == "linear" else jacobians[1])
    converged = converged and int(out.status) == Status.IMPACT
    warnings = notes + fall_warnings(out, track) + identifiability_warnings(keys, corr, condition)
    return Calibration(
        keys=keys,
        initial=initial,
        value=np.asarray(out.p),
        std=std,
        covariance=cov,
        correlation=corr,
        condition_number=condition,
        residual_rms=residual_rms(table, track.columns),
        chi2_per_dof=float(np.sum(table["normalised"] ** 2) / (table["t"].size - len(keys))),
        iterations=int(iterations),
        converged=bool(converged),
        warnings=tuple(warnings + solver_warnings(converged, iterations, estimated)),
        sigma={c: (None if track.sigma[c] is not None else common[c]) for c in track.columns},
        sigma_estimated=estimated,
        log=tuple(log),
        starts=costs,
        residual_table=table,
        impact_time=float(out.t0 + out.impact_time),
        status=status_label(int(out.status)),
        loss=loss,
        loss_scale=float(loss_scale),
    )


def best_start(prob, settings, points, run: dict):
    """The result of least final cost over the starts `points` (s, k) [z] and every start's
    final cost."""
    results = [run_start(prob, settings, z, start=i, **run) for i, z in enumerate(points)]
    costs = tuple(float(result[2]) for result in results)
    return results[int(np.argmin(np.nan_to_num(costs, nan=np.inf)))], costs


def residual_rms(table: dict, columns) -> dict[str, float]:
    """{column: RMS of simulated - observed [SI]} of the per-point `table`."""
    return {
        c: float(np.sqrt(np.mean(table["residual"][table["column"] == c] ** 2))) for c in columns
    }


def solver_warnings(converged: bool, iterations: int, estimated) -> list[str]:
    """Warnings about the solve: no convergence; sigma estimated from the residuals."""
    out = [] if converged else [f"the fit did not converge ({iterations} iterations)"]
    if estimated:
        out.append(
            f"sigma of {', '.join(estimated)} estimated from the residuals: chi2_per_dof is "
            "about 1 by construction"
        )
    return out


def evaluate(prob, settings, state, track: Track):
    """(Evaluation, (J, J of the robust residuals) (m, k) [per SI], residual table) at the
    last accepted point of `state`, on the m observations of the track's columns."""
    jac_z, out = prob.jacobian(state)
    z = settings.coordinates.coordinates(out.p)
    slope = np.diagonal(np.asarray(jax.jacfwd(settings.coordinates.values)(z)))
    rows = np.concatenate(
        [
            np.arange(track.t.size) + i * track.t.size
            for i, c in enumerate(TRACK_COLUMNS)
            if c in track.values
        ]
    )
    r = np.asarray(out.r)[rows]
    slope_r = jax.vmap(jax.grad(robust_residuals), in_axes=(0, None, None))
    weight = np.asarray(slope_r(out.r, settings.loss, settings.scale))[rows]
    robust_jac = np.asarray(jac_z)[rows] / slope
    sigma = np.asarray(settings.data.sigma).reshape(-1)[rows]
    table = {
        "t": np.tile(track.t, len(track.columns)),
        "column": np.repeat(np.array(track.columns), track.t.size),
        "observed": np.asarray(settings.data.observed).reshape(-1)[rows],
        "simulated": np.asarray(out.simulated).reshape(-1)[rows],
        "residual": r * sigma,
        "normalised": r,
    }
    return out, (robust_jac / weight[:, None], robust_jac), table


def fall_warnings(simulated, track: Track) -> list[str]:
    """Warnings about the fitted fall: not a ground impact; landing before the last tracked
    point; points before the release."""
    out = []
    status = int(simulated.status)
    if status != Status.IMPACT:
        out.append(
            f"the fitted fall ends with status {status_label(status)!r}, not a ground impact"
        )
    t0, landing = float(simulated.t0), float(simulated.t0 + simulated.impact_time)
    if landing < track.t[-1]:
        after = int(np.sum(track.t > landing))
        out.append(
            f"the simulated fall lands at {landing:.3g} s, before the last tracked point at "
            f"{track.t[-1]:.3g} s ({after} point(s) compared with the impact state carried on "
            "along its rates)"
        )
    if track.t[0] < t0:
        out.append(
            f"{int(np.sum(track.t < t0))} tracked point(s) precede the release at {t0:.3g} s"
        )
    return out
