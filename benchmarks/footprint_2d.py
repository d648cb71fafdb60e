"""2-D footprints end to end: samples per second of `debrisjax footprint` with the 6-DOF model,
and the cost of the 2-D statistics, contours, GeoJSON/KML and the offline map.

The run is `debrisjax/examples/footprint_sixdof.toml` (a 40 kg interstage panel shed at 20 km
off Kourou, tumbling down through a dispersed trade-wind profile over WGS-84: about 480 s of
fall), through `debrisjax.io.run_footprint` on every CPU core (one XLA host device per core, as
the command does). The first run of N samples includes compiling the 256-lane block (compile
time = its wall time less N / rate of the second run); the second, into a new folder, reuses
the compiled program and gives the rate. The stage after the solves (`write_footprint`:
statistics, KDE grid, contours, GeoJSON, KML, PNG, HTML map) is timed separately.
Usage: python benchmarks/footprint_2d.py [--n N]
"""

import argparse
import pathlib
import tempfile
import time

from debrisjax.montecarlo import use_every_core

use_every_core()  # before JAX's first computation

from _machine import machine_info, write_result  # noqa: E402

from debrisjax.io import load_scenario, run_footprint, write_footprint  # noqa: E402

EXAMPLE = pathlib.Path(__file__).parents[1] / "debrisjax" / "examples" / "footprint_sixdof.toml"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=4096, help="samples per run")
    args = parser.parse_args()
    info = machine_info()
    print(f"{info['processor']}, {info['cpu_count']} cores, load {info['load_average']}")
    scenario = load_scenario(EXAMPLE)
    with tempfile.TemporaryDirectory() as folder:
        start = time.perf_counter()
        run_footprint(scenario, args.n, pathlib.Path(folder) / "a", progress=False)
        first_s = time.perf_counter() - start
        second = run_footprint(scenario, args.n, pathlib.Path(folder) / "b", progress=False)
        start = time.perf_counter()
        paths = write_footprint(scenario, pathlib.Path(folder) / "b", seed=0)
        statistics_s = time.perf_counter() - start
    rate = second["samples_per_s"]
    compile_s = first_s - args.n / rate
    print(f"6-DOF footprint, N = {args.n}: compile {compile_s:.1f} s (first run {first_s:.1f} s)")
    print(f"  solves: {second['elapsed_s']:.1f} s, {rate:.0f} samples/s ({second['execution']})")
    print(f"  statistics, contours, GeoJSON, KML, PNG, HTML: {statistics_s:.1f} s")
    print(f"  status counts: {second['status_counts']}")
    result = {
        "config": str(EXAMPLE.name),
        "samples": args.n,
        "devices": info["cpu_count"],
        "compile_s": compile_s,
        "first_run_s": first_s,
        "run_s": second["elapsed_s"],
        "samples_per_s": rate,
        "samples_per_s_per_core": rate / info["cpu_count"],
        "statistics_and_files_s": statistics_s,
        "files": [p.name for p in paths],
        "status_counts": second["status_counts"],
    }
    print(f"wrote {write_result('footprint_2d', result)}")


if __name__ == "__main__":
    main()
