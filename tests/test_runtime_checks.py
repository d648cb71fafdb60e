"""A runtime check inside the compiled solve (equinox's `error_if`, as diffrax and optimistix
use it) is never lost: `debrisjax simulate` (the export cache, which traces the checks as NaN)
ends without an impact, its status printed (a NaN trial step is rejected, and so is every
later one, until max_steps); every other command, which keeps equinox's default,
stops with one clear `error:` line and exit code 3. The check is injected into the planar
model's vector field for these runs only, in a fresh process."""

import os
import subprocess
import sys

from debrisjax.io import default_config_path

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INJECTED = """
import sys
import equinox as eqx
from debrisjax.dynamics import PlanarModel

unchecked = PlanarModel.vector_field


def checked(self, t, state, body, env):
    return eqx.error_if(unchecked(self, t, state, body, env), t > 1.0, "injected check: t > 1 s")


PlanarModel.vector_field = checked
from debrisjax.cli import main

sys.exit(main(sys.argv[1:]))
"""


def _config(tmp_path):
    """The default example with 2000 steps allowed (the rejected steps end sooner)."""
    text = (
        default_config_path()
        .read_text()
        .replace("[simulation]\n", "[simulation]\nmax_steps = 2000\n")
    )
    path = tmp_path / "config.toml"
    path.write_text(text)
    return str(path)


def _run(arguments, tmp_path, **env):
    environment = {**os.environ, "PYTHONPATH": ROOT, "DEBRISJAX_CACHE_DIR": str(tmp_path), **env}
    environment.pop("EQX_ON_ERROR", None)
    return subprocess.run(
        [sys.executable, "-c", INJECTED, *arguments],
        capture_output=True,
        text=True,
        env=environment,
        cwd=tmp_path,
    )


def test_simulate_reports_a_failed_status(tmp_path):
    done = _run(["simulate", _config(tmp_path), "--no-plots"], tmp_path)
    assert done.returncode == 1, done.stderr
    assert done.stderr == "simulation failed: status max_steps (no ground impact)\n"
    assert "status max_steps" in done.stdout and "impact time   1.000 s" in done.stdout


def test_other_commands_stop_with_one_error_line(tmp_path):
    arguments = ["sweep", _config(tmp_path), "--param", "body.mass", "--values", "90,110"]
    done = _run([*arguments, "--no-plots"], tmp_path)
    assert done.returncode == 3, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: a runtime check"), done.stderr
    assert "injected check: t > 1 s" in lines[0]
