"""A 6-DOF scenario's continuous parameters by key path, and the traceable map from their
values to the body, release state and environment of `debrisjax.sixdof.simulate_sixdof`: what
dispersions and Monte Carlo runs of `[simulation] model = "sixdof"` vary.

Scalar keys (SI): body.mass, body.reference_area, body.span, body.chord, the inertia components
body.Ixx, body.Iyy, body.Izz, body.Ixy, body.Ixz, body.Iyz, the aerodynamic coefficients
body.aero.<name> (constant model: CD ... Cnr; a planar law: its keys and Clp; DAVE-ML: none),
site.latitude, site.longitude [rad] (the release point), initial.altitude, the Earth-relative
release velocity initial.velocity_north, _east, _down [m/s], the attitude initial.yaw, .pitch,
.roll [rad] (3-2-1 vs local NED), the body rates initial.roll_rate, .pitch_rate, .yaw_rate
[rad/s] (p, q, r), the wind's wind.speed_factor and wind.rotation [rad] (`WindNED`) and the
atmosphere's keys. When the config gave no inertia (the solid-cylinder default), a new mass
scales the whole tensor with it (derived key body.inertia), as the planar default inertia.
"""

from collections.abc import Mapping

import equinox as eqx
import jax.numpy as jnp

from ..sixdof import AxisymmetricAero, ConstantAero, RigidBody, SixDofEnvironment, SixDofInitial
from ._keys import build_atmosphere

INERTIA_KEYS = ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")
VELOCITY_KEYS = ("velocity_north", "velocity_east", "velocity_down")
EULER_KEYS = ("yaw", "pitch", "roll")
RATE_KEYS = ("roll_rate", "pitch_rate", "yaw_rate")
CONSTANT_AERO_KEYS = ("CD", "CY", "CL", "Cl", "Cm", "Cn", "Clp", "Clr", "Cmq", "Cnp", "Cnr")
SIXDOF_PARAMETER_UNITS = {
    **{f"initial.{k}": "m/s" for k in VELOCITY_KEYS},
    **{f"initial.{k}": "rad" for k in EULER_KEYS},
    **{f"initial.{k}": "rad/s" for k in RATE_KEYS},
    "wind.speed_factor": "",
    "wind.rotation": "rad",
}
"""SI units of the 6-DOF parameters that are not config keys of their own."""


class SixDofCase(eqx.Module):
    """One fragment's inputs to `simulate_sixdof`: `body`, `initial` and `environment`."""

    body: RigidBody
    initial: SixDofInitial
    environment: SixDofEnvironment


def _aero_parameters(aero) -> dict[str, object]:
    """{coefficient name: value} of a constant or axisymmetric aero model ({} otherwise)."""
    if isinstance(aero, ConstantAero):
        return {key: getattr(aero, key) for key in CONSTANT_AERO_KEYS}
    if isinstance(aero, AxisymmetricAero):
        inner = {
            key: value
            for key, value in vars(aero.aero).items()
            if jnp.ndim(value) == 0 and not isinstance(value, str | bool)
        }
        return {**inner, "Clp": aero.Clp}
    return {}


def _initial(keys, vector) -> dict[str, float]:
    return {f"initial.{k}": v for k, v in zip(keys, vector.tolist(), strict=True)}


def sixdof_parameters(scenario) -> dict[str, float]:
    """Every continuous parameter of a `SixDofScenario` as {key path: SI value}, in a fixed
    order (module docstring)."""
    body, initial, env = scenario.body, scenario.initial, scenario.environment
    inertia = [*body.moments.tolist(), *body.products.tolist()]
    out = {
        "body.mass": body.mass,
        "body.reference_area": body.reference_area,
        "body.span": body.span,
        "body.chord": body.chord,
        **{f"body.{key}": value for key, value in zip(INERTIA_KEYS, inertia, strict=True)},
        **{f"body.aero.{key}": value for key, value in _aero_parameters(body.aero).items()},
        "site.latitude": initial.latitude,
        "site.longitude": initial.longitude,
        "initial.altitude": initial.altitude,
        **dict(
            zip((f"initial.{k}" for k in VELOCITY_KEYS), initial.velocity_ned.tolist(), strict=True)
        ),
        **dict(zip((f"initial.{k}" for k in EULER_KEYS), initial.euler.tolist(), strict=True)),
        **dict(zip((f"initial.{k}" for k in RATE_KEYS), initial.rates.tolist(), strict=True)),
        "wind.speed_factor": env.wind.speed_factor,
        "wind.rotation": env.wind.rotation,
    }
    atmosphere = scenario.resolved["atmosphere"]
    out.update({f"atmosphere.{k}": v for k, v in atmosphere.items() if k != "model"})
    return {key: float(value) for key, value in out.items()}


def build_sixdof_case(scenario, values: Mapping[str, object] | None = None) -> SixDofCase:
    """The `SixDofCase` of `scenario` with `values` ({key path: SI value}, any subset of
    `sixdof_parameters(scenario)`) in place of the config's. Traceable: values may be JAX
    arrays or tracers; out-of-range values give the status "non_physical" in the solve."""
    from ._parameters import check_parameter_keys  # it dispatches back here: no cycle at import

    values = dict(values or {})
    check_parameter_keys(scenario, values, "parameters")
    nominal = sixdof_parameters(scenario)
    p = {**nominal, **values}
    g = lambda *keys: jnp.stack([jnp.asarray(p[k], float) for k in keys])  # noqa: E731
    inertia = g(*(f"body.{k}" for k in INERTIA_KEYS))
    scaled = "body.inertia" in scenario.derived and not set(values) & {
        f"body.{k}" for k in INERTIA_KEYS
    }
    if scaled:
        inertia = inertia * (p["body.mass"] / nominal["body.mass"])
    aero = scenario.body.aero
    names = list(_aero_parameters(aero))
    if isinstance(aero, AxisymmetricAero):
        inner = [name for name in names if name != "Clp"]
        aero = eqx.tree_at(
            lambda a: [getattr(a.aero, n) for n in inner] + [a.Clp],
            aero,
            [p[f"body.aero.{n}"] for n in names if n != "Clp"] + [p["body.aero.Clp"]],
        )
    elif names:
        aero = type(aero)(**{n: p[f"body.aero.{n}"] for n in names})
    body = RigidBody(
        p["body.mass"],
        inertia[:3],
        aero,
        reference_area=p["body.reference_area"],
        span=p["body.span"],
        chord=p["body.chord"],
        products=inertia[3:],
    )
    initial = SixDofInitial(
        p["site.latitude"],
        p["site.longitude"],
        p["initial.altitude"],
        g(*(f"initial.{k}" for k in VELOCITY_KEYS)),
        g(*(f"initial.{k}" for k in EULER_KEYS)),
        g(*(f"initial.{k}" for k in RATE_KEYS)),
        heading=scenario.initial.heading,
    )
    env = scenario.environment
    wind = eqx.tree_at(
        lambda w: (w.speed_factor, w.rotation),
        env.wind,
        (p["wind.speed_factor"], p["wind.rotation"]),
    )
    table = scenario.resolved["atmosphere"]
    atmosphere = build_atmosphere(
        table["model"], {k: p[f"atmosphere.{k}"] for k in table if k != "model"}
    )
    environment = eqx.tree_at(lambda e: (e.wind, e.atmosphere), env, (wind, atmosphere))
    return SixDofCase(body, initial, environment)
