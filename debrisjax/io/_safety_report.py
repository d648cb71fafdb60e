"""Result files of a safety-area run: safety_area.json, safety_area.csv, impacts.csv,
casualties.json and envelope.png, each written atomically."""

import csv
import io
import pathlib

from .._status import status_label
from ..safety import BANDS
from ._writers import atomic_write, write_json

CSV_COLUMNS = (
    "failure_time_s", "class", "count", "samples", "failed", "impacts", "x_mean_m", "x_std_m",
    *(f"{band[:-2]}_{side}_m" for band in BANDS for side in ("low", "high")),
)  # fmt: skip
"""safety_area.csv: one row per failure time and class, a row 'all' (the hull over classes)
per failure time and a last row 'overall' (the hull over failure times); lengths in m."""


def safety_rows(summary: dict) -> list[dict]:
    """The rows of safety_area.csv (see `CSV_COLUMNS`) from a `safety_summary` dict."""
    rows = []
    for time in summary["failure_times"]:
        t = time["failure_time_s"]
        rows += [_row(t, c["name"], c) for c in time["classes"]]
        rows.append(_row(t, "all", time))
    rows.append(_row(None, "overall", summary["overall"]))
    return rows


def _row(time, name: str, entry: dict) -> dict:
    row = {"failure_time_s": time, "class": name, **{k: entry.get(k) for k in CSV_COLUMNS[2:8]}}
    for band in BANDS:
        low, high = entry.get(band) or (None, None)
        row[f"{band[:-2]}_low_m"], row[f"{band[:-2]}_high_m"] = low, high
    return row


def write_safety_csv(path, summary: dict) -> pathlib.Path:
    """safety_area.csv (empty cells where a value does not apply)."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, CSV_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for row in safety_rows(summary):
        writer.writerow(
            {
                k: "" if v is None else (repr(v) if isinstance(v, float) else v)
                for k, v in row.items()
            }
        )
    return atomic_write(path, buffer.getvalue())


def write_impacts_csv(path, run) -> pathlib.Path:
    """impacts.csv: one row per sample (failed ones included) with its failure time, class,
    sample_id, every input (delta_v, release state, dispersed keys) and output (SI units;
    status as its label); a column a class does not have is left empty."""
    columns = ["failure_time_s", "class"]
    for row in run.impacts:
        for table in row:
            columns += [k for k in table if k not in columns]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, columns, restval="", lineterminator="\n")
    writer.writeheader()
    for time, row in zip(run.failure_times, run.impacts, strict=True):
        for name, table in zip(run.classes, row, strict=True):
            for i in range(run.samples):
                values = {k: v[i].item() for k, v in table.items()}
                values["status"] = status_label(values["status"])
                writer.writerow({"failure_time_s": float(time), "class": name, **values})
    return atomic_write(path, buffer.getvalue())


def write_safety_results(
    out_dir, summary: dict, run, casualties: dict | None, plots: bool
) -> list[pathlib.Path]:
    """Write the result files into `out_dir` (created if needed); returns their paths."""
    out_dir = pathlib.Path(out_dir)
    paths = [
        write_json(out_dir / "safety_area.json", summary),
        write_safety_csv(out_dir / "safety_area.csv", summary),
        write_impacts_csv(out_dir / "impacts.csv", run),
    ]
    if casualties is not None:
        paths.append(write_json(out_dir / "casualties.json", casualties))
    if plots:
        from ..plotting import plot_envelope, save_png

        paths.append(save_png(plot_envelope(summary), out_dir / "envelope.png"))
    return paths
