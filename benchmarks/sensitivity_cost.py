"""Cost of `debrisjax.sensitivity` Jacobians relative to one forward solve.

The built-in default example (10 km release, ~73 s fall, tsit5, rtol = atol = 1e-8), its
6 impact metrics (impact_range, impact_time, impact_speed, impact_flight_path_angle, apogee,
turns) with respect to all 20 parameters, and two smaller cases (20 parameters x 1 metric,
2 parameters x 6 metrics). Forward mode (jax.jacfwd, diffrax.ForwardMode) and reverse mode
(jax.jacrev, RecursiveCheckpointAdjoint), for 1 and N fragments (CD0 and alpha0 varied),
vmapped: the programs of `debrisjax.sensitivity` itself. Times: compile, then the best of
`--repeats` runs (10 times as many for one fragment); the forward solve is the same program
without derivatives.
Usage: python benchmarks/sensitivity_cost.py [--quick] [--repeats R]
"""

import argparse

import numpy as np
from _machine import machine_info, timed, write_result

import debrisjax as dj  # noqa: F401, I001  (enables float64 before jax is used)
from debrisjax.io import load_scenario
from debrisjax.scenario import parameters
from debrisjax.sensitivity._functions import compiled, free_keys, point_values

METRICS = (
    "impact_range",
    "impact_time",
    "impact_speed",
    "impact_flight_path_angle",
    "apogee",
    "turns",
)
CASES = [(20, 6), (20, 1), (2, 6)]
"""(parameters, metrics): all 20 parameters or body.mass and body.aero.CD0; the 6 metrics or
impact_range alone."""


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="N = 100 instead of 1000")
    parser.add_argument("--repeats", type=int, default=3, help="timed runs (best is kept)")
    args = parser.parse_args()
    info = machine_info()
    print(info)
    scenario = load_scenario()
    everything = tuple(parameters(scenario))
    rows = []
    for n in [1, 100] if args.quick else [1, 1000]:
        values = {
            "body.aero.CD0": np.linspace(0.3, 0.5, n),
            "initial.angle_of_attack": np.radians(np.linspace(0.0, 20.0, n)),
        }
        for n_params, n_metrics in CASES:
            names = everything if n_params == len(everything) else ("body.mass", "body.aero.CD0")
            metrics = METRICS[:n_metrics]
            inputs = names + tuple(key for key in values if key not in names)
            free = free_keys(scenario, names, tuple(values))
            points = point_values(scenario, inputs, values)
            times = np.zeros(0)
            solve = compiled(scenario, inputs, names, free, metrics, "value")
            repeats = args.repeats * (10 if n == 1 else 1)  # one fragment: milliseconds
            _, solve_s = timed(solve, (points, np.zeros((n, len(names))), times), repeats)
            for mode in ("forward", "reverse"):
                jac = compiled(scenario, inputs, names, free, metrics, mode)
                compile_s, run_s = timed(jac, (points, np.zeros(len(names)), times), repeats)
                row = dict(
                    n_fragments=n,
                    n_params=len(names),
                    n_metrics=len(metrics),
                    mode=mode,
                    compile_s=compile_s,
                    run_s=run_s,
                    forward_solve_s=solve_s,
                    ratio=run_s / solve_s,
                )
                rows.append(row)
                print(
                    f"N={n:5d} params={len(names):2d} metrics={len(metrics)} {mode:8s} "
                    f"jacobian {run_s:9.4f} s  forward solve {solve_s:9.4f} s  "
                    f"ratio {run_s / solve_s:6.2f}  (compile {compile_s:5.1f} s)",
                    flush=True,
                )
    name = "sensitivity_cost_quick" if args.quick else "sensitivity_cost"
    print("wrote", write_result(name, {"repeats": args.repeats, "rows": rows}))


if __name__ == "__main__":
    main()
