"""`debrisjax sweep CONFIG --param KEY --values V1,V2,... | --range A:B:N`: one run per value.

Writes to DIR: `sweep.csv` (one row per value: the impact summary), `trajectories.png` and
`time_histories.png` (at most 10 values evenly spaced over the sweep), `sweep_metrics.png`
(every value), and with --all-trajectories `trajectories/trajectory_<index>.csv`. The values
are solved in chunks (`_sweep_run`), so memory does not grow with their number."""

import collections
import copy
import pathlib
import re

TRAJECTORY_CHUNK = 256
"""Values whose trajectories `--all-trajectories` solves and writes per step."""


NEGATIVE_VALUE = re.compile(r"^-\.?\d")
"""An argument that starts like a negative number (e.g. -1,0.4 or -5 km:5 km:3)."""


def register(commands) -> None:
    """Add the `sweep` sub-command."""
    parser = commands.add_parser("sweep", help="run a config for several values of one key")
    # argparse reads an argument as a value, not an option, when it looks like a negative
    # number; its own pattern (-1, -0.4) does not cover lists: "--values -1,0.4" needs this.
    parser._negative_number_matcher = NEGATIVE_VALUE
    parser.add_argument("config", type=pathlib.Path, help="TOML scenario file (one [body])")
    parser.add_argument(
        "--param", required=True, metavar="KEY", help="dotted key path, e.g. body.aero.CD0"
    )
    values = parser.add_mutually_exclusive_group(required=True)
    values.add_argument(
        "--values",
        metavar="V,...",
        help='comma-separated values, units allowed: "5 km,10 km"; negative ones too: -1,0.4',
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
    parser.add_argument(
        "--no-plots",
        action="store_true",
        help="do not write the PNG figures (otherwise: the trajectories of at most "
        "10 values evenly spaced over the sweep, and the metrics of every value)",
    )
    parser.add_argument(
        "--all-trajectories",
        action="store_true",
        help="also write the trajectory of every value: DIR/trajectories/trajectory_<index>.csv",
    )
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
    from debrisjax.io import PARSE_ERRORS, registry

    try:
        first, last = registry().Quantity(str(start)), registry().Quantity(str(stop))
        last = last.to(first.units)
    except PARSE_ERRORS as exc:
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
    from debrisjax.io import ConfigError, planar_only, read_toml, scenario_from_dict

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
        planar_only(scenario, "sweep")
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
    import numpy as np

    from debrisjax.io import writable_folder, write_summary_csv
    from debrisjax.montecarlo import use_every_core

    from . import _sweep_run

    use_every_core()  # before JAX's first computation: the blocks run on every core
    _check_memory(args)
    values = parse_values(args.values, args.range)
    writable_folder(args.out)  # fail before the simulation, not after
    sweep = _sweep_run.plan_sweep(args.config, args.param, values)
    unit = sweep.nominal.units.get(args.param, "")
    column = f"{args.param} [{unit}]" if unit else args.param
    kept = _Kept(_sweep_run.plotted_indices(len(values)))
    paths = [write_summary_csv(args.out / "sweep.csv", _rows(sweep, column, kept))]
    times = np.concatenate(kept.metrics["impact time [s]"])
    if not args.no_plots:
        paths += _plots(sweep, unit, kept, times, args.out)
    if args.all_trajectories:
        paths.append(_write_all_trajectories(sweep, times, args.out / "trajectories"))
    print(f"sweep of {args.param}: {len(values)} runs ({_counts(kept.statuses)})")
    for index, row in kept.rows.items():
        print(
            f"  {str(values[index]):>16}  {row['status']:<10} t {row['impact_time_s']:9.3f} s  "
            f"x {row['impact_x_m'] / 1e3:9.4f} km  V {row['impact_speed_mps']:8.2f} m/s"
        )
    if len(kept.rows) < len(values):
        print(f"  ... and {len(values) - len(kept.rows)} more rows in sweep.csv")
    print("wrote:")
    for path in paths:
        print(f"  {path}")
    return 0 if set(kept.statuses) <= {"impact"} else 1


def _check_memory(args) -> None:
    """Refuse, before parsing the values, a sweep whose values alone cannot fit in memory."""
    from debrisjax.io import check_fits

    from . import _sweep_run

    if args.values is not None:
        option, count = "--values", args.values.count(",") + 1
    else:
        last = args.range.rsplit(":", 1)[-1].strip()
        option, count = "--range", int(last) if last.isdigit() else 0
    needed = _sweep_run.BASE_BYTES + count * _sweep_run.BYTES_PER_VALUE
    check_fits(f"a sweep of {count} values", needed, option, "split it into several sweeps")


class _Kept:
    """What a sweep keeps of each value once its row is written: the metrics of the figure,
    the status counts, and the whole rows of the `shown` indices (printed and plotted)."""

    def __init__(self, shown: list[int]):
        self.shown = shown
        self.rows: dict[int, dict] = {}
        self.statuses: collections.Counter = collections.Counter()
        self.metrics = {"impact range x [km]": [], "impact time [s]": [], "impact speed [m/s]": []}

    def add(self, start: int, columns: dict, rows: list[dict]) -> None:
        import numpy as np

        self.metrics["impact range x [km]"].append(np.asarray(columns["x"]) / 1e3)
        self.metrics["impact time [s]"].append(np.asarray(columns["time"], dtype=float))
        self.metrics["impact speed [m/s]"].append(np.asarray(columns["speed"], dtype=float))
        self.statuses.update(row["status"] for row in rows)
        for index in self.shown:
            if start <= index < start + len(rows):
                self.rows[index] = rows[index - start]


def _rows(sweep, column: str, kept: _Kept):
    """The rows of sweep.csv, solved one chunk of values at a time."""
    from . import _sweep_run

    for start, columns in _sweep_run.sweep_impacts(sweep):
        rows = _sweep_run.impact_rows(columns)
        kept.add(start, columns, rows)
        for offset, row in enumerate(rows):
            index = start + offset
            yield {"value": str(sweep.values[index]), column: float(sweep.si[index]), **row}


def _plots(sweep, unit: str, kept: _Kept, times, out) -> list[pathlib.Path]:
    """trajectories.png and time_histories.png of the shown values, sweep_metrics.png of all."""
    import numpy as np

    from debrisjax.plotting import plot_overlay, plot_sweep

    from . import _sweep_run

    shown = kept.shown
    trajectories = list(_sweep_run.sized_trajectories(sweep, shown, times[shown], held=True))
    labels = [f"{sweep.param} = {sweep.values[i]}" for i in kept.shown]
    paths = plot_overlay(trajectories, labels, out)
    metrics = {label: np.concatenate(parts) for label, parts in kept.metrics.items()}
    return [*paths, plot_sweep(sweep.si, metrics, sweep.param, unit, out)]


def _write_all_trajectories(sweep, times, folder: pathlib.Path) -> pathlib.Path:
    """trajectory_<index>.csv of every value into `folder`, one chunk of values at a time."""
    from debrisjax.io import write_trajectory_csv

    from . import _sweep_run

    count = len(sweep.values)
    for start in range(0, count, TRAJECTORY_CHUNK):
        indices = list(range(start, min(start + TRAJECTORY_CHUNK, count)))
        trajectories = _sweep_run.sized_trajectories(sweep, indices, times[indices])
        for index, trajectory in zip(indices, trajectories, strict=True):
            write_trajectory_csv(folder / f"trajectory_{index:06d}.csv", trajectory)
    return folder


def _counts(statuses) -> str:
    return ", ".join(f"{label} {n}" for label, n in sorted(statuses.items()))
