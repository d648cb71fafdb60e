"""`debrisjax simulate`'s figures drawn in a child process (`debrisjax.cli._figure_process`):
the same bytes as drawn here, no JAX in the child, failures reported, no child left behind."""

import errno
import os
import subprocess
import sys

import pytest

from debrisjax.cli import main
from debrisjax.cli._figure_process import FigureError, FigureProcess, child_program
from debrisjax.io import load_scenario
from debrisjax.plotting._flight import write_flight_figures
from debrisjax.plotting._overlay import write_overlay_figures


@pytest.fixture(scope="module")
def columns():
    return load_scenario(None).simulate().trajectory.columns()


def test_child_draws_the_same_files_as_this_process(columns, tmp_path):
    with FigureProcess() as figures:
        paths = figures.write("flight", columns, tmp_path / "child")
    assert [p.name for p in paths] == ["trajectory.png", "time_histories.png"]
    here = write_flight_figures(columns, tmp_path / "here")
    for drawn, reference in zip(paths, here, strict=True):
        assert drawn.read_bytes() == reference.read_bytes(), drawn.name
    with FigureProcess() as figures:
        paths = figures.write("overlay", [columns, columns], ["a", "b"], tmp_path / "child")
    here = write_overlay_figures([columns, columns], ["a", "b"], tmp_path / "here")
    for drawn, reference in zip(paths, here, strict=True):
        assert drawn.read_bytes() == reference.read_bytes(), drawn.name


def test_child_imports_the_writers_without_jax():
    check = (
        "from debrisjax.cli._figure_process import _WRITERS, _writer\n"
        "[_writer(name) for name in _WRITERS]\n"
        "assert 'matplotlib' in sys.modules\n"
        "assert not {'jax', 'jaxlib', 'equinox'} & set(sys.modules), sorted(sys.modules)"
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}  # the same debrisjax as here
    subprocess.run([sys.executable, "-c", child_program(check)], check=True, env=env)


def test_an_os_error_of_the_child_is_raised_as_itself(columns, tmp_path):
    (tmp_path / "file").write_text("")
    with FigureProcess() as figures, pytest.raises(NotADirectoryError) as caught:
        figures.write("flight", columns, tmp_path / "file" / "out")
    assert caught.value.errno == errno.ENOTDIR


def test_other_failures_carry_the_childs_traceback(columns, tmp_path):
    without_x = {name: values for name, values in columns.items() if name != "x"}
    with FigureProcess() as figures, pytest.raises(FigureError, match="^KeyError: 'x'$") as caught:
        figures.write("flight", without_x, tmp_path)
    assert "Traceback" in caught.value.details and "_trajectory_figure" in caught.value.details


def test_the_cli_reports_a_figure_failure_in_one_line(tmp_path, monkeypatch, capsys):
    """The summary and the CSV are written; the figures' failure is an `error:` line, exit 2."""

    def failing(self, name, *arguments):
        raise FigureError("KeyError: 'x'", "Traceback (most recent call last): ...")

    monkeypatch.setattr(FigureProcess, "write", failing)
    assert main(["simulate", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.splitlines()[-1].startswith("error: the figures were not drawn: KeyError: 'x'")
    assert (tmp_path / "summary.json").exists() and (tmp_path / "trajectory.csv").exists()


def test_leaving_the_block_early_stops_the_child():
    with pytest.raises(ValueError), FigureProcess() as figures:
        raise ValueError("e.g. a config error after the child started")
    assert figures._child.poll() is not None


def test_without_a_child_the_figures_are_drawn_here(columns, tmp_path, monkeypatch):
    monkeypatch.setattr(sys, "executable", str(tmp_path / "no-python"))
    with FigureProcess() as figures:
        assert figures._child is None
        paths = figures.write("flight", columns, tmp_path)
    assert all(path.exists() for path in paths)
