"""Jacobians of impact metrics with respect to a scenario's parameters, vmapped over fragments."""

from collections.abc import Mapping, Sequence

import equinox as eqx
import numpy as np

from ..scenario import check_parameter_keys
from ..scenario import parameters as scenario_parameters
from ._functions import (
    choose_mode,
    compiled,
    covering_falls,
    evaluate,
    free_keys,
    point_values,
)
from ._metrics import DEFAULT_METRICS, check_metrics


class Sensitivity(eqx.Module):
    """The Jacobian of `metrics` with respect to `parameters` at one point per fragment.

    Shapes, with `*k` = () for one fragment or (k,) for a batch, n parameters, m metrics:
    `point` (*k, n) parameter values [SI, `scenario.units`], `value` (*k, m) metric values
    [SI, `METRICS[name].unit`], `jacobian` (*k, m, n): d metric_i / d parameter_j [SI per SI],
    `status`, `full_rotations` and `impact_time` [s] (*k,) of each fall. `inputs` are the
    parameters followed by the other keys given explicitly (`values` of `jacobian`),
    `input_values` (*k, len(inputs)) their values; `mode` is the one used ('forward' or
    'reverse').
    """

    metrics: tuple[str, ...] = eqx.field(static=True)
    parameters: tuple[str, ...] = eqx.field(static=True)
    inputs: tuple[str, ...] = eqx.field(static=True)
    explicit: tuple[str, ...] = eqx.field(static=True)
    mode: str = eqx.field(static=True)
    alpha_step: float | None = eqx.field(static=True)
    input_values: np.ndarray
    value: np.ndarray
    jacobian: np.ndarray
    status: np.ndarray
    full_rotations: np.ndarray
    impact_time: np.ndarray

    @property
    def point(self) -> np.ndarray:
        """Parameter values (*k, n) [SI]."""
        return self.input_values[..., : len(self.parameters)]


def check_parameters(scenario, names: Sequence[str] | None, where: str) -> tuple[str, ...]:
    """`names` (default: every continuous parameter of `scenario`) as a checked tuple."""
    known = scenario_parameters(scenario)
    names = tuple(known if names is None else names)
    if not names:
        raise ValueError(f"{where}: no parameter given; choose from {', '.join(known)}")
    check_parameter_keys(scenario, names, where)
    if len(set(names)) != len(names):
        raise ValueError(f"{where}: {list(names)} names a parameter more than once")
    return names


def jacobian(
    scenario,
    parameters: Sequence[str] | None = None,
    metrics: Sequence[str] = DEFAULT_METRICS,
    *,
    values: Mapping[str, object] | None = None,
    mode: str = "auto",
    alpha_step: float | None = None,
) -> Sensitivity:
    """d metric / d parameter for a scenario, at its config values or at `values`.

    **Arguments:**

    - `scenario`: a `debrisjax.scenario.Scenario` (e.g. from `load_scenario`).
    - `parameters`: config key paths (default: all of `scenario.parameters()`).
    - `metrics`: names in `METRICS` (default `DEFAULT_METRICS`).
    - `values`: {key path: scalar or (k,) array} [SI] replacing the config's values; an array
      makes a batch of k fragments, solved in one vmapped program.
    - `mode`: "forward" (`jax.jacfwd`, `diffrax.ForwardMode`: one solve carrying n tangents),
      "reverse" (`jax.jacrev`, `diffrax.RecursiveCheckpointAdjoint`: one backward pass per
      metric, vectorised) or "auto" (the cheaper by the measured costs `FORWARD_COST`,
      `REVERSE_COST`: forward for n <= about 2 m + 8).
    - `alpha_step`: output step [s] of the sampled trajectory of `max_abs_alpha` (default the
      scenario's output step).

    A derived key (default inertia, reference area, CM_alpha from cp_cm_distance) that is not
    in `values` follows the keys it is derived from: d/d body.mass includes the change of a
    default inertia, d/d body.inertia is taken at fixed mass.

    **Returns:** a `Sensitivity`. The derivatives are local: check them with
    `check_smoothness` where the fall may change character nearby.
    """
    names = check_parameters(scenario, parameters, "parameters")
    metrics = check_metrics(metrics)
    values = dict(values or {})
    check_parameter_keys(scenario, values, "values")
    kind = choose_mode(mode, len(names), len(metrics))
    explicit = tuple(values)
    inputs = names + tuple(key for key in explicit if key not in names)
    free = free_keys(scenario, names, explicit)
    points = point_values(scenario, inputs, values)
    function = compiled(scenario, inputs, names, free, metrics, kind)

    def run(times):
        out = function(points, np.zeros(len(names)), times)
        return out, np.asarray(out[1][3])

    jac, (value, status, rotations, fall) = covering_falls(
        run, scenario, inputs, points, metrics, alpha_step
    )
    batched = any(np.ndim(v) > 0 for v in values.values())
    pick = (lambda x: np.asarray(x)) if batched else (lambda x: np.asarray(x)[0])
    return Sensitivity(
        metrics=metrics,
        parameters=names,
        inputs=inputs,
        explicit=explicit,
        mode=kind,
        alpha_step=None if alpha_step is None else float(alpha_step),
        input_values=pick(points),
        value=pick(value),
        jacobian=pick(jac),
        status=pick(status),
        full_rotations=pick(rotations),
        impact_time=pick(fall),
    )


def metric_values(
    scenario,
    values: Mapping[str, object],
    metrics: Sequence[str] = DEFAULT_METRICS,
    *,
    alpha_step: float | None = None,
    lanes: int = 64,
) -> dict[str, np.ndarray]:
    """The metrics of k fragments (no derivatives): `values` {key path: scalar or (k,)} [SI]
    replace the config's values (derived keys follow as in `jacobian`), solved in vmapped
    blocks of `lanes`. Returns {metric: (k,), "status", "full_rotations", "impact_time"}.

    Shares its compiled program with `check_smoothness` of a `jacobian` over all parameters
    (for the same metrics) when `values` sets no derived key, e.g. for sweeps beside
    gradients."""
    metrics = check_metrics(metrics)
    values = dict(values)
    check_parameter_keys(scenario, values, "values")
    names = tuple(scenario_parameters(scenario))
    free = free_keys(scenario, names, tuple(values))
    points = point_values(scenario, names, values)
    deltas = np.zeros_like(points)

    def run(times):
        out = evaluate(scenario, names, names, free, metrics, points, deltas, times, lanes)
        return out, out[3]

    value, status, rotations, fall = covering_falls(
        run, scenario, names, points, metrics, alpha_step
    )
    out = {name: value[:, i] for i, name in enumerate(metrics)}
    return {**out, "status": status, "full_rotations": rotations, "impact_time": fall}
