"""Wall time of `debrisjax simulate` on the built-in default example, cold and warm.

Cold: an empty persistent compilation cache (a fresh DEBRISJAX_CACHE_DIR); warm: the same cache
again. Each run is a new process, as a user would start it. Usage: python benchmarks/startup.py
[--repeats N]
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time

from _machine import machine_info, write_result


def run_once(cache_dir: str, out_dir: str, extra: list[str]) -> float:
    env = dict(os.environ, DEBRISJAX_CACHE_DIR=cache_dir)
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "debrisjax.cli", "simulate", "--out", out_dir, *extra],
        check=True,
        env=env,
        stdout=subprocess.DEVNULL,
    )
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(machine_info())
    rows = {}
    for label, extra in [("with plots", []), ("--no-plots", ["--no-plots"])]:
        cold, warm = [], []
        for _ in range(args.repeats):
            with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as out:
                cold.append(run_once(cache, out, extra))
                warm.append(run_once(cache, out, extra))
        rows[label] = {"cold_s": cold, "warm_s": warm}
        print(
            f"{label:12s} cold {min(cold):6.2f} s (median {sorted(cold)[len(cold) // 2]:.2f})"
            f"   warm {min(warm):6.2f} s (median {sorted(warm)[len(warm) // 2]:.2f})"
        )
    print("wrote", write_result("startup", {"runs": rows}))


if __name__ == "__main__":
    main()
