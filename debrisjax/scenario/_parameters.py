"""A scenario's continuous parameters by config key path, and the traceable map from their
values to the simulated fall: the common ground of dispersions, Monte Carlo and sensitivities.

`parameters(scenario)` lists every continuous input as {key path: SI value}, e.g.
{"body.mass": 100.0, "body.aero.CD0": 0.4, "initial.altitude": 10000.0, ...}. `build_case`
turns any subset of new values (floats, or JAX tracers under `jax.vmap`/`jax.grad`) into the
body, release state and environment; keys the config derived from others (a default inertia,
reference area or CM_alpha from cp_cm_distance) are re-derived from the new values unless
given themselves.
"""

import math
from collections.abc import Mapping

import diffrax
import equinox as eqx
import jax.numpy as jnp

from .. import (
    Body,
    ConstantWind,
    Environment,
    Flight,
    InitialConditions,
    default_pitch_inertia,
    simulate,
)
from .._config_error import ConfigError, suggestion
from .._ranges import check
from .._solver_choice import choose_solver
from ._keys import AERO_CLASSES, AERO_KEYS, INITIAL_KEYS, build_atmosphere
from ._sixdof import SIXDOF_MODEL
from ._sixdof_parameters import build_sixdof_case, sixdof_parameters

_BODY_KEYS = ("mass", "length", "radius", "reference_area", "inertia", "cp_cm_distance")
"""The continuous [body] keys, in the order `Body` checks them."""


class Case(eqx.Module):
    """One fragment's inputs: `body`, release state `initial` and `environment`."""

    body: Body
    initial: InitialConditions
    environment: Environment


def parameters(scenario) -> dict[str, float]:
    """Every continuous parameter of `scenario` as {config key path: SI value}, in a fixed order
    (body, body.aero, initial, atmosphere, wind, ground altitude). Units: `scenario.units`.
    A `SixDofScenario`'s are `sixdof_parameters`."""
    if scenario.model == SIXDOF_MODEL:
        return sixdof_parameters(scenario)
    r = scenario.resolved
    body, aero = r["body"], r["body"]["aero"]
    out = {f"body.{key}": body[key] for key in _BODY_KEYS}
    out.update(
        {f"body.aero.{key}": aero[key] for key in AERO_KEYS[aero["model"]] if key != "table"}
    )
    out.update({f"initial.{key}": r["initial"][key] for key in INITIAL_KEYS})
    out.update(
        {f"atmosphere.{key}": value for key, value in r["atmosphere"].items() if key != "model"}
    )
    if "speed" in r["wind"]:
        out["wind.speed"] = r["wind"]["speed"]
    out["simulation.ground_altitude"] = r["simulation"]["ground_altitude"]
    return {key: float(value) for key, value in out.items()}


def check_parameter_keys(scenario, keys, where: str) -> None:
    """Raise `ConfigError` for any key that is not a continuous parameter of `scenario`."""
    known = parameters(scenario)
    for key in keys:
        if key not in known:
            raise ConfigError(
                f"{where}: {key!r} is not a continuous parameter of this scenario"
                f"{suggestion(key, known)}; parameters: {', '.join(known)}",
                key=f"{where}.{key}",
            )


def build_case(scenario, values: Mapping[str, object] | None = None) -> Case:
    """The `Case` of `scenario` with `values` ({key path: SI value}, any subset of
    `parameters(scenario)`) in place of the config's. Traceable: values may be JAX arrays or
    tracers, and non-physical values are reported by the solver (status "non_physical"). A
    `SixDofScenario` gives a `SixDofCase` (`build_sixdof_case`)."""
    if scenario.model == SIXDOF_MODEL:
        return build_sixdof_case(scenario, values)
    values = dict(values or {})
    check_parameter_keys(scenario, values, "parameters")
    p = {**parameters(scenario), **values}
    derived = scenario.derived - set(values)
    g = lambda key: p[key]  # noqa: E731
    for key in _BODY_KEYS:  # before anything is derived from them (no overflow, no 1/0)
        if f"body.{key}" not in derived:
            check(f"body.{key}", g(f"body.{key}"))
    if "body.reference_area" in derived:
        p["body.reference_area"] = math.pi * g("body.radius") ** 2
    if "body.inertia" in derived:
        p["body.inertia"] = default_pitch_inertia(
            g("body.mass"), g("body.length"), g("body.radius")
        )
    if "body.aero.CM_alpha" in derived:
        p["body.aero.CM_alpha"] = (
            -g("body.aero.CL_alpha") * g("body.cp_cm_distance") / g("body.length")
        )
    model = scenario.resolved["body"]["aero"]["model"]
    if model == "table":
        aero = eqx.tree_at(lambda a: a.CMq, scenario.body.aero, jnp.asarray(g("body.aero.CMq")))
    else:
        names = [key for key in AERO_KEYS[model]]
        aero = AERO_CLASSES[model](**{key: g(f"body.aero.{key}") for key in names})
    body = Body(
        g("body.mass"),
        g("body.length"),
        g("body.radius"),
        aero,
        reference_area=g("body.reference_area"),
        inertia=g("body.inertia"),
        cp_cm_distance=g("body.cp_cm_distance"),
    )
    initial = InitialConditions(**{key: g(f"initial.{key}") for key in INITIAL_KEYS})
    atmosphere_table = scenario.resolved["atmosphere"]
    atmosphere = build_atmosphere(
        atmosphere_table["model"],
        {key: g(f"atmosphere.{key}") for key in atmosphere_table if key != "model"},
    )
    wind = ConstantWind(g("wind.speed")) if "wind.speed" in p else scenario.wind
    environment = Environment(atmosphere, wind, scenario.gravity, g("simulation.ground_altitude"))
    return Case(body, initial, environment)


def fixed_solver(scenario) -> str:
    """The scenario's solver name, with "auto" decided once from its nominal case (the choice
    needs concrete values, so it cannot be made per element under `jax.vmap`)."""
    if scenario.solver != "auto":
        return scenario.solver
    nominal = build_case(scenario)
    return choose_solver(scenario.dynamics(), nominal.body, nominal.initial, nominal.environment)


def stepsize_controller(scenario) -> diffrax.PIDController:
    """The step-size controller of [simulation] rtol and atol."""
    return diffrax.PIDController(rtol=scenario.rtol, atol=scenario.atol)


def simulate_keywords(scenario, *, saveat=None, solver=None) -> dict:
    """The keywords of `debrisjax.simulate` that [simulation] sets: model, solver (default
    `fixed_solver(scenario)`), step-size controller, max_time, `saveat` and max_steps."""
    return dict(
        model=scenario.dynamics(),
        solver=fixed_solver(scenario) if solver is None else solver,
        stepsize_controller=stepsize_controller(scenario),
        max_time=scenario.max_time,
        saveat=saveat,
        max_steps=scenario.max_steps,
    )


def simulate_case(scenario, case: Case, *, saveat=None, solver=None, **overrides) -> Flight:
    """`debrisjax.simulate` of `case` with the scenario's settings (`simulate_keywords`).

    `saveat` defaults to `None` (impact summary only); `solver` to `fixed_solver(scenario)`;
    `overrides` replace other keywords of `simulate` (e.g. `adjoint`). Traceable and vmappable
    over `case`."""
    if scenario.model == SIXDOF_MODEL:
        return _simulate_sixdof_case(scenario, case, saveat=saveat, solver=solver, **overrides)
    kwargs = {**simulate_keywords(scenario, saveat=saveat, solver=solver), **overrides}
    return simulate(case.body, case.initial, case.environment, **kwargs)


def _simulate_sixdof_case(scenario, case, *, saveat=None, solver=None, **overrides):
    """`simulate_sixdof` of a `SixDofCase` with the scenario's settings."""
    from ..sixdof import simulate_sixdof

    kwargs = {**scenario.simulate_keywords(), "saveat": saveat, **overrides}
    if solver is not None:
        kwargs["solver"] = solver
    return simulate_sixdof(case.body, case.initial, case.environment, **kwargs)
