"""Trajectories per second and peak memory of the Monte Carlo path, from 10^2 to 10^6 fragments.

Each size runs `debrisjax footprint CONFIG --samples N --out DIR --no-plots --allow-failures`
(default CONFIG: the shipped debrisjax/examples/footprint.toml, the default stage with five
dispersed parameters, tsit5 at rtol 1e-6 / atol 1e-9) in a new process, as a user would: the
samples are drawn, solved in chunks of 1024 (ChunkSolver blocks), streamed to Parquet files
and summarised. Measured per size: the wall time of the process, the run's own elapsed time
(`summary.json`: drawing, solving and writing, compilation of the first chunk included), the
peak resident memory of the process and its children (`os.wait4` ru_maxrss), and the size of
the results on disk. The steady rate is the slope between the two largest sizes (from 10^3
up). The first size also fills the persistent compilation cache the later ones use.

Sizes whose predicted time does not fit in the remaining `--budget` seconds are not run: their
time and memory are EXTRAPOLATED (marked so in the table and the JSON) from the measured ones,
time from the steady rate, memory by the line through the two largest measured sizes.

Usage: python benchmarks/scaling.py [--sizes 100,1000,...] [--budget 900] [--workers K]
"""

import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np
from _machine import machine_info, write_result

DEFAULT_CONFIG = (
    pathlib.Path(__file__).resolve().parent.parent / "debrisjax" / "examples" / "footprint.toml"
)


def run_size(config, n: int, cache: str, workers: int | None) -> dict:
    """One `debrisjax footprint` process on `n` samples: wall, elapsed, peak RSS, disk."""
    with tempfile.TemporaryDirectory() as folder:
        out = pathlib.Path(folder) / "out"
        command = [sys.executable, "-m", "debrisjax.cli", "footprint", str(config)]
        command += ["--samples", str(n), "--out", str(out), "--no-plots", "--allow-failures"]
        if workers:
            command += ["--workers", str(workers)]
        env = dict(os.environ, DEBRISJAX_CACHE_DIR=cache)
        log_out, log_err = pathlib.Path(folder) / "stdout", pathlib.Path(folder) / "stderr"
        with open(log_out, "w") as f_out, open(log_err, "w") as f_err:
            start = time.perf_counter()
            process = subprocess.Popen(command, env=env, stdout=f_out, stderr=f_err)
            # os.wait4, not Popen.wait: it also returns this child's own peak memory
            _, status, usage = os.wait4(process.pid, 0)
            wall = time.perf_counter() - start
        process.returncode = os.waitstatus_to_exitcode(status)
        stdout, stderr = log_out.read_text(), log_err.read_text()
        if process.returncode:
            raise RuntimeError(f"footprint failed ({process.returncode}): {stderr[-2000:]}")
        summary = json.loads((out / "summary.json").read_text())
        disk = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
    return {
        "n": n,
        "wall_s": wall,
        "elapsed_s": summary["elapsed_s"],
        "samples_per_s": summary["samples_per_s"],
        "peak_rss_mib": usage.ru_maxrss / 1024,  # ru_maxrss is in KiB on Linux
        "disk_mib": disk / 2**20,
        "status_counts": summary["status_counts"],
        "execution": summary.get("execution"),
        "extrapolated": False,
        "stdout": stdout.strip().splitlines()[:3],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="100,1000,10000,100000,1000000")
    parser.add_argument("--budget", type=float, default=900.0, help="seconds of wall time")
    parser.add_argument("--workers", type=int, default=None, help="footprint --workers K")
    parser.add_argument("--config", type=pathlib.Path, default=DEFAULT_CONFIG)
    args = parser.parse_args()
    info = machine_info()
    print(info)
    sizes = [int(float(s)) for s in args.sizes.split(",")]
    start = time.perf_counter()
    rows: list[dict] = []
    with tempfile.TemporaryDirectory() as cache:
        for n in sizes:
            measured = [r for r in rows if not r["extrapolated"]]
            left = args.budget - (time.perf_counter() - start)
            if len(measured) >= 3 and _predict(measured, n)["wall_s"] > left:
                rows.append(_predict(measured, n))
            else:
                rows.append(run_size(args.config, n, cache, args.workers))
            r = rows[-1]
            print(
                f"N {n:>8d}  wall {r['wall_s']:8.1f} s  elapsed {r['elapsed_s']:8.1f} s"
                f"  {r['samples_per_s']:7.0f} samples/s  peak RSS {r['peak_rss_mib']:7.0f} MiB"
                f"  disk {r['disk_mib']:7.1f} MiB{'  EXTRAPOLATED' if r['extrapolated'] else ''}",
                flush=True,
            )
    measured = [r for r in rows if not r["extrapolated"]]
    steady = _steady_rate(measured)
    print(f"steady rate {steady:.0f} samples/s (slope between the two largest measured sizes)")
    name = "scaling" if not args.workers else f"scaling_workers{args.workers}"
    result = {"config": str(args.config), "workers": args.workers, "steady_samples_per_s": steady}
    print("wrote", write_result(name, {**result, "rows": rows}))


def _steady_rate(measured: list[dict]) -> float:
    """Samples/s between the two largest sizes (their difference cancels the start-up and the
    first chunk's compilation); N / elapsed of the largest when that slope is not usable."""
    ordered = sorted(measured, key=lambda r: r["n"])
    last = ordered[-1]
    if len(ordered) >= 2 and ordered[-2]["n"] >= 1000:
        a = ordered[-2]
        if last["elapsed_s"] > a["elapsed_s"]:
            return (last["n"] - a["n"]) / (last["elapsed_s"] - a["elapsed_s"])
    return last["n"] / last["elapsed_s"]


def _predict(measured: list[dict], n: int) -> dict:
    """Time from the steady rate after the largest measured size; memory and disk by the line
    through the two largest measured sizes (the small ones are all fixed cost)."""
    a, last = sorted(measured, key=lambda r: r["n"])[-2:]
    rate = _steady_rate(measured)
    ns = np.array([a["n"], last["n"]], float)
    rss = np.polyfit(ns, [a["peak_rss_mib"], last["peak_rss_mib"]], 1)
    disk = np.polyfit(ns, [a["disk_mib"], last["disk_mib"]], 1)
    elapsed = last["elapsed_s"] + (n - last["n"]) / rate
    return {
        "n": n,
        "wall_s": elapsed + (last["wall_s"] - last["elapsed_s"]),
        "elapsed_s": elapsed,
        "samples_per_s": n / elapsed,
        "peak_rss_mib": float(np.polyval(rss, n)),
        "disk_mib": float(np.polyval(disk, n)),
        "rss_mib_per_million": float(rss[0] * 1e6),
        "extrapolated": True,
    }


if __name__ == "__main__":
    main()
