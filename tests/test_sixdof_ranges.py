"""The 6-DOF model reads the same table of valid ranges as the planar one: every checked input
of `simulate_sixdof`, just outside its range, gives the status "non_physical" naming its key
when traced, and the concrete check refuses the same value."""

import re

import equinox as eqx
import jax
import jax.numpy as jnp
import pytest
from test_valid_ranges import _outside, _set

import debrisjax as dj
from debrisjax._ranges import INPUT_KEYS, Checked, check, under
from debrisjax.sixdof import (
    AxisymmetricAero,
    ConstantAero,
    RigidBody,
    SixDofEnvironment,
    SixDofInitial,
    WindNED,
    release_range,
    simulate_sixdof,
)

_AERO = {
    "constant": ConstantAero(0.3, 0.1, 0.2, 0.01, -0.02, 0.01, -0.5, 0.1, -1.0, 0.1, -0.5),
    "axisymmetric": AxisymmetricAero(dj.FullCircleAero(0.4, 2.0, 5.0, -0.2, CMq=-5.0), Clp=-0.5),
}
_RELEASE = SixDofInitial(
    0.4, -1.2, 120.0, (20.0, 5.0, -10.0), (0.3, 0.2, 0.1), (0.5, 1.0, -0.4), 0.7
)
_ENV = SixDofEnvironment(
    wind=WindNED((0.0, 500.0), (2.0, 4.0), (1.0, -3.0), (0.0, 0.1)), ground_altitude=20.0
)


class _Inputs(eqx.Module):
    body: RigidBody
    initial: SixDofInitial
    env: SixDofEnvironment
    rtol: jax.Array
    atol: jax.Array
    max_time: jax.Array


def _traced(aero):
    body = RigidBody(
        8.0,
        (0.2, 0.5, 0.6),
        _AERO[aero],
        reference_area=0.05,
        span=0.3,
        chord=0.8,
        products=(0.01, 0.0, 0.02),
    )
    inputs = _Inputs(body, _RELEASE, _ENV, 1e-6, 1e-8, 600.0)
    return jax.tree_util.tree_map(lambda leaf: jnp.asarray(leaf, float), inputs)


def _fields(inputs):
    release = release_range(inputs.env)
    return (
        under("body", inputs.body.checked_fields())
        + under("initial", inputs.initial.checked_fields())
        + under("env", inputs.env.checked_fields())
        + tuple(Checked(f"simulation.{name}", name) for name in ("rtol", "atol", "max_time"))
        + (Checked("initial.altitude", "initial.altitude", release),)
    )


@eqx.filter_jit
def _solve(inputs):
    return simulate_sixdof(
        inputs.body,
        inputs.initial,
        inputs.env,
        rtol=inputs.rtol,
        atol=inputs.atol,
        max_time=inputs.max_time,
    ).impact


def sixdof_keys() -> set[str]:
    """Every key the 6-DOF walk below covers."""
    return {f.key for aero in _AERO for f in _fields(_traced(aero))}


_NOT_PHYSICAL = (Checked("body.inertia", "body.moments"), jnp.array([1.0, 1.0, 3.0]))
"""Principal moments 1, 1, 3 break the triangle inequality: refused as body.inertia (as the
concrete constructor refuses it) although each moment is inside its range."""


@pytest.mark.parametrize("aero", list(_AERO))
def test_traced_out_of_range_values_are_non_physical(aero):
    nominal = _traced(aero)
    variants = [(f, v) for f in _fields(nominal) for v in _outside(f.range)]
    batch = [nominal] + [_set(nominal, f.path, v) for f, v in variants]
    batch.append(eqx.tree_at(lambda i: i.body.moments, nominal, _NOT_PHYSICAL[1]))
    impact = jax.vmap(_solve)(jax.tree_util.tree_map(lambda *x: jnp.stack(x), *batch))
    assert int(impact.status[0]) == dj.Status.IMPACT
    for lane, (field, value) in enumerate([*variants, _NOT_PHYSICAL], start=1):
        assert int(impact.status[lane]) == dj.Status.NON_PHYSICAL, (field.key, value)
        assert INPUT_KEYS[int(impact.invalid_input[lane])] == field.key, (field.key, value)
        if lane <= len(variants):
            with pytest.raises(ValueError, match=re.escape(field.key)):
                check(field.key, value, field.valid)
