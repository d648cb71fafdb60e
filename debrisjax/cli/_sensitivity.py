"""`debrisjax sensitivity CONFIG --out DIR`: every d metric / d parameter, ranked and checked.

Writes `sensitivity.csv` (metric, parameter, value, derivative, elasticity, flag) and its
Markdown copy `sensitivity.md`, `linear_covariance.json` when the config has a [dispersion]
(J Sigma J^T of the metrics, impact_range replaced by the impact point impact_x; with
`--monte-carlo N`, compared with N Monte Carlo falls) and `tornado.png`. Exit codes: 0, 1 the
nominal fall did not reach the ground, 2 config or usage error.
"""

import pathlib
import sys


def register(commands) -> None:
    """Add the `sensitivity` sub-command."""
    parser = commands.add_parser(
        "sensitivity", help="derivatives of the impact metrics with respect to every parameter"
    )
    parser.add_argument("config", type=pathlib.Path, help="TOML scenario file (one [body])")
    parser.add_argument(
        "--out",
        type=pathlib.Path,
        default=pathlib.Path("debrisjax-sensitivity"),
        metavar="DIR",
        help="output folder (default: %(default)s)",
    )
    parser.add_argument(
        "--metrics",
        metavar="M,...",
        help="comma-separated names of debrisjax.sensitivity.METRICS (default: all but impact_x)",
    )
    parser.add_argument(
        "--params", metavar="KEY,...", help="comma-separated key paths (default: every parameter)"
    )
    parser.add_argument(
        "--mode",
        choices=("auto", "forward", "reverse"),
        default="auto",
        help="differentiation mode (default: auto, by the numbers of parameters and metrics)",
    )
    parser.add_argument(
        "--fd-step",
        type=float,
        default=1e-3,
        metavar="REL",
        help="relative step of the finite-difference check (default: %(default)g)",
    )
    parser.add_argument(
        "--monte-carlo",
        type=int,
        default=0,
        metavar="N",
        help="compare the linear covariance with N Monte Carlo falls (needs [dispersion])",
    )
    parser.add_argument("--seed", type=int, default=0, help="Monte Carlo seed (default: 0)")
    parser.add_argument("--no-plots", action="store_true", help="do not write the PNG figure")
    parser.set_defaults(run=_run)


def _names(text: str | None, option: str) -> list[str] | None:
    from debrisjax.io import ConfigError

    if text is None:
        return None
    names = [name.strip() for name in text.split(",")]
    if not all(names):
        raise ConfigError(f"{option} {text!r}: empty name in the list")
    return names


def _scenario(config, command: str = "sensitivity"):
    from debrisjax.io import ConfigError, load_scenarios, planar_only

    scenarios = [planar_only(s, command) for s in load_scenarios(config)]
    if scenarios[0].batch_index is not None:
        raise ConfigError(
            f"{config}: sensitivity needs a single [body] config, not {len(scenarios)} [[body]] "
            "tables",
            key="body",
        )
    return scenarios[0]


def _check_options(args, scenario, metrics) -> None:
    from debrisjax.io import ConfigError
    from debrisjax.sensitivity import MONTE_CARLO_COLUMNS

    if not 0.0 < args.fd_step < 1.0:
        raise ConfigError(f"--fd-step {args.fd_step!r}: must be a relative step in (0, 1)")
    if args.monte_carlo < 0 or args.monte_carlo in (1, 2):
        raise ConfigError(f"--monte-carlo {args.monte_carlo}: must be 0 (none) or at least 3")
    if args.monte_carlo and scenario.dispersion.empty():
        raise ConfigError("--monte-carlo: the config has no [dispersion] table", "dispersion")
    unsupported = [m for m in _propagated(metrics) if m not in MONTE_CARLO_COLUMNS]
    if args.monte_carlo and unsupported:
        raise ConfigError(
            f"--monte-carlo: {', '.join(unsupported)} is not a Monte Carlo output; leave it out "
            f"with --metrics (Monte Carlo outputs: {', '.join(MONTE_CARLO_COLUMNS)})"
        )


def _run(args) -> int:
    import numpy as np

    from debrisjax import sensitivity as ds
    from debrisjax import status_label
    from debrisjax.io import writable_folder, write_summary_csv
    from debrisjax.scenario import check_parameter_keys

    scenario = _scenario(args.config)
    metrics = ds.check_metrics(_names(args.metrics, "--metrics") or ds.DEFAULT_METRICS, "--metrics")
    params = _names(args.params, "--params")
    if params is not None:
        check_parameter_keys(scenario, params, "--params")
    _check_options(args, scenario, metrics)
    writable_folder(args.out)  # fail before the solves, not after

    s = ds.jacobian(scenario, params, metrics, mode=args.mode)
    check = ds.check_smoothness(scenario, s, rel_step=args.fd_step)
    rows = ds.ranked_table(s, check)
    paths = [
        write_summary_csv(args.out / "sensitivity.csv", rows),
        _write_markdown(args.out / "sensitivity.md", scenario, s, rows, args.fd_step),
    ]
    status = status_label(s.status)
    print(
        f"sensitivity of {scenario.name}: {len(s.metrics)} metrics x {len(s.parameters)} "
        f"parameters, {s.mode} mode, status {status}"
    )
    for i, metric in enumerate(s.metrics):
        top = [r for r in rows if r["metric"] == metric][:3]
        ranked = ", ".join(f"{r['parameter']} {r['elasticity']:+.3g}" for r in top)
        unit = ds.METRICS[metric].unit
        print(f"  {metric} = {s.value[i]:.6g}{f' {unit}' if unit else ''}; largest: {ranked}")
    flagged = [r for r in rows if r["flag"]]
    print(
        f"  flagged: {len(flagged)} of {len(rows)} entries (central differences at relative "
        f"step {args.fd_step:g})"
    )
    if not scenario.dispersion.empty():
        linear = ds.linear_covariance(scenario, _propagated(metrics), mode=args.mode)
        mc = None
        if args.monte_carlo:
            mc = ds.compare_monte_carlo(scenario, linear, samples=args.monte_carlo, seed=args.seed)
        paths.append(_write_linear(args.out / "linear_covariance.json", scenario, linear, mc))
        stds = ", ".join(
            f"{m} {np.sqrt(linear.covariance[i, i]):.4g}" for i, m in enumerate(linear.metrics)
        )
        print(f"  linear std over {len(linear.parameters)} dispersed parameters: {stds}")
        if mc is not None:
            ratios = ", ".join(f"{m} {mc.ratio[i, i]:.3f}" for i, m in enumerate(mc.metrics))
            print(
                f"  Monte Carlo / linear variance ({mc.samples} falls): {ratios}; "
                f"{100 * mc.level:g} % interval {mc.variance_interval[0]:.3f}-"
                f"{mc.variance_interval[1]:.3f}"
            )
    if not args.no_plots:
        from debrisjax.plotting import plot_tornado

        paths.append(plot_tornado(rows, args.out / "tornado.png"))
    print("wrote:")
    for path in paths:
        print(f"  {path}")
    if status != "impact":
        print(f"simulation failed: status {status} (no ground impact)", file=sys.stderr)
        return 1
    return 0


def _propagated(metrics) -> tuple[str, ...]:
    """The metrics of `linear_covariance.json`: `metrics` with impact_range replaced by the
    impact point impact_x (the footprint is in ground coordinates)."""
    out = ["impact_x" if m == "impact_range" else m for m in metrics]
    return tuple(dict.fromkeys(out))


def _unit(scenario, key: str) -> str:
    return scenario.units.get(key, "")


def _write_markdown(path, scenario, s, rows, fd_step) -> pathlib.Path:
    """The ranked table as Markdown, units in the cells."""
    from debrisjax import sensitivity as ds
    from debrisjax.io import atomic_write

    lines = [
        f"# Sensitivity of {scenario.name}",
        "",
        f"Derivatives at the config's values ({s.mode} mode), in SI units per SI unit; "
        "elasticity = (p / m) dm/dp. Flags: `mismatch` (derivative and central difference at "
        f"relative step {fd_step:g} disagree), `regime` (the number of full rotations changes "
        "within the step), `status` (a fall of the step did not reach the ground).",
        "",
        "| metric | value |",
        "|---|---|",
    ]
    for i, metric in enumerate(s.metrics):
        lines.append(f"| {metric} | {s.value[i]:.6g} {ds.METRICS[metric].unit} |")
    lines += [
        "",
        "| metric | parameter | value | derivative | elasticity | flag |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        unit = _unit(scenario, r["parameter"])
        wrapped = f"({unit})" if "/" in unit or " " in unit else unit
        per = f"{ds.METRICS[r['metric']].unit or '1'}/{wrapped}" if unit else ""
        lines.append(
            f"| {r['metric']} | {r['parameter']} | {r['value']:.6g} {unit} | "
            f"{r['derivative']:.6g} {per} | {r['elasticity']:.4g} | {r['flag']} |"
        )
    return atomic_write(path, "\n".join(lines) + "\n")


def _write_linear(path, scenario, linear, mc) -> pathlib.Path:
    """`linear_covariance.json`: J Sigma J^T and, if run, the Monte Carlo comparison."""
    import numpy as np

    from debrisjax import sensitivity as ds
    from debrisjax import status_label
    from debrisjax.io import write_json

    std = np.sqrt(np.diag(linear.covariance))
    with np.errstate(divide="ignore", invalid="ignore"):
        correlation = linear.covariance / np.outer(std, std)
    data = {
        "name": scenario.name,
        "metrics": list(linear.metrics),
        "metric_units": {m: ds.METRICS[m].unit for m in linear.metrics},
        "parameters": list(linear.parameters),
        "parameter_units": {p: _unit(scenario, p) for p in linear.parameters},
        "mean_input": linear.mean_input.tolist(),
        "input_covariance": linear.input_covariance.tolist(),
        "value": linear.value.tolist(),
        "status": status_label(linear.status),
        "jacobian": linear.jacobian.tolist(),
        "covariance": linear.covariance.tolist(),
        "std": std.tolist(),
        "correlation": correlation.tolist(),
        "monte_carlo": None,
    }
    if mc is not None:
        data["monte_carlo"] = {
            "requested": mc.requested,
            "samples": mc.samples,
            "mean": mc.mean.tolist(),
            "covariance": mc.covariance.tolist(),
            "covariance_stderr": mc.covariance_stderr.tolist(),
            "ratio": mc.ratio.tolist(),
            "ratio_stderr": mc.ratio_stderr.tolist(),
            "level": mc.level,
            "variance_interval": mc.variance_interval.tolist(),
            "within": mc.within.tolist(),
        }
    return write_json(path, data)
