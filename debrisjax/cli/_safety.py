"""`debrisjax safety-area CONFIG --out DIR [--samples N] [--seed S] [--no-plots]`: the safety
area along a launch trajectory and, with a [population] table, the expected casualties. A
planar config gives the downrange envelope; a 6-DOF config ([simulation] model = "sixdof")
the 2-D safety polygon (GeoJSON, KML, the map safety_area.html) and Ec on a population grid.

Exit codes: 0 success, 1 some samples did not reach the ground (counted in the results, which
are still written), 2 config or usage error.
"""

import pathlib
import sys


def register(commands) -> None:
    """Add the `safety-area` sub-command."""
    parser = commands.add_parser(
        "safety-area", help="safety area and expected casualties along a launch trajectory"
    )
    parser.add_argument("config", type=pathlib.Path, help="safety-area TOML file")
    parser.add_argument(
        "--out",
        type=pathlib.Path,
        default=pathlib.Path("debrisjax-safety"),
        metavar="DIR",
        help="output folder (default: %(default)s)",
    )
    parser.add_argument(
        "--samples", type=int, metavar="N", help="samples per class and failure time (>= 2)"
    )
    parser.add_argument("--seed", type=int, metavar="S", help="random seed (>= 0)")
    parser.add_argument(
        "--no-plots",
        action="store_true",
        help="do not write envelope.png (nor safety_area.html with the 6-DOF model)",
    )
    parser.set_defaults(run=_run)


def _run(args) -> int:
    from tqdm import tqdm

    from debrisjax.io import ConfigError, load_safety_config, writable_folder

    if args.samples is not None and args.samples < 2:
        raise ConfigError(f"--samples {args.samples}: must be an integer >= 2")
    if args.seed is not None and args.seed < 0:
        raise ConfigError(f"--seed {args.seed}: must be an integer >= 0")
    config = load_safety_config(args.config)
    writable_folder(args.out)  # fail before the simulation, not after
    samples = config.samples if args.samples is None else args.samples
    total = samples * len(config.fragments) * len(config.failure_times)
    with tqdm(total=total, unit="fragment", desc="safety area", file=sys.stderr) as bar:
        solve, report = (_sixdof, _print_2d) if config.model == "sixdof" else (_planar, _print)
        summary, casualties, paths = solve(config, samples, args, bar.update)
    report(summary, casualties)
    print("wrote:")
    for path in paths:
        print(f"  {path}")
    failed = summary["overall"]["failed"]
    if failed:
        print(
            f"{failed} of {total} samples did not reach the ground (see 'failures' in "
            "safety_area.json); they are left out of the statistics",
            file=sys.stderr,
        )
        return 1
    return 0


def _planar(config, samples: int, args, progress):
    """(summary, casualties, written paths) of a planar config."""
    from debrisjax.io import write_safety_results
    from debrisjax.safety import expected_casualties, run_safety_area, safety_summary

    run = run_safety_area(config, samples=samples, seed=args.seed, progress=progress)
    summary = safety_summary(config, run)
    casualties = None if config.population is None else expected_casualties(config, run)
    paths = write_safety_results(args.out, summary, run, casualties, plots=not args.no_plots)
    return summary, casualties, paths


def _sixdof(config, samples: int, args, progress):
    """(summary, casualties, written paths) of a 6-DOF config."""
    from debrisjax.io import write_safety_2d_results
    from debrisjax.safety import expected_casualties_2d, run_sixdof_safety_area, safety_area_2d

    run = run_sixdof_safety_area(config, samples=samples, seed=args.seed, progress=progress)
    area = safety_area_2d(config, run)
    casualties = None if config.population is None else expected_casualties_2d(config, run)
    paths = write_safety_2d_results(
        args.out, area, run, casualties, config.population, plots=not args.no_plots
    )
    return area.summary, casualties, paths


def _print_ec(casualties: dict | None, time: float) -> str:
    """'  Ec value [low, high]' of failure time `time` ('' without one)."""
    rows = {row["failure_time_s"]: row for row in (casualties or {}).get("failure_times", [])}
    if time not in rows or rows[time]["ec"] is None:
        return ""
    low, high = rows[time]["ec_interval"]
    return f"  Ec {rows[time]['ec']:.3g} [{low:.3g}, {high:.3g}]"


def _print_total(casualties: dict | None) -> None:
    if casualties is not None and casualties["total"] is not None:
        total = casualties["total"]
        low, high = total["ec_interval"]
        print(f"  Ec per launch: {total['ec']:.3g} [{low:.3g}, {high:.3g}]")


def _print_2d(summary: dict, casualties: dict | None) -> None:
    print(
        f"{summary['name']} (6-DOF): {summary['samples_per_class']} samples per class and "
        f"failure time, seed {summary['seed']}"
    )
    for row in summary["failure_times"]:
        areas = [c["statistics"]["region_area_km2"] for c in row["classes"] if c["statistics"]]
        largest = max(areas, default=0.0)
        line = f"  t = {row['failure_time_s']:8.2f} s  largest class region {largest:9.3f} km^2"
        line += _print_ec(casualties, row["failure_time_s"])
        print(line + (f"  ({row['failed']} failed)" if row["failed"] else ""))
    area = summary["overall"]["safety_area_km2"]
    print(f"  safety area: {'-' if area is None else f'{area:.4g} km^2'}")
    _print_total(casualties)


def _print(summary: dict, casualties: dict | None) -> None:
    km = lambda band: "-" if band is None else f"[{band[0] / 1e3:9.3f}, {band[1] / 1e3:9.3f}] km"  # noqa: E731
    print(
        f"{summary['name']}: {summary['samples_per_class']} samples per class and failure "
        f"time, seed {summary['seed']}"
    )
    for row in summary["failure_times"]:
        line = f"  t = {row['failure_time_s']:8.2f} s  envelope {km(row['envelope_m'])}"
        line += _print_ec(casualties, row["failure_time_s"])
        print(line + (f"  ({row['failed']} failed)" if row["failed"] else ""))
    print(f"  safety area (downrange): {km(summary['overall']['envelope_m'])}; cross-range n/a")
    _print_total(casualties)
