"""Cost of Jacobians of impact metrics relative to one forward solve.

Metrics: impact range, impact time, impact speed. Parameters: the first 2 or all 10 of CD0,
CM_alpha, CL_alpha, CW, CMq, mass, inertia, release speed, flight-path angle, angle of attack.
Forward mode (jax.jacfwd, diffrax.ForwardMode) and reverse mode (jax.jacrev,
RecursiveCheckpointAdjoint), for 1 and N fragments (vmapped), against scipy central finite
differences (DOP853, 2 solves per parameter). The non-stiff case of throughput.py.
Usage: python benchmarks/gradients.py [--quick]
"""

import argparse
import time

import diffrax
import jax
import jax.numpy as jnp
import numpy as np
from _machine import machine_info, timed, write_result
from _scipy_model import impact as scipy_impact
from throughput import ATOL, CASES, RTOL, samples

import debrisjax as dj  # noqa: I001  (enables float64 before jax is used)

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


def metrics(params, rate, adjoint, n_params):
    """(range, time, speed) of one fall; `params` holds the first `n_params` of NAMES."""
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
    initial = dj.InitialConditions(0.0, CASE["altitude"], p[7], p[8], p[9], rate)
    impact = dj.simulate(body, initial, rtol=RTOL, atol=ATOL, adjoint=adjoint).impact
    return jnp.stack([impact.x, impact.time, impact.speed])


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
