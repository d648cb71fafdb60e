"""`debrisjax footprint CONFIG --samples N --out DIR [--calibration FILE]`: a Monte Carlo impact
footprint (of a calibrated drop test with `--calibration` or a [calibration] table).

Writes to DIR: `samples/` (the Parquet `samples` table, one row per sample), `manifest.json`,
`summary.json` (counts by status, failures, speed), `footprint.json` (mean, covariance, sigma
ellipses, 3-sigma extents with bootstrap intervals, containment contours, impact probability
grid), `footprint.png`, and with a [site] `footprint.geojson`, `footprint.kml` and
`footprint.html` (the offline interactive map). A 6-DOF config gives 2-D footprints.
"""

import pathlib
import sys


def register(commands) -> None:
    """Add the `footprint` sub-command."""
    parser = commands.add_parser(
        "footprint", help="Monte Carlo impact footprint of a config with a [dispersion] table"
    )
    parser.add_argument("config", type=pathlib.Path, help="TOML scenario file with [dispersion]")
    parser.add_argument("--samples", type=int, required=True, metavar="N", help="sample count")
    parser.add_argument(
        "--out",
        type=pathlib.Path,
        default=pathlib.Path("debrisjax-footprint"),
        metavar="DIR",
        help="output folder (default: %(default)s)",
    )
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="seed (default: 0)")
    parser.add_argument(
        "--calibration",
        type=pathlib.Path,
        metavar="FILE",
        help="calibration.json of `debrisjax calibrate`: its fitted keys at their fitted values, "
        "dispersed by the fit (as a [calibration] table with this file)",
    )
    parser.add_argument(
        "--chunk",
        type=int,
        default=1024,
        metavar="C",
        help="samples per stored chunk and per task (default: %(default)s)",
    )
    parser.add_argument("--resume", action="store_true", help="complete the interrupted run in DIR")
    parser.add_argument(
        "--allow-failures",
        action="store_true",
        help="exit 0 even if some samples did not end in ground impact",
    )
    cluster = parser.add_mutually_exclusive_group()
    cluster.add_argument(
        "--workers", type=int, metavar="K", help="run on a local Dask cluster of K processes"
    )
    cluster.add_argument(
        "--scheduler", metavar="ADDR", help="run on the Dask cluster at ADDR (tcp://host:port)"
    )
    parser.add_argument("--no-plots", action="store_true", help="do not write footprint.png")
    parser.set_defaults(run=_run)


def _run(args) -> int:
    from debrisjax.montecarlo import use_every_core

    if args.workers is None and args.scheduler is None:
        use_every_core()  # before JAX's first computation; Dask workers use one core each
    from debrisjax.io import load_scenario, run_footprint, writable_folder, write_footprint

    scenario = load_scenario(args.config, calibration=args.calibration)
    writable_folder(args.out)  # fail before the simulation, not after
    summary = run_footprint(
        scenario,
        args.samples,
        args.out,
        seed=args.seed,
        chunk=args.chunk,
        resume=args.resume,
        workers=args.workers,
        scheduler=args.scheduler,
    )
    paths = [args.out / name for name in ("samples", "manifest.json", "summary.json")]
    paths += write_footprint(scenario, args.out, seed=args.seed, plots=not args.no_plots)
    counts = ", ".join(f"{label} {n}" for label, n in sorted(summary["status_counts"].items()))
    resumed = f", {summary['resumed']} were done before" if summary["resumed"] else ""
    print(f"{scenario.name}: {summary['samples']} samples (seed {summary['seed']})")
    if "calibration" in scenario.resolved:
        calibration = scenario.resolved["calibration"]
        print(f"  calibrated by {calibration['file']} (use = {calibration['use']})")
    print(
        f"  computed {summary['computed']} in {summary['elapsed_s']:.1f} s "
        f"({summary['samples_per_s']:.0f} samples/s, {summary['execution']}){resumed}"
    )
    print(f"  status: {counts}")
    print("wrote:")
    for path in paths:
        print(f"  {path}")
    if summary["failed"]:
        first = summary["failures"][0]
        print(
            f"{summary['failed']} samples failed (first: sample {first['sample_id']}, "
            f"{first['failure']}); inputs and causes are in {args.out / 'samples'} (column "
            "failure)" + ("" if args.allow_failures else "; --allow-failures accepts them"),
            file=sys.stderr,
        )
        return 0 if args.allow_failures else 1
    return 0
