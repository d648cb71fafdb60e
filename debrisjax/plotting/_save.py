"""Atomic saving of figures and animations (temporary file in the same folder, `os.replace`)."""

import contextlib
import os
import pathlib
import tempfile

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

_UMASK = os.umask(0)
os.umask(_UMASK)


@contextlib.contextmanager
def atomic_path(path: pathlib.Path):
    """A temporary path with `path`'s suffix, moved onto `path` if the block succeeds."""
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix)
    os.close(fd)
    try:
        os.chmod(tmp, 0o666 & ~_UMASK)
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        pathlib.Path(tmp).unlink(missing_ok=True)
        raise


def save_png(figure: Figure, path: pathlib.Path) -> pathlib.Path:
    """Save `figure` as a PNG at `path`, atomically."""
    FigureCanvasAgg(figure)
    with atomic_path(path) as tmp:
        figure.savefig(tmp, format="png", dpi=120)
    return pathlib.Path(path)
