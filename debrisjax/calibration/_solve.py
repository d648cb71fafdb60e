"""Levenberg-Marquardt from one start (optimistix, stepped one iteration at a time so that each
can be logged) with the exact Jacobian through the solver (docs/calibration.md, "The fit")."""

import functools

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import optimistix as optx

from ._losses import robust_residuals
from ._residuals import residual_function

TOLERANCE = 1e-7
"""rtol = atol of the Levenberg-Marquardt termination on the step in z and the change of the
residuals."""


class Settings(eqx.Module):
    """The data of one fit, arguments of its compiled program: the key `coordinates`, the
    track `data`, the loss's index in `LOSSES` and its `scale` [sigmas]."""

    coordinates: object
    data: object
    loss: jax.Array
    scale: jax.Array


class Evaluation(eqx.Module):
    """At one z: the robust residuals `robust` (3 n,), the normalised residuals `r` (3 n,),
    the simulated observables `simulated` (3, n) [SI], the fall's `impact_time` [s,
    simulated clock], `status` (a `Status` code, as a float), `t0` [s] and `p` (k,) [SI]."""

    robust: jax.Array
    r: jax.Array
    simulated: jax.Array
    impact_time: jax.Array
    status: jax.Array
    t0: jax.Array
    p: jax.Array


def evaluation_function(scenario, keys):
    """(z, Settings) -> Evaluation, with a JVP that materialises the Jacobian of every output
    by one forward-mode solve carrying k tangents (`jax.jacfwd`, `diffrax.ForwardMode`): the
    linearisation the Levenberg-Marquardt steps take is then a matrix product. Settings are
    data, never differentiated."""
    residuals = residual_function(scenario, keys, "forward")

    def evaluate(z, settings):
        p = settings.coordinates.values(z)
        r, sim = residuals(p, settings.data)
        robust = robust_residuals(r, settings.loss, settings.scale)
        status = sim.status.astype(float)
        return Evaluation(robust, r, sim.values, sim.impact_time, status, sim.t0, p)

    @jax.custom_jvp
    def evaluated(z, settings):
        return evaluate(z, settings)

    @evaluated.defjvp
    def _(primals, tangents):
        z, settings = primals
        jac, out = jax.jacfwd(lambda q: (evaluate(q, settings),) * 2, has_aux=True)(z)
        return out, jax.tree_util.tree_map(lambda j: j @ tangents[0], jac)

    return evaluated


class Problem(eqx.Module):
    """The compiled pieces of one fit problem (keys of a scenario): `init(z, settings)`,
    `step(z, state, settings)` and `jacobian(state)` (the materialised Jacobian (3 n, k) of
    the robust residuals with respect to z at the last accepted point)."""

    init: object
    step: object
    jacobian: object


@functools.lru_cache(maxsize=16)
def problem(scenario, keys: tuple) -> Problem:
    """The `Problem` of `keys` of `scenario` (cached per scenario object)."""
    evaluated = evaluation_function(scenario, keys)
    solver = optx.LevenbergMarquardt(rtol=TOLERANCE, atol=TOLERANCE)
    options = {"jac": "fwd"}
    tags = frozenset()

    def fn(z, settings):
        out = evaluated(z, settings)
        return out.robust, out

    def init(z, settings):
        f_struct, aux_struct = jax.eval_shape(fn, z, settings)
        return solver.init(fn, z, settings, options, f_struct, aux_struct, tags)

    def step(z, state, settings):
        z, state, _ = solver.step(fn, z, settings, options, state, tags)
        done, result = solver.terminate(fn, z, settings, options, state, tags)
        cost = 0.5 * jnp.sum(state.f_info.residual**2)
        accepted = state.num_steps_since_acceptance == 0
        return z, state, (cost, done, result == optx.RESULTS.successful, accepted)

    def jacobian(state):
        return state.f_info.jac.as_matrix(), state.aux

    return Problem(eqx.filter_jit(init), eqx.filter_jit(step), eqx.filter_jit(jacobian))


def run_start(prob: Problem, settings, z, *, keys, start, max_iterations, callback, log):
    """Levenberg-Marquardt from z (k,); appends one record per iteration to `log` and calls
    `callback(iteration, cost, record)`. Returns (z, state, cost, iterations, converged)."""
    z = jnp.asarray(z, float)
    state = prob.init(z, settings)
    cost, converged, iterations = np.inf, False, 0
    for iteration in range(1, max_iterations + 1):
        z, state, (cost, done, ok, accepted) = prob.step(z, state, settings)
        cost = float(cost)
        values = np.asarray(settings.coordinates.values(z)).tolist()
        record = dict(
            start=start,
            iteration=iteration,
            cost=cost,
            accepted=bool(accepted),
            values=dict(zip(keys, values, strict=True)),
        )
        log.append(record)
        if callback is not None:
            callback(iteration, cost, record)
        iterations = iteration
        if bool(done):
            converged = bool(ok)
            break
    return np.asarray(z), state, cost, iterations, converged
