"""The segmented solve of one fall: ascent, descent and a model's restarts as one `lax.scan`
over `diffeqsolve` (docs/model.md section 6, "Segments")."""

from typing import NamedTuple

import diffrax
import equinox as eqx
import jax
import jax.numpy as jnp
import optimistix as optx
from jaxtyping import Array, Bool, Float, Int, PyTree

from ._body import Body
from ._environment import Environment
from ._initial import InitialConditions
from ._status import Status
from .dynamics import AbstractModel, ExtraEvent

_APOGEE, _SKIPPED = -1, -2  # end codes beside the `Status` values
_IDLE_SPAN = 1e-6  # [s] span of a segment that has nothing left to integrate


class SolveEnds(eqx.Module):
    """What the segment scan hands to the results (scalars, or PyTrees of the model's state):
    the apogee's time [s], state, whether it was reached and its altitude [m]; the final time
    [s], state and `Status` code; the states at the output times (`None` without them) and
    the solver steps of all segments."""

    t_apogee: Float[Array, ""]
    y_apogee: PyTree
    reached_apogee: Bool[Array, ""]
    apogee_altitude: Float[Array, ""]
    t_final: Float[Array, ""]
    y_final: PyTree
    status: Int[Array, ""]
    samples: PyTree | None
    num_steps: Int[Array, ""]


class _Carry(eqx.Module):
    """The state of the fall between two segments."""

    t: Float[Array, ""]  # [s] start of the next segment
    y: PyTree  # the model's state there
    ended: Bool[Array, ""]  # the fall has ended (an impact, a failure, ...)
    climbing: Bool[Array, ""]  # still before the apogee
    restarts_used: Int[Array, ""]  # extra events continued from so far
    status: Int[Array, ""]  # `Status` of the fall (MAX_TIME until it ends)
    t_apogee: Float[Array, ""]  # [s]
    y_apogee: PyTree
    reached_apogee: Bool[Array, ""]


class _SegmentEnd(NamedTuple):
    """How a segment ended: `code` (a `Status`, `_APOGEE`, or `_SKIPPED` for a restart or an
    idle segment), and whether it ended at a restart or at the apogee."""

    code: Int[Array, ""]
    restart: Bool[Array, ""]
    apogee: Bool[Array, ""]


def _solver_status(result) -> Int[Array, ""]:
    """Status code of a diffrax solve that did not end on an event."""
    return jnp.where(
        result == diffrax.RESULTS.successful,
        Status.MAX_TIME,
        jnp.where(
            result == diffrax.RESULTS.max_steps_reached, Status.MAX_STEPS, Status.SOLVER_FAILURE
        ),
    )


def _where(condition, a: PyTree, b: PyTree) -> PyTree:
    """`a` where `condition`, else `b`, leaf by leaf."""
    return jax.tree_util.tree_map(lambda x, y: jnp.where(condition, x, y), a, b)


class Fall(eqx.Module):
    """One fall's solve problem: the body in its environment under `model`, integrated by
    `solver` under `controller` up to `t_end` [s], sampled at `times` [s] (or `None`)."""

    body: Body
    env: Environment
    model: AbstractModel
    extra: ExtraEvent | None
    solver: diffrax.AbstractSolver
    controller: diffrax.AbstractStepSizeController
    root_finder: optx.AbstractRootFinder
    adjoint: diffrax.AbstractAdjoint
    max_steps: int
    times: Float[Array, " n"] | None
    t_end: Float[Array, ""]

    @property
    def restarts(self) -> int:
        """Extra events the fall may continue from (0 without an extra event)."""
        return 0 if self.extra is None else self.extra.restarts

    @property
    def extra_status(self) -> Status:
        """The status of a fall ended by its extra event."""
        return Status.SOLVER_FAILURE if self.extra is None else self.extra.status

    def ground_or_apogee(self, t, y, climbing):
        """Z - h_ground [m], and while climbing also dZ/dt [m/s]: the smaller."""
        above_ground = self.model.altitude(t, y) - self.env.ground_altitude
        return jnp.where(
            climbing,
            jnp.minimum(above_ground, self.model.vertical_speed(t, y, self.body, self.env)),
            above_ground,
        )

    def event_function(self, t, y, climbing):
        """One event function (the root finders take one): the minimum of the ground/apogee
        function and the extra function; which one ended the solve is decided afterwards."""
        if self.extra is None:
            return self.ground_or_apogee(t, y, climbing)
        return jnp.minimum(self.ground_or_apogee(t, y, climbing), self.extra.function(t, y))

    def solve(self, t0, t1, y_start, climbing) -> diffrax.Solution:
        """One segment from (t0, y_start) to t1 or its first event. The vector field and the
        event are closures (as diffrax closes over the body and environment)."""
        subs = [diffrax.SubSaveAt(t1=True)]
        if self.times is not None:
            subs.append(diffrax.SubSaveAt(ts=jnp.clip(self.times, t0, t1)))
        return diffrax.diffeqsolve(
            diffrax.ODETerm(lambda t, y, args: self.model.vector_field(t, y, self.body, self.env)),
            self.solver,
            t0,
            t1,
            None,
            y_start,
            args=climbing,
            stepsize_controller=self.controller,
            event=diffrax.Event(
                lambda t, y, args, **kwargs: self.event_function(t, y, args),
                self.root_finder,
                direction=False,
            ),
            saveat=diffrax.SaveAt(subs=subs),
            max_steps=self.max_steps,
            adjoint=self.adjoint,
            throw=False,
        )

    def classify_end(self, solution, t1, y1, carry: _Carry) -> _SegmentEnd:
        """Impact, apogee, extra event (a restart, or the end with the extra status) or the
        solver's status, of a segment that ended at (t1, y1)."""
        event = solution.result == diffrax.RESULTS.event_occurred
        hit_extra = jnp.zeros((), bool)
        if self.extra is not None:
            hit_extra = event & (
                self.extra.function(t1, y1) < self.ground_or_apogee(t1, y1, carry.climbing)
            )
        hit_ground_or_apogee = event & ~hit_extra
        on_ground = self.model.altitude(t1, y1) - self.env.ground_altitude <= jnp.abs(
            self.model.vertical_speed(t1, y1, self.body, self.env)
        )
        impact = hit_ground_or_apogee & on_ground
        restart = hit_extra & (carry.restarts_used < self.restarts)
        code = jnp.where(
            impact,
            Status.IMPACT,
            jnp.where(
                hit_extra,
                jnp.where(restart, _SKIPPED, self.extra_status),
                jnp.where(event, _APOGEE, _solver_status(solution.result)),
            ),
        )
        return _SegmentEnd(code, restart, hit_ground_or_apogee & ~on_ground)

    def segment(self, carry: _Carry, index):
        """The `lax.scan` step: solve one segment (idle once the fall has ended, and for a
        body released descending, the ascent) and carry its end on."""
        active = ~carry.ended & (carry.climbing | (index > 0))
        # An idle segment still spans _IDLE_SPAN: a zero-length solve would keep its output
        # times pending, and under vmap its masked save loop would run over every output
        # time at every step of the other elements, many times slower. Its result is
        # discarded.
        t_stop = jnp.where(active, self.t_end, carry.t + _IDLE_SPAN)
        solution = self.solve(carry.t, t_stop, carry.y, carry.climbing)
        t1 = jnp.where(active, solution.ts[0][-1], carry.t)
        y1 = jax.tree_util.tree_map(lambda leaf: leaf[-1], solution.ys[0])
        end = self.classify_end(solution, t1, y1, carry)
        code = jnp.where(active, end.code, _SKIPPED)
        y1 = _where(active, y1, carry.y)
        y_next = y1
        if self.restarts > 0:
            restart = lambda y: self.extra.restart(t1, y)  # noqa: E731
            y_next = jax.lax.cond(active & end.restart, restart, lambda y: y, y1)
        new_apogee = active & end.apogee
        next_carry = _Carry(
            t=t1,
            y=y_next,
            ended=carry.ended | (code >= 0),
            climbing=carry.climbing & ~new_apogee,
            restarts_used=carry.restarts_used + (active & end.restart).astype(int),
            status=jnp.where(active & (code >= 0), code, carry.status),
            t_apogee=jnp.where(new_apogee, t1, carry.t_apogee),
            y_apogee=_where(new_apogee, y1, carry.y_apogee),
            reached_apogee=carry.reached_apogee | new_apogee,
        )
        saved = None if self.times is None else solution.ys[1]
        return next_carry, (carry.t, saved, solution.stats["num_steps"])

    def start(self, y0) -> _Carry:
        """The carry at release: climbing if dZ/dt > 0; ended at once where nothing is to be
        integrated (`t_end` = 0) or the extra function is below -1/2."""
        broken = jnp.zeros((), bool)
        if self.extra is not None:
            broken = self.extra.function(0.0, y0) < -0.5
        return _Carry(
            t=jnp.zeros(()),
            y=y0,
            ended=broken | (self.t_end <= 0),
            climbing=self.model.vertical_speed(0.0, y0, self.body, self.env) > 0,
            restarts_used=jnp.zeros((), int),
            status=jnp.where(broken, self.extra_status, Status.MAX_TIME),
            t_apogee=jnp.zeros(()),
            y_apogee=y0,
            reached_apogee=jnp.zeros((), bool),
        )


def solve_segments(fall: Fall, initial: InitialConditions, y0, physical) -> SolveEnds:
    """One compiled `diffeqsolve` run as a `lax.scan` over `restarts + 2` segments: the ascent
    (only if released climbing) until the apogee or the ground, the descent until the ground,
    and the restarts of a model with an `ExtraEvent`. Each segment stops at the ground, at the
    apogee while climbing, or at a down-crossing of 0 of the extra function. A body released
    descending skips the first segment, so that under `jax.vmap` every body's descent runs in
    the same loop: otherwise the descending bodies fall during the climbers' ascent and the
    climbers' descent runs after it, nearly doubling the loop's iterations for a mixed batch.
    `physical`: False where an input was invalid (status "non_physical")."""

    def step(carry, index):  # not `fall.segment`: `lax.scan` hashes its function
        return fall.segment(carry, index)

    carry, (t_starts, saved, steps) = jax.lax.scan(
        step, fall.start(y0), jnp.arange(fall.restarts + 2)
    )
    t_apogee = jnp.where(carry.reached_apogee, carry.t_apogee, 0.0)
    apogee_altitude = jnp.where(
        carry.reached_apogee,
        fall.model.altitude(t_apogee, carry.y_apogee),
        _highest_without_apogee(fall, initial, carry.t, carry.y),
    )
    return SolveEnds(
        t_apogee=t_apogee,
        y_apogee=carry.y_apogee,
        reached_apogee=carry.reached_apogee,
        apogee_altitude=apogee_altitude,
        t_final=carry.t,
        y_final=carry.y,
        status=_final_status(fall, carry, physical, apogee_altitude),
        samples=None if fall.times is None else _merged_samples(t_starts, saved, fall.times),
        num_steps=jnp.sum(steps),
    )


def _final_status(fall: Fall, carry: _Carry, physical, apogee_altitude) -> Int[Array, ""]:
    """The fall's `Status`: the carried one; the extra status where every segment was used
    without an end (the last extra event was a restart); "non_physical" for an invalid input;
    "out_of_atmosphere" for an impact or an unfinished fall whose apogee left the
    atmosphere model's range."""
    status = jnp.where(carry.ended, carry.status, fall.extra_status)
    status = jnp.where(physical, status, Status.NON_PHYSICAL)
    left_atmosphere = fall.env.atmosphere.out_of_range(apogee_altitude)
    unfinished = (status == Status.MAX_TIME) | (status == Status.MAX_STEPS)
    return jnp.where(
        ((status == Status.IMPACT) | unfinished) & left_atmosphere,
        Status.OUT_OF_ATMOSPHERE,
        status,
    )


def _merged_samples(t_starts, saved, times) -> PyTree:
    """The state at each output time from the segment it lies in (rows: segments; columns:
    output times)."""
    index = jnp.maximum(jnp.sum(t_starts[:, None] <= times[None, :], axis=0) - 1, 0)
    columns = jnp.arange(times.shape[0])
    return jax.tree_util.tree_map(lambda leaf: leaf[index, columns], saved)


def _highest_without_apogee(fall: Fall, initial: InitialConditions, t_final, y_final):
    """The apogee [m] of a fall whose apogee event did not occur: the release altitude, or the
    final altitude if higher; for a body still climbing above the atmosphere model's range
    (where no air is left to slow it), its ballistic apogee in vacuum, inf if it escapes."""
    model, body, env = fall.model, fall.body, fall.env
    z, w = model.altitude(t_final, y_final), model.vertical_speed(t_final, y_final, body, env)
    above = (w > 0) & (z > env.atmosphere.z_max)
    ballistic = env.gravity.ballistic_apogee(z, jnp.where(above, w, 0.0))
    return jnp.where(above, ballistic, jnp.maximum(initial.altitude, z))
