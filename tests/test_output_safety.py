"""Output folders: debrisjax deletes only its own files, refuses chunk files it did not list, and
checks that --out is writable before any simulation (issue 13, section 4)."""

import pathlib
import tempfile

import pytest

import debrisjax as dj
from debrisjax.cli import main
from debrisjax.io import ConfigError, SampleStore
from debrisjax.io._sample_store import MANIFEST, TABLE
from debrisjax.io._writers import TEMP_PREFIX

EXAMPLES = dj.io.default_config_path().parent
DEFAULT = EXAMPLES / "default.toml"
IDENTITY = {"config_hash": "0", "seed": 0}


def test_store_keeps_the_users_files(tmp_path):
    (tmp_path / ".notes.tmp").write_text("mine")
    (tmp_path / TABLE).mkdir()
    (tmp_path / TABLE / ".draft.parquet.tmp").write_text("mine too")
    stale = tmp_path / f"{TEMP_PREFIX}{MANIFEST}.x1y2.tmp"  # left by a killed manifest write
    stale.write_text("{")
    SampleStore(tmp_path, IDENTITY, resume=False)
    assert (tmp_path / ".notes.tmp").read_text() == "mine"
    assert (tmp_path / TABLE / ".draft.parquet.tmp").read_text() == "mine too"
    assert not stale.exists()


@pytest.mark.parametrize("resume", [True, False])
def test_chunk_files_without_manifest_are_refused(tmp_path, resume):
    chunk = tmp_path / TABLE / "chunk-000000.parquet"
    chunk.parent.mkdir()
    chunk.write_bytes(b"PAR1 someone's data")
    with pytest.raises(ConfigError, match=f"{MANIFEST} is missing"):
        SampleStore(tmp_path, IDENTITY, resume=resume)
    assert chunk.read_bytes() == b"PAR1 someone's data"
    assert not (tmp_path / MANIFEST).exists()


def test_resume_without_manifest_exits_2(tmp_path, capsys):
    chunk = tmp_path / TABLE / "chunk-000000.parquet"
    chunk.parent.mkdir()
    chunk.write_bytes(b"PAR1")
    argv = ["footprint", str(EXAMPLES / "footprint.toml"), "--samples", "8", "--chunk", "4"]
    assert main([*argv, "--out", str(tmp_path), "--resume"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: ") and "manifest.json" in err[0]
    assert chunk.read_bytes() == b"PAR1"


def _unwritable(kind: str, tmp_path) -> pathlib.Path:
    """A folder below a regular file, or /sys: an existing folder that even root cannot write
    into although `os.access` says it may."""
    if kind == "below_a_file":
        (tmp_path / "file").write_text("")
        return tmp_path / "file" / "out"
    try:
        tempfile.TemporaryFile(dir="/sys").close()
    except OSError:
        return pathlib.Path("/sys")
    pytest.skip("/sys is writable here")


COMMANDS = {
    "simulate": (
        ["simulate", str(DEFAULT), "--no-plots"],
        ["debrisjax.scenario.Scenario.simulate"],
    ),
    "sweep": (
        ["sweep", str(DEFAULT), "--param", "body.aero.CD0", "--values", "0.3,0.4", "--no-plots"],
        ["debrisjax.io.simulate_scenarios", "debrisjax.cli._sweep_run.sweep_impacts"],
    ),
    "safety-area": (
        ["safety-area", str(EXAMPLES / "safety_area.toml"), "--no-plots"],
        ["debrisjax.safety.run_safety_area"],
    ),
    "sensitivity": (["sensitivity", str(DEFAULT)], ["debrisjax.sensitivity.jacobian"]),
    "footprint": (
        ["footprint", str(EXAMPLES / "footprint.toml"), "--samples", "8", "--no-plots"],
        ["debrisjax.montecarlo._run._solved_chunks"],
    ),
}


@pytest.mark.parametrize("kind", ["below_a_file", "sys"])
@pytest.mark.parametrize("command", COMMANDS)
def test_unwritable_out_fails_before_simulating(command, kind, tmp_path, monkeypatch, capsys):
    argv, entry_points = COMMANDS[command]
    out = _unwritable(kind, tmp_path)

    def simulation_started(*args, **kwargs):
        raise AssertionError(f"{command}: simulated before checking --out")

    for target in entry_points:
        monkeypatch.setattr(target, simulation_started, raising=False)
    assert main([*argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"error: --out {out}: cannot write"), err
