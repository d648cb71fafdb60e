"""Random, often non-physical draws of every parameter, solved as one vmapped batch: a sample
is reported as an impact only if the concrete checks accept its inputs, and every sample the
concrete checks refuse is "non_physical", naming the key they name."""

import math
import pathlib

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import debrisjax as dj
from debrisjax.io import load_scenario
from debrisjax.montecarlo import failure_causes
from debrisjax.scenario import build_case, simulate_case, stepsize_controller

SCENARIO = load_scenario(pathlib.Path(dj.__file__).parent / "examples" / "footprint.toml")
NAMES = [key for key in SCENARIO.parameters() if key not in SCENARIO.derived]
LANES = 16


@eqx.filter_jit
def _solve(values):
    def one(row):
        case = build_case(SCENARIO, dict(zip(NAMES, row, strict=True)))
        return simulate_case(SCENARIO, case, solver="tsit5").impact

    return jax.vmap(one)(values)


def _concrete_error(row) -> str:
    """The message of the concrete checks for these inputs, '' when they accept them."""
    try:
        case = build_case(SCENARIO, {n: float(v) for n, v in zip(NAMES, row, strict=True)})
        controller = stepsize_controller(SCENARIO)
        dj.check_inputs(case.initial, case.environment, stepsize_controller=controller)
    except ValueError as exc:
        return str(exc)
    return ""


_NOMINAL = np.array([SCENARIO.parameters()[n] for n in NAMES])
_perturbation = st.one_of(
    st.just(0.0),
    st.floats(-3.0, 3.0),
    st.sampled_from([math.nan, math.inf, -math.inf, -1.0, -1e-300, 1e300]),
)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.lists(_perturbation, min_size=3, max_size=3), min_size=LANES, max_size=LANES))
def test_no_non_physical_sample_is_an_impact(perturbations):
    rng = np.random.default_rng(len(perturbations))
    values = np.tile(_NOMINAL, (LANES, 1))
    for lane, (a, b, c) in enumerate(perturbations):
        # three keys of each sample move: one scaled, one shifted, one replaced outright
        i, j, k = rng.choice(len(NAMES), 3, replace=False)
        values[lane, i] *= 1.0 + a
        values[lane, j] += b * max(abs(values[lane, j]), 1.0)
        if c != 0.0:
            values[lane, k] = c
    impact = _solve(jnp.asarray(values))
    status = np.asarray(impact.status)
    columns = {n: values[:, m] for m, n in enumerate(NAMES)}
    outputs = {"status": status, "impact_x": np.asarray(impact.x)}
    causes = failure_causes(SCENARIO, columns, outputs)
    for lane in range(LANES):
        error = _concrete_error(values[lane])
        if error:
            assert status[lane] == dj.Status.NON_PHYSICAL, (values[lane], error)
            key = dj.invalid_input_key(impact.invalid_input[lane])
            assert key and error.startswith(key), (key, error)
            assert causes[lane] == f"non_physical: {error}"
        else:
            assert status[lane] != dj.Status.NON_PHYSICAL, values[lane]
        if status[lane] == dj.Status.IMPACT:
            assert np.isfinite(impact.x[lane]) and not error
