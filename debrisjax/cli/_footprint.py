"""`debrisjax footprint CONFIG --samples N --out DIR [--calibration FILE]`: a Monte Carlo impact
footprint (of a calibrated drop test with `--calibration` or a [calibration] table).

Writes to DIR: `samples/` (the Parquet `samples` table, one row per sample), `manifest.json`,
`summary.json` (counts by status, failures, speed), `footprint.json` (mean, covariance, sigma
ellipses, 3-sigma extents with bootstrap intervals, containment contours, impact probability
grid), `footprint.png`, and with a [site] `footprint.geojson` and `footprint.kml`.
"""

import json
import math
import pathlib
import sys

CONTAINMENT = (0.97, 0.99)
"""Probabilities of the highest-density containment contours."""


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
    from debrisjax.io import load_scenario, planar_only, run_footprint, writable_folder

    scenario = planar_only(load_scenario(args.config, calibration=args.calibration), "footprint")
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


def write_footprint(scenario, out, *, seed: int = 0, plots: bool = True) -> list[pathlib.Path]:
    """Footprint statistics of the successful samples stored in `out`: footprint.json, and
    footprint.png (`plots`), footprint.geojson and footprint.kml (when `scenario.site` is set).
    Returns the paths written (none with fewer than 2 successful samples)."""
    import numpy as np

    from debrisjax.footprint import (
        LaunchSite,
        containment_contours,
        footprint_statistics,
        impact_grid,
    )
    from debrisjax.io import atomic_write, read_samples, write_geojson, write_kml

    table = read_samples(out, columns=["impact_x", "failure"]).to_pydict()
    ok = np.array(table["failure"]) == ""
    x = np.asarray(table["impact_x"], dtype=float)[ok]
    if x.size < 2 or np.ptp(x) == 0:
        print(
            f"warning: {x.size} successful samples, not enough distinct impact points for "
            "footprint statistics",
            file=sys.stderr,
        )
        return []
    out = pathlib.Path(out)
    statistics = footprint_statistics(x, seed=seed)
    grid = impact_grid(x)
    contours = containment_contours(grid, CONTAINMENT)
    footprint = {
        "samples_used": int(x.size),
        "failed_excluded": int((~ok).sum()),
        "frame": "x downrange along the launch azimuth [m] (planar model: y = 0)",
        **statistics.to_dict(),
        "containment_contours": [c.to_dict() for c in contours],
        "impact_grid": {
            "dimension": grid.dimension,
            "bandwidth_m": grid.bandwidth.tolist(),
            "x_edges_m": grid.x_edges.tolist(),
            "y_edges_m": grid.y_edges.tolist(),
            "kde_probability": grid.kde_probability.tolist(),
            "histogram_probability": grid.histogram_probability.tolist(),
        },
    }
    paths = [atomic_write(out / "footprint.json", json.dumps(footprint, indent=1) + "\n")]
    if plots:
        from debrisjax.plotting import plot_footprint

        figure = plot_footprint(statistics, x, contours=contours)
        figure.savefig(out / "footprint.png", dpi=150)
        paths.append(out / "footprint.png")
    if scenario.site is not None:
        site = LaunchSite(
            math.degrees(scenario.site["latitude"]),
            math.degrees(scenario.site["longitude"]),
            math.degrees(scenario.site["azimuth"]) % 360.0,
        )
        kwargs = dict(statistics=statistics, contours=contours, x=x)
        paths.append(write_geojson(out / "footprint.geojson", site, **kwargs))
        paths.append(write_kml(out / "footprint.kml", site, name=scenario.name, **kwargs))
    return paths
