"""Machine and version information printed and stored with every benchmark result, and the
compile-then-time helper of the JAX benchmarks."""

import json
import os
import pathlib
import platform
import time


def _cpu_model() -> str:
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_info() -> dict:
    import diffrax
    import equinox
    import jax

    return {
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        "platform": platform.platform(),
        "processor": _cpu_model(),
        "cpu_count": os.cpu_count(),
        "load_average": [round(x, 2) for x in os.getloadavg()],
        "python": platform.python_version(),
        "jax": jax.__version__,
        "jax_backend": jax.default_backend(),
        "diffrax": diffrax.__version__,
        "equinox": equinox.__version__,
    }


def write_result(name: str, result: dict) -> pathlib.Path:
    """Write `result` with the machine info to benchmarks/results/<name>.json."""
    folder = pathlib.Path(__file__).resolve().parent / "results"
    folder.mkdir(exist_ok=True)
    path = folder / f"{name}.json"
    path.write_text(json.dumps({"machine": machine_info(), **result}, indent=2) + "\n")
    return path


def timed(jitted, args, repeats: int) -> tuple[float, float]:
    """(compile s, best run s of `repeats`) of the jitted function `jitted` on `args`."""
    import jax

    start = time.perf_counter()
    program = jitted.lower(*args).compile()
    compile_s = time.perf_counter() - start
    runs = []
    for _ in range(repeats):
        start = time.perf_counter()
        jax.block_until_ready(program(*args))
        runs.append(time.perf_counter() - start)
    return compile_s, min(runs)
