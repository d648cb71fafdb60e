"""Trajectories per second: debrisjax (jit + vmap) against a scipy solve_ivp loop, at equal
accuracy, on the same tumbling case.

Case "nonstiff": planar model, USSA76, full-circle aerodynamics, m = 100 kg, S = 0.2 m^2,
l = 2 m, I = 50 kg m^2, released at 10 km and 300 m/s with a random flight-path angle,
angle of attack (0-360 deg) and pitch rate, to ground impact, rtol 1e-6, atol 1e-9.
Case "stiff": a light, strongly pitch-damped fragment (m = 0.5 kg, l = 0.3 m, C_Mq = -200:
pitch-damping eigenvalue ~ -300 1/s near terminal speed), where implicit solvers matter.

The impact-range error of every method is measured against a tight reference (debrisjax
Dopri8 at rtol = atol = 1e-12 on the same samples). Compile time and run time are printed
separately. Usage: python benchmarks/throughput.py [--quick]
"""

import argparse
import time

import jax
import jax.numpy as jnp
import numpy as np
from _machine import machine_info, write_result
from _scipy_model import impact as scipy_impact

import debrisjax as dj  # noqa: I001  (enables float64 before jax is used)

CASES = {
    "nonstiff": dict(
        mass=100.0,
        length=2.0,
        area=0.2,
        inertia=50.0,
        cd0=0.5,
        cl_alpha=2.0,
        cw=10.0,
        cm_alpha=-0.5,
        cmq=-20.0,
        speed=300.0,
        altitude=10e3,
        pitch_rate=1.0,
    ),
    "stiff": dict(
        mass=0.5,
        length=0.3,
        area=np.pi * 0.05**2,
        inertia=0.0041,
        cd0=0.8,
        cl_alpha=1.0,
        cw=1.5,
        cm_alpha=-0.3,
        cmq=-200.0,
        speed=50.0,
        altitude=3e3,
        pitch_rate=5.0,
    ),
}
RTOL, ATOL = 1e-6, 1e-9


def samples(case, n, seed=0):
    """Random release states (flight-path angle, angle of attack, pitch rate), shape (n,) each."""
    rng = np.random.default_rng(seed)
    gamma = rng.uniform(-0.5, 0.8, n)
    alpha = rng.uniform(0.0, 2 * np.pi, n)
    rate = rng.uniform(-case["pitch_rate"], case["pitch_rate"], n)
    return gamma, alpha, rate


def body_of(case):
    aero = dj.FullCircleAero(
        case["cd0"], case["cl_alpha"], case["cw"], case["cm_alpha"], case["cmq"]
    )
    return dj.Body(
        case["mass"],
        case["length"],
        float(np.sqrt(case["area"] / np.pi)),
        aero,
        reference_area=case["area"],
        inertia=case["inertia"],
    )


def debrisjax_solver(case, solver, rtol, atol):
    """A jitted function (gamma, alpha, rate) batch -> (impact x, status, solver steps)."""
    body = body_of(case)

    def one(gamma, alpha, rate):
        initial = dj.InitialConditions(0.0, case["altitude"], case["speed"], gamma, alpha, rate)
        impact = dj.simulate(
            body, initial, solver=solver, rtol=rtol, atol=atol, max_steps=200_000
        ).impact
        return impact.x, impact.status, impact.num_steps

    return jax.jit(jax.vmap(one))


def time_debrisjax(case, solver, gamma, alpha, rate, rtol=RTOL, atol=ATOL):
    args = tuple(jnp.asarray(a) for a in (gamma, alpha, rate))
    start = time.perf_counter()
    compiled = debrisjax_solver(case, solver, rtol, atol).lower(*args).compile()
    compile_s = time.perf_counter() - start
    start = time.perf_counter()
    x, status, steps = jax.block_until_ready(compiled(*args))
    run_s = time.perf_counter() - start
    return compile_s, run_s, np.asarray(x), np.asarray(status), float(np.mean(steps))


def time_scipy(case, method, gamma, alpha, rate):
    body = (
        case["mass"],
        case["length"],
        case["area"],
        case["inertia"],
        case["cd0"],
        case["cl_alpha"],
        case["cw"],
        case["cm_alpha"],
        case["cmq"],
    )
    xs, steps = [], 0
    start = time.perf_counter()
    for g, a, q in zip(gamma, alpha, rate, strict=True):
        v = case["speed"]
        y0 = [0.0, case["altitude"], v * np.cos(g), v * np.sin(g), g + a, q]
        _, x, n = scipy_impact(y0, body, method, RTOL, ATOL)
        xs.append(x)
        steps += n
    return time.perf_counter() - start, np.asarray(xs), steps / len(gamma)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small N, a few minutes")
    args = parser.parse_args()
    info = machine_info()
    print(info)
    sizes = [1, 100, 1000] if args.quick else [1, 100, 1000, 10000]
    scipy_n = {
        "DOP853": 20 if args.quick else 200,
        "LSODA": 20 if args.quick else 200,
        "Radau": 5 if args.quick else 50,
        "BDF": 5 if args.quick else 50,
    }
    jax_solvers = {
        "nonstiff": ["tsit5", "dopri8", "kvaerno5"],
        "stiff": ["tsit5", "kvaerno5", "ros23"],
    }
    results = []
    for case_name, case in CASES.items():
        n_max = max(sizes)
        gamma, alpha, rate = samples(case, n_max)
        reference = time_debrisjax(case, "dopri8", gamma, alpha, rate, 1e-12, 1e-12)[2]
        print(f"\n== {case_name}: reference impact range {np.mean(reference):.1f} m (mean)")
        print(
            f"{'method':22s} {'N':>6s} {'compile s':>10s} {'run s':>9s} {'traj/s':>10s}"
            f" {'max |dx| m':>11s} {'steps':>7s}"
        )
        for method, n in scipy_n.items():
            run_s, x, steps = time_scipy(case, method, gamma[:n], alpha[:n], rate[:n])
            error = float(np.nanmax(np.abs(x - reference[:n])))
            row = dict(
                case=case_name,
                method=f"scipy {method}",
                n=n,
                compile_s=0.0,
                run_s=run_s,
                per_s=n / run_s,
                max_range_error_m=error,
                mean_steps=steps,
            )
            results.append(row)
            print(
                f"{row['method']:22s} {n:6d} {0.0:10.2f} {run_s:9.3f} {n / run_s:10.1f}"
                f" {error:11.2e} {steps:7.0f}"
            )
        for solver in jax_solvers[case_name]:
            for n in sizes:
                compile_s, run_s, x, status, steps = time_debrisjax(
                    case, solver, gamma[:n], alpha[:n], rate[:n]
                )
                error = float(np.nanmax(np.abs(x - reference[:n])))
                row = dict(
                    case=case_name,
                    method=f"debrisjax {solver}",
                    n=n,
                    compile_s=compile_s,
                    run_s=run_s,
                    per_s=n / run_s,
                    max_range_error_m=error,
                    mean_steps=steps,
                    failures=int(np.sum(status != 0)),
                )
                results.append(row)
                print(
                    f"{row['method']:22s} {n:6d} {compile_s:10.2f} {run_s:9.3f}"
                    f" {n / run_s:10.1f} {error:11.2e} {steps:7.0f}"
                )
    print(
        "wrote",
        write_result(
            "throughput_quick" if args.quick else "throughput",
            {"rtol": RTOL, "atol": ATOL, "results": results},
        ),
    )


if __name__ == "__main__":
    main()
