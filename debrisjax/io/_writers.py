"""Result files: `summary.json` (impact summary + resolved config) and `trajectory.csv`.

Every file is written atomically: to a temporary file in the same folder, then `os.replace`d,
so a reader never sees half a file.
"""

import contextlib
import csv
import io
import itertools
import json
import math
import os
import pathlib
import re
import tempfile
import warnings
from collections.abc import Iterable

import numpy as np

from .._config_error import ConfigError
from .._results import TRAJECTORY_UNITS, Flight, Trajectory, impact_summary

_UMASK = os.umask(0)
os.umask(_UMASK)
FILE_MODE = 0o666 & ~_UMASK
"""Permissions of written files: those of a plain `open` (mkstemp alone would give 0o600)."""


TEMP_PREFIX = ".debrisjax-partial."
"""Prefix of every temporary file `atomic_open` creates: the only files debrisjax removes
without having listed them (one left by a kill during a write)."""


@contextlib.contextmanager
def atomic_open(path, mode: str = "w"):
    """A file object (`mode` "w" text, "wb" bytes) on a temporary file beside `path`, moved to
    `path` with `os.replace` when the block ends without error and removed otherwise, so that
    a reader never sees half a file. Creates the folder of `path` if needed."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f"{TEMP_PREFIX}{path.name}.", suffix=".tmp")
    try:
        os.chmod(tmp, FILE_MODE)
        with os.fdopen(fd, mode, **({} if "b" in mode else {"encoding": "utf-8"})) as f:
            yield f
        os.replace(tmp, path)
    except BaseException:
        pathlib.Path(tmp).unlink(missing_ok=True)
        raise


def atomic_write(path, data: str | bytes) -> pathlib.Path:
    """Write `data` to `path` (creating its folder) with `atomic_open`."""
    with atomic_open(path, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)
    return pathlib.Path(path)


def writable_folder(path, option: str = "--out") -> pathlib.Path:
    """Create folder `path` if needed and check that files can be made in it, by creating and
    removing a probe file (the permission bits alone say nothing for root or on a read-only
    mount). Raises `ConfigError` naming `option` before any work whose results would be lost."""
    path = pathlib.Path(path)
    try:
        path.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=path, prefix=f"{TEMP_PREFIX}probe.", suffix=".tmp")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ConfigError(
            f"{option} {path}: cannot write results there ({reason}); choose a writable folder",
            key=option,
        ) from None
    return path


def _finite_or_none(value):
    """JSON has no NaN/inf: such floats become null (recursively)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite_or_none(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite_or_none(v) for v in value]
    return value


def summary_dict(flight: Flight, scenario) -> dict:
    """The content of `summary.json`: `name`, the keys of `debrisjax.impact_summary` (SI units,
    angles in degrees), `debrisjax_version` and `config` (the scenario's resolved config)."""
    from .. import __version__

    return {
        "name": scenario.name,
        **impact_summary(flight.impact),
        **_third_order_labels(flight, scenario),
        "debrisjax_version": __version__,
        "config": scenario.resolved,
    }


def _third_order_labels(flight: Flight, scenario) -> dict:
    """For the third-order form: its branch, the fixed root label whose root is V0 at t = 0,
    and the branch-point time of a fixed-label run that ended there."""
    if scenario.model != "freefall_third_order":
        return {}
    from .._status import Status
    from ..dynamics import matching_label

    ended_at_branch_point = int(np.asarray(flight.impact.status)) == Status.BRANCH_POINT
    return {
        "branch": scenario.branch,
        "label_matching_v0": matching_label(
            scenario.body, scenario.initial, scenario.environment()
        ),
        "branch_point_time_s": float(flight.impact.time) if ended_at_branch_point else None,
    }


def write_summary_json(path, flight: Flight, scenario) -> pathlib.Path:
    """Write `summary_dict(flight, scenario)` as JSON (non-finite numbers as null)."""
    with warnings.catch_warnings():  # the caller has seen impact_summary's warnings already
        warnings.simplefilter("ignore", UserWarning)
        summary = summary_dict(flight, scenario)
    return write_json(path, summary)


def write_json(path, data) -> pathlib.Path:
    """Write `data` as indented JSON, non-finite floats as null, atomically; its path."""
    return atomic_write(path, json.dumps(_finite_or_none(data), indent=2, allow_nan=False) + "\n")


def write_trajectory_csv(path, trajectory: Trajectory) -> pathlib.Path:
    """Write the valid rows of one trajectory, one column per `TRAJECTORY_UNITS` entry (SI),
    with a header naming the units: ``t [s],x [m],z [m],...``."""
    return write_columns_csv(path, trajectory.columns(), TRAJECTORY_UNITS)


def write_columns_csv(path, columns: dict, units: dict[str, str]) -> pathlib.Path:
    """Write the (n,) arrays `columns[name]` for each name of `units` ({name: SI unit}), in
    that order, under a header naming the units: ``t [s],x [m],...``."""
    header = ",".join(f"{name} [{unit}]" for name, unit in units.items())
    table = np.column_stack([columns[name] for name in units])
    buffer = io.StringIO()
    np.savetxt(buffer, table, fmt="%.17g", delimiter=",", header=header, comments="")
    return atomic_write(path, buffer.getvalue())


def write_summary_csv(path, rows: Iterable[dict]) -> pathlib.Path:
    """Write one CSV row per dict of `rows` (the keys of the first row as the header; nested
    values such as `config` left out), e.g. the `summary_dict`s of a batch. `rows` may be a
    generator: each row is written as it comes (the file appears, atomically, at the end)."""
    rows = iter(rows)
    first = next(rows)
    columns = [key for key, value in first.items() if not isinstance(value, dict | list)]
    with atomic_open(path) as f:
        writer = csv.DictWriter(f, columns, extrasaction="ignore", lineterminator="\n")
        writer.writeheader()
        for row in itertools.chain([first], rows):
            writer.writerow({key: _csv_value(row.get(key)) for key in columns})
    return pathlib.Path(path)


def _csv_value(value):
    return repr(value) if isinstance(value, float) else value


def file_stem(name: str) -> str:
    """`name` made safe as part of a file name: runs of other characters than letters,
    digits, '-', '.' and '_' become '_'."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("_") or "body"


def write_batch_results(out_dir, scenarios, flights) -> tuple[list[pathlib.Path], list[dict]]:
    """Write `summary_<name>.json` and `trajectory_<name>.csv` per body and `summary.csv` (one
    row per body: name and the `debrisjax.impact_summary` keys) into `out_dir`. Returns the
    paths and the summary rows."""
    out_dir = pathlib.Path(out_dir)
    paths, rows, stems = [], [], set()
    for scenario, flight in zip(scenarios, flights, strict=True):
        stem = file_stem(scenario.name)
        stem = stem if stem not in stems else f"{stem}_{len(stems)}"
        stems.add(stem)
        paths.append(write_summary_json(out_dir / f"summary_{stem}.json", flight, scenario))
        if flight.trajectory is not None:
            path = out_dir / f"trajectory_{stem}.csv"
            paths.append(write_trajectory_csv(path, flight.trajectory))
        rows.append({"name": scenario.name, **impact_summary(flight.impact)})
    paths.insert(0, write_summary_csv(out_dir / "summary.csv", rows))
    return paths, rows
