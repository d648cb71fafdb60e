"""The results of a Monte Carlo run on disk: the `samples` table as Parquet chunk files, and a
manifest that makes the run resumable and checkable (the `debrisjax.montecarlo.ChunkSink` of
`run_footprint`).

    OUT/manifest.json             identity of the run and its completed chunks (see below)
    OUT/samples/chunk-000000.parquet, ...   one file per chunk, rows in sample_id order

`pyarrow.parquet.read_table("OUT/samples")` reads the table; `read_samples(OUT)` reads it
after checking every chunk against its hash. The manifest holds the run's identity: the
config hash (sha256 of the canonical JSON of `scenario.resolved`), the resolved config itself,
the keys the config derived from others (e.g. a default inertia, re-derived per sample), the
seed, the sample count, the chunk size, the lanes and the versions of debrisjax, jax, jaxlib,
diffrax, equinox, numpy and pyarrow; and, per completed chunk, its file, row count and the
file's sha256. Every file is written to a temporary name and moved into place with
`os.replace`, the manifest after its chunk, so a kill at any point leaves a consistent state.
"""

from __future__ import annotations

import hashlib
import io
import json
import pathlib
import re
import typing

import numpy as np

from .._config_error import ConfigError
from ._schema import flatten
from ._writers import TEMP_PREFIX, atomic_write

if typing.TYPE_CHECKING:  # pyarrow is imported where used: `debrisjax.io` starts every command
    import pyarrow as pa

MANIFEST = "manifest.json"
TABLE = "samples"
"""Folder of the chunk files: the table named `samples`."""
FORMAT = 1
"""Version of the folder layout and manifest."""
_CHUNK_ENTRY = {"index": int, "file": str, "rows": int, "sha256": str}
"""The keys of a manifest's chunk entry and their JSON types."""
_CHUNK_FILE = re.compile(r"chunk-\d{6}\.parquet")


class CorruptChunkError(ValueError):
    """A chunk file is missing or does not match the sha256 of the manifest."""


class SampleStore:
    """The chunk files and manifest of one run folder `out`.

    Opening a folder that holds no manifest starts a new run. One that holds a manifest is
    refused unless `resume`; on resume the stored identity must equal `identity` (else a
    `ConfigError` lists every difference), and completed chunks whose file is missing or does
    not match its hash are dropped, to be recomputed (listed in `self.dropped`). A folder
    whose `samples/` holds chunk files but no manifest is refused (they are not this run's).
    The store removes no file of the user's: only its own temporary files (`TEMP_PREFIX`) of
    a killed write; a chunk file written before a kill but not yet listed is overwritten when
    its chunk is recomputed.
    """

    def __init__(self, out, identity: dict, *, resume: bool):
        self.out = pathlib.Path(out)
        self.folder = self.out / TABLE
        self.identity = identity
        self.chunks: dict[int, dict] = {}
        self.dropped: list[tuple[int, str]] = []
        """(chunk index, reason) of each stored chunk that failed its check."""
        path = self.out / MANIFEST
        if path.exists():
            if not resume:
                raise ConfigError(
                    f"{self.out} already holds a Monte Carlo run ({MANIFEST}): pass --resume "
                    "(resume=True) to complete it, or choose another output folder"
                )
            stored = read_manifest(self.out)
            differences = identity_differences(stored["identity"], identity)
            if differences:
                raise ConfigError(
                    f"cannot resume the run in {self.out}: it was made with different "
                    f"settings: {'; '.join(differences)} (use the same config and options, "
                    "or another output folder)"
                )
            for entry in stored["chunks"]:
                problem = _check_file(self.folder / entry["file"], entry["sha256"])
                if problem:
                    self.dropped.append((entry["index"], problem))
                else:
                    self.chunks[entry["index"]] = entry
        else:
            _refuse_unlisted_chunks(self.folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        for stale in [
            *self.folder.glob(f"{TEMP_PREFIX}chunk-*.parquet.*.tmp"),
            *self.out.glob(f"{TEMP_PREFIX}{MANIFEST}.*.tmp"),
        ]:
            stale.unlink()  # left by a kill during one of this store's writes
        self._write_manifest()

    def pending(self, count: int) -> list[int]:
        """Indices in [0, count) of the chunks not yet completed, in order."""
        return [index for index in range(count) if index not in self.chunks]

    def write(self, index: int, columns: dict[str, np.ndarray], units: dict[str, str]) -> None:
        """Store chunk `index` ({name: (k,) values}, each with its SI unit in `units`) as a
        Parquet file (atomically), then record it in the manifest."""
        import pyarrow.parquet as pq

        table = samples_table(columns, units)
        sink = io.BytesIO()
        pq.write_table(table, sink)
        data = sink.getvalue()
        name = f"chunk-{index:06d}.parquet"
        atomic_write(self.folder / name, data)
        self.chunks[index] = {
            "index": index,
            "file": name,
            "rows": table.num_rows,
            "sha256": hashlib.sha256(data).hexdigest(),
        }
        self._write_manifest()

    def _write_manifest(self) -> None:
        manifest = {
            "format": FORMAT,
            "identity": self.identity,
            "chunks": [self.chunks[index] for index in sorted(self.chunks)],
        }
        atomic_write(self.out / MANIFEST, json.dumps(manifest, indent=1).encode())


def read_manifest(out) -> dict:
    """The manifest of run folder `out`; `ConfigError` if it is missing or unreadable."""
    path = pathlib.Path(out) / MANIFEST
    try:
        manifest = json.loads(path.read_text())
    except FileNotFoundError:
        raise ConfigError(f"{path}: no Monte Carlo run here (manifest not found)") from None
    except (OSError, ValueError, RecursionError) as exc:
        raise ConfigError(
            f"{path}: unreadable manifest ({exc}); remove the folder or choose another"
        ) from None
    if not isinstance(manifest, dict) or manifest.get("format") != FORMAT:
        raise ConfigError(f"{path}: not a manifest of format {FORMAT}")
    problem = _manifest_problem(manifest)
    if problem:
        raise ConfigError(
            f"{path}: damaged manifest: {problem}; remove the folder or choose another"
        )
    return manifest


def _manifest_problem(manifest: dict) -> str:
    """What is missing or malformed in a parsed manifest, or ""."""
    if not isinstance(manifest.get("identity"), dict):
        return "identity is missing or not an object"
    if not isinstance(manifest.get("chunks"), list):
        return "chunks is missing or not a list"
    for number, entry in enumerate(manifest["chunks"]):
        entry = entry if isinstance(entry, dict) else {}
        bad = [key for key, kind in _CHUNK_ENTRY.items() if not isinstance(entry.get(key), kind)]
        if bad:
            return f"chunks[{number}] lacks a valid {', '.join(bad)}"
        if not _CHUNK_FILE.fullmatch(entry["file"]):
            return f"chunks[{number}].file is not a chunk file name (chunk-NNNNNN.parquet)"
    return ""


def read_samples(out, columns: list[str] | None = None) -> pa.Table:
    """The completed rows of the `samples` table of run folder `out`, in sample_id order,
    after checking each chunk file against its sha256 (`CorruptChunkError` if one fails:
    resume the run to recompute it). `columns`: a subset to read (default all)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    out = pathlib.Path(out)
    tables = []
    for entry in read_manifest(out)["chunks"]:
        path = out / TABLE / entry["file"]
        data = _read_bytes(path)
        if data is None or hashlib.sha256(data).hexdigest() != entry["sha256"]:
            raise CorruptChunkError(
                f"{path}: {'missing' if data is None else 'does not match its sha256'} in "
                f"{out / MANIFEST}; resume the run to recompute chunk {entry['index']}"
            )
        tables.append(pq.read_table(pa.BufferReader(data), columns=columns))
    if not tables:
        return pa.table({})
    return pa.concat_tables(tables)


def samples_table(columns: dict[str, np.ndarray], units: dict[str, str]) -> pa.Table:
    """An Arrow table of `columns` ({name: (k,)}), each field's SI unit in its metadata."""
    import pyarrow as pa

    arrays = [pa.array(values) for values in columns.values()]
    fields = [
        pa.field(name, array.type, metadata={"unit": units.get(name, "")})
        for name, array in zip(columns, arrays, strict=True)
    ]
    return pa.Table.from_arrays(arrays, schema=pa.schema(fields))


def identity_differences(stored: dict, current: dict) -> list[str]:
    """Each difference between two run identities, as "key: stored X, now Y"."""
    flat_stored, flat_current = dict(flatten(stored)), dict(flatten(current))
    flat_stored.pop("config_hash", None)
    flat_current.pop("config_hash", None)
    out = []
    for key in [*flat_current, *(key for key in flat_stored if key not in flat_current)]:
        old, new = flat_stored.get(key, "(absent)"), flat_current.get(key, "(absent)")
        if old != new:
            out.append(f"{key}: stored {old!r}, now {new!r}")
    return out


def _refuse_unlisted_chunks(folder: pathlib.Path) -> None:
    """`ConfigError` if `folder` holds chunk files: a run always writes its manifest before its
    first chunk, so these belong to no run this folder can continue."""
    found = sorted(folder.glob("chunk-*.parquet")) if folder.is_dir() else []
    if found:
        raise ConfigError(
            f"{folder} holds {len(found)} chunk files (first {found[0].name}) but "
            f"{folder.parent / MANIFEST} is missing: they belong to no run that can be resumed; "
            "move them away or choose another output folder (nothing was deleted)"
        )


def _check_file(path: pathlib.Path, sha256: str) -> str:
    """ "" if the file exists with the given hash, else what is wrong."""
    data = _read_bytes(path)
    if data is None:
        return f"{path.name} is missing"
    if hashlib.sha256(data).hexdigest() != sha256:
        return f"{path.name} does not match its sha256 (corrupted or truncated)"
    return ""


def _read_bytes(path: pathlib.Path) -> bytes | None:
    try:
        return path.read_bytes()
    except FileNotFoundError:
        return None
