"""6-DOF throughput next to the planar model's: fragments per second, jit(vmap) on the CPU.

The same tumbling finned body (m = 40 kg, l = 1.5 m, r = 0.15 m, full-circle aerodynamics
CD0 = 0.5, CL_alpha = 2, CW = 1.2, CM_alpha = -0.8, CMq = -3) released at 3 km with a random
speed (30-90 m/s), flight-path angle (-60 to 30 deg), angle of attack (0-360 deg) and pitch
rate (-3 to 3 rad/s), to ground impact, rtol 1e-6, atol 1e-9, Tsit5:

- `planar`: `debrisjax.simulate` (the exact planar model, USSA76, no wind);
- `sixdof flat`: `simulate_sixdof` of the same falls over a flat non-rotating Earth
  (`AxisymmetricAero`, roll inertia 0.3 I): the planar physics in the 6-DOF model;
- `sixdof wgs84`: over the rotating WGS-84 Earth with J2 at 28.5 N, with a random heading,
  roll angle and 3-axis rates (-3 to 3 rad/s each), i.e. a 3-D tumble.

Compile time (lower + compile for N fragments) and run time (best of two runs) are printed
separately. Also: the wall time of the eight NASA check cases (`debrisjax.checkcases`, rtol
1e-12, first case with compilation). Usage: python benchmarks/sixdof.py [--n N]
"""

import argparse
import time

import diffrax
import jax
import jax.numpy as jnp
import numpy as np
from _machine import machine_info, timed, write_result

import debrisjax as dj  # noqa: I001  (enables float64 before jax is used)
from debrisjax import checkcases
from debrisjax.sixdof import (
    AxisymmetricAero,
    FlatEarth,
    RigidBody,
    SixDofEnvironment,
    SixDofInitial,
    simulate_sixdof,
)

AERO = dj.FullCircleAero(CD0=0.5, CL_alpha=2.0, CW=1.2, CM_alpha=-0.8, CMq=-3.0)
BODY = dj.Body(mass=40.0, length=1.5, radius=0.15, aero=AERO)
RIGID = RigidBody(
    BODY.mass,
    (0.3 * BODY.inertia, BODY.inertia, BODY.inertia),
    AxisymmetricAero(AERO),
    reference_area=BODY.reference_area,
    span=BODY.length,
    chord=BODY.length,
)
TOLERANCES = dict(rtol=1e-6, atol=1e-9)


def draws(n, seed):
    rng = np.random.default_rng(seed)
    return {
        "speed": rng.uniform(30, 90, n),
        "gamma": np.radians(rng.uniform(-60, 30, n)),
        "alpha": np.radians(rng.uniform(0, 360, n)),
        "q": rng.uniform(-3, 3, n),
        "heading": np.radians(rng.uniform(0, 360, n)),
        "roll": np.radians(rng.uniform(-180, 180, n)),
        "p": rng.uniform(-3, 3, n),
        "r": rng.uniform(-3, 3, n),
    }


def planar(d):
    initial = dj.InitialConditions(
        altitude=3000.0,
        speed=d["speed"],
        flight_path_angle=d["gamma"],
        angle_of_attack=d["alpha"],
        pitch_rate=d["q"],
    )
    controller = diffrax.PIDController(**TOLERANCES)
    return dj.simulate(BODY, initial, stepsize_controller=controller).impact


def _velocity(d, heading):
    horizontal = d["speed"] * jnp.cos(d["gamma"])
    return jnp.stack(
        [
            horizontal * jnp.cos(heading),
            horizontal * jnp.sin(heading),
            -d["speed"] * jnp.sin(d["gamma"]),
        ]
    )


def sixdof_flat(d):
    initial = SixDofInitial(
        0.0,
        0.0,
        3000.0,
        _velocity(d, 0.0),
        jnp.stack([0.0, d["gamma"] + d["alpha"], 0.0]),
        jnp.stack([0.0, d["q"], 0.0]),
    )
    return simulate_sixdof(
        RIGID, initial, SixDofEnvironment(earth=FlatEarth()), **TOLERANCES
    ).impact


def sixdof_wgs84(d):
    initial = SixDofInitial(
        np.radians(28.5),
        np.radians(-80.6),
        3000.0,
        _velocity(d, d["heading"]),
        jnp.stack([d["heading"], d["gamma"] + d["alpha"], d["roll"]]),
        jnp.stack([d["p"], d["q"], d["r"]]),
        heading=d["heading"],
    )
    return simulate_sixdof(RIGID, initial, SixDofEnvironment(), **TOLERANCES).impact


def measure(name, function, n):
    batched = jax.jit(jax.vmap(function))
    sample = {key: jnp.asarray(value) for key, value in draws(n, 1).items()}
    compile_s, run_s = timed(batched, (sample,), repeats=2)
    impact = batched(sample)
    ok = int(np.sum(np.asarray(impact.status) == 0))
    row = {
        "compile_s": compile_s,
        "run_s": run_s,
        "falls_per_s": n / run_s,
        "impacts": ok,
        "mean_steps": float(np.mean(np.asarray(impact.num_steps))),
        "mean_fall_time_s": float(np.mean(np.asarray(impact.time))),
    }
    print(
        f"{name:14s} N={n}: compile {compile_s:6.1f} s, run {run_s:6.2f} s (best of 2), "
        f"{row['falls_per_s']:8.0f} falls/s, {ok}/{n} impacts, {row['mean_steps']:.0f} steps/fall"
    )
    return row


def check_case_times():
    times = {}
    for number, case in checkcases.CASES.items():
        start = time.perf_counter()
        checkcases.run_case(case)
        times[f"{number:02d}"] = time.perf_counter() - start
    print("check cases [s]:", {k: round(v, 2) for k, v in times.items()})
    return times


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=2000, help="fragments per batch")
    args = parser.parse_args()
    info = machine_info()
    print(info)
    result = {
        "n": args.n,
        "tolerances": TOLERANCES,
        "planar": measure("planar", planar, args.n),
        "sixdof_flat": measure("sixdof flat", sixdof_flat, args.n),
        "sixdof_wgs84": measure("sixdof wgs84", sixdof_wgs84, args.n),
        "checkcases_s": check_case_times(),
    }
    print("wrote", write_result("sixdof", result))


if __name__ == "__main__":
    main()
