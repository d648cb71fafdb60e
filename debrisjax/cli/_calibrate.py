"""`debrisjax calibrate CONFIG TRACK --fit KEY[,KEY...] --out DIR`: fit scenario parameters to a
tracked fall (debrisjax.calibration.fit: weighted least squares, exact Jacobian).

Writes to DIR: `calibration.json` (fitted values, standard errors, covariance, correlation,
residual RMS, chi2 per degree of freedom, warnings; SI with units per key), `calibrated.toml`
(the config with the fitted values in place), `residuals.csv`, `convergence.csv` (one row per
iteration of every start), `calibration_fit.png` and `calibration_residuals.png`, and with
`--posterior N` `posterior.parquet` (NUTS draws, R-hat and ESS in its metadata). Exit codes:
0 converged, 1 not converged, 2 bad config, track or option.
"""

import pathlib
import sys

MAX_STARTS = 1000
MAX_POSTERIOR = 1_000_000
MAX_CHAINS = 64
PLOT_POINTS = 400
"""Samples of the fitted trajectory drawn over the track."""


def register(commands) -> None:
    """Add the `calibrate` sub-command."""
    parser = commands.add_parser(
        "calibrate", help="fit parameters of a scenario to a tracked trajectory (CSV)"
    )
    parser.add_argument("config", type=pathlib.Path, help="TOML scenario file (one [body])")
    parser.add_argument(
        "track", type=pathlib.Path, help="track CSV: t [s] and any of x, z, theta, sigma_<name>"
    )
    parser.add_argument(
        "--fit",
        required=True,
        metavar="KEY,...",
        help="comma-separated keys to fit, as `sensitivity --params` names them "
        "(e.g. body.aero.CD0,body.aero.CM_alpha), and track.t0 (the release time on the "
        "track's clock)",
    )
    parser.add_argument(
        "--out",
        type=pathlib.Path,
        default=pathlib.Path("debrisjax-calibration"),
        metavar="DIR",
        help="output folder (default: %(default)s)",
    )
    parser.add_argument(
        "--sigma",
        metavar="COL=VALUE,...",
        help="common standard deviation of a column with units, e.g. x=5cm,theta=1deg (default: "
        "the track's sigma_<name> column, else estimated from the residuals)",
    )
    parser.add_argument(
        "--loss",
        choices=("linear", "huber", "cauchy"),
        default="linear",
        help="loss of the normalised residuals (default: %(default)s)",
    )
    parser.add_argument(
        "--loss-scale",
        type=float,
        default=1.0,
        metavar="K",
        help="where a robust loss turns, in sigmas (default: %(default)g)",
    )
    parser.add_argument(
        "--starts", type=int, default=1, metavar="N", help="multi-start count (default: 1)"
    )
    parser.add_argument(
        "--max-iterations",
        type=int,
        default=100,
        metavar="I",
        help="Levenberg-Marquardt iterations per start (default: %(default)s)",
    )
    parser.add_argument(
        "--posterior",
        type=int,
        default=0,
        metavar="N",
        help="N posterior draws per chain by NUTS (blackjax) under the priors of "
        "debrisjax.calibration.posterior, written to posterior.parquet (default: none)",
    )
    parser.add_argument(
        "--chains", type=int, default=4, metavar="C", help="posterior chains (default: 4)"
    )
    parser.add_argument("--seed", type=int, default=0, metavar="S", help="seed (default: 0)")
    parser.add_argument("--no-plots", action="store_true", help="do not write the PNG figures")
    parser.set_defaults(run=_run)


def parse_sigma(text: str | None, columns) -> dict[str, float] | None:
    """`--sigma x=5cm,theta=1deg` -> {column: SI}; each column observed by the track."""
    from debrisjax.calibration import TRACK_COLUMNS
    from debrisjax.io import ConfigError, parse_quantity

    if text is None:
        return None
    dimensions = {"x": "length", "z": "length", "theta": "angle"}
    sigma = {}
    for item in text.split(","):
        name, equals, value = (part.strip() for part in item.partition("="))
        if not equals or not name or not value:
            raise ConfigError(f"--sigma {text!r}: expected COLUMN=VALUE items (e.g. x=5cm)")
        if name not in TRACK_COLUMNS:
            raise ConfigError(
                f"--sigma {name}: unknown column; known: {', '.join(TRACK_COLUMNS)}", "--sigma"
            )
        if name not in columns:
            raise ConfigError(
                f"--sigma {name}: the track has no {name} column (it has {', '.join(columns)})",
                "--sigma",
            )
        sigma[name] = parse_quantity(value, dimensions[name], f"--sigma {name}")
        if not sigma[name] > 0:
            raise ConfigError(f"--sigma {name}={value}: must be positive", "--sigma")
    return sigma


def _check_counts(args) -> None:
    from debrisjax.io import ConfigError

    for option, value, low, high in (
        ("--starts", args.starts, 1, MAX_STARTS),
        ("--max-iterations", args.max_iterations, 1, 10_000),
        ("--posterior", args.posterior, 0, MAX_POSTERIOR),
        ("--chains", args.chains, 1, MAX_CHAINS),
    ):
        if not low <= value <= high:
            raise ConfigError(f"{option} {value}: must be in [{low}, {high}]", option)
    if not 0.0 < args.loss_scale < float("inf"):
        raise ConfigError(f"--loss-scale {args.loss_scale!r}: must be positive", "--loss-scale")


def _check_keys(scenario, keys: list[str], track) -> None:
    """Scenario parameters or track.t0, each once, fewer than the observations."""
    from debrisjax.calibration import T0
    from debrisjax.io import ConfigError
    from debrisjax.scenario import check_parameter_keys

    repeated = sorted({key for key in keys if keys.count(key) > 1})
    if repeated:
        raise ConfigError(f"--fit: {', '.join(repeated)} given more than once", "--fit")
    check_parameter_keys(scenario, [key for key in keys if key != T0], "--fit")
    if track.size <= len(keys):
        raise ConfigError(
            f"track: {track.t.size} rows x {len(track.columns)} column(s) "
            f"({', '.join(track.columns)}) = {track.size} observations for {len(keys)} fitted "
            "keys; a fit needs more observations than keys",
            "--fit",
        )


def _run(args) -> int:
    from tqdm import tqdm

    from debrisjax.calibration import T0, fit
    from debrisjax.io import load_track, writable_folder

    from ._sensitivity import _names, _scenario

    _check_counts(args)
    scenario = _scenario(args.config, "calibrate")
    track = load_track(args.track)
    keys = _names(args.fit, "--fit")
    _check_keys(scenario, keys, track)
    sigma = parse_sigma(args.sigma, track.columns)
    writable_folder(args.out)  # fail before the fit, not after

    with tqdm(desc="fit", unit="iteration", file=sys.stderr, disable=None) as bar:

        def progress(iteration, cost, record):
            bar.update(1)
            bar.set_postfix(start=record.get("start", 0), cost=f"{float(cost):.6g}")

        calibration = fit(
            scenario,
            track,
            keys,
            sigma=sigma,
            loss=args.loss,
            loss_scale=args.loss_scale,
            starts=args.starts,
            seed=args.seed,
            max_iterations=args.max_iterations,
            callback=progress,
        )
    paths = _write_results(args, scenario, track, calibration)
    _print_summary(scenario, calibration, T0)
    if args.posterior and calibration.converged:
        paths.append(_posterior(args, scenario, track, calibration))
    elif args.posterior:
        print("  posterior: not drawn (the fit did not converge)")
    print("wrote:")
    for path in paths:
        print(f"  {path}")
    for warning in calibration.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    if not calibration.converged:
        print(
            f"the fit did not converge in {calibration.iterations} iterations; its values are "
            "written but are not a least-squares minimum",
            file=sys.stderr,
        )
        return 1
    return 0


def _write_results(args, scenario, track, calibration) -> list[pathlib.Path]:
    from debrisjax.calibration import T0
    from debrisjax.io import (
        write_calibrated_toml,
        write_calibration_json,
        write_convergence_csv,
        write_residuals_csv,
    )

    values = calibration.values()
    config_values = {key: value for key, value in values.items() if key != T0}
    paths = [
        write_calibration_json(
            args.out / "calibration.json",
            calibration,
            scenario.units,
            config=str(args.config.resolve()),
            track=str(args.track.resolve()),
        ),
        write_calibrated_toml(
            args.out / "calibrated.toml", args.config, config_values, scenario.units
        ),
        write_residuals_csv(args.out / "residuals.csv", calibration.residual_table),
        write_convergence_csv(args.out / "convergence.csv", calibration.log),
    ]
    if not args.no_plots:
        from debrisjax.plotting import write_calibration_figures

        fitted = _fitted_trajectory(scenario, track, config_values, values.get(T0, 0.0))
        paths += write_calibration_figures(
            track, fitted, calibration.residual_table, args.out, sigma=calibration.sigma
        )
    return paths


def _fitted_trajectory(scenario, track, values: dict, t0: float) -> dict:
    """The fall with the fitted `values` from its release to the track's last time (or the
    impact), at `PLOT_POINTS` times, in the track's clock: {t, x, z, theta} (valid rows)."""
    import numpy as np

    from debrisjax.scenario import build_case, simulate_case

    times = np.linspace(0.0, max(float(track.t[-1]) - t0, 1e-3), PLOT_POINTS)
    flight = simulate_case(scenario, build_case(scenario, values), saveat=times)
    columns = flight.trajectory.columns()
    return {"t": columns["t"] + t0, **{name: columns[name] for name in ("x", "z", "theta")}}


def _print_summary(scenario, calibration, t0_key: str) -> None:
    rms = ", ".join(f"{c} {v:.4g}" for c, v in calibration.residual_rms.items())
    state = "converged" if calibration.converged else "NOT converged"
    print(
        f"calibration of {scenario.name}: {state} in {calibration.iterations} iterations; "
        f"chi2/dof {calibration.chi2_per_dof:.4g}; condition number "
        f"{calibration.condition_number:.3g}"
    )
    for key, value, std, initial in zip(
        calibration.keys, calibration.value, calibration.std, calibration.initial, strict=True
    ):
        unit = "s" if key == t0_key else scenario.units.get(key, "")
        unit = f" {unit}" if unit else ""
        print(f"  {key} = {value:.6g} +- {std:.3g}{unit} (start {initial:.6g})")
    print(f"  residual RMS (SI): {rms}")


def _posterior(args, scenario, track, calibration) -> pathlib.Path:
    from debrisjax.calibration import posterior
    from debrisjax.io import write_posterior_parquet

    draws = posterior(
        scenario,
        track,
        calibration,
        num_samples=args.posterior,
        num_chains=args.chains,
        seed=args.seed,
    )
    print(
        f"  posterior: {args.chains} chains x {args.posterior} draws (NUTS, {draws.num_warmup} "
        f"warm-up steps), {draws.divergences} divergences, acceptance {draws.acceptance_rate:.2f}"
    )
    for key in calibration.keys:
        print(
            f"    {key}: mean {draws.mean[key]:.6g}, std {draws.std[key]:.3g}; "
            f"R-hat {draws.rhat[key]:.4f}, ESS {draws.ess[key]:.0f}; prior {draws.priors[key]}"
        )
    for warning in draws.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    return write_posterior_parquet(args.out / "posterior.parquet", draws, scenario.units)
