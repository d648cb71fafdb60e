"""Sweeps and batches in memory bounded by the work (issue 13, section 5): chunked solves, the
trajectories of a few values only, each sized by its own fall, and refusal up front."""

import os
import pathlib
import subprocess
import sys

import jax
import numpy as np
import pytest

import debrisjax as dj
from debrisjax._results import TRAJECTORY_UNITS
from debrisjax.cli import main
from debrisjax.io import load_scenarios, read_toml, scenario_from_dict
from debrisjax.io._sized import sample_count

EXAMPLES = dj.io.default_config_path().parent
SWEEP = ["--param", "body.aero.CD0"]


@pytest.fixture
def long_max_time(tmp_path) -> pathlib.Path:
    """The built-in example (a 70-80 s fall) with max_time = 2000 s, as in the issue."""
    path = tmp_path / "sweep.toml"
    text = (EXAMPLES / "default.toml").read_text()
    path.write_text(text.replace('max_time = "1 h"', 'max_time = "2000 s"'))
    return path


def test_sweep_peak_memory(long_max_time, tmp_path):
    """400 values: the old code kept 20001 samples per value (about 3 GB); now under 1 GiB."""
    env = {
        **os.environ,
        "PYTHONPATH": str(pathlib.Path(dj.__file__).parents[1]),
        "DEBRISJAX_CACHE_DIR": str(jax.config.jax_compilation_cache_dir),
    }
    command = [sys.executable, "-m", "debrisjax.cli", "sweep", str(long_max_time), *SWEEP]
    command += ["--range", "0.3:0.7:400", "--no-plots", "--out", str(tmp_path / "out")]
    # A forked child's peak RSS counts the parent's pages at the fork (Linux keeps the high
    # water mark across exec), and this test process may hold gigabytes: measure the sweep as
    # the child of a fresh, small launcher.
    launcher = (
        "import resource, subprocess, sys; code = subprocess.run(sys.argv[1:], "
        "stdout=subprocess.DEVNULL).returncode; "
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(code)"
    )
    run = subprocess.run(
        [sys.executable, "-c", launcher, *command], env=env, capture_output=True, text=True
    )
    assert run.returncode == 0, run.stderr
    assert len((tmp_path / "out" / "sweep.csv").read_text().splitlines()) == 401
    assert int(run.stdout) * 1024 < 2**30


def test_sweep_refused_up_front(long_max_time, tmp_path, monkeypatch, capsys):
    def simulation_started(*args, **kwargs):
        raise AssertionError("simulated a sweep that cannot fit")

    for target in ["debrisjax.io.simulate_scenarios", "debrisjax.cli._sweep_run.sweep_impacts"]:
        monkeypatch.setattr(target, simulation_started, raising=False)
    monkeypatch.setenv("DEBRISJAX_MEMORY_LIMIT", "1e6")
    argv = ["sweep", str(long_max_time), *SWEEP, "--range", "0.3:0.7:50"]
    assert main([*argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("error: --range: a sweep of 50 values needs"), err
    assert "GiB" in err[0]


def test_sample_count_follows_the_fall(long_max_time):
    scenario = load_scenarios(long_max_time)[0]
    assert sample_count([scenario], [75.0]) == 1024  # 752 samples of 0.1 s, not 20001
    assert sample_count([scenario], [float("nan")]) == 1  # a non-physical input: no fall
    assert sample_count([scenario], [1999.95]) == 20001  # never past max_time


@pytest.mark.slow  # 104 s on a loaded 2-core machine; chunked impacts stay in the default suite
def test_all_trajectories_equal_single_runs(long_max_time, tmp_path):
    out = tmp_path / "out"
    argv = ["sweep", str(long_max_time), *SWEEP, "--values", "0.3,0.5,0.7", "--no-plots"]
    assert main([*argv, "--all-trajectories", "--out", str(out)]) == 0
    data = read_toml(long_max_time)
    for index, cd0 in enumerate((0.3, 0.5, 0.7)):
        data["body"]["aero"]["CD0"] = cd0
        single = scenario_from_dict(data, long_max_time.parent).simulate().trajectory.columns()
        path = out / "trajectories" / f"trajectory_{index:06d}.csv"
        table = np.loadtxt(path, delimiter=",", skiprows=1)
        assert table.shape == (len(single["t"]), len(TRAJECTORY_UNITS))
        for column, name in enumerate(TRAJECTORY_UNITS):
            np.testing.assert_allclose(table[:, column], single[name], rtol=1e-12, atol=1e-9)


@pytest.mark.slow  # 49 s (batches of falls of different lengths): CI step 2
def test_batch_trajectories_sized_by_the_fall():
    """Samples up to the batch's longest fall (rounded up to a power of 2), not to max_time."""
    scenarios = load_scenarios(EXAMPLES / "batch.toml")
    flights = dj.io.simulate_scenarios(scenarios)
    longest = max(float(flight.impact.time) for flight in flights)
    step, max_time = scenarios[0].output_step, scenarios[0].max_time
    for flight in flights:
        assert len(flight.trajectory.t) <= 2 * (longest / step + 2) + 1 < max_time / step


@pytest.mark.parametrize(
    ("param", "values"),
    [("body.aero.CD0", [0.3, 0.45, 0.6, "0.7"]), ("simulation.max_time", ["60 s", 2000.0])],
)
def test_chunked_impacts_equal_single_runs(long_max_time, param, values):
    """Chunks of 3 values (a continuous parameter, vmapped) or one by one (another key)."""
    from debrisjax.cli._sweep_run import plan_sweep, sweep_impacts

    sweep = plan_sweep(long_max_time, param, values)
    chunks = list(sweep_impacts(sweep, chunk=3))
    assert [start for start, _ in chunks] == list(range(0, len(values), 3))
    x = np.concatenate([np.asarray(columns["x"]) for _, columns in chunks])
    status = np.concatenate([np.asarray(columns["status"]) for _, columns in chunks])
    for index, scenario in enumerate(sweep.scenarios(range(len(values)))):
        single = scenario.simulate().impact
        assert status[index] == int(single.status)
        np.testing.assert_allclose(x[index], float(single.x), rtol=1e-10)
