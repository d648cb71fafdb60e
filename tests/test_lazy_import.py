"""`import debrisjax` and the command line's parser import no JAX (a fast `--help` and usage
error); float64 is on however JAX gets imported."""

import os
import subprocess
import sys
import time

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _python(code: str, **env) -> str:
    """Run `code` in a fresh interpreter (this checkout first on the path); its stdout."""
    environment = {**os.environ, "PYTHONPATH": ROOT, **env}
    environment.pop("JAX_ENABLE_X64", None)
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=environment, check=True
    )
    return done.stdout.strip()


def test_the_parser_imports_neither_jax_nor_numpy():
    loaded = _python(
        "import sys, debrisjax.cli._main as m; m._parser();"
        "print(sorted({n.split('.')[0] for n in sys.modules} & {'jax', 'numpy', 'diffrax'}))"
    )
    assert loaded == "[]"


@pytest.mark.parametrize(
    "code",
    [
        "import debrisjax, jax.numpy as jnp; print(jnp.zeros(1).dtype)",  # JAX after
        "import jax, debrisjax, jax.numpy as jnp; print(jnp.zeros(1).dtype)",  # JAX before
        "from debrisjax.aero import FullCircleAero; import jax.numpy as jnp;"
        "print(jnp.zeros(1).dtype)",  # a subpackage first
    ],
)
def test_float64_however_jax_is_imported(code):
    assert _python(code) == "float64"


def test_public_names_resolve_on_first_use():
    names = _python(
        "import debrisjax as dj; print(dj.simulate.__module__, dj.Body.__name__,"
        "dj.io.__name__, 'simulate' in dir(dj), dj.__version__)"
    )
    assert names == "debrisjax._simulate Body debrisjax.io True 0.1.0"
    with pytest.raises(subprocess.CalledProcessError):
        _python("import debrisjax; debrisjax.no_such_name")


def test_help_and_usage_errors_take_under_half_a_second():
    """Wall time of the whole process, best of three (a loaded CI machine gets 3x slack)."""
    for arguments in (["--help"], ["simulate", "--no-such-option"]):
        best = min(_timed([sys.executable, "-m", "debrisjax.cli", *arguments]) for _ in range(3))
        assert best < 1.5, (arguments, best)


def _timed(command) -> float:
    start = time.perf_counter()
    subprocess.run(command, capture_output=True, env={**os.environ, "PYTHONPATH": ROOT})
    return time.perf_counter() - start
