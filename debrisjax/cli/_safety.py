"""`debrisjax safety-area CONFIG --out DIR [--samples N] [--seed S] [--no-plots]`: the safety
area along a launch trajectory and, with a [population] table, the expected casualties.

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
    parser.add_argument("--no-plots", action="store_true", help="do not write envelope.png")
    parser.set_defaults(run=_run)


def _run(args) -> int:
    from tqdm import tqdm

    from debrisjax.io import (
        ConfigError,
        load_safety_config,
        writable_folder,
        write_safety_results,
    )
    from debrisjax.safety import expected_casualties, run_safety_area, safety_summary

    if args.samples is not None and args.samples < 2:
        raise ConfigError(f"--samples {args.samples}: must be an integer >= 2")
    if args.seed is not None and args.seed < 0:
        raise ConfigError(f"--seed {args.seed}: must be an integer >= 0")
    config = load_safety_config(args.config)
    writable_folder(args.out)  # fail before the simulation, not after
    samples = config.samples if args.samples is None else args.samples
    total = samples * len(config.fragments) * len(config.failure_times)
    with tqdm(total=total, unit="fragment", desc="safety area", file=sys.stderr) as bar:
        run = run_safety_area(config, samples=samples, seed=args.seed, progress=bar.update)
    summary = safety_summary(config, run)
    casualties = None if config.population is None else expected_casualties(config, run)
    paths = write_safety_results(args.out, summary, run, casualties, plots=not args.no_plots)
    _print(summary, casualties)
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


def _print(summary: dict, casualties: dict | None) -> None:
    km = lambda band: "-" if band is None else f"[{band[0] / 1e3:9.3f}, {band[1] / 1e3:9.3f}] km"  # noqa: E731
    print(
        f"{summary['name']}: {summary['samples_per_class']} samples per class and failure "
        f"time, seed {summary['seed']}"
    )
    ec = {row["failure_time_s"]: row for row in (casualties or {}).get("failure_times", [])}
    for row in summary["failure_times"]:
        line = f"  t = {row['failure_time_s']:8.2f} s  envelope {km(row['envelope_m'])}"
        if row["failure_time_s"] in ec and ec[row["failure_time_s"]]["ec"] is not None:
            low, high = ec[row["failure_time_s"]]["ec_interval"]
            line += f"  Ec {ec[row['failure_time_s']]['ec']:.3g} [{low:.3g}, {high:.3g}]"
        print(line + (f"  ({row['failed']} failed)" if row["failed"] else ""))
    print(f"  safety area (downrange): {km(summary['overall']['envelope_m'])}; cross-range n/a")
    if casualties is not None and casualties["total"] is not None:
        total = casualties["total"]
        low, high = total["ec_interval"]
        print(f"  Ec per launch: {total['ec']:.3g} [{low:.3g}, {high:.3g}]")
