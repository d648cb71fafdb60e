"""The figures of `debrisjax simulate`, drawn by a child Python process while this one runs.

Importing matplotlib and drawing the two figures of one fall cost about 1 s, a third of a warm
`debrisjax simulate`. A child process started before the simulation imports matplotlib on
another core meanwhile, then draws from the NumPy columns it is sent. The child never imports
JAX (1.6 s): it loads the figure modules under stand-ins for their parent packages, whose
`__init__` would import it. Where no child can be started, the figures are drawn here.
"""

import importlib
import os
import pathlib
import pickle
import subprocess
import sys

_PACKAGE = pathlib.Path(__file__).resolve().parents[1]
_STAND_INS = ("debrisjax", "debrisjax.cli", "debrisjax.plotting")
"""Packages replaced in the child by empty modules with this installation's folders as path."""

_WRITERS = {
    "flight": ("debrisjax.plotting._flight", "write_flight_figures"),
    "overlay": ("debrisjax.plotting._overlay", "write_overlay_figures"),
    "sixdof": ("debrisjax.plotting._sixdof", "write_sixdof_figures"),
}
"""The figure writers the child runs: name -> (module, function); NumPy and matplotlib only."""


def _writer(name: str):
    module, function = _WRITERS[name]
    return getattr(importlib.import_module(module), function)


def child_program(then: str = "from debrisjax.cli._figure_process import serve; serve()") -> str:
    """The child's `python -c` program: the stand-in packages, then the code `then`."""
    lines = ["import sys, types"]
    for name in _STAND_INS:
        folder = str(_PACKAGE.joinpath(*name.split(".")[1:]))
        lines.append(f"sys.modules[{name!r}] = types.ModuleType({name!r})")
        lines.append(f"sys.modules[{name!r}].__path__ = [{folder!r}]")
    return "\n".join([*lines, then])


def serve() -> None:
    """The child: import the figure writers (before reading: matplotlib is imported while
    the parent computes), read `(writer name, arguments)` from stdin, run it, and answer on
    stdout with a dict: the `paths` written, or the failure's `traceback` (and `errno`,
    `strerror`, `filename` of an `OSError`)."""
    import traceback

    answers, sys.stdout = sys.stdout.buffer, sys.stderr  # stray prints cannot spoil the answer
    try:
        writers = {name: _writer(name) for name in _WRITERS}
        name, arguments = pickle.load(sys.stdin.buffer)
        answer = {"paths": [str(path) for path in writers[name](*arguments)]}
    except Exception as exc:  # every failure goes back to the parent, which reports it
        answer = {"traceback": traceback.format_exc()}
        if isinstance(exc, OSError):
            answer |= {"errno": exc.errno, "strerror": exc.strerror, "filename": exc.filename}
    pickle.dump(answer, answers)
    answers.flush()
    os._exit(0)  # the parent waits for the end of the answer; matplotlib's tear-down is 0.1 s


class FigureError(RuntimeError):
    """The figure process failed other than by an `OSError`: `str()` is the child's last
    traceback line, `details` the whole traceback (or how the process ended)."""

    def __init__(self, message: str, details: str):
        super().__init__(message)
        self.details = details


class FigureProcess:
    """`with FigureProcess() as figures: ...; paths = figures.write("flight", columns, out)`.

    Starts the child on entry. `write(name, *arguments)` sends it the arguments of one writer
    of `_WRITERS` (e.g. `Trajectory.columns` and the output folder) and waits for the paths
    it wrote; one `write` per process. An `OSError` of the child (e.g. a folder that cannot
    be written) is raised here as the same `OSError`; any other failure as a `FigureError`
    holding the child's traceback. Leaving the block early stops the child.
    """

    def __enter__(self) -> "FigureProcess":
        try:
            self._child = subprocess.Popen(
                [sys.executable, "-c", child_program()],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
            )
        except OSError:  # no interpreter to start (e.g. an embedded Python): draw here
            self._child = None
        return self

    def write(self, name: str, *arguments) -> list[pathlib.Path]:
        if self._child is None:
            return _writer(name)(*arguments)
        answer, _ = self._child.communicate(pickle.dumps((name, arguments)))
        if not answer:
            ended = f"the figure process ended with code {self._child.returncode}"
            raise FigureError(ended, ended)
        answer = pickle.loads(answer)
        if "paths" in answer:
            return [pathlib.Path(path) for path in answer["paths"]]
        if answer.get("errno") is not None:  # e.g. PermissionError, rebuilt from its errno
            raise OSError(answer["errno"], answer["strerror"], answer["filename"])
        text = answer["traceback"]
        raise FigureError(text.strip().splitlines()[-1], text)

    def __exit__(self, *exc_info) -> None:
        if self._child is not None and self._child.poll() is None:
            self._child.kill()
            self._child.wait()
