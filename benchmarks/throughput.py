"""Trajectories per second: debrisjax (jit + vmap) against a scipy solve_ivp loop and a compiled
scalar reference, at equal accuracy, on the same tumbling case.

Case "nonstiff": planar model, USSA76, full-circle aerodynamics, m = 100 kg, S = 0.2 m^2,
l = 2 m, I = 50 kg m^2, released at 10 km and 300 m/s with a random flight-path angle,
angle of attack (0-360 deg) and pitch rate, to ground impact, rtol 1e-6, atol 1e-9.
Case "stiff": a light, strongly pitch-damped fragment (m = 0.5 kg, l = 0.3 m, C_Mq = -200:
pitch-damping eigenvalue ~ -300 1/s near terminal speed), where implicit solvers matter.

Sections per case: scipy loops (DOP853, LSODA, Radau, BDF); the compiled C reference
(benchmarks/reference/planar_dopri5.c, Dopri5 with diffrax's step control, built with gcc -O2
now) on 1 and on `--devices` processes (best of 3); every debrisjax solver as one jit(vmap)
over N; then the case's best solver in these layouts:

- `vmap`: one jit(vmap) over all N fragments (compiled for that N);
- `blocks L`: one program for L fragments, run block after block (padded with copies of a real
  sample): one compilation serves every N (fixed padded batch size);
- `lax.map L`: one program, `jax.lax.map(batch_size=L)` over the vmapped solve;
- `pmap D x lax.map L`: the batch split over D host devices (`jax.pmap`), each running
  lax.map blocks; `device blocks L x D`: the `blocks L` program compiled for each of D host
  devices, blocks dealt round-robin and dispatched asynchronously;
- `sorted`: fragments ordered by `debrisjax.montecarlo.expected_flight_time` first, so a
  vmapped block does not wait on one slow member (the time includes the sort);
- `PI 0.3/0.4` (experiment): `debrisjax.simulate` with
  `stepsize_controller=diffrax.PIDController(rtol, atol, pcoeff=0.3, icoeff=0.4)` instead of
  the default integral controller;
- `ChunkSolver L`: `debrisjax.montecarlo.ChunkSolver`, the Monte Carlo path's solve (its
  warm-up runs one block on every device, so each device's compilation is left out);
- `rtol R atol A`: the sorted device blocks at other tolerances, for the speed at equal
  accuracy (non-stiff 5e-6 and 1e-5; stiff 5e-8, tighter than Radau's error, and 1e-5).

The impact-range error of every method is measured against a tight reference (debrisjax Dopri8
at rtol = atol = 1e-12 on the same samples), over all its samples and over the first samples,
those every scipy method ran ("common"; the JSON also has the maximum over the first n, for
the n of each scipy method). Compile time and run time are printed separately;
`cpu s` is the CPU time of the process (all threads) or of the C processes, and `load` the
1-minute load average after the row (other work on the machine slows wall times).

Usage: python benchmarks/throughput.py [--quick] [--devices D] [--cases nonstiff,stiff]
`--devices` (default: every CPU core) sets XLA_FLAGS=--xla_force_host_platform_device_count
before jax is imported.
"""

import os
import sys


def _host_devices(argv: list[str]) -> int:
    """The value of `--devices` in `argv`, default the number of CPU cores."""
    for i, arg in enumerate(argv):
        if arg.startswith("--devices="):
            return int(arg.split("=", 1)[1])
        if arg == "--devices" and i + 1 < len(argv):
            return int(argv[i + 1])
    return os.cpu_count() or 1


if __name__ == "__main__" and "xla_force_host_platform_device_count" not in os.environ.get(
    "XLA_FLAGS", ""
):
    # XLA reads its flags once, when jax creates its CPU client: set them before importing jax.
    os.environ["XLA_FLAGS"] = (
        os.environ.get("XLA_FLAGS", "")
        + f" --xla_force_host_platform_device_count={_host_devices(sys.argv[1:])}"
    ).strip()

import argparse  # noqa: E402
import time  # noqa: E402

import diffrax  # noqa: E402
import jax  # noqa: E402
import numpy as np  # noqa: E402
from _machine import machine_info, write_result  # noqa: E402
from _scipy_model import impact as scipy_impact  # noqa: E402
from reference import compiled as reference  # noqa: E402

import debrisjax as dj  # noqa: E402, I001  (enables float64 before jax is used)
from debrisjax.io import scenario_from_dict  # noqa: E402
from debrisjax.montecarlo import ChunkSolver, expected_flight_time  # noqa: E402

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
MAX_STEPS = 200_000
NAMES = ("initial.flight_path_angle", "initial.angle_of_attack", "initial.pitch_rate")
"""The dispersed parameters, as config key paths (for ChunkSolver and the flight-time sort)."""
STIFF_CANDIDATES = ("ros23", "rodas5p", "kvaerno5")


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


def scenario_of(case, solver, rtol=RTOL, atol=ATOL):
    """The case as a config `Scenario` (for ChunkSolver and `expected_flight_time`)."""
    return scenario_from_dict(
        {
            "name": "throughput benchmark",
            "body": {
                "mass": case["mass"],
                "length": case["length"],
                "radius": float(np.sqrt(case["area"] / np.pi)),
                "reference_area": case["area"],
                "inertia": case["inertia"],
                "aero": {
                    "model": "full_circle",
                    "CD0": case["cd0"],
                    "CL_alpha": case["cl_alpha"],
                    "CW": case["cw"],
                    "CM_alpha": case["cm_alpha"],
                    "CMq": case["cmq"],
                },
            },
            "initial": {
                "altitude": case["altitude"],
                "speed": case["speed"],
                "flight_path_angle": 0.0,
                "angle_of_attack": 0.0,
            },
            "atmosphere": {"model": "ussa76"},
            "simulation": {
                "solver": solver,
                "rtol": rtol,
                "atol": atol,
                "max_time": 3600.0,
                "max_steps": MAX_STEPS,
            },
        }
    )


def fall(case, solver, controller):
    """One fall (gamma, alpha, rate) -> (impact x [m], status, solver steps) under the
    step-size `controller`; vmap it."""
    body = body_of(case)

    def one(gamma, alpha, rate):
        initial = dj.InitialConditions(0.0, case["altitude"], case["speed"], gamma, alpha, rate)
        impact = dj.simulate(
            body, initial, solver=solver, stepsize_controller=controller, max_steps=MAX_STEPS
        ).impact
        return impact.x, impact.status, impact.num_steps

    return one


class _Clock:
    """Wall and process CPU time of a `with` block."""

    def __enter__(self):
        self.wall, self.cpu = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc):
        self.wall = time.perf_counter() - self.wall
        self.cpu = time.process_time() - self.cpu


def _pad(arrays, size):
    """Each array padded to `size` with copies of its last element."""
    return tuple(np.concatenate([a, np.repeat(a[-1:], size - len(a))]) for a in arrays)


def _numpy(outputs, n):
    return tuple(np.asarray(o).reshape(-1)[:n] for o in outputs)


def compile_layout(one, layout, n, lanes, devices):
    """(compile seconds, run(gamma, alpha, rate) -> (x, status, steps) NumPy arrays of length
    n) for one of the layouts of the module docstring."""
    with _Clock() as clock:
        run = _build_layout(one, layout, n, lanes, devices)
    return clock.wall, run


def _build_layout(one, layout, n, lanes, devices):
    vmapped = jax.vmap(one)
    spec = jax.ShapeDtypeStruct
    if layout == "vmap":
        compiled = jax.jit(vmapped).lower(*[spec((n,), float)] * 3).compile()
        return lambda *xs: _numpy(compiled(*xs), n)
    if layout == "lax.map":
        size = -(-n // lanes) * lanes
        mapped = jax.jit(lambda *xs: jax.lax.map(lambda x: one(*x), xs, batch_size=lanes))
        compiled = mapped.lower(*[spec((size,), float)] * 3).compile()
        return lambda *xs: _numpy(compiled(*_pad(xs, size)), n)
    if layout == "pmap":
        count = len(devices)
        size = -(-n // (count * lanes)) * count * lanes

        def per_device(*xs):
            return jax.lax.map(lambda x: one(*x), xs, batch_size=lanes)

        mapped = jax.pmap(per_device, devices=devices)
        shape = spec((count, size // count), float)
        compiled = mapped.lower(shape, shape, shape).compile()

        def run_pmap(*xs):
            # sample i -> device i % count: each device gets every count-th (sorted) sample
            dealt = [x.reshape(-1, count).T for x in _pad(xs, size)]
            out = compiled(*dealt)
            return tuple(np.asarray(o).T.reshape(-1)[:n] for o in out)

        return run_pmap
    if layout == "blocks":
        programs = []
        for device in devices:
            shape = spec((lanes,), float, sharding=jax.sharding.SingleDeviceSharding(device))
            programs.append((device, jax.jit(vmapped).lower(shape, shape, shape).compile()))

        def run_blocks(*xs):
            size = -(-n // lanes) * lanes
            padded = _pad(xs, size)
            pending = []
            for k, start in enumerate(range(0, size, lanes)):
                device, program = programs[k % len(programs)]
                block = jax.device_put([x[start : start + lanes] for x in padded], device)
                pending.append(program(*block))  # asynchronous: the devices run concurrently
            return tuple(np.concatenate([np.asarray(p[i]) for p in pending])[:n] for i in range(3))

        return run_blocks
    raise ValueError(layout)


def measure_layout(
    case, solver, layout, gamma, alpha, rate, *, lanes=0, devices=None, sort=False, **kw
):
    """Compile and time one layout; returns (compile s, run s, cpu s, x, status, steps)."""
    n = len(gamma)
    controller = diffrax.PIDController(
        rtol=kw.get("rtol", RTOL), atol=kw.get("atol", ATOL), **kw.get("coefficients", {})
    )
    one = fall(case, solver, controller)
    compile_s, run = compile_layout(one, layout, n, lanes, devices or jax.devices()[:1])
    scenario = scenario_of(case, solver) if sort else None
    if sort:  # the sort key's own first-call compilation counts as compile time
        with _Clock() as clock:
            expected_flight_time(scenario, dict(zip(NAMES, (gamma, alpha, rate), strict=True)))
        compile_s += clock.wall
    with _Clock() as clock:
        xs = (gamma, alpha, rate)
        if sort:
            key = expected_flight_time(scenario, dict(zip(NAMES, xs, strict=True)))
            order = np.argsort(key, kind="stable")
            xs = tuple(x[order] for x in xs)
        out = run(*xs)
        if sort:
            unsorted = tuple(np.empty_like(o) for o in out)
            for u, o in zip(unsorted, out, strict=True):
                u[order] = o
            out = unsorted
    return compile_s, clock.wall, clock.cpu, *out


def measure_chunk_solver(case, solver, gamma, alpha, rate, lanes, sort=True):
    """`ChunkSolver(scenario, NAMES, lanes)` on the samples (sorted by expected flight time
    first, as the Monte Carlo run does): (compile s, run s, cpu s, x, status, steps)."""
    scenario = scenario_of(case, solver)
    values = dict(zip(NAMES, (gamma, alpha, rate), strict=True))
    with _Clock() as clock:
        chunk_solver = ChunkSolver(scenario, NAMES, lanes)
        warm = lanes * len(chunk_solver.devices)  # one block on every device: each compiles
        chunk_solver({name: np.resize(v, warm) for name, v in values.items()})
        expected_flight_time(scenario, values)
    compile_s = clock.wall
    with _Clock() as clock:
        order = np.arange(len(gamma))
        if sort:
            order = np.argsort(expected_flight_time(scenario, values), kind="stable")
        out = chunk_solver({name: v[order] for name, v in values.items()})
        x, status, steps = (np.empty(len(gamma)) for _ in range(3))
        x[order], status[order], steps[order] = (
            out["impact_x"],
            out["status"],
            out["num_steps"],
        )
    return compile_s, clock.wall, clock.cpu, x, status, steps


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
    with _Clock() as clock:
        for g, a, q in zip(gamma, alpha, rate, strict=True):
            v = case["speed"]
            y0 = [0.0, case["altitude"], v * np.cos(g), v * np.sin(g), g + a, q]
            _, x, n = scipy_impact(y0, body, method, RTOL, ATOL)
            xs.append(x)
            steps += n
    return clock.wall, clock.cpu, np.asarray(xs), steps / len(gamma)


class Table:
    """Rows printed as they come and kept for the JSON file."""

    def __init__(self, case, reference_x, firsts):
        self.case, self.reference, self.rows = case, reference_x, []
        self.firsts, self.common = sorted(set(firsts)), min(firsts)
        print(
            f"{'method':50s} {'N':>6s} {'compile s':>9s} {'run s':>8s} {'cpu s':>8s}"
            f" {'traj/s':>8s} {'max |dx| m':>10s} {'common':>8s} {'steps':>6s} {'load':>5s}"
        )

    def add(self, method, n, compile_s, run_s, cpu_s, x, steps, status=None, **extra):
        error = np.abs(x - self.reference[:n])
        row = dict(
            case=self.case,
            method=method,
            n=n,
            compile_s=compile_s,
            run_s=run_s,
            cpu_s=cpu_s,
            per_s=n / run_s,
            max_range_error_m=float(np.nanmax(error)),
            max_range_error_common_m=float(np.nanmax(error[: self.common])),
            max_range_error_first_m={
                str(k): float(np.nanmax(error[:k])) for k in self.firsts if k <= n
            },
            mean_steps=float(np.mean(steps)),
            load=os.getloadavg()[0],
            **extra,
        )
        if status is not None:
            row["failures"] = int(np.sum(np.asarray(status) != 0))
        self.rows.append(row)
        print(
            f"{method:50s} {n:6d} {compile_s:9.2f} {run_s:8.3f} {cpu_s:8.3f} {n / run_s:8.1f}"
            f" {row['max_range_error_m']:10.2e} {row['max_range_error_common_m']:8.1e}"
            f" {row['mean_steps']:6.0f} {row['load']:5.1f}",
            flush=True,
        )
        return row


def plan(quick: bool, case_name: str) -> dict:
    """Sample counts of each section (quick: under 5 minutes for both cases together)."""
    if case_name == "nonstiff":
        return dict(
            scipy={"DOP853": 20, "LSODA": 20, "Radau": 5, "BDF": 5}
            if quick
            else {"DOP853": 200, "LSODA": 200, "Radau": 50, "BDF": 50},
            solvers=("tsit5", "dopri5", "dopri8", "kvaerno5"),
            solver_sizes=[100] if quick else [1, 100, 1000],
            layout_sizes=[1000] if quick else [1000, 10000],
            reference_n=1000,
            chunk_lanes=(16, 64, 256),
        )
    return dict(
        scipy={"DOP853": 5, "LSODA": 20, "Radau": 5, "BDF": 5}
        if quick
        else {"DOP853": 20, "LSODA": 200, "Radau": 50, "BDF": 50},
        solvers=("tsit5", *[s for s in STIFF_CANDIDATES if s in dj.SOLVERS]),
        solver_sizes=[100] if quick else [1, 100, 1000],
        layout_sizes=[256] if quick else [1000, 2000],
        reference_n=256,
        chunk_lanes=(64,),
    )


def run_case(case_name, quick, devices, program):
    case = CASES[case_name]
    p = plan(quick, case_name)
    n_max = max(p["layout_sizes"] + p["solver_sizes"] + [p["reference_n"]])
    gamma, alpha, rate = samples(case, n_max)
    all_devices = jax.devices()[:devices]
    with _Clock() as clock:  # the tight reference, on every device (sorted device blocks)
        reference_x = measure_layout(
            case,
            "dopri8",
            "blocks",
            gamma,
            alpha,
            rate,
            lanes=64,
            devices=all_devices,
            sort=True,
            rtol=1e-12,
            atol=1e-12,
        )[3]
    common = min(p["scipy"].values())
    print(
        f"\n== {case_name}: reference (dopri8, rtol = atol = 1e-12, N = {n_max},"
        f" {clock.wall:.0f} s) mean impact range {np.mean(reference_x):.1f} m;"
        f" 'common' = the first {common} samples"
    )
    table = Table(case_name, reference_x, list(p["scipy"].values()))
    for method, n in p["scipy"].items():
        run_s, cpu_s, x, steps = time_scipy(case, method, gamma[:n], alpha[:n], rate[:n])
        table.add(f"scipy {method} loop", n, 0.0, run_s, cpu_s, x, steps)
    if program is not None:
        n = p["reference_n"]
        for processes in sorted({1, devices}):
            runs = [  # best of 3: each takes about a second
                reference.run(program, case, gamma[:n], alpha[:n], rate[:n], RTOL, ATOL, processes)
                for _ in range(3)
            ]
            r = min(runs, key=lambda run: run["run_s"])
            table.add(
                f"C Dopri5 (gcc -O2), {processes} process{'es' * (processes > 1)}",
                n,
                0.0,
                r["run_s"],
                r["cpu_s"],
                r["x"],
                r["steps"],
                integration_s=r["integration_s"],
            )
    for solver in p["solvers"]:
        for n in p["solver_sizes"]:
            c, run_s, cpu_s, x, status, steps = measure_layout(
                case, solver, "vmap", gamma[:n], alpha[:n], rate[:n]
            )
            table.add(f"debrisjax {solver}, vmap", n, c, run_s, cpu_s, x, steps, status)
    best = _best_solver(table.rows, case_name)
    layouts = _layouts(case_name, quick, devices)
    for n in p["layout_sizes"]:
        g, a, r = gamma[:n], alpha[:n], rate[:n]
        for label, layout, options in layouts:
            if n > p["layout_sizes"][0] and not options.get("large", False):
                continue
            kw = {k: v for k, v in options.items() if k not in ("large", "devices")}
            used = all_devices[: options.get("devices", 1)]
            c, run_s, cpu_s, x, status, steps = measure_layout(
                case, best, layout, g, a, r, devices=used, **kw
            )
            table.add(f"debrisjax {best}, {label}", n, c, run_s, cpu_s, x, steps, status)
        for lanes in p["chunk_lanes"] if n == p["layout_sizes"][0] else ():
            c, run_s, cpu_s, x, status, steps = measure_chunk_solver(case, best, g, a, r, lanes)
            table.add(
                f"debrisjax {best}, ChunkSolver {lanes} (sorted)",
                n,
                c,
                run_s,
                cpu_s,
                x,
                steps,
                status,
            )
    return table.rows


def _best_solver(rows, case_name):
    """nonstiff: tsit5; stiff: the fastest Rosenbrock/ESDIRK solver at the largest N run."""
    if case_name == "nonstiff":
        return "tsit5"
    candidates = [
        r
        for r in rows
        if r["method"].startswith("debrisjax")
        and r["method"].split()[1].rstrip(",") in STIFF_CANDIDATES
    ]
    n = max(r["n"] for r in candidates)
    fastest = max((r for r in candidates if r["n"] == n), key=lambda r: r["per_s"])
    return fastest["method"].split()[1].rstrip(",")


def _layouts(case_name, quick, devices):
    """(label, layout, options) of the layout section; "large": also run at the larger N."""
    d = devices
    rows = [
        ("vmap", "vmap", dict(large=True)),
        ("blocks 64", "blocks", dict(lanes=64)),
        ("blocks 64, sorted", "blocks", dict(lanes=64, sort=True)),
        ("lax.map 64, sorted", "lax.map", dict(lanes=64, sort=True)),
        (f"pmap {d} x lax.map 64, sorted", "pmap", dict(lanes=64, sort=True, devices=d)),
        (f"device blocks 64 x {d}, sorted", "blocks", dict(lanes=64, sort=True, devices=d)),
        (
            f"device blocks 256 x {d}, sorted",
            "blocks",
            dict(lanes=256, sort=True, devices=d, large=True),
        ),
    ]
    if case_name == "nonstiff":
        rows += [
            (
                "vmap, PI 0.3/0.4 (experiment)",
                "vmap",
                dict(coefficients=dict(pcoeff=0.3, icoeff=0.4)),
            ),
            *_tolerance_rows(((5e-6, 5e-9), (1e-5, 1e-8)), lanes=256, devices=d),
        ]
    else:  # equal accuracy: tighter than Radau's error, looser towards BDF's
        rows += _tolerance_rows(((5e-8, 5e-11), (1e-5, 1e-8)), lanes=64, devices=d)
    if quick:  # under 5 minutes: without the layouts that lost in full runs
        rows = [r for r in rows if r[0] not in ("blocks 64", "lax.map 64, sorted")]
        if case_name == "stiff":  # N = 256: blocks of 256 would leave one device idle
            rows = [r for r in rows if "256" not in r[0]]
    return rows


def _tolerance_rows(tolerances, lanes, devices):
    """Layout rows of the best layout at other (rtol, atol): speed at equal accuracy."""
    return [
        (
            f"rtol {rtol:g} atol {atol:g}, device blocks {lanes} x {devices}, sorted",
            "blocks",
            dict(lanes=lanes, sort=True, devices=devices, rtol=rtol, atol=atol, large=True),
        )
        for rtol, atol in tolerances
    ]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small N, under 5 minutes")
    parser.add_argument(
        "--devices",
        type=int,
        default=os.cpu_count() or 1,
        help="host devices for the multi-device layouts (default: CPU cores)",
    )
    parser.add_argument("--cases", default="nonstiff,stiff", help="comma-separated")
    args = parser.parse_args()
    start = time.perf_counter()
    devices = min(args.devices, len(jax.devices()))
    info = machine_info()
    info["host_devices"] = len(jax.devices())
    info["compiler"] = reference.compiler_version()
    print(info)
    program = reference.build()
    results = []
    for case_name in args.cases.split(","):
        results += run_case(case_name, args.quick, devices, program)
    total = time.perf_counter() - start
    print(f"total {total:.0f} s")
    print(
        "wrote",
        write_result(
            "throughput_quick" if args.quick else "throughput",
            {"rtol": RTOL, "atol": ATOL, "devices": devices, "total_s": total, "results": results},
        ),
    )


if __name__ == "__main__":
    main()
