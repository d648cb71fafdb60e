"""The traceable map from parameter values to impact metrics, and its compiled forms.

A scenario is evaluated at a point (values of `inputs`, config key paths, SI) displaced by
`delta` along the differentiated parameters `names` (the first entries of `inputs`).
Derivatives are taken with respect to `delta` at 0. A key that the config derived from others
(`Scenario.derived`: default inertia, reference area, CM_alpha from cp_cm_distance) and that
is not given explicitly follows the keys it is derived from, plus its own displacement: so the
derivative with respect to body.mass includes the change of a default inertia, and the one
with respect to body.inertia is taken at fixed mass.
"""

import functools
from collections.abc import Sequence

import diffrax
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from ..montecarlo import expected_flight_time
from ..scenario import build_case, fixed_solver, parameters, simulate_case
from ._metrics import METRICS, needs_trajectory, output_times

MODES = ("auto", "forward", "reverse")
"""Differentiation modes of `jacobian`."""

FORWARD_COST = (0.7, 0.67)
"""(a, b): a forward-mode Jacobian of n parameters costs about a + b n forward solves."""
REVERSE_COST = (6.2, 1.6)
"""(c, d): a reverse-mode Jacobian of m metrics costs about c + d m forward solves. Both
fitted to benchmarks/sensitivity_cost.py (its runs: docs/sensitivity.md); `mode="auto"` picks
the cheaper."""


def choose_mode(mode: str, n_parameters: int, n_metrics: int) -> str:
    """'forward' or 'reverse' for `mode` ('auto': the cheaper by `FORWARD_COST` and
    `REVERSE_COST` for the numbers of parameters and metrics)."""
    if mode not in MODES:
        raise ValueError(f"mode = {mode!r}: expected one of {', '.join(MODES)}")
    if mode != "auto":
        return mode
    forward = FORWARD_COST[0] + FORWARD_COST[1] * n_parameters
    reverse = REVERSE_COST[0] + REVERSE_COST[1] * n_metrics
    return "forward" if forward <= reverse else "reverse"


def _attribute(case, key: str):
    """The leaf of `case` at a body key path (e.g. body.inertia -> case.body.inertia)."""
    return functools.reduce(getattr, key.split("."), case)


def case_at(scenario, inputs, names, free, point, delta):
    """The `Case` at `point` (values of `inputs`) displaced by `delta` (along `names`).

    `free`: the derived keys among `names` that follow the keys they are derived from."""
    values = {key: point[i] for i, key in enumerate(inputs)}
    for i, key in enumerate(names):
        values[key] = values[key] + delta[i]
    case = build_case(scenario, {key: v for key, v in values.items() if key not in free})
    for i, key in enumerate(names):
        if key in free:
            case = eqx.tree_at(
                lambda c, key=key: _attribute(c, key), case, replace_fn=lambda x, i=i: x + delta[i]
            )
    return case


def point_values(scenario, inputs: Sequence[str], values: dict) -> np.ndarray:
    """The values (k, len(inputs)) of `inputs` for k fragments: `values` ({key: scalar or (k,)},
    the explicit ones), the config's values of the others; a derived key that is not explicit
    takes its derived value for each fragment."""
    count = max([np.size(v) for v in values.values()], default=1)
    for key, v in values.items():
        if np.size(v) not in (1, count):
            raise ValueError(
                f"values[{key!r}] has {np.size(v)} entries: expected 1 or {count} (one per "
                "fragment)"
            )
    columns = {
        key: np.broadcast_to(np.asarray(v, float).ravel(), (count,)) for key, v in values.items()
    }
    nominal = parameters(scenario)
    derived = [key for key in inputs if key in scenario.derived and key not in columns]

    def derive(explicit):
        case = build_case(scenario, explicit)
        return {key: _attribute(case, key) for key in derived}

    if derived and columns:
        rest = jax.vmap(derive)({key: jnp.asarray(v) for key, v in columns.items()})
    else:
        rest = derive({})
    for key in inputs:
        if key not in columns:
            columns[key] = np.broadcast_to(np.asarray(rest.get(key, nominal[key]), float), (count,))
    return np.stack([columns[key] for key in inputs], -1)


def free_keys(scenario, names: Sequence[str], explicit: Sequence[str]) -> frozenset:
    """Keys of `names` that the config derived and that `explicit` does not set."""
    return frozenset(key for key in names if key in scenario.derived and key not in explicit)


@functools.lru_cache(maxsize=32)
def compiled(scenario, inputs, names, free, metrics, kind: str):
    """A jitted function of (points (k, len(inputs)), deltas, times) vmapped over fragments.

    kind "value": deltas (k, len(names)) -> (values (k, m), status (k,), full_rotations (k,),
    impact time (k,)); "forward"/"reverse": deltas (len(names),) zeros -> (jacobian (k, m, n),
    (values, status, full_rotations, impact time)), by `jax.jacfwd` with `diffrax.ForwardMode`
    or by `jax.jacrev` with `diffrax.RecursiveCheckpointAdjoint`. `times`: output times of the
    trajectory metrics (ignored when there are none). Cached per scenario object and arguments."""
    solver = fixed_solver(scenario)
    trajectory = needs_trajectory(metrics)
    adjoint = diffrax.ForwardMode() if kind == "forward" else diffrax.RecursiveCheckpointAdjoint()

    def f(point, delta, times):
        case = case_at(scenario, inputs, names, free, point, delta)
        saveat = times if trajectory else None
        flight = simulate_case(scenario, case, saveat=saveat, solver=solver, adjoint=adjoint)
        m = jnp.stack([METRICS[name].function(flight, case) for name in metrics])
        impact = flight.impact
        return m, (m, impact.status, impact.full_rotations, impact.time)

    if kind == "value":
        return jax.jit(jax.vmap(lambda p, d, t: f(p, d, t)[1], in_axes=(0, 0, None)))
    derivative = jax.jacfwd if kind == "forward" else jax.jacrev
    return jax.jit(jax.vmap(derivative(f, argnums=1, has_aux=True), in_axes=(0, None, None)))


def evaluate(scenario, inputs, names, free, metrics, points, deltas, times, lanes: int = 64):
    """Metric values at points (k, len(inputs)) displaced by deltas (k, len(names)), solved in
    vmapped blocks of `lanes` (padded with copies of the first point, so one program serves
    every k). Returns (values (k, m), status (k,), full_rotations (k,), impact time (k,)) as
    NumPy arrays."""
    function = compiled(scenario, inputs, names, free, metrics, "value")
    count = points.shape[0]
    blocks = []
    for start in range(0, count, lanes):
        stop = min(start + lanes, count)
        pad = lanes - (stop - start)
        p = np.concatenate([points[start:stop], np.repeat(points[start : start + 1], pad, 0)])
        d = np.concatenate([deltas[start:stop], np.repeat(deltas[start : start + 1], pad, 0)])
        out = function(jnp.asarray(p), jnp.asarray(d), jnp.asarray(times))
        blocks.append([np.asarray(x)[: stop - start] for x in out])
    return tuple(np.concatenate([b[i] for b in blocks]) for i in range(4))


def trajectory_times(scenario, inputs, points, metrics, step, longest=None) -> np.ndarray:
    """Output times for the trajectory metrics of `metrics` at `points` (k, len(inputs)):
    every `step` [s] (default: the scenario's output step) up to 1.25 times the longest fall
    plus 10 steps, capped at max_time. `longest` [s]: the longest fall if known, else the
    longest `montecarlo.expected_flight_time` (`covering_falls` checks that the falls ended
    inside). Empty if no metric needs them."""
    if not needs_trajectory(metrics):
        return np.zeros(0)
    step = scenario.output_step if step is None else float(step)
    if longest is None:
        columns = {key: points[:, i] for i, key in enumerate(inputs)}
        estimate = expected_flight_time(scenario, columns)
        finite = estimate[np.isfinite(estimate)]
        longest = float(np.max(finite)) if finite.size else float(scenario.max_time)
    return output_times(step, min(1.25 * longest + 10.0 * step, float(scenario.max_time)))


def covering_falls(run, scenario, inputs, points, metrics, step, longest=None):
    """`run(times)` -> (result, impact times) with output times (`trajectory_times`) that
    cover every fall: run again, once, with the longest fall found when one outlasted them.
    Returns the result."""
    times = trajectory_times(scenario, inputs, points, metrics, step, longest)
    result, fall = run(times)
    fall = np.asarray(fall)[np.isfinite(fall)]
    if times.size and fall.size and fall.max() > times[-1]:
        times = trajectory_times(scenario, inputs, points, metrics, step, float(fall.max()))
        result, _ = run(times)
    return result
