"""Monte Carlo runs: bitwise reproducibility over chunk sizes, lanes and Dask workers; resume
after SIGKILL; failed samples recorded; corrupted chunks recomputed; resume refusals."""

import json
import os
import pathlib
import random
import shutil
import signal
import subprocess
import sys
import time

import jax
import numpy as np
import pytest

import debrisjax
from debrisjax.cli import main
from debrisjax.io import ConfigError, CorruptChunkError, load_scenario, read_samples, run_footprint

SAMPLES = 600
CHUNK = 4
"""Chunk size of the killed runs: 150 chunks, each a chance for the kill to land mid-write."""
CONFIG = """
name = "mc-test"

[body]
mass = "10 kg"
length = "1 m"
radius = "0.1 m"
cp_cm_distance = "0.05 m"

[body.aero]
model = "full_circle"
CD0 = 0.5
CL_alpha = 2.0
CW = 8.0
CMq = -10.0

[initial]
altitude = "300 m"
speed = "60 m/s"
flight_path_angle = "20 deg"
angle_of_attack = "10 deg"

[atmosphere]
model = "constant"
density = 1.2

[simulation]
rtol = 1e-6
atol = 1e-9

[site]
latitude = "69.3 deg"
longitude = "16.0 deg"
azimuth = "335 deg"

[dispersion]
"body.aero.CD0" = { dist = "normal", std = 0.05 }
"body.mass" = { dist = "normal", std = "0.5 kg" }
"initial.angle_of_attack" = { dist = "uniform", low = "0 deg", high = "360 deg" }
"initial.pitch_rate" = { dist = "normal", mean = 0, std = "30 deg/s" }
"""
FAILING = {
    '"body.mass" = { dist = "normal", std = "0.5 kg" }': '"body.mass" = { dist = "normal", '
    'std = "6 kg" }',  # about 5 % of the masses are negative
    "atol = 1e-9": "atol = 1e-9\nmax_steps = 64",  # cuts off the longer falls
}


def _write_config(folder: pathlib.Path, replacements: dict | None = None) -> pathlib.Path:
    text = CONFIG
    for old, new in (replacements or {}).items():
        assert old in text
        text = text.replace(old, new)
    path = folder / "config.toml"
    path.write_text(text)
    return path


def _columns(out) -> dict[str, np.ndarray]:
    table = read_samples(out)
    return {name: table[name].to_numpy() for name in table.column_names}


def _assert_identical(actual: dict, expected: dict, rows=slice(None)) -> None:
    assert list(actual) == list(expected)
    for name in expected:
        np.testing.assert_array_equal(actual[name], expected[name][rows], err_msg=name)


@pytest.fixture(scope="module")
def config(tmp_path_factory) -> pathlib.Path:
    return _write_config(tmp_path_factory.mktemp("montecarlo"))


@pytest.fixture(scope="module")
def reference(config):
    """The uninterrupted single-process run: 600 samples in chunks of 128."""
    out = config.parent / "reference"
    summary = run_footprint(load_scenario(config), SAMPLES, out, chunk=128, progress=False)
    return out, summary, _columns(out)


def test_reference_table(reference):
    out, summary, columns = reference
    np.testing.assert_array_equal(columns["sample_id"], np.arange(SAMPLES))
    assert summary["status_counts"] == {"impact": SAMPLES} and summary["failed"] == 0
    assert set(columns["status"]) == {"impact"} and set(columns["failure"]) == {""}
    assert np.all(columns["impact_x"] > 0) and np.all(np.isfinite(columns["impact_time"]))
    schema = read_samples(out).schema
    units = {name: schema.field(name).metadata[b"unit"].decode() for name in schema.names}
    assert units["body.mass"] == "kg" and units["impact_x"] == "m"
    assert units["initial.pitch_rate"] == "rad/s"
    manifest = json.loads((out / "manifest.json").read_text())
    assert [c["index"] for c in manifest["chunks"]] == [0, 1, 2, 3, 4]
    assert manifest["identity"]["seed"] == 0 and manifest["identity"]["chunk"] == 128
    assert json.loads((out / "summary.json").read_text())["samples"] == SAMPLES


@pytest.mark.parametrize("chunk, samples", [(1, 40), (7, SAMPLES)])
def test_chunk_size_and_run_length_do_not_change_results(
    config, reference, tmp_path, chunk, samples
):
    run_footprint(load_scenario(config), samples, tmp_path, chunk=chunk, progress=False)
    _assert_identical(_columns(tmp_path), reference[2], slice(samples))


@pytest.mark.slow  # 120 s on a loaded 2-core machine (Dask); chunked runs stay in the default suite
def test_dask_workers_give_identical_results(config, reference, tmp_path):
    from dask.distributed import LocalCluster

    scenario = load_scenario(config)
    two = run_footprint(scenario, SAMPLES, tmp_path / "two", workers=2, chunk=128)
    assert two["execution"] == "2 local dask workers"
    _assert_identical(_columns(tmp_path / "two"), reference[2])
    with LocalCluster(n_workers=1, threads_per_worker=1, dashboard_address=None) as cluster:
        address = cluster.scheduler_address
        one = run_footprint(scenario, SAMPLES, tmp_path / "one", scheduler=address, chunk=128)
    assert one["execution"] == f"dask scheduler {address}"
    _assert_identical(_columns(tmp_path / "one"), reference[2])


def kill_and_resume(
    config, out: pathlib.Path, reference_columns, cycles: int, seed: int, samples=SAMPLES
):
    """Run the CLI in a subprocess, SIGKILL it at a random moment after it stored a new chunk,
    `cycles` times, then resume to the end; returns the number of kills (chunks of `CHUNK`).
    The CLI asks XLA for one host device per core (`use_every_core`), so on a multi-core
    machine this also checks that blocks spread over several devices equal the single-device
    reference bit for bit."""
    env = {
        **os.environ,
        "PYTHONPATH": str(pathlib.Path(debrisjax.__file__).parents[1]),
        "DEBRISJAX_CACHE_DIR": str(jax.config.jax_compilation_cache_dir),
    }
    command = [sys.executable, "-m", "debrisjax.cli", "footprint", str(config)]
    command += ["--samples", str(samples), "--chunk", str(CHUNK), "--out", str(out), "--resume"]
    rng, kills = random.Random(seed), 0
    for _ in range(cycles):
        before = len(_stored_chunks(out))
        process = subprocess.Popen(command, env=env, stdout=subprocess.DEVNULL)
        deadline = time.monotonic() + 120.0
        while len(_stored_chunks(out)) <= before and process.poll() is None:
            assert time.monotonic() < deadline, "the run stored no chunk in 120 s"
            time.sleep(0.01)
        time.sleep(rng.uniform(0.0, 0.3))
        if process.poll() is None:
            process.send_signal(signal.SIGKILL)
            kills += 1
        process.wait()
    final = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    assert final.returncode == 0, final.stderr
    columns = _columns(out)
    _assert_identical(columns, reference_columns)  # every sample once, equal to the reference
    assert sorted(c["index"] for c in _stored_chunks(out)) == list(range(samples // CHUNK))
    assert sorted(p.name for p in (out / "samples").iterdir()) == [
        f"chunk-{i:06d}.parquet" for i in range(samples // CHUNK)
    ]
    for name in ("footprint.json", "footprint.png", "footprint.geojson", "footprint.kml"):
        assert (out / name).stat().st_size > 0
    return kills


def _stored_chunks(out: pathlib.Path) -> list:
    try:
        return json.loads((out / "manifest.json").read_text())["chunks"]
    except (FileNotFoundError, ValueError):
        return []


@pytest.mark.slow  # 45 s; resuming corrupted and truncated runs stays in the default suite
def test_kill_and_resume(config, reference, tmp_path):
    assert kill_and_resume(config, tmp_path / "run", reference[2], cycles=4, seed=1) >= 3


@pytest.mark.slow
def test_kill_and_resume_many_times(config, reference, tmp_path):
    assert kill_and_resume(config, tmp_path / "run", reference[2], cycles=15, seed=2) >= 10


def test_failed_samples_are_recorded_and_the_run_completes(tmp_path, capsys):
    config = _write_config(tmp_path, FAILING)
    out = tmp_path / "out"
    args = ["footprint", str(config), "--samples", "200", "--chunk", "64", "--out", str(out)]
    assert main([*args, "--no-plots"]) == 1
    assert "samples failed" in capsys.readouterr().err
    assert main([*args, "--resume", "--allow-failures"]) == 0
    columns = _columns(out)
    summary = json.loads((out / "summary.json").read_text())
    bad_mass = columns["status"] == "non_physical"
    cut = columns["status"] == "max_steps"
    assert bad_mass.sum() > 0 and cut.sum() > 0
    assert summary["failed"] == bad_mass.sum() + cut.sum() == (columns["failure"] != "").sum()
    assert summary["status_counts"]["max_steps"] == cut.sum()
    assert np.all(columns["body.mass"][bad_mass] < 1e-6)  # the failed sample's inputs are kept
    for cause in columns["failure"][bad_mass]:
        assert cause.startswith("non_physical: body.mass = -") and "[1e-06, 1e+08] kg" in cause
    assert all("simulation.max_steps = 64" in cause for cause in columns["failure"][cut])
    footprint = json.loads((out / "footprint.json").read_text())
    assert footprint["samples_used"] == (columns["status"] == "impact").sum()
    assert footprint["failed_excluded"] == summary["failed"]


def test_corrupted_and_truncated_chunks_are_recomputed(config, reference, tmp_path):
    out = tmp_path / "run"
    shutil.copytree(reference[0], out)
    first, second = sorted((out / "samples").iterdir())[:2]
    data = bytearray(first.read_bytes())
    middle = len(data) // 2
    data[middle : middle + 4] = bytes(b ^ 0xFF for b in data[middle : middle + 4])
    first.write_bytes(bytes(data))
    second.write_bytes(second.read_bytes()[:-100])
    with pytest.raises(CorruptChunkError, match="chunk-000000.parquet"):
        read_samples(out)
    with pytest.warns(UserWarning) as warned:
        summary = run_footprint(
            load_scenario(config), SAMPLES, out, chunk=128, resume=True, progress=False
        )
    messages = " ".join(str(w.message) for w in warned)
    for index in (0, 1):
        assert f"chunk {index}: chunk-00000{index}.parquet does not match its sha256" in messages
    assert summary["recomputed_chunks"] == [0, 1] and summary["computed"] == 128 * 2
    _assert_identical(_columns(out), reference[2])


def test_resume_refuses_another_seed_config_or_chunk(config, reference, tmp_path, capsys):
    out = reference[0]
    scenario = load_scenario(config)
    with pytest.raises(ConfigError, match="already holds a Monte Carlo run"):
        run_footprint(scenario, SAMPLES, out, chunk=128)
    with pytest.raises(ConfigError, match="seed: stored 0, now 1"):
        run_footprint(scenario, SAMPLES, out, chunk=128, seed=1, resume=True)
    with pytest.raises(ConfigError, match="chunk: stored 128, now 64"):
        run_footprint(scenario, SAMPLES, out, chunk=64, resume=True)
    changed = load_scenario(_write_config(tmp_path, {'mass = "10 kg"': 'mass = "11 kg"'}))
    with pytest.raises(ConfigError, match=r"config.body.mass: stored 10.0, now 11.0"):
        run_footprint(changed, SAMPLES, out, chunk=128, resume=True)
    args = ["footprint", str(config), "--samples", str(SAMPLES), "--out", str(out)]
    assert main([*args, "--chunk", "128", "--seed", "3", "--resume"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: cannot resume") and "seed: stored 0, now 3" in err
    assert "Traceback" not in err
    assert read_samples(out).num_rows == SAMPLES  # the refused runs changed nothing


def test_argument_errors(config, tmp_path, capsys):
    scenario = load_scenario(config)
    with pytest.raises(ConfigError, match=r"samples = 0: must be an integer in \[1, "):
        run_footprint(scenario, 0, tmp_path)
    with pytest.raises(ConfigError, match="give one or the other"):
        run_footprint(scenario, 10, tmp_path, workers=2, scheduler="tcp://localhost:1")
    plain = load_scenario(debrisjax.io.default_config_path())
    with pytest.raises(ConfigError, match="no parameter is dispersed"):
        run_footprint(plain, 10, tmp_path)
    assert main(["footprint", str(config), "--samples", "-5", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "samples = -5" in err and "Traceback" not in err
