"""Build and run `planar_dopri5.c`, the compiled scalar reference of the benchmark case.

`build()` compiles it with `gcc -O2` into a temporary folder at benchmark time; `run()` times
it on given release states in one or several concurrent processes (each process one core,
one trajectory at a time). Used by benchmarks/throughput.py.
"""

import os
import pathlib
import resource
import shutil
import subprocess
import tempfile
import time

import numpy as np

SOURCE = pathlib.Path(__file__).resolve().parent / "planar_dopri5.c"
CFLAGS = ["-O2"]
BODY_KEYS = (
    "mass",
    "length",
    "area",
    "inertia",
    "cd0",
    "cl_alpha",
    "cw",
    "cm_alpha",
    "cmq",
    "speed",
    "altitude",
)


def build(folder: str | None = None) -> pathlib.Path | None:
    """The compiled program (gcc -O2), or None when no C compiler is found."""
    compiler = shutil.which("gcc") or shutil.which("cc")
    if compiler is None:
        return None
    folder = pathlib.Path(folder or tempfile.mkdtemp(prefix="debrisjax-reference-"))
    program = folder / "planar_dopri5"
    subprocess.run(
        [compiler, *CFLAGS, "-o", str(program), str(SOURCE), "-lm"], check=True, capture_output=True
    )
    return program


def compiler_version() -> str:
    compiler = shutil.which("gcc") or shutil.which("cc")
    if compiler is None:
        return "none"
    out = subprocess.run([compiler, "--version"], capture_output=True, text=True).stdout
    return out.splitlines()[0] if out else compiler


def run(program, case: dict, gamma, alpha, rate, rtol: float, atol: float, processes: int = 1):
    """Impact ranges and steps of every release state, and the timing, with the samples dealt
    round-robin to `processes` concurrent processes.

    Returns {"run_s": wall time from the first start to the last exit, "integration_s": the
    longest in-process integration time (file reading and writing excluded), "cpu_s": CPU time
    of the processes, "x": (n,) impact range [m], "steps": (n,) steps}."""
    n = len(gamma)
    states = np.stack([gamma, alpha, rate], axis=1)
    args = [repr(float(case[key])) for key in BODY_KEYS] + [repr(rtol), repr(atol)]
    with tempfile.TemporaryDirectory() as folder:
        parts = [np.arange(k, n, processes) for k in range(processes)]
        inputs = [os.path.join(folder, f"in{k}.txt") for k in range(processes)]
        outputs = [os.path.join(folder, f"out{k}.txt") for k in range(processes)]
        for path, part in zip(inputs, parts, strict=True):
            np.savetxt(path, states[part], fmt="%.17g")
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        jobs = [
            subprocess.Popen([str(program), i, o, *args], stdout=subprocess.PIPE, text=True)
            for i, o in zip(inputs, outputs, strict=True)
        ]
        seconds = [float(job.communicate()[0]) for job in jobs]
        run_s = time.perf_counter() - start
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if any(job.returncode for job in jobs):
            raise RuntimeError(f"{program} failed")
        x, steps = np.empty(n), np.empty(n)
        for path, part in zip(outputs, parts, strict=True):
            result = np.loadtxt(path, ndmin=2)
            x[part], steps[part] = result[:, 1], result[:, 2]
    cpu_s = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    return {"run_s": run_s, "integration_s": max(seconds), "cpu_s": cpu_s, "x": x, "steps": steps}
