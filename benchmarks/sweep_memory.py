"""Peak memory and time of `debrisjax sweep` against the number of swept values.

Each case runs the CLI (`sweep` of body.aero.CD0 over the built-in example with
max_time = "2000 s", a 70-80 s fall, figures on) in a child process of its own, with JAX's
persistent compilation cache off: compile time is the JAX tracing, lowering and XLA compile
events of the child (`jax.monitoring`), run time the rest of the sweep. The peak RSS is the
child's `ru_maxrss` (`os.wait4`: the rusage of that child alone, where
`resource.getrusage(RUSAGE_CHILDREN)` would give the largest over all children so far). Usage:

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
COMPILE_EVENTS = (
    "/jax/core/compile/jaxpr_trace_duration",
    "/jax/core/compile/jaxpr_to_mlir_module_duration",
    "/jax/core/compile/backend_compile_duration",
)


def child(count: int, folder: pathlib.Path) -> None:
    """Run one sweep of `count` values in this process; print its times as JSON."""
    import jax

    compile_s = [0.0]

    def listen(event: str, duration: float, **kwargs) -> None:
        if event in COMPILE_EVENTS:
            compile_s[0] += duration

    jax.monitoring.register_event_duration_secs_listener(listen)
    from debrisjax.cli import main

    config = folder / "sweep.toml"
    config.write_text(CONFIG.read_text().replace('max_time = "1 h"', 'max_time = "2000 s"'))
    argv = ["sweep", str(config), "--param", "body.aero.CD0", "--range", f"0.3:0.7:{count}"]
    start = time.perf_counter()
    code = main([*argv, "--out", str(folder / "out")])
    wall = time.perf_counter() - start
    rows = sum(1 for _ in open(folder / "out" / "sweep.csv")) - 1 if code in (0, 1) else 0
    print(json.dumps({"exit": code, "rows": rows, "wall_s": wall, "compile_s": compile_s[0]}))


def measure(count: int) -> dict:
    """One case in a child process: its times and peak RSS."""
    with tempfile.TemporaryDirectory() as folder:
        env = {**os.environ, "JAX_ENABLE_COMPILATION_CACHE": "false"}
        command = [sys.executable, __file__, "--child", str(count), folder]
        process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, text=True)
        output = process.stdout.read()
        _, status, usage = os.wait4(process.pid, 0)
        process.returncode = os.waitstatus_to_exitcode(status)
    last = output.strip().splitlines()[-1] if output.strip() else "{}"
    result = {"values": count, "process_exit": process.returncode, **json.loads(last)}
    result["peak_rss_bytes"] = usage.ru_maxrss * 1024  # Linux: kilobytes
    if "wall_s" in result:
        result["run_s"] = result["wall_s"] - result["compile_s"]
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--values", default="200,1000,4020,100000", help="value counts")
    parser.add_argument("--name", default="sweep_memory", help="result file name")
    parser.add_argument("--child", nargs=2, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        return child(int(args.child[0]), pathlib.Path(args.child[1]))
    print(json.dumps(machine_info()))
    cases = []
    for count in [int(v) for v in args.values.split(",")]:
        case = measure(count)
        cases.append(case)
        print(
            f"{count:>7} values: exit {case.get('exit')}, peak RSS "
            f"{case['peak_rss_bytes'] / 2**30:.2f} GiB, compile {case.get('compile_s', 0):.1f} s, "
            f"run {case.get('run_s', 0):.1f} s",
            flush=True,
        )
    print(write_result(args.name, {"cases": cases}))


if __name__ == "__main__":
    main()
