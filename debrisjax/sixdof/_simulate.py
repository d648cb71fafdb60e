"""`simulate_sixdof`: one body's 6-DOF fall from release to ground impact, on diffrax."""

import diffrax
import equinox as eqx
import jax
import jax.numpy as jnp
import optimistix as optx

from .._ranges import (
    INPUT_KEYS,
    Checked,
    Range,
    check,
    check_all,
    first_invalid,
    sanitized,
    under,
)
from .._segments import _solver_status
from .._simulate import _blank_if_invalid, _output_times
from .._solvers import resolve_solver
from .._status import Status
from .._validation import is_concrete
from ._body import RigidBody
from ._model import SixDofState, initial_state, observables, vector_field
from ._results import SixDofFlight, SixDofImpact, SixDofTrajectory
from ._rotations import rotation_matrix
from ._setup import SixDofEnvironment, SixDofInitial

ROOT_FINDER = optx.Bisection(rtol=1e-12, atol=1e-9, flip=True)
"""Root finder of the ground event (as the planar model's `DEFAULT_ROOT_FINDER`)."""


def simulate_sixdof(
    body: RigidBody,
    initial: SixDofInitial,
    environment: SixDofEnvironment = SixDofEnvironment(),
    *,
    solver="tsit5",
    rtol=1e-10,
    atol=1e-10,
    max_time=3600.0,
    saveat=None,
    max_steps: int = 65536,
    adjoint: diffrax.AbstractAdjoint = diffrax.RecursiveCheckpointAdjoint(),
    ground: bool = True,
) -> SixDofFlight:
    """Simulate one rigid body in 6-DOF from release until it reaches the ground.

    **Arguments:** the body, its release state and the environment (default: WGS-84 rotating
    Earth with J2, USSA76, calm air, ground at 0 m); `solver` (a name in `debrisjax.SOLVERS`
    or a diffrax solver); the PID controller's `rtol`, `atol`; `max_time` [s]; `saveat`:
    `None`, an output step [s] or a 1-D array of times [s]; `max_steps` solver steps;
    `adjoint` (`diffrax.ForwardMode()` for `jax.jacfwd`); `ground=False` integrates to
    `max_time` without the ground event (the NASA check cases).

    **Returns:** a `SixDofFlight`. Failures are statuses, never exceptions, so the function
    works under `jax.vmap`, `jax.grad` and `jax.jacfwd`; concrete out-of-range inputs raise
    `ValueError` naming the key, the value and the range.
    """
    check("simulation.rtol", rtol)
    check("simulation.atol", atol)
    check("simulation.max_time", max_time)
    if is_concrete((initial.altitude, environment.ground_altitude)) and ground:
        check("initial.altitude", initial.altitude, release_range(environment))
    body, initial, environment = _as_arrays((body, initial, environment))
    return _simulate(
        body,
        initial,
        environment,
        jnp.asarray(rtol, float),
        jnp.asarray(atol, float),
        jnp.asarray(max_time, float),
        _output_times(saveat, max_time),
        solver=resolve_solver(solver),
        max_steps=max_steps,
        adjoint=adjoint,
        ground=ground,
    )


def _as_arrays(tree):
    """Every Python number of `tree` as a float array: arguments of the compiled solve, not
    constants of it, so that one compilation serves every body, release and environment of
    the same structure."""
    number = lambda x: isinstance(x, (float, int)) and not isinstance(x, bool)  # noqa: E731
    return jax.tree_util.tree_map(lambda x: jnp.asarray(x, float) if number(x) else x, tree)


def check_sixdof_inputs(body: RigidBody, initial: SixDofInitial, env: SixDofEnvironment) -> None:
    """The concrete twin of the solver's traced checks: `ValueError` naming the first input out
    of its range (`debrisjax._ranges`), the release altitude included. Objects made with
    `eqx.tree_at` (the dispersed cases of `debrisjax.scenario.build_case`) skip their
    constructors' checks; this runs them."""
    fields = (
        under("body", body.checked_fields())
        + under("initial", initial.checked_fields())
        + under("env", env.checked_fields())
    )
    check_all(_Checkable(body, initial, env), fields)
    check("initial.altitude", initial.altitude, release_range(env))


class _Checkable(eqx.Module):
    body: RigidBody
    initial: SixDofInitial
    env: SixDofEnvironment


def release_range(env: SixDofEnvironment) -> Range:
    """Release altitudes [m]: at or above the ground, at most the atmosphere's top (the
    ground altitude may be traced)."""
    z_max = env.atmosphere.z_max
    safe = jnp.minimum(env.ground_altitude + 1e3, 0.5 * (env.ground_altitude + z_max))
    return Range(env.ground_altitude, z_max, True, True, "m", safe)


class _Inputs(eqx.Module):
    body: RigidBody
    initial: SixDofInitial
    env: SixDofEnvironment
    rtol: jax.Array
    atol: jax.Array
    max_time: jax.Array


_EDGES = (
    Checked("simulation.rtol", "rtol"),
    Checked("simulation.atol", "atol"),
    Checked("simulation.max_time", "max_time"),
)


def _validated(inputs: _Inputs):
    """(inputs with invalid traced values replaced by safe ones, index of the first invalid
    input in `INPUT_KEYS` or -1); a tensor that is not physical counts as `body.inertia`."""
    fields = (
        under("body", inputs.body.checked_fields())
        + under("initial", inputs.initial.checked_fields())
        + under("env", inputs.env.checked_fields())
        + _EDGES
    )
    code = first_invalid(inputs, fields)
    inputs = sanitized(inputs, fields)
    release = (Checked("initial.altitude", "initial.altitude", release_range(inputs.env)),)
    code = jnp.where(code < 0, first_invalid(inputs, release), code)
    inputs = sanitized(inputs, release)
    physical = jax.lax.stop_gradient(inputs.body.is_physical())
    code = jnp.where((code < 0) & ~physical, INPUT_KEYS.index("body.inertia"), code)
    body = eqx.tree_at(
        lambda b: b.moments, inputs.body, jnp.where(physical, inputs.body.moments, 1.0)
    )
    body = eqx.tree_at(lambda b: b.products, body, jnp.where(physical, body.products, 0.0))
    return eqx.tree_at(lambda i: i.body, inputs, body), code


@eqx.filter_jit
def _simulate(
    body, initial, env, rtol, atol, max_time, times, *, solver, max_steps, adjoint, ground
):
    inputs, invalid = _validated(_Inputs(body, initial, env, rtol, atol, max_time))
    body, initial, env = inputs.body, inputs.initial, inputs.env
    physical = invalid < 0
    y0 = initial_state(initial, env)
    inverse_inertia = jnp.linalg.inv(body.inertia)
    t_end = jnp.where(physical, inputs.max_time, 0.0)
    subs = [diffrax.SubSaveAt(t1=True)]
    if times is not None:
        subs.append(diffrax.SubSaveAt(ts=jnp.clip(times, 0.0, t_end)))
    event = diffrax.Event(
        lambda t, y, args, **kwargs: _event_function(t, y, env, ground),
        ROOT_FINDER,
        direction=False,
    )
    solution = diffrax.diffeqsolve(
        diffrax.ODETerm(lambda t, y, args: vector_field(t, y, body, inverse_inertia, env)),
        solver,
        0.0,
        t_end,
        None,
        y0,
        stepsize_controller=diffrax.PIDController(rtol=inputs.rtol, atol=inputs.atol),
        event=event,
        saveat=diffrax.SaveAt(subs=subs),
        max_steps=max_steps,
        adjoint=adjoint,
        throw=False,
    )
    t_final = solution.ts[0][-1]
    y_final = jax.tree_util.tree_map(lambda leaf: leaf[-1], solution.ys[0])
    altitude = env.earth.geodetic(t_final, y_final.position)[2]
    above_middle = altitude > 0.5 * (env.ground_altitude + env.atmosphere.z_max)
    status = jnp.where(
        solution.result == diffrax.RESULTS.event_occurred,
        jnp.where(above_middle, Status.OUT_OF_ATMOSPHERE, Status.IMPACT),
        _solver_status(solution.result),
    )
    status = jnp.where(physical, status, Status.NON_PHYSICAL)
    impact = _impact(
        t_final, y_final, body, initial, env, status, invalid, solution.stats["num_steps"]
    )
    trajectory = None
    if times is not None:
        trajectory = _trajectory(times, solution.ys[1], t_final, y_final, body, initial, env)
    return _blank_if_invalid(SixDofFlight(impact, trajectory), invalid)


def _event_function(t, y: SixDofState, env: SixDofEnvironment, ground: bool):
    """Decreasing through 0 where the fall ends: at the ground (h - h_ground, when `ground`)
    or at the top of the atmosphere model (z_max - h: beyond it its values would be clamped,
    the status is "out_of_atmosphere")."""
    altitude = env.earth.geodetic(t, y.position)[2]
    top = env.atmosphere.z_max - altitude
    return jnp.minimum(altitude - env.ground_altitude, top) if ground else top


def ground_offsets(initial: SixDofInitial, env: SixDofEnvironment, latitude, longitude):
    """(downrange, cross-range) [m] of a geodetic ground point from the release point's:
    their Earth-fixed offset in the local east-north plane at the release point, along and to
    the right of the heading."""
    earth = env.earth
    origin = earth.inertial_position(0.0, initial.latitude, initial.longitude, 0.0)
    point = earth.inertial_position(0.0, latitude, longitude, 0.0)
    ned = rotation_matrix(earth.ned_quaternion(0.0, initial.latitude, initial.longitude))
    north, east, _ = ned.T @ (point - origin)
    sin_h, cos_h = jnp.sin(initial.heading), jnp.cos(initial.heading)
    return north * cos_h + east * sin_h, -north * sin_h + east * cos_h


def _impact(t, y: SixDofState, body, initial, env, status, invalid, num_steps) -> SixDofImpact:
    obs = _located_observables(t, y, body, initial, env)
    downrange, crossrange = obs["downrange"], obs["crossrange"]
    velocity_ned = jnp.stack([obs["velocity_north"], obs["velocity_east"], obs["velocity_down"]])
    speed = jnp.sqrt(jnp.dot(velocity_ned, velocity_ned))
    finite = jnp.all(
        jnp.stack([jnp.all(jnp.isfinite(leaf)) for leaf in jax.tree_util.tree_leaves(y)])
    )
    status = jnp.where((status != Status.NON_PHYSICAL) & ~finite, Status.SOLVER_FAILURE, status)
    return SixDofImpact(
        time=t,
        latitude=obs["latitude"],
        longitude=obs["longitude"],
        altitude=obs["altitude"],
        downrange=downrange,
        crossrange=crossrange,
        velocity_ned=velocity_ned,
        speed=speed,
        airspeed=obs["airspeed"],
        euler=jnp.stack([obs["yaw"], obs["pitch"], obs["roll"]]),
        rates=y.rates,
        kinetic_energy=0.5 * body.mass * speed**2,
        rotational_energy=0.5 * jnp.dot(y.rates, body.inertia @ y.rates),
        status=status.astype(int),
        invalid_input=invalid.astype(int),
        num_steps=jnp.asarray(num_steps, int),
    )


def _trajectory(times, samples, t_final, y_final, body, initial, env) -> SixDofTrajectory:
    """The observables at `times`; samples after the end (diffrax fills them with inf) are
    replaced by the end state first, so no inf or NaN reaches the observables or gradients."""
    valid = times <= t_final
    samples = jax.tree_util.tree_map(
        lambda column, final: jnp.where(
            jnp.reshape(valid, valid.shape + (1,) * (column.ndim - 1)), column, final
        ),
        samples,
        y_final,
    )
    t = jnp.where(valid, times, t_final)
    columns = jax.vmap(lambda ti, yi: _located_observables(ti, yi, body, initial, env))(t, samples)
    end = _located_observables(t_final, y_final, body, initial, env)
    return SixDofTrajectory(times, valid, columns, samples, t_final, end)


def _located_observables(t, y, body, initial, env) -> dict:
    """`observables` with the downrange and cross-range of the ground point below."""
    columns = observables(t, y, body, env)
    columns["downrange"], columns["crossrange"] = ground_offsets(
        initial, env, columns["latitude"], columns["longitude"]
    )
    return columns
