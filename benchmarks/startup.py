"""Wall time of `debrisjax simulate` on the built-in default example, cold and warm.

Cold: empty caches (a fresh DEBRISJAX_CACHE_DIR: JAX's persistent compilation cache and, inside
it, debrisjax's cache of exported programs, `debrisjax._export_cache`); warm: the same caches
again. "warm, no export cache": DEBRISJAX_EXPORT_CACHE=0, the compilation cache warm (the
start-up before the export cache). "import only": `python -c "import debrisjax.cli._main"`,
the floor every command pays. Each run is a new process, as a user would start it; the rows of
one repeat run back to back. Usage: python benchmarks/startup.py [--repeats N]
"""

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

from _machine import machine_info, write_result


def run_once(cache_dir: str, out_dir: str, extra: list[str], export: bool = True) -> float:
    env = dict(os.environ, DEBRISJAX_CACHE_DIR=cache_dir)
    env["DEBRISJAX_EXPORT_CACHE"] = "1" if export else "0"
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "debrisjax.cli", "simulate", "--out", out_dir, *extra],
        check=True,
        env=env,
        stdout=subprocess.DEVNULL,
    )
    return time.perf_counter() - start


def _exported(cache: str) -> list[str]:
    """The files of debrisjax's export cache in `cache` (a warm run must add none)."""
    return sorted(p.name for p in pathlib.Path(cache, "debrisjax-export").glob("*"))


def import_once() -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "import debrisjax.cli._main"], check=True)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(machine_info())
    rows = {"import only": {"warm_s": [import_once() for _ in range(args.repeats)]}}
    for label, extra in [("with plots", []), ("--no-plots", ["--no-plots"])]:
        cold, warm, warm_plain, loads = [], [], [], []
        for _ in range(args.repeats):
            with tempfile.TemporaryDirectory() as cache, tempfile.TemporaryDirectory() as out:
                cold.append(run_once(cache, out, extra))
                exported = _exported(cache)
                warm.append(run_once(cache, out, extra))
                if _exported(cache) != exported:  # e.g. the source changed in between
                    print(f"warning: the warm run {label!r} missed the export cache")
                warm_plain.append(run_once(cache, out, extra, export=False))
                loads.append(os.getloadavg()[0])
        rows[label] = {
            "cold_s": cold,
            "warm_s": warm,
            "warm_no_export_cache_s": warm_plain,
            "load_average": loads,
        }
    for label, row in rows.items():
        text = "   ".join(
            f"{key[:-2].replace('_', ' ')} {min(v):6.2f} s (median {statistics.median(v):.2f})"
            for key, v in row.items()
            if key.endswith("_s")
        )
        print(f"{label:12s} {text}")
    print("wrote", write_result("startup", {"runs": rows}))


if __name__ == "__main__":
    main()
