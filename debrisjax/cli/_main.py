"""The `debrisjax` command line: `simulate [CONFIG] --out DIR`, `validate CONFIG`, `--version`.

Exit codes: 0 success, 1 the simulation ended without impact (status printed), 2 config or
usage error, 3 a runtime check inside a compiled program failed (equinox's `error_if`, e.g. in
diffrax; a bug or an input no check caught): one `error: ...` line on stderr, no traceback.
"""

import argparse
import atexit
import contextlib
import importlib.metadata
import logging
import os
import pathlib
import re
import sys
import tomllib
import typing
import warnings

from ._figure_process import FigureError, FigureProcess

_EXTRA_COMMANDS = []
"""Functions `register(subparsers)` of the commands defined in their own modules; each adds its
sub-parser and sets `run=function(args) -> exit code` with `set_defaults`."""
_EXTRA_COMMANDS.append(importlib.import_module("._analytic", __package__).register)
_EXTRA_COMMANDS.append(importlib.import_module("._presets", __package__).register)
_EXTRA_COMMANDS.append(importlib.import_module("._sweep", __package__).register)
_EXTRA_COMMANDS.append(importlib.import_module("._footprint", __package__).register)
_EXTRA_COMMANDS.append(importlib.import_module("._safety", __package__).register)
_EXTRA_COMMANDS.append(importlib.import_module("._sensitivity", __package__).register)
_EXTRA_COMMANDS.append(importlib.import_module("._calibrate", __package__).register)
_EXTRA_COMMANDS.append(importlib.import_module("._video", __package__).register)
_EXTRA_COMMANDS.append(importlib.import_module("._checkcases", __package__).register)

CACHE_ENV = "DEBRISJAX_CACHE_DIR"
"""Environment variable overriding the folder of the persistent compilation cache."""
MAX_ERROR_CHARS = 500
"""Longest `error:` line printed (a longer message is cut, ending in '...')."""


class _Parser(argparse.ArgumentParser):
    """argparse's parser, its usage errors ending in one `error: PROG: ...` line."""

    def error(self, message: str) -> typing.NoReturn:
        self.print_usage(sys.stderr)
        self.exit(2, f"error: {self.prog}: {message}\n")


def _version() -> str:
    try:
        return importlib.metadata.version("debrisjax")
    except importlib.metadata.PackageNotFoundError:
        from debrisjax import __version__

        return __version__


def _parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="debrisjax", description="Simulate the tumbling fall of rocket debris.")
    parser.add_argument("--version", action="version", version=f"debrisjax {_version()}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    sim = commands.add_parser("simulate", help="simulate a scenario and write its results")
    sim.add_argument(
        "config",
        nargs="?",
        type=pathlib.Path,
        help="TOML scenario file (default: the built-in example)",
    )
    sim.add_argument(
        "--out",
        type=pathlib.Path,
        default=pathlib.Path("debrisjax-out"),
        metavar="DIR",
        help="output folder (default: %(default)s)",
    )
    sim.add_argument("--no-plots", action="store_true", help="do not write the PNG figures")
    sim.add_argument(
        "--animate", action="store_true", help="also write an animation (GIF; MP4 with ffmpeg)"
    )
    sim.set_defaults(run=_simulate)
    check = commands.add_parser("validate", help="check a scenario file, print its SI values")
    check.add_argument("config", type=pathlib.Path, help="TOML scenario file")
    check.set_defaults(run=_validate)
    for register in _EXTRA_COMMANDS:
        register(commands)
    return parser


def _enable_compilation_cache() -> None:
    """Turn on JAX's persistent compilation cache, so that warm starts skip XLA compilation:
    in $DEBRISJAX_CACHE_DIR if set, else in a folder JAX was already given, else in
    ~/.cache/debrisjax/jax (under $XDG_CACHE_HOME if set)."""
    import jax

    folder = os.environ.get(CACHE_ENV)
    if not folder and jax.config.jax_compilation_cache_dir:
        return
    folder = folder or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "debrisjax", "jax"
    )
    jax.config.update("jax_compilation_cache_dir", folder)
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
    jax.config.update("jax_persistent_cache_min_entry_size_bytes", 0)


def _quiet_runtime_checks() -> None:
    """JAX logs a failed host callback with its traceback (logger `jax._src.callback`) before
    raising it again as a `JaxRuntimeError`; a failed equinox runtime check is reported by
    `main` as one `error:` line instead. Other callbacks' failures are still logged."""
    logging.getLogger("jax._src.callback").addFilter(
        lambda record: (
            not (record.exc_info and type(record.exc_info[1]).__name__ == "_EquinoxRuntimeError")
        )
    )


def _plain_warnings() -> None:
    """Warnings (e.g. a large validity indicator) as one `warning: ...` line each."""
    warnings.formatwarning = lambda message, *args, **kwargs: f"warning: {message}\n"


def _fail(message: str, code: int = 2) -> int:
    """Print `message` as one `error:` line of at most `MAX_ERROR_CHARS`; the exit `code`."""
    line = " ".join(message.split())
    if len(line) > MAX_ERROR_CHARS:
        line = line[: MAX_ERROR_CHARS - 3] + "..."
    print(f"error: {line}", file=sys.stderr)
    return code


def _runtime_check_message(exc: RuntimeError) -> str | None:
    """The message of the failed equinox runtime check behind a JAX runtime error, or None if
    `exc` is not a JAX runtime error."""
    jax = sys.modules.get("jax")
    if jax is None or not isinstance(exc, jax.errors.JaxRuntimeError):
        return None
    found = re.search(r"EquinoxRuntimeError: (.+?)(?:\n\s*\n|$)", str(exc), re.S)
    return (found.group(1) if found else str(exc).splitlines()[0]).strip()


def main(argv: list[str] | None = None) -> int:
    """Run the command line with `argv` (default `sys.argv[1:]`); returns the exit code."""
    try:
        args = _parser().parse_args(argv)
    except SystemExit as exc:  # --help, --version and usage errors
        return exc.code if isinstance(exc.code, int) else 2
    _enable_compilation_cache()
    _plain_warnings()
    _quiet_runtime_checks()
    from debrisjax.io import ConfigError

    try:
        return args.run(args)
    except ConfigError as exc:
        return _fail(str(exc))
    except (FileNotFoundError, tomllib.TOMLDecodeError, ValueError) as exc:
        return _fail(str(exc))
    except MemoryError as exc:  # e.g. numpy refusing a huge array for a huge --samples
        return _fail(f"not enough memory for this run ({exc}); ask for less work")
    except FigureError as exc:  # the other results are written by then
        print(exc.details, file=sys.stderr)
        return _fail(f"the figures were not drawn: {exc} (the figure process's report is above)")
    except BrokenPipeError:  # e.g. `debrisjax validate x.toml | head`
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:
        return _fail(f"cannot write the results: {exc}")
    except RuntimeError as exc:
        message = _runtime_check_message(exc)
        if message is None:
            raise
        return _fail(f"a runtime check in the compiled solve failed: {message}", code=3)


def console_main() -> typing.NoReturn:
    """The `debrisjax` executable and `python -m debrisjax.cli`: `main`, then the exit.

    Once `main` has returned, every result is written and closed. The atexit handlers run
    (logging, JAX's clean-up, a Dask cluster's shutdown), then the process ends without the
    interpreter's tear-down of the JAX runtime and of every module, which costs 0.3 s, a tenth
    of a warm `debrisjax simulate`.
    """
    code = main()
    with contextlib.suppress(BrokenPipeError):  # e.g. `debrisjax validate x.toml | head`
        sys.stdout.flush()
        sys.stderr.flush()
    atexit._run_exitfuncs()  # CPython's own exit step (no public name), before os._exit
    os._exit(code)


def _validate(args) -> int:
    from debrisjax.io import flatten, load_scenarios

    for scenario in load_scenarios(args.config):
        print(f"OK: {scenario.name}")
        for key, value in flatten(scenario.resolved):
            unit = scenario.units.get(key, "")
            print(f"  {key} = {value!r}{f' {unit}' if unit else ''}")
    return 0


def _simulate(args) -> int:
    from debrisjax.io import (
        load_scenarios,
        summary_dict,
        writable_folder,
        write_summary_json,
        write_trajectory_csv,
    )

    with FigureProcess() if not args.no_plots else contextlib.nullcontext() as figures:
        scenarios = load_scenarios(args.config)
        writable_folder(args.out)  # fail before the simulation, not after
        if scenarios[0].model == "sixdof":
            return _simulate_sixdof(scenarios[0], args, figures)
        if scenarios[0].batch_index is not None:
            return _simulate_batch(scenarios, args, figures)
        scenario = scenarios[0]
        flight = _cached_simulation(scenario)
        summary = summary_dict(flight, scenario)
        paths = [
            write_summary_json(args.out / "summary.json", flight, scenario),
            write_trajectory_csv(args.out / "trajectory.csv", flight.trajectory),
        ]
        if figures is not None:
            paths += figures.write("flight", _plot_columns(scenario, flight), args.out)
    if args.animate:
        from debrisjax.plotting import animate_flight

        paths += animate_flight(flight.trajectory, float(scenario.body.length), args.out)
    print(f"{scenario.name}: status {summary['status']}")
    print(f"  impact time   {summary['impact_time_s']:.3f} s")
    print(f"  range         {summary['impact_x_m'] / 1e3:.4f} km")
    print(f"  impact speed  {summary['impact_speed_mps']:.2f} m/s")
    print(f"  apogee        {summary['apogee_m'] / 1e3:.4f} km")
    print(f"  regime        {summary['regime']} ({summary['full_rotations']} full rotations)")
    if "label_matching_v0" in summary:
        print(
            f"  branch        {summary['branch']} (the label whose root is V0 at t = 0: "
            f"{summary['label_matching_v0']})"
        )
        if summary["branch_point_time_s"] is not None:
            print(f"  branch point  {summary['branch_point_time_s']:.6f} s")
    return _report_written(paths, summary["status"])


def _report_written(paths, status: str) -> int:
    """Print the files written; the exit code of one fall with this status (1 unless an
    impact, with the reason on stderr)."""
    print("wrote:")
    for path in paths:
        print(f"  {path}")
    if status != "impact":
        print(f"simulation failed: status {status} (no ground impact)", file=sys.stderr)
        return 1
    return 0


def _simulate_sixdof(scenario, args, figures) -> int:
    """A 6-DOF config: summary.json, trajectory.csv and the figures (by `figures`, a
    `FigureProcess`, unless it is None)."""
    from debrisjax.io import ConfigError, sixdof_columns, sixdof_summary_dict, write_sixdof_results

    if args.animate:
        raise ConfigError(
            "--animate: the animation is drawn for planar falls only", key="--animate"
        )
    flight = _cached_sixdof_simulation(scenario)
    summary = sixdof_summary_dict(flight, scenario)
    paths = write_sixdof_results(args.out, flight, scenario)
    if figures is not None:
        paths += figures.write("sixdof", sixdof_columns(flight.trajectory), args.out)
    print(f"{scenario.name}: status {summary['status']}")
    print(f"  impact time   {summary['impact_time_s']:.3f} s")
    print(
        f"  impact point  {summary['impact_latitude_deg']:.6f} deg N, "
        f"{summary['impact_longitude_deg']:.6f} deg E"
    )
    print(f"  downrange     {summary['impact_downrange_m'] / 1e3:.4f} km")
    print(f"  crossrange    {summary['impact_crossrange_m'] / 1e3:.4f} km")
    print(f"  impact speed  {summary['impact_speed_mps']:.2f} m/s")
    return _report_written(paths, summary["status"])


def _cached_sixdof_simulation(scenario):
    """`scenario.simulate()` of a `SixDofScenario`, its traced program from disk on warm
    starts (as `_cached_simulation`)."""
    from debrisjax._export_cache import call
    from debrisjax.sixdof import simulate_sixdof

    keywords = scenario.simulate_keywords()
    return call(simulate_sixdof, scenario.body, scenario.initial, scenario.environment, **keywords)


def _cached_simulation(scenario):
    """`scenario.simulate()`, its traced program from disk on warm starts (jax.export): the
    whole `debrisjax.simulate` is traced, its config already checked ("auto" solver choice
    made from the nominal case first, `fixed_solver`)."""
    from debrisjax import simulate
    from debrisjax._export_cache import call
    from debrisjax.scenario import simulate_keywords

    keywords = simulate_keywords(scenario, saveat=scenario.output_step)
    return call(simulate, scenario.body, scenario.initial, scenario.environment(), **keywords)


def _plot_columns(scenario, flight) -> dict:
    """The columns of `plot_flight`: the trajectory and the exact time derivatives of alpha
    (orders 1-3) and gamma."""
    from debrisjax import _export_cache, trajectory_derivatives

    derivatives = _export_cache.call(
        trajectory_derivatives,
        scenario.dynamics(),
        scenario.body,
        scenario.environment(),
        flight.trajectory,
    )
    return flight.trajectory.columns(derivatives)


def _simulate_batch(scenarios, args, figures) -> int:
    """A [[body]] config: all bodies vmapped, per-body files, summary.csv, overlaid plots
    (by `figures`, a `FigureProcess`, unless it is None)."""
    from debrisjax.io import simulate_scenarios, write_batch_results

    flights = simulate_scenarios(scenarios)
    paths, summaries = write_batch_results(args.out, scenarios, flights)
    if figures is not None:
        columns = [flight.trajectory.columns() for flight in flights]
        paths += figures.write("overlay", columns, [s.name for s in scenarios], args.out)
    if args.animate:
        from debrisjax.io import file_stem
        from debrisjax.plotting import animate_flight

        for scenario, flight in zip(scenarios, flights, strict=True):
            stem = f"flight_{file_stem(scenario.name)}"
            length = float(scenario.body.length)
            paths += animate_flight(flight.trajectory, length, args.out, stem=stem)
    print(f"{len(scenarios)} bodies:")
    for row in summaries:
        print(
            f"  {row['name']:<24} {row['status']:<10} t {row['impact_time_s']:9.3f} s  "
            f"x {row['impact_x_m'] / 1e3:9.4f} km  V {row['impact_speed_mps']:8.2f} m/s"
        )
    print("wrote:")
    for path in paths:
        print(f"  {path}")
    failed = [row["name"] for row in summaries if row["status"] != "impact"]
    if failed:
        print(f"simulation failed (no ground impact): {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0
