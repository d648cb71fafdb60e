"""Cost of Jacobians of impact metrics relative to one forward solve.

Metrics: impact range, impact time, impact speed. Parameters: the first 2 or all 10 of CD0,
CM_alpha, CL_alpha, CW, CMq, mass, inertia, release speed, flight-path angle, angle of attack.
Forward mode (jax.jacfwd, diffrax.ForwardMode) and reverse mode (jax.jacrev,
RecursiveCheckpointAdjoint), for 1 and N fragments (vmapped), against scipy central finite
differences (DOP853, 2 solves per parameter). The non-stiff case of throughput.py.
For each N it also measures the pieces a Jacobian cannot do without: the right-hand side per
lane alone (f, f with 10 tangents, f with 3 cotangents) and diffrax's Tsit5 loop carrying 60
more floats per lane, as many as the 10 tangents.
Usage: python benchmarks/gradients.py [--quick]
"""

import argparse
import time

import diffrax
import jax
import jax.numpy as jnp
import numpy as np
import optimistix as optx
from _machine import machine_info, timed, write_result
from _scipy_model import impact as scipy_impact
from throughput import ATOL, CASES, RTOL, samples

import debrisjax as dj  # noqa: I001  (enables float64 before jax is used)
from debrisjax._environment import Environment
from debrisjax._simulate import DEFAULT_ROOT_FINDER
from debrisjax.dynamics import PlanarModel

CASE = CASES["nonstiff"]
REPEATS = 5  # timed runs, the best kept: single runs of these 6-400 ms calls varied by 2x
NAMES = [
    "CD0",
    "CM_alpha",
    "CL_alpha",
    "CW",
    "CMq",
    "mass",
    "inertia",
    "speed",
    "flight_path_angle",
    "angle_of_attack",
]
NOMINAL = np.array(
    [
        CASE["cd0"],
        CASE["cm_alpha"],
        CASE["cl_alpha"],
        CASE["cw"],
        CASE["cmq"],
        CASE["mass"],
        CASE["inertia"],
        CASE["speed"],
        0.3,
        0.5,
    ]
)

ENVIRONMENT = Environment(dj.USSA76(), dj.ConstantWind(0.0))
"""That of `dj.simulate`'s defaults, for the right-hand-side and loop probes."""


def case(params, rate, n_params):
    """(body, initial conditions) of one fall; `params` holds the first `n_params` of NAMES."""
    p = jnp.concatenate([params, jnp.asarray(NOMINAL[n_params:])])
    aero = dj.FullCircleAero(p[0], p[2], p[3], p[1], p[4])
    body = dj.Body(
        p[5],
        CASE["length"],
        float(np.sqrt(CASE["area"] / np.pi)),
        aero,
        reference_area=CASE["area"],
        inertia=p[6],
    )
    return body, dj.InitialConditions(0.0, CASE["altitude"], p[7], p[8], p[9], rate)


def metrics(params, rate, adjoint, n_params):
    """(range, time, speed) of one fall; `params` holds the first `n_params` of NAMES."""
    body, initial = case(params, rate, n_params)
    impact = dj.simulate(
        body,
        initial,
        stepsize_controller=diffrax.PIDController(rtol=RTOL, atol=ATOL),
        adjoint=adjoint,
    ).impact
    return jnp.stack([impact.x, impact.time, impact.speed])


def right_hand_side_ns(params, rates, repeats=2000):
    """ns per lane of the planar equations of motion on the batch's release states: f alone,
    f with its 10 parameter tangents (`jax.linearize`, as forward mode evaluates it) and f with
    3 cotangents (`jax.vjp`, as reverse mode does), each in a compiled loop of `repeats`
    evaluations."""
    model, env = PlanarModel(), ENVIRONMENT

    def f(y, p, rate):
        return model.vector_field(0.0, y, case(p, rate, len(NAMES))[0], env)

    def tangents(y, p, rate):
        out, linear = jax.linearize(lambda y, p: f(y, p, rate), y, p)
        directions = jax.tree_util.tree_map(lambda leaf: jnp.full(10, 0.1) * leaf, y)
        return out, jax.vmap(linear)(directions, jnp.eye(10))

    def cotangents(y, p, rate):
        out, pullback = jax.vjp(lambda y, p: f(y, p, rate), y, p)
        return out, jax.vmap(pullback)(jax.tree_util.tree_map(lambda x: jnp.arange(3.0) * x, out))

    states = jax.vmap(lambda p, r: model.initial_state(*case(p, r, len(NAMES)), env))(params, rates)
    costs = {}
    for name, function in (("f", f), ("f+10 jvp", tangents), ("f+3 vjp", cotangents)):

        def loop(y0, p, r, function=function):
            def body(i, total):  # each evaluation depends on the last: nothing is hoisted
                y = jax.tree_util.tree_map(lambda x: x * (1.0 + 1e-9 * i) + 1e-12 * total, y0)
                out = jax.vmap(function)(y, p, r)
                return total + 1e-30 * sum(jnp.sum(x) for x in jax.tree_util.tree_leaves(out))

            return jax.lax.fori_loop(0, repeats, body, 0.0)

        run_s = timed(jax.jit(loop), (states, params, rates), REPEATS)[1]
        costs[name] = 1e9 * run_s / repeats / params.shape[0]
    return costs


def carried_floats_ratio(params, rates, extra=60):
    """Time of diffrax's Tsit5 loop carrying `extra` more floats per lane (as many as 10
    tangents of the 6-float state) with a trivial right-hand side (z' = -1e-3 z), over the time
    without them: one descent to the ground event with simulate's controller, tolerances and
    root finder, the step size controlled by the 6 physical floats alone (the same steps)."""
    model, env = PlanarModel(), ENVIRONMENT

    def fall(p, rate, width):
        body, initial = case(p, rate, len(NAMES))
        state = model.initial_state(body, initial, env)
        if width:  # the physical floats, then `width` more
            y0, physical = (state, jnp.full(width, p[0])), lambda y: y[0]

            def field(t, y, args):
                return model.vector_field(t, y[0], body, env), -1e-3 * y[1]
        else:
            y0, physical = state, lambda y: y

            def field(t, y, args):
                return model.vector_field(t, y, body, env)

        solution = diffrax.diffeqsolve(
            diffrax.ODETerm(field),
            diffrax.Tsit5(),
            0.0,
            3600.0,
            None,
            y0,
            stepsize_controller=diffrax.PIDController(
                rtol=RTOL, atol=ATOL, norm=lambda error: optx.rms_norm(physical(error))
            ),
            event=diffrax.Event(lambda t, y, args, **kw: physical(y).z, DEFAULT_ROOT_FINDER),
            saveat=diffrax.SaveAt(t1=True),
            max_steps=65536,
            throw=False,
        )
        return jax.tree_util.tree_map(lambda leaf: leaf[-1], solution.ys)  # all: none is dead

    times = [
        timed(jax.jit(jax.vmap(lambda p, r, w=width: fall(p, r, w))), (params, rates), REPEATS)[1]
        for width in (0, extra)
    ]
    return times[1] / times[0]


def tangent_floor(n, solve_s, costs, steps):
    """Lower bounds, in forward solves, from the right-hand sides alone: the solve itself plus
    6 new stages per Tsit5 step (FSAL) x `steps` (the batch's most steps: the vmapped loop runs
    at least that many) x n lanes, each costing the extra of f with 10 tangents (forward mode)
    or the whole of f with 3 cotangents (reverse mode's backward pass)."""
    evaluations = 6 * steps * n * 1e-9
    return dict(
        forward=1.0 + evaluations * (costs["f+10 jvp"] - costs["f"]) / solve_s,
        reverse=1.0 + evaluations * costs["f+3 vjp"] / solve_s,
    )


def scipy_fd_seconds(rate, n_params, step=1e-6):
    def run(p):
        v, g, a = p[7], p[8], p[9]
        body = (p[5], CASE["length"], CASE["area"], p[6], p[0], p[2], p[3], p[1], p[4])
        y0 = [0.0, CASE["altitude"], v * np.cos(g), v * np.sin(g), g + a, rate]
        return scipy_impact(y0, body, "DOP853", RTOL, ATOL)

    start = time.perf_counter()
    for i in range(n_params):
        for sign in (1, -1):
            p = NOMINAL.copy()
            p[i] += sign * step * max(1.0, abs(p[i]))
            run(p)
    return time.perf_counter() - start


def steps_of(params, rate):
    """Solver steps of one fall (all segments)."""
    body, initial = case(params, rate, len(NAMES))
    return dj.simulate(
        body, initial, stepsize_controller=diffrax.PIDController(rtol=RTOL, atol=ATOL)
    ).impact.num_steps


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    print(machine_info())
    rows = []
    sizes = [1, 16, 100] if args.quick else [1, 16, 100, 1000]
    forward = diffrax.ForwardMode()
    reverse = diffrax.RecursiveCheckpointAdjoint()
    for n in sizes:
        rates = jnp.asarray(samples(CASE, n)[2])
        # One forward solve per size, timed before and after the Jacobians (best of both):
        # single timings of the same program varied by 30 % on this machine.
        params = jnp.tile(jnp.asarray(NOMINAL), (n, 1))
        solve = jax.jit(jax.vmap(lambda p, r: metrics(p, r, reverse, len(NAMES))))
        solve_s = [timed(solve, (params, rates), REPEATS)[1]]
        size_rows = []
        for n_params in (2, 10):
            params = jnp.tile(jnp.asarray(NOMINAL[:n_params]), (n, 1))
            jac_fwd = jax.vmap(jax.jacfwd(lambda p, r: metrics(p, r, forward, n_params)))  # noqa: B023
            jac_rev = jax.vmap(jax.jacrev(lambda p, r: metrics(p, r, reverse, n_params)))  # noqa: B023
            for mode, function in (("forward", jac_fwd), ("reverse", jac_rev)):
                compile_s, run_s = timed(jax.jit(function), (params, rates), REPEATS)
                size_rows.append(
                    dict(n=n, n_params=n_params, mode=mode, compile_s=compile_s, run_s=run_s)
                )
            fd_s = scipy_fd_seconds(float(rates[0]), n_params)
            print(f"        scipy DOP853 central differences, one fragment: {fd_s:.3f} s")
            rows.append(dict(n=1, n_params=n_params, mode="scipy central FD", run_s=fd_s))
        params = jnp.tile(jnp.asarray(NOMINAL), (n, 1))
        solve_s.append(timed(solve, (params, rates), REPEATS)[1])
        steps = int(jnp.max(jax.jit(jax.vmap(steps_of))(params, rates)))
        costs = right_hand_side_ns(params, rates)
        floor = tangent_floor(n, min(solve_s), costs, steps)
        carried = carried_floats_ratio(params, rates)
        print(
            f"N={n:5d} right-hand side per lane: "
            + ", ".join(f"{k} {v:.0f} ns" for k, v in costs.items())
            + f"; most steps {steps}; 10-parameter Jacobian >= {floor['forward']:.2f} solves"
            f" (forward), >= {floor['reverse']:.2f} (reverse) from these alone; 60 more floats"
            f" carried through diffrax's Tsit5 loop (trivial right-hand side): {carried:.2f}x"
            " the solve's time"
        )
        rows.append(
            dict(
                n=n,
                rhs_ns_per_lane=costs,
                most_steps=steps,
                floor_solves=floor,
                carry_60_floats_ratio=carried,
            )
        )
        for row in size_rows:
            row.update(forward_solve_s=min(solve_s), ratio=row["run_s"] / min(solve_s))
            print(
                f"N={n:5d} params={row['n_params']:2d} {row['mode']:8s} jacobian"
                f" {row['run_s']:8.3f} s ({1e3 * row['run_s'] / n:6.2f} ms per fragment)"
                f"  forward solve {min(solve_s):8.4f} s (of {solve_s[0]:.4f}, {solve_s[1]:.4f})"
                f"  ratio {row['ratio']:5.2f}  (compile {row['compile_s']:.1f} s)"
            )
        rows += size_rows
    print("wrote", write_result("gradients_quick" if args.quick else "gradients", {"rows": rows}))


if __name__ == "__main__":
    main()
