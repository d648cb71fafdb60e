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
    from debrisjax.io import load_scenario, run_footprint, writable_folder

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


def write_footprint(scenario, out, *, seed: int = 0, plots: bool = True) -> list[pathlib.Path]:
    """Footprint statistics of the successful samples stored in `out`: footprint.json, and
    footprint.png (`plots`), footprint.geojson and footprint.kml (when `scenario.site` is set).
    Returns the paths written (none with fewer than 2 successful samples)."""
    import numpy as np

    from debrisjax.footprint import containment_contours, footprint_statistics, impact_grid
    from debrisjax.io import atomic_write, write_geojson, write_kml

    site = _launch_site(scenario)
    x, y, failed = _impact_points(scenario, out, site)
    if x.size < 2 or (np.ptp(x) == 0 and (y is None or np.ptp(y) == 0)):
        print(
            f"warning: {x.size} successful samples, not enough distinct impact points for "
            "footprint statistics",
            file=sys.stderr,
        )
        return []
    out = pathlib.Path(out)
    statistics = footprint_statistics(x, y, seed=seed)
    grid = impact_grid(x, y)
    contours = containment_contours(grid, CONTAINMENT)
    footprint = {
        "samples_used": int(x.size),
        "failed_excluded": failed,
        "frame": _FRAMES[scenario.model == "sixdof" and y is not None],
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

        figure = plot_footprint(statistics, x, y, contours=contours)
        figure.savefig(out / "footprint.png", dpi=150)
        paths.append(out / "footprint.png")
    if site is not None:
        kwargs = dict(statistics=statistics, contours=contours, x=x, y=y)
        paths.append(write_geojson(out / "footprint.geojson", site, **kwargs))
        paths.append(write_kml(out / "footprint.kml", site, name=scenario.name, **kwargs))
    return paths


_FRAMES = {
    False: "x downrange along the launch azimuth [m] (planar model: y = 0)",
    True: "x downrange along site.heading, y cross-range to its left [m]: the site's azimuthal "
    "equidistant projection of the impact latitude and longitude (a flat Earth: the ground "
    "plane itself)",
}


def _launch_site(scenario):
    """The `LaunchSite` of the scenario's [site] (degrees), or None."""
    from debrisjax.footprint import LaunchSite

    if scenario.site is None:
        return None
    site = scenario.site
    azimuth = site["heading"] if "heading" in site else site["azimuth"]
    return LaunchSite(
        math.degrees(site["latitude"]),
        math.degrees(site["longitude"]),
        math.degrees(azimuth) % 360.0,
    )


def _impact_points(scenario, out, site):
    """(x, y, failed count) of the stored samples that succeeded: y None for a planar run;
    for a 6-DOF run over WGS-84, x, y of the impact latitude and longitude by
    `geodetic_to_local` of the site; over a flat Earth, its downrange and cross-range."""
    import numpy as np

    from debrisjax.footprint import geodetic_to_local
    from debrisjax.io import read_samples

    if scenario.model != "sixdof":
        table = read_samples(out, columns=["impact_x", "failure"]).to_pydict()
        ok = np.array(table["failure"]) == ""
        return np.asarray(table["impact_x"], dtype=float)[ok], None, int((~ok).sum())
    columns = ["impact_latitude", "impact_longitude", "impact_downrange", "impact_crossrange"]
    table = read_samples(out, columns=[*columns, "failure"]).to_pydict()
    ok = np.array(table["failure"]) == ""
    value = {name: np.asarray(table[name], dtype=float)[ok] for name in columns}
    if scenario.resolved["earth"]["model"] == "flat":
        x, y = value["impact_downrange"], -value["impact_crossrange"]
    else:
        latitude, longitude = (np.degrees(value[name]) for name in columns[:2])
        x, y = geodetic_to_local(site, latitude, longitude)
    return x, y, int((~ok).sum())
