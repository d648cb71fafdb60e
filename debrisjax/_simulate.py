"""`simulate`: one body's fall from release to ground impact, on diffrax."""

import diffrax
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import optimistix as optx
from jaxtyping import Array

from ._angles import unwrap_series, wrap_angle
from ._body import Body
from ._environment import Environment
from ._initial import InitialConditions
from ._ranges import Checked, check, check_all, first_invalid, sanitized, under
from ._results import Flight, Impact, Trajectory
from ._segments import Fall, SolveEnds, solve_segments
from ._solver_choice import choose_solver
from ._solvers import resolve_solver
from ._status import Status
from ._validation import is_concrete
from .dynamics import AbstractModel, PlanarModel

DEFAULT_ROOT_FINDER = optx.Bisection(rtol=1e-12, atol=1e-9, flip=True)
"""Root finder of the ground and apogee events. It stops when the bracket is below
1e-9 s + 1e-12 t AND the event function (altitude [m] or vertical speed [m/s]) is below 1e-9;
tighter absolute values are lost to round-off and end in a root-finder failure. Bisection also
works under pmap and shard_map (Newton does not); gradients come from the implicit function
theorem either way. `flip=True`: every event is a down-crossing (diffrax also feeds the root
finder a decreasing function for batch elements without an event), so the bracket needs no
sign check, which would fail on those elements under vmap."""

DEFAULT_CONTROLLER = diffrax.PIDController(rtol=1e-8, atol=1e-8)
"""The step-size controller of `simulate` unless given: diffrax's adaptive (integral)
controller at rtol = atol = 1e-8."""


def simulate(
    body: Body,
    initial: InitialConditions,
    environment: Environment = Environment(),
    *,
    model: AbstractModel = PlanarModel(),
    solver="tsit5",
    stepsize_controller: diffrax.AbstractStepSizeController = DEFAULT_CONTROLLER,
    max_time=3600.0,
    saveat=None,
    max_steps: int = 65536,
    adjoint: diffrax.AbstractAdjoint = diffrax.RecursiveCheckpointAdjoint(),
    root_finder: optx.AbstractRootFinder = DEFAULT_ROOT_FINDER,
) -> Flight:
    """Simulate one body from release until it reaches the ground.

    **Arguments:**

    - `body`, `initial`: the fragment and its release state.
    - `environment`: atmosphere, wind, gravity and ground altitude [m] (default: USSA76, still
      air, uniform gravity, ground at 0 m).
    - `model`: equations of motion (default the exact planar model; also `FreefallModel`,
      `ThirdOrderModel`); its hooks `check_environment` and `extra_event` (see
      `AbstractModel`) refuse environments and add events such as branch points.
    - `solver`: a name in `debrisjax.SOLVERS` ("tsit5", "dopri8", "kvaerno5", "rodas5p", ...), a
      diffrax solver, or "auto" (tsit5 or rodas5p from the stiffness of the body at release,
      `debrisjax._solver_choice`; concrete inputs only).
    - `stepsize_controller`: an adaptive diffrax controller with `rtol` and `atol` fields
      (default `diffrax.PIDController(rtol=1e-8, atol=1e-8)`). Its tolerances are checked
      inputs (`simulation.rtol`, `simulation.atol`); a controller without them (e.g.
      `diffrax.ConstantStepSize`, which would also need a first step) is refused with
      `ValueError`.
    - `max_time` [s]: the fall is abandoned (status "max_time") at this time.
    - `saveat`: `None` (impact summary only), an output step [s], or a 1-D array of times [s].
    - `max_steps`: solver steps allowed in each segment (ascent, descent and, for a model with
      an extra event, each stretch between restarts).
    - `adjoint`: diffrax adjoint; `diffrax.ForwardMode()` for `jax.jacfwd`/`jax.jvp`, the default
      `RecursiveCheckpointAdjoint` for `jax.grad`.
    - `root_finder`: of the ground, apogee and extra events (default `DEFAULT_ROOT_FINDER`).

    **Returns:** a `Flight` with `impact` (an `Impact`) and `trajectory` (a `Trajectory`, or
    `None` when `saveat` is `None`). Failures are statuses, never exceptions: the function
    works under `jax.vmap` over bodies and initial states, and under `jax.grad`/`jax.jacfwd`.
    Concrete out-of-range inputs raise `ValueError` naming the field.
    """
    check_inputs(initial, environment, stepsize_controller=stepsize_controller, max_time=max_time)
    model.check_environment(environment)  # e.g. FreefallModel refuses wind shear
    if isinstance(solver, str) and solver.lower() == "auto":
        solver = choose_solver(model, body, initial, environment)
    return _simulate(
        body,
        initial,
        environment,
        _with_array_tolerances(stepsize_controller),
        jnp.asarray(max_time, float),
        _output_times(saveat, max_time),
        model=model,
        solver=resolve_solver(solver),
        max_steps=max_steps,
        adjoint=adjoint,
        root_finder=root_finder,
    )


def check_inputs(
    initial: InitialConditions,
    environment: Environment = Environment(),
    *,
    stepsize_controller: diffrax.AbstractStepSizeController = DEFAULT_CONTROLLER,
    max_time=3600.0,
) -> None:
    """The concrete checks of what no constructor checks: the controller's tolerances, time
    span [s], the ground and the release inside the atmosphere model, the release above the
    ground. Raises `ValueError` naming the key, the value and the range (`debrisjax._ranges`),
    or for a controller without `rtol` and `atol`; traced values are skipped (`simulate`
    gives them the status "non_physical")."""
    if not (hasattr(stepsize_controller, "rtol") and hasattr(stepsize_controller, "atol")):
        raise ValueError(
            "simulate needs an adaptive stepsize_controller with rtol and atol (e.g. "
            f"diffrax.PIDController), got {type(stepsize_controller).__name__}"
        )
    inputs = _Inputs(None, initial, environment, stepsize_controller, max_time)
    check_all(inputs, _edge_fields(environment))
    if is_concrete(environment.ground_altitude):
        check("initial.altitude", initial.altitude, environment.release_range())


def _with_array_tolerances(controller):
    """`controller` with its tolerances as float arrays: arguments of the compiled solve, not
    constants of it (one compilation for all tolerances; traceable under `jax.vmap`)."""
    return eqx.tree_at(
        lambda c: (c.rtol, c.atol),
        controller,
        (jnp.asarray(controller.rtol, float), jnp.asarray(controller.atol, float)),
    )


class _Inputs(eqx.Module):
    """Everything a fall depends on that has a valid range (`debrisjax._ranges`)."""

    body: Body | None
    initial: InitialConditions
    env: Environment
    controller: diffrax.AbstractStepSizeController
    max_time: Array


def _edge_fields(env) -> tuple[Checked, ...]:
    """The checked inputs of `_Inputs` that no constructor checks, but for the release
    altitude (whose range depends on the ground's value)."""
    return (
        Checked("simulation.rtol", "controller.rtol"),
        Checked("simulation.atol", "controller.atol"),
        Checked("simulation.max_time", "max_time"),
        Checked("simulation.ground_altitude", "env.ground_altitude", env.ground_range()),
    )


def _validated(inputs: _Inputs):
    """(inputs with every invalid value replaced by a safe one, index of the first invalid
    input in `debrisjax._ranges.INPUT_KEYS` or -1): the traced twin of the concrete checks."""
    fields = (
        under("body", inputs.body.checked_fields())
        + under("initial", inputs.initial.checked_fields())
        + under("env", inputs.env.checked_fields())
        + _edge_fields(inputs.env)
    )
    code = first_invalid(inputs, fields)
    inputs = sanitized(inputs, fields)
    release = (Checked("initial.altitude", "initial.altitude", inputs.env.release_range()),)
    release_code = first_invalid(inputs, release)
    return sanitized(inputs, release), jnp.where(code < 0, release_code, code)


def _output_times(saveat, max_time):
    if saveat is None:
        return None
    if np.ndim(saveat) == 0:
        check("simulation.output_step", saveat)
        count = int(np.floor(float(max_time) / float(saveat) + 1e-9)) + 1
        return jnp.asarray(np.arange(count) * float(saveat))  # NumPy: no eager JAX op
    times = jnp.asarray(saveat, float)
    if is_concrete(times) and (np.any(np.diff(np.asarray(times)) < 0) or np.any(times < 0)):
        raise ValueError("saveat times must be non-negative and non-decreasing")
    return times


@eqx.filter_jit
def _simulate(
    body,
    initial,
    env,
    controller,
    max_time,
    times,
    *,
    model,
    solver,
    max_steps,
    adjoint,
    root_finder,
):
    """The compiled fall, after the concrete checks: the traced checks (an invalid input is
    replaced by a stand-in and gives "non_physical"), the segmented solve, the results."""
    inputs, invalid = _validated(_Inputs(body, initial, env, controller, max_time))
    body, initial, env = inputs.body, inputs.initial, inputs.env
    physical = invalid < 0
    y0 = model.initial_state(body, initial, env)
    fall = Fall(
        body=body,
        env=env,
        model=model,
        extra=model.extra_event(body, env),
        solver=solver,
        controller=inputs.controller,
        root_finder=root_finder,
        adjoint=adjoint,
        max_steps=max_steps,
        times=times,
        t_end=jnp.where(physical, inputs.max_time, 0.0),  # a non-physical input is not solved
    )
    ends = solve_segments(fall, initial, y0, physical)
    return _flight(body, initial, env, model, times, y0, ends, invalid)


def _speed_limit(initial, env):
    """An upper bound [m/s] on the ground speed of any fall from this release: twice the
    release airspeed, the wind and the drag-free fall speed sqrt(2 g h) together (air-relative
    mechanical energy does not grow; the wind adds at most twice its largest speed), plus
    100 m/s. A state beyond it is a diverged solve, not physics (docs/model.md section 6)."""
    drop = jnp.maximum(initial.altitude - env.ground_altitude, 0.0)
    fall = jnp.sqrt(2.0 * env.gravity(env.ground_altitude) * drop)
    return 2.0 * (initial.speed + fall + 2.0 * env.wind.max_speed()) + 100.0


def _full_rotations(alpha_change):
    """floor(|alpha_change| / 2 pi) as an integer; -1 where that is not finite or would not
    fit in 32 bits (only a failed solve gets there)."""
    turns = jnp.abs(alpha_change) / (2 * jnp.pi)
    fits = jnp.isfinite(turns) & (turns < 2.0**31)
    return jnp.where(fits, jnp.floor(jnp.where(fits, turns, 0.0)), -1).astype(int)


def _flight(body, initial, env, model, times, y0, ends: SolveEnds, invalid):
    """The `Flight` from the end points of the solve and the samples at `times`; a diverged
    solve (a non-finite state, or a speed beyond `_speed_limit`) gets "solver_failure"."""
    t_final, y_final = ends.t_final, ends.y_final
    observe = lambda t, y: model.observables(t, y, body, env)  # noqa: E731
    start, at_apogee, final = (
        observe(0.0, y0),
        observe(ends.t_apogee, ends.y_apogee),
        observe(t_final, y_final),
    )
    gamma_change = wrap_angle(at_apogee["gamma"] - start["gamma"]) + wrap_angle(
        final["gamma"] - at_apogee["gamma"]
    )
    alpha_change = final["theta"] - start["theta"] - gamma_change
    speed = jnp.hypot(final["u"], final["w"])
    finite = jnp.all(
        jnp.stack([jnp.all(jnp.isfinite(leaf)) for leaf in jax.tree_util.tree_leaves(y_final)])
    )
    diverged = ~finite | ~(speed <= _speed_limit(initial, env))
    failed = (ends.status != Status.NON_PHYSICAL) & diverged
    status = jnp.where(failed, Status.SOLVER_FAILURE, ends.status)
    impact = Impact(
        time=t_final,
        x=final["x"],
        speed=speed,
        airspeed=final["airspeed"],
        flight_path_angle=jnp.arctan2(final["w"], final["u"]),
        pitch_angle=wrap_angle(final["theta"]),
        kinetic_energy=0.5 * body.mass * speed**2,
        rotational_energy=0.5 * body.inertia * final["q"] ** 2,
        apogee=ends.apogee_altitude,
        apogee_time=jnp.where(ends.reached_apogee, ends.t_apogee, 0.0),
        alpha_change=alpha_change,
        full_rotations=_full_rotations(alpha_change),
        status=status.astype(int),
        invalid_input=invalid.astype(int),
        validity=jnp.asarray(final.get("validity", 0.0), float),
        num_steps=ends.num_steps,
    )
    trajectory = None
    if times is not None:
        trajectory = _trajectory(times, ends.samples, t_final, y_final, initial, observe)
    return _blank_if_invalid(Flight(impact=impact, trajectory=trajectory), invalid)


def _blank_if_invalid(flight: Flight, invalid) -> Flight:
    """NaN in every float output of a fall with an invalid input (computed from stand-ins).
    `jnp.where`, so no cotangent reaches the stand-ins' computation."""

    def blank(leaf):
        if jnp.issubdtype(leaf.dtype, jnp.floating):
            return jnp.where(invalid < 0, leaf, jnp.nan)
        return leaf

    return jax.tree_util.tree_map(blank, flight)


def _trajectory(times, samples, t_final, y_final, initial, observe):
    """Append the impact point to the merged samples, derive the observables.

    Samples after impact (diffrax fills them with inf) are replaced by the impact state before
    the observables are computed, so that no inf or NaN enters them: masking afterwards would
    still turn reverse-mode cotangents into 0 * inf = NaN."""
    valid = jnp.concatenate([times < t_final, jnp.ones(1, bool)])

    def with_impact(column, final):
        column = jnp.concatenate([column, final[None]])
        keep = jnp.reshape(valid, valid.shape + (1,) * (column.ndim - 1))
        return jnp.where(keep, column, final)

    samples = jax.tree_util.tree_map(with_impact, samples, y_final)
    t = jnp.concatenate([times, t_final[None]])
    obs = jax.vmap(observe)(jnp.where(valid, t, t_final), samples)
    gamma = unwrap_series(obs["gamma"], initial.flight_path_angle)
    alpha = obs["theta"] - gamma
    return Trajectory(
        t=t,
        valid=valid,
        x=obs["x"],
        z=obs["z"],
        u=obs["u"],
        w=obs["w"],
        airspeed=obs["airspeed"],
        gamma=gamma,
        gamma_wrapped=obs["gamma"],
        theta=obs["theta"],
        q=obs["q"],
        alpha=alpha,
        alpha_wrapped=wrap_angle(alpha),
        density=obs["density"],
        state=samples,
    )
