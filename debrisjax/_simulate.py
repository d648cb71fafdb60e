"""`simulate`: one body's fall from release to ground impact, on diffrax."""

from typing import NamedTuple

import diffrax
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import optimistix as optx
from jaxtyping import Array, PyTree

from ._angles import unwrap_series, wrap_angle
from ._body import Body
from ._environment import Environment
from ._gravity import AbstractGravity, ConstantGravity
from ._initial import InitialConditions
from ._ranges import Checked, check, check_all, first_invalid, sanitized, under
from ._results import Flight, Impact, Trajectory
from ._solver_choice import choose_solver
from ._solvers import resolve_solver
from ._status import Status
from ._validation import is_concrete
from ._wind import AbstractWind, ConstantWind
from .atmosphere import USSA76, AbstractAtmosphere
from .dynamics import AbstractModel, PlanarModel

_APOGEE, _SKIPPED = -1, -2  # phase codes beside the `Status` values
_IDLE_SPAN = 1e-6  # [s] span of a segment that has nothing left to integrate

DEFAULT_ROOT_FINDER = optx.Bisection(rtol=1e-12, atol=1e-9, flip=True)
"""Root finder of the ground and apogee events. It stops when the bracket is below
1e-9 s + 1e-12 t AND the event function (altitude [m] or vertical speed [m/s]) is below 1e-9;
tighter absolute values are lost to round-off and end in a root-finder failure. Bisection also
works under pmap and shard_map (Newton did not, PERFORMANCE_NOTES.md); gradients come from the
implicit function theorem either way. `flip=True`: every event is a down-crossing (diffrax also
feeds the root finder a decreasing function for batch elements without an event), so the
bracket needs no sign check, which would fail on those elements under vmap."""


def simulate(
    body: Body,
    initial: InitialConditions,
    *,
    atmosphere: AbstractAtmosphere = USSA76(),
    wind: AbstractWind = ConstantWind(0.0),
    gravity: AbstractGravity = ConstantGravity(),
    ground_altitude=0.0,
    model: AbstractModel = PlanarModel(),
    solver="tsit5",
    rtol=1e-8,
    atol=1e-8,
    max_time=3600.0,
    saveat=None,
    max_steps: int = 65536,
    adjoint: diffrax.AbstractAdjoint = diffrax.RecursiveCheckpointAdjoint(),
    root_finder: optx.AbstractRootFinder = DEFAULT_ROOT_FINDER,
) -> Flight:
    """Simulate one body from release until it reaches the ground.

    **Arguments:**

    - `body`, `initial`: the fragment and its release state.
    - `atmosphere`, `wind`, `gravity`, `ground_altitude` [m]: the environment.
    - `model`: equations of motion (default the exact planar model; also `FreefallModel`,
      `ThirdOrderModel`); its hooks `check_environment` and `extra_event` (see
      `AbstractModel`) refuse environments and add events such as branch points.
    - `solver`: a name in `debrisjax.SOLVERS` ("tsit5", "dopri8", "kvaerno5", "rodas5p", ...), a
      diffrax solver, or "auto" (tsit5 or rodas5p from the stiffness of the body at release,
      `debrisjax._solver_choice`; concrete inputs only); adaptive PID step-size control with
      relative/absolute tolerances `rtol`, `atol`.
    - `max_time` [s]: the fall is abandoned (status "max_time") at this time.
    - `saveat`: `None` (impact summary only), an output step [s], or a 1-D array of times [s].
    - `max_steps`: solver steps allowed in each segment (ascent, descent and, for a model with
      an extra event, each stretch between restarts).
    - `adjoint`: diffrax adjoint; `diffrax.ForwardMode()` for `jax.jacfwd`/`jax.jvp`, the default
      `RecursiveCheckpointAdjoint` for `jax.grad`.

    **Returns:** a `Flight` with `impact` (an `Impact`) and `trajectory` (a `Trajectory`, or
    `None` when `saveat` is `None`). Failures are statuses, never exceptions: the function
    works under `jax.vmap` over bodies and initial states, and under `jax.grad`/`jax.jacfwd`.
    Concrete out-of-range inputs raise `ValueError` naming the field.
    """
    env = Environment(atmosphere, wind, gravity, ground_altitude)
    check_inputs(initial, env, rtol, atol, max_time)
    model.check_environment(env)  # e.g. FreefallModel refuses wind shear, non-uniform gravity
    if isinstance(solver, str) and solver.lower() == "auto":
        solver = choose_solver(model, body, initial, env)
    times = _output_times(saveat, max_time)
    return _simulate(
        body,
        initial,
        env,
        jnp.asarray(rtol, float),
        jnp.asarray(atol, float),
        jnp.asarray(max_time, float),
        times,
        model=model,
        solver=resolve_solver(solver),
        max_steps=max_steps,
        adjoint=adjoint,
        root_finder=root_finder,
    )


def check_inputs(initial, env, rtol=1e-8, atol=1e-8, max_time=3600.0) -> None:
    """The concrete checks of what no constructor checks: tolerances, time span [s], the
    ground and the release inside the atmosphere model, the release above the ground. Raises
    `ValueError` naming the key, the value and the range (`debrisjax._ranges`); traced values
    are skipped (`simulate` gives them the status "non_physical")."""
    check_all(_Inputs(None, initial, env, rtol, atol, max_time), _edge_fields(env))
    if is_concrete(env.ground_altitude):
        check("initial.altitude", initial.altitude, env.release_range())


class _Inputs(eqx.Module):
    """Everything a fall depends on that has a valid range (`debrisjax._ranges`)."""

    body: Body | None
    initial: InitialConditions
    env: Environment
    rtol: Array
    atol: Array
    max_time: Array


def _edge_fields(env) -> tuple[Checked, ...]:
    """The checked inputs of `_Inputs` that no constructor checks, but for the release
    altitude (whose range depends on the ground's value)."""
    return (
        Checked("simulation.rtol", "rtol"),
        Checked("simulation.atol", "atol"),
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


def _phase_status(result):
    """Status code of a diffrax solve that did not end on an event."""
    return jnp.where(
        result == diffrax.RESULTS.successful,
        Status.MAX_TIME,
        jnp.where(
            result == diffrax.RESULTS.max_steps_reached, Status.MAX_STEPS, Status.SOLVER_FAILURE
        ),
    )


@eqx.filter_jit
def _simulate(
    body,
    initial,
    env,
    rtol,
    atol,
    max_time,
    times,
    *,
    model,
    solver,
    max_steps,
    adjoint,
    root_finder,
):
    inputs, invalid = _validated(_Inputs(body, initial, env, rtol, atol, max_time))
    body, initial, env = inputs.body, inputs.initial, inputs.env
    rtol, atol, max_time = inputs.rtol, inputs.atol, inputs.max_time
    physical = invalid < 0
    y0 = model.initial_state(body, initial, env)
    t_end = jnp.where(physical, max_time, 0.0)  # a non-physical input is not integrated
    ends = _solve_segments(
        body,
        initial,
        env,
        rtol,
        atol,
        t_end,
        physical,
        y0,
        times,
        model.extra_event(body, env),
        model=model,
        solver=solver,
        max_steps=max_steps,
        adjoint=adjoint,
        root_finder=root_finder,
    )
    return _flight(body, initial, env, model, times, y0, ends, invalid)


class _SolveEnds(NamedTuple):
    """What the segment scan hands to `_flight` (scalars, or PyTrees of the model's state)."""

    t_apogee: Array
    y_apogee: PyTree
    reached_apogee: Array
    apogee_altitude: Array
    t_final: Array
    y_final: PyTree
    status: Array
    samples: PyTree | None
    num_steps: Array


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


def _flight(body, initial, env, model, times, y0, ends: _SolveEnds, invalid):
    """The `Flight` from the end points of the solve and the samples at `times`; a diverged
    solve (a non-finite state, or a speed beyond `_speed_limit`) gets "solver_failure"."""
    t_apogee, y_apogee, reached_apogee, apogee_altitude, t_final, y_final, status = ends[:7]
    observe = lambda t, y: model.observables(t, y, body, env)  # noqa: E731
    start, at_apogee, final = (
        observe(0.0, y0),
        observe(t_apogee, y_apogee),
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
    status = jnp.where((status != Status.NON_PHYSICAL) & diverged, Status.SOLVER_FAILURE, status)
    impact = Impact(
        time=t_final,
        x=final["x"],
        speed=speed,
        airspeed=final["airspeed"],
        flight_path_angle=jnp.arctan2(final["w"], final["u"]),
        pitch_angle=wrap_angle(final["theta"]),
        kinetic_energy=0.5 * body.mass * speed**2,
        rotational_energy=0.5 * body.inertia * final["q"] ** 2,
        apogee=apogee_altitude,
        apogee_time=jnp.where(reached_apogee, t_apogee, 0.0),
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


def _highest_without_apogee(initial, env, model, body, t_final, y_final):
    """The apogee [m] of a fall whose apogee event did not occur: the release altitude, or the
    final altitude if higher; for a body still climbing above the atmosphere model's range
    (where no air is left to slow it), its ballistic apogee in vacuum, inf if it escapes."""
    z, w = model.altitude(t_final, y_final), model.vertical_speed(t_final, y_final, body, env)
    above = (w > 0) & (z > env.atmosphere.z_max)
    ballistic = env.gravity.ballistic_apogee(z, jnp.where(above, w, 0.0))
    return jnp.where(above, ballistic, jnp.maximum(initial.altitude, z))


def _solve_segments(
    body,
    initial,
    env,
    rtol,
    atol,
    t_end,
    physical,
    y0,
    times,
    extra,
    *,
    model,
    solver,
    max_steps,
    adjoint,
    root_finder,
):
    """One compiled `diffeqsolve` run as a `lax.scan` over `restarts + 2` segments: the ascent
    (only if released climbing) until the apogee or the ground, the descent until the ground,
    and the restarts of a model with an extra event `extra = (function(t, y), status,
    restarts)` (see `AbstractModel.extra_event`; `None`: no extra event, two segments).
    Each segment stops at the ground, at the apogee while climbing, or at a down-crossing of 0
    of the extra function; the first `restarts` extra events continue from `model.restart`,
    the next ends the fall with `status`. A body released descending skips the first
    segment, so that under `jax.vmap` every body's descent runs in the same loop: otherwise
    the descending bodies fall during the climbers' ascent and the climbers' descent runs
    after it, nearly doubling the loop's iterations for a mixed batch (measured 1.5-1.8x)."""
    if extra is None:
        extra_fn, extra_status, restarts = None, Status.SOLVER_FAILURE, 0
    else:
        extra_fn, extra_status, restarts = extra
    n_segments = restarts + 2

    def vector_field(t, y, args):
        return model.vector_field(t, y, body, env)

    def ground_or_apogee(t, y, args, **kwargs):
        climbing = args
        above_ground = model.altitude(t, y) - env.ground_altitude
        return jnp.where(
            climbing,
            jnp.minimum(above_ground, model.vertical_speed(t, y, body, env)),
            above_ground,
        )

    def event(t, y, args, **kwargs):
        """One event function (the root finders take one): the minimum of the ground/apogee
        function and the extra function; which one ended the solve is decided afterwards."""
        if extra_fn is None:
            return ground_or_apogee(t, y, args)
        return jnp.minimum(ground_or_apogee(t, y, args), extra_fn(t, y))

    def solve(t0, t1, y_start, climbing):
        subs = [diffrax.SubSaveAt(t1=True)]
        if times is not None:
            subs.append(diffrax.SubSaveAt(ts=jnp.clip(times, t0, t1)))
        return diffrax.diffeqsolve(
            diffrax.ODETerm(vector_field),
            solver,
            t0,
            t1,
            None,
            y_start,
            args=climbing,
            stepsize_controller=diffrax.PIDController(rtol=rtol, atol=atol),
            event=diffrax.Event(event, root_finder, direction=False),
            saveat=diffrax.SaveAt(subs=subs),
            max_steps=max_steps,
            adjoint=adjoint,
            throw=False,
        )

    broken_at_start = jnp.zeros((), bool) if extra_fn is None else extra_fn(0.0, y0) < -0.5
    climbing0 = model.vertical_speed(0.0, y0, body, env) > 0

    def segment(carry, index):
        t0, y_start, ended, climbing, used, status, t_apo, y_apo, reached = carry
        active = ~ended & (climbing | (index > 0))
        # An idle segment still spans _IDLE_SPAN: a zero-length solve would keep its output
        # times pending, and under vmap its masked save loop would run over every output time
        # at every step of the other elements (measured 50-800x slower). Its result is discarded.
        solution = solve(t0, jnp.where(active, t_end, t0 + _IDLE_SPAN), y_start, climbing)
        t1 = jnp.where(active, solution.ts[0][-1], t0)
        y1 = jax.tree_util.tree_map(lambda leaf: leaf[-1], solution.ys[0])
        event = solution.result == diffrax.RESULTS.event_occurred
        hit_extra = jnp.zeros((), bool)
        if extra_fn is not None:
            hit_extra = event & (extra_fn(t1, y1) < ground_or_apogee(t1, y1, climbing))
        hit_ground_or_apogee = event & ~hit_extra
        on_ground = model.altitude(t1, y1) - env.ground_altitude <= jnp.abs(
            model.vertical_speed(t1, y1, body, env)
        )
        impact = hit_ground_or_apogee & on_ground
        apogee = hit_ground_or_apogee & ~on_ground
        restart = hit_extra & (used < restarts)
        code = jnp.where(
            impact,
            Status.IMPACT,
            jnp.where(
                hit_extra,
                jnp.where(restart, _SKIPPED, extra_status),
                jnp.where(event, _APOGEE, _phase_status(solution.result)),
            ),
        )
        code = jnp.where(active, code, _SKIPPED)
        y1 = jax.tree_util.tree_map(lambda a, b: jnp.where(active, a, b), y1, y_start)
        y_next = y1
        if restarts > 0:
            y_next = jax.lax.cond(
                active & restart, lambda y: model.restart(t1, y, body, env), lambda y: y, y1
            )
        new_apogee = active & apogee
        carry = (
            t1,
            y_next,
            ended | (code >= 0),
            climbing & ~new_apogee,
            used + (active & restart).astype(int),
            jnp.where(active & (code >= 0), code, status),
            jnp.where(new_apogee, t1, t_apo),
            jax.tree_util.tree_map(lambda a, b: jnp.where(new_apogee, a, b), y1, y_apo),
            reached | new_apogee,
        )
        saved = None if times is None else solution.ys[1]
        return carry, (t0, saved, solution.stats["num_steps"])

    start = (
        jnp.zeros(()),
        y0,
        broken_at_start | (t_end <= 0),
        climbing0,
        jnp.zeros((), int),
        jnp.where(broken_at_start, extra_status, Status.MAX_TIME),
        jnp.zeros(()),
        y0,
        jnp.zeros((), bool),
    )
    carry, (t_starts, saved, steps) = jax.lax.scan(segment, start, jnp.arange(n_segments))
    t_final, y_final, ended, _, _, status, t_apogee, y_apogee, reached_apogee = carry
    # All segments used without an end: the last extra event was a restart.
    status = jnp.where(ended, status, extra_status)
    t_apogee = jnp.where(reached_apogee, t_apogee, 0.0)
    apogee_altitude = jnp.where(
        reached_apogee,
        model.altitude(t_apogee, y_apogee),
        _highest_without_apogee(initial, env, model, body, t_final, y_final),
    )
    status = jnp.where(physical, status, Status.NON_PHYSICAL)
    left_atmosphere = env.atmosphere.out_of_range(apogee_altitude)
    unfinished = (status == Status.MAX_TIME) | (status == Status.MAX_STEPS)
    status = jnp.where(
        ((status == Status.IMPACT) | unfinished) & left_atmosphere,
        Status.OUT_OF_ATMOSPHERE,
        status,
    )
    saved_samples = None
    if times is not None:
        index = jnp.maximum(jnp.sum(t_starts[:, None] <= times[None, :], axis=0) - 1, 0)
        columns = jnp.arange(times.shape[0])
        saved_samples = jax.tree_util.tree_map(lambda leaf: leaf[index, columns], saved)
    return _SolveEnds(
        t_apogee,
        y_apogee,
        reached_apogee,
        apogee_altitude,
        t_final,
        y_final,
        status,
        saved_samples,
        jnp.sum(steps),
    )
