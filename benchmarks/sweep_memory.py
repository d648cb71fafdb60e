"""Peak memory and time of `debrisjax sweep` against the number of swept values.

Each case runs the CLI (`sweep` of body.aero.CD0 over the built-in example with
max_time = "2000 s", a 70-80 s fall, figures on) twice, each time in a child process of its
own sharing a fresh JAX persistent compilation cache: cold (compiles), then warm (loads the
compiled programs). Compile time = cold wall time - warm wall time; run time = warm wall time
(both times of `main`, imports excluded). The peak RSS is each child's `ru_maxrss` from
`os.wait4` (the rusage of that child alone, where `resource.getrusage(RUSAGE_CHILDREN)` gives
the largest over all children so far). Usage:

    python benchmarks/sweep_memory.py [--values 200,1000,4020,100000] [--name sweep_memory]
"""

import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

from _machine import machine_info, write_result

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIG = ROOT / "debrisjax" / "examples" / "default.toml"


def child(count: int, folder: pathlib.Path, run: str) -> None:
    """Run one sweep of `count` values in this process; print its exit code and time as JSON."""
    from debrisjax.cli import main

    config = folder / "sweep.toml"
    config.write_text(CONFIG.read_text().replace('max_time = "1 h"', 'max_time = "2000 s"'))
    argv = ["sweep", str(config), "--param", "body.aero.CD0", "--range", f"0.3:0.7:{count}"]
    start = time.perf_counter()
    code = main([*argv, "--out", str(folder / run)])
    wall = time.perf_counter() - start
    rows = len((folder / run / "sweep.csv").read_text().splitlines()) - 1 if code < 2 else 0
    print(json.dumps({"exit": code, "rows": rows, "wall_s": wall}))


def _child_process(count: int, folder: str, run: str) -> dict:
    env = {**os.environ, "DEBRISJAX_CACHE_DIR": os.path.join(folder, "jax-cache")}
    command = [sys.executable, __file__, "--child", str(count), folder, run]
    process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, text=True)
    output = process.stdout.read().strip()
    _, status, usage = os.wait4(process.pid, 0)
    result = json.loads(output.splitlines()[-1]) if output else {}
    result["process_exit"] = os.waitstatus_to_exitcode(status)
    result["peak_rss_bytes"] = usage.ru_maxrss * 1024  # Linux: kilobytes
    return result


def measure(count: int) -> dict:
    """One case: a cold and a warm child process, their times and peak RSS."""
    with tempfile.TemporaryDirectory() as folder:
        cold = _child_process(count, folder, "cold")
        warm = _child_process(count, folder, "warm")
    return {
        "values": count,
        "cold": cold,
        "warm": warm,
        "compile_s": cold.get("wall_s", 0.0) - warm.get("wall_s", 0.0),
        "run_s": warm.get("wall_s", 0.0),
        "peak_rss_bytes": max(cold["peak_rss_bytes"], warm["peak_rss_bytes"]),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--values", default="200,1000,4020,100000", help="value counts")
    parser.add_argument("--name", default="sweep_memory", help="result file name")
    parser.add_argument("--child", nargs=3, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        return child(int(args.child[0]), pathlib.Path(args.child[1]), args.child[2])
    print(json.dumps(machine_info()))
    cases = []
    for count in [int(v) for v in args.values.split(",")]:
        case = measure(count)
        cases.append(case)
        print(
            f"{count:>7} values: exit {case['cold'].get('exit')}/{case['warm'].get('exit')}, "
            f"peak RSS {case['peak_rss_bytes'] / 2**30:.2f} GiB, compile "
            f"{case['compile_s']:.1f} s, run {case['run_s']:.1f} s",
            flush=True,
        )
    print(write_result(args.name, {"cases": cases}))


if __name__ == "__main__":
    main()
