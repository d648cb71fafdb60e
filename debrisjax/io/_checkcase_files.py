"""Files of the NASA check cases: the shipped reference runs (sim_04 of NASA/TM-2015-218675)
and the per-case CSV in the TM's column names and units."""

import importlib.resources
import io

import numpy as np

from ._writers import atomic_write


def checkcase_reference(number: int) -> tuple[str, dict[str, np.ndarray]] | None:
    """(file name, {TM column: values}) of the TM's reference run sim_04 of case `number`
    shipped with debrisjax (cases 1, 2 and 6), or `None` when none is at hand."""
    folder = importlib.resources.files("debrisjax.checkcases") / "data"
    names = sorted(p.name for p in folder.iterdir() if p.name.endswith("_sim_04.csv"))
    prefix = f"Atmos_{number:02d}_"
    matches = [name for name in names if name.startswith(prefix)]
    if not matches:
        return None
    data = np.genfromtxt(io.StringIO((folder / matches[0]).read_text()), delimiter=",", names=True)
    return matches[0], {name: np.asarray(data[name]) for name in data.dtype.names}


def write_checkcase_csv(path, table: dict[str, np.ndarray]):
    """Write a check-case table ({TM column: values}, `time` first) as CSV with the TM's
    header and 17 significant digits; its path."""
    buffer = io.StringIO()
    np.savetxt(
        buffer,
        np.column_stack(list(table.values())),
        fmt="%.17g",
        delimiter=",",
        header=",".join(table),
        comments="",
    )
    return atomic_write(path, buffer.getvalue())
