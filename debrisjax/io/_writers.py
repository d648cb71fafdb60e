"""Result files: `summary.json` (impact summary + resolved config) and `trajectory.csv`.

Every file is written atomically: to a temporary file in the same folder, then `os.replace`d,
so a reader never sees half a file.
"""

import io
import json
import math
import os
import pathlib
import tempfile

import numpy as np

from .._results import TRAJECTORY_UNITS, Flight, Trajectory, impact_summary

_UMASK = os.umask(0)
os.umask(_UMASK)
FILE_MODE = 0o666 & ~_UMASK
"""Permissions of written files: those of a plain `open` (mkstemp alone would give 0o600)."""


def atomic_write(path, data: str | bytes) -> pathlib.Path:
    """Write `data` to `path` (creating its folder) via a temporary file and `os.replace`."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.chmod(tmp, FILE_MODE)
        with os.fdopen(fd, mode, **({} if mode == "wb" else {"encoding": "utf-8"})) as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        pathlib.Path(tmp).unlink(missing_ok=True)
        raise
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
        "debrisjax_version": __version__,
        "config": scenario.resolved,
    }


def write_summary_json(path, flight: Flight, scenario) -> pathlib.Path:
    """Write `summary_dict(flight, scenario)` as JSON (non-finite numbers as null)."""
    text = json.dumps(_finite_or_none(summary_dict(flight, scenario)), indent=2, allow_nan=False)
    return atomic_write(path, text + "\n")


def write_trajectory_csv(path, trajectory: Trajectory) -> pathlib.Path:
    """Write the valid rows of one trajectory, one column per `TRAJECTORY_UNITS` entry (SI),
    with a header naming the units: ``t [s],x [m],z [m],...``."""
    columns = trajectory.columns()
    header = ",".join(f"{name} [{unit}]" for name, unit in TRAJECTORY_UNITS.items())
    table = np.column_stack([columns[name] for name in TRAJECTORY_UNITS])
    buffer = io.StringIO()
    np.savetxt(buffer, table, fmt="%.17g", delimiter=",", header=header, comments="")
    return atomic_write(path, buffer.getvalue())
