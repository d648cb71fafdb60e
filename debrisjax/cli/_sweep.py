"""`debrisjax sweep CONFIG --param KEY --values V1,V2,... | --range A:B:N`: one run per value."""

import copy
import pathlib


def register(commands) -> None:
    """Add the `sweep` sub-command."""
    parser = commands.add_parser("sweep", help="run a config for several values of one key")
    parser.add_argument("config", type=pathlib.Path, help="TOML scenario file (one [body])")
    parser.add_argument(
        "--param", required=True, metavar="KEY", help="dotted key path, e.g. body.aero.CD0"
    )
    values = parser.add_mutually_exclusive_group(required=True)
    values.add_argument(
        "--values", metavar="V,...", help='comma-separated values, units allowed: "5 km,10 km"'
    )
    values.add_argument(
        "--range", metavar="A:B:N", help='N evenly spaced values from A to B, e.g. "5 km:10 km:6"'
    )
    parser.add_argument(
        "--out",
        type=pathlib.Path,
        default=pathlib.Path("debrisjax-sweep"),
        metavar="DIR",
        help="output folder (default: %(default)s)",
    )
    parser.add_argument("--no-plots", action="store_true", help="do not write the PNG figures")
    parser.set_defaults(run=_run)


def parse_values(values: str | None, span: str | None) -> list:
    """The swept values: numbers (SI) or strings with units, from --values or --range."""
    from debrisjax.io import ConfigError

    if values is not None:
        items = [item.strip() for item in values.split(",")]
        if not all(items):
            raise ConfigError(f"--values {values!r}: empty value in the list")
        return [_number_or_text(item) for item in items]
    parts = [part.strip() for part in span.split(":")]
    if len(parts) != 3 or not parts[2].isdigit() or int(parts[2]) < 2:
        raise ConfigError(f"--range {span!r}: expected A:B:N with an integer N >= 2")
    start, stop, count = _number_or_text(parts[0]), _number_or_text(parts[1]), int(parts[2])
    if isinstance(start, float) and isinstance(stop, float):
        return [start + (stop - start) * i / (count - 1) for i in range(count)]
    from debrisjax.io._units import _PARSE_ERRORS, registry

    try:
        first, last = registry().Quantity(str(start)), registry().Quantity(str(stop))
        last = last.to(first.units)
    except _PARSE_ERRORS as exc:
        raise ConfigError(f"--range {span!r}: A and B must be quantities of one kind") from exc
    step = (last.magnitude - first.magnitude) / (count - 1)
    return [f"{first.magnitude + step * i!r} {first.units}" for i in range(count)]


def _number_or_text(item: str):
    try:
        return float(item)
    except ValueError:
        return item


def sweep_scenarios(config, param: str, values: list) -> list:
    """One `Scenario` per value, through the config loader (so every value is checked)."""
    from debrisjax.io import ConfigError, scenario_from_dict
    from debrisjax.io._config import read_toml

    path = pathlib.Path(config)
    data = read_toml(path)
    if isinstance(data.get("body"), list):
        raise ConfigError(f"{path}: a sweep needs a single [body] config, not [[body]]", "body")
    keys = param.split(".")
    scenarios = []
    for value in values:
        config_data = copy.deepcopy(data)
        table = config_data
        for depth, key in enumerate(keys[:-1]):
            table = table.setdefault(key, {})
            if not isinstance(table, dict):
                where = ".".join(keys[: depth + 1])
                raise ConfigError(f"--param {param!r}: {where} is not a table", key=param)
        table[keys[-1]] = value
        scenario = scenario_from_dict(config_data, path.resolve().parent, default_name=path.stem)
        _resolved_number(scenario, param)
        scenarios.append(scenario)
    return scenarios


def _resolved_number(scenario, param: str) -> float:
    """The SI value of key `param` in the scenario's resolved config; it must be a number."""
    from debrisjax.io import ConfigError

    value = scenario.resolved
    for key in param.split("."):
        value = value.get(key) if isinstance(value, dict) else None
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"--param {param!r}: not a numeric key of the config", key=param)
    return float(value)


def _run(args) -> int:
    from debrisjax import impact_summary
    from debrisjax.io import simulate_scenarios, write_summary_csv

    values = parse_values(args.values, args.range)
    scenarios = sweep_scenarios(args.config, args.param, values)
    args.out.mkdir(parents=True, exist_ok=True)
    flights = simulate_scenarios(scenarios)
    unit = scenarios[0].units.get(args.param, "")
    column = f"{args.param} [{unit}]" if unit else args.param
    rows = [
        {"value": str(value), column: _resolved_number(s, args.param), **impact_summary(f.impact)}
        for value, s, f in zip(values, scenarios, flights, strict=True)
    ]
    paths = [write_summary_csv(args.out / "sweep.csv", rows)]
    if not args.no_plots:
        from debrisjax.plotting import plot_overlay, plot_sweep

        labels = [f"{args.param} = {value}" for value in values]
        paths += plot_overlay([f.trajectory for f in flights], labels, args.out)
        metrics = {
            "impact range x [km]": [row["impact_x_m"] / 1e3 for row in rows],
            "impact time [s]": [row["impact_time_s"] for row in rows],
            "impact speed [m/s]": [row["impact_speed_mps"] for row in rows],
        }
        si = [row[column] for row in rows]
        paths.append(plot_sweep(si, metrics, args.param, unit, args.out))
    print(f"sweep of {args.param}: {len(rows)} runs")
    for row in rows:
        print(
            f"  {row['value']:>16}  {row['status']:<10} t {row['impact_time_s']:9.3f} s  "
            f"x {row['impact_x_m'] / 1e3:9.4f} km  V {row['impact_speed_mps']:8.2f} m/s"
        )
    print("wrote:")
    for path in paths:
        print(f"  {path}")
    return 0 if all(row["status"] == "impact" for row in rows) else 1
