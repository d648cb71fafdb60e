"""An on-disk cache of traced JAX programs (`jax.export`), for a fast command-line start-up.

A warm `debrisjax simulate` spends most of its time tracing the solve (and the derivatives of
the plots) again, even when JAX's persistent compilation cache skips XLA compilation. `call`
keeps the traced program of a function, serialised by `jax.export`, in a file named by a key
of everything that changes the program, and on later runs deserialises it instead of tracing:

- the function's module and name, and the SHA-256 of every source file of debrisjax;
- the versions of jax, jaxlib, diffrax, equinox, optimistix, lineax and numpy, the backend and
  `jax_enable_x64`;
- the arguments' structure: every class and field name, every non-array value exactly (floats
  by `float.hex`; they are constants of the program; functions by module and name, e.g. a
  step-size controller's norm), and the shape, dtype and weak type of every array (an
  argument of the program).

The arguments are split as `equinox.filter_jit` splits them (arrays are traced, everything else
is static), so the cached program is the one the uncached call runs. Equinox's runtime checks
(`eqx.error_if`, in diffrax and optimistix) are host callbacks by default, which jax.export
cannot serialise: inside `call`, and only there, they are traced as NaN outputs instead
(`errors_as_nan`), cached or not, and a fall whose state turns NaN ends with the status
"solver_failure". Any failure (an argument the key cannot describe, a program jax.export cannot
serialise, an unreadable or stale file) falls back to calling the function itself; the cache
is off where an export could not succeed (see `enabled`).
A program without LAPACK calls is called without jaxlib's LAPACK initialisation, which
`Exported.call` would otherwise run on CPU (`_lapack_initialisation`).
DEBRISJAX_EXPORT_CACHE=0 turns the cache off. Files are written atomically. Serialisation
needs the `flatbuffers` package (without it every call falls back).
"""

import contextlib
import dataclasses
import functools
import hashlib
import importlib
import importlib.util
import inspect
import json
import os
import pathlib
import re
import tempfile

import jax
import numpy as np

from ._versions import installed_versions

ENABLE_ENV = "DEBRISJAX_EXPORT_CACHE"
"""Environment variable: "0" turns the export cache off; "debug" reports every fallback."""
_MAGIC = b"debrisjax-export-2\n"
_NOT_LAPACK = {"Sharding", "SPMDFullToShardShape", "SPMDShardToFullShape"}
"""Custom-call targets of exported programs that are not jaxlib's LAPACK/BLAS kernels."""
_VERSIONED = ("jax", "jaxlib", "diffrax", "equinox", "optimistix", "lineax", "numpy")


class _Uncacheable(Exception):
    """An argument or result the cache cannot describe exactly."""


def enabled() -> bool:
    """Off with DEBRISJAX_EXPORT_CACHE=0 and without `flatbuffers` (jax.export cannot
    serialise): a failing export would cost a second tracing on every run."""
    return (
        os.environ.get(ENABLE_ENV, "1") != "0"
        and importlib.util.find_spec("flatbuffers") is not None
    )


@contextlib.contextmanager
def errors_as_nan():
    """Within the block, equinox traces its runtime checks as NaN outputs (its EQX_ON_ERROR
    "nan", set on equinox's module for the block only: equinox has no public way to scope it)
    instead of host callbacks."""
    import equinox._errors as eqx_errors

    previous = eqx_errors.EQX_ON_ERROR
    eqx_errors.EQX_ON_ERROR = "nan"
    try:
        yield
    finally:
        eqx_errors.EQX_ON_ERROR = previous


def _fallback(function, args, kwargs, reason: BaseException):
    """The uncached call after a failure of the cache (reported if DEBRISJAX_EXPORT_CACHE=debug)."""
    if os.environ.get(ENABLE_ENV) == "debug":
        import warnings

        warnings.warn(f"export cache not used: {type(reason).__name__}: {reason}", stacklevel=3)
    return function(*args, **kwargs)


def default_folder() -> pathlib.Path | None:
    """`debrisjax-export/` inside JAX's persistent compilation cache folder (JAX's own cache
    only reads the files of its folder, not subfolders), or None if that is not set."""
    folder = jax.config.jax_compilation_cache_dir
    return pathlib.Path(folder) / "debrisjax-export" if folder else None


@functools.cache
def _environment() -> str:
    root = pathlib.Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return json.dumps(
        {
            "source": digest.hexdigest(),
            "versions": installed_versions(_VERSIONED),
            "backend": jax.default_backend(),
            "x64": bool(jax.config.jax_enable_x64),
        },
        sort_keys=True,
    )


def _is_array(x) -> bool:
    return isinstance(x, jax.Array | np.ndarray | np.generic)


def _describe(x):
    """An exact, JSON-able description of a static value or of an array's type."""
    if x is None or isinstance(x, bool | str):
        return x
    if isinstance(x, int):
        return {"int": str(x)}
    if isinstance(x, float):
        return {"float": x.hex()}
    if _is_array(x):
        weak = bool(getattr(x, "weak_type", False))
        return {"array": [list(np.shape(x)), str(np.dtype(x.dtype)), weak]}
    if isinstance(x, tuple | list):
        return {type(x).__name__: [_describe(v) for v in x]}
    if isinstance(x, dict):
        if not all(isinstance(k, str) for k in x):
            raise _Uncacheable("dict keys must be strings")
        return {"dict": {k: _describe(v) for k, v in sorted(x.items())}}
    if inspect.isfunction(x) or inspect.isbuiltin(x):  # e.g. a step-size controller's norm
        return {"function": _qualified_name(x)}
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return {
            "class": _class_name(type(x)),
            "fields": {f.name: _describe(getattr(x, f.name)) for f in dataclasses.fields(x)},
        }
    raise _Uncacheable(f"cannot describe a {type(x).__name__}")


def _class_name(cls) -> str:
    if "<locals>" in cls.__qualname__:
        raise _Uncacheable(f"local class {cls.__qualname__}")
    return f"{cls.__module__}:{cls.__qualname__}"


def _qualified_name(function) -> str:
    """module:name of a function defined at a module's top level (a lambda or a local
    function is not named stably)."""
    if "<" in function.__qualname__:
        raise _Uncacheable(f"unnamed function {function.__qualname__}")
    return f"{function.__module__}:{function.__qualname__}"


def _encode(x, leaves: list):
    """A JSON spec of a result, its arrays appended to `leaves` (rebuilt by `_decode`)."""
    if x is None or isinstance(x, bool | str):
        return {"value": x}
    if isinstance(x, int | float) and not isinstance(x, bool):
        return {"value": _describe(x)}
    if _is_array(x):
        leaves.append(x)
        return {"leaf": len(leaves) - 1}
    if isinstance(x, tuple | list):
        return {type(x).__name__: [_encode(v, leaves) for v in x]}
    if isinstance(x, dict):
        if not all(isinstance(k, str) for k in x):
            raise _Uncacheable("dict keys must be strings")
        return {"dict": [[k, _encode(v, leaves)] for k, v in x.items()]}
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        fields = {f.name: _encode(getattr(x, f.name), leaves) for f in dataclasses.fields(x)}
        return {"class": _class_name(type(x)), "fields": fields}
    raise _Uncacheable(f"cannot encode a {type(x).__name__}")


def _decode(spec, leaves):
    if "leaf" in spec:
        return leaves[spec["leaf"]]
    if "value" in spec:
        value = spec["value"]
        if isinstance(value, dict):
            return int(value["int"]) if "int" in value else float.fromhex(value["float"])
        return value
    if "tuple" in spec:
        return tuple(_decode(v, leaves) for v in spec["tuple"])
    if "list" in spec:
        return [_decode(v, leaves) for v in spec["list"]]
    if "dict" in spec:
        return {k: _decode(v, leaves) for k, v in spec["dict"]}
    module, qualname = spec["class"].split(":")
    cls = importlib.import_module(module)
    for part in qualname.split("."):
        cls = getattr(cls, part)
    obj = object.__new__(cls)  # as equinox unflattens a Module: fields set, __init__ skipped
    for name, value in spec["fields"].items():
        object.__setattr__(obj, name, _decode(value, leaves))
    return obj


def _key(function, args, kwargs, dynamic) -> str:
    static = jax.tree_util.tree_map(lambda x: None if _is_array(x) else x, (args, kwargs))
    text = json.dumps(
        {
            "function": f"{function.__module__}:{function.__qualname__}",
            "environment": _environment(),
            "static": _describe(static),
            "dynamic": [_describe(x) for x in dynamic],
            "structure": str(jax.tree_util.tree_structure((args, kwargs))),
        },
        sort_keys=True,
    )
    if " at 0x" in text:  # an object whose description holds its address: not stable
        raise _Uncacheable("unstable description")
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _load(path: pathlib.Path):
    data = path.read_bytes()
    if not data.startswith(_MAGIC):
        raise _Uncacheable("not an export file")
    size = int.from_bytes(data[len(_MAGIC) : len(_MAGIC) + 8], "little")
    start = len(_MAGIC) + 8
    spec = json.loads(data[start : start + size])
    return spec, jax.export.deserialize(bytearray(data[start + size :]))


def _store(path: pathlib.Path, spec, exported) -> None:
    header = json.dumps(spec).encode()
    data = _MAGIC + len(header).to_bytes(8, "little") + header + bytes(exported.serialize())
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        pathlib.Path(tmp).unlink(missing_ok=True)
        raise


def _export(function, args, kwargs, dynamic):
    treedef = jax.tree_util.tree_structure((args, kwargs))
    leaves = jax.tree_util.tree_leaves((args, kwargs))
    positions = [i for i, x in enumerate(leaves) if _is_array(x)]
    spec = {}

    def program(*arrays):
        full = list(leaves)
        for i, array in zip(positions, arrays, strict=True):
            full[i] = array
        call_args, call_kwargs = jax.tree_util.tree_unflatten(treedef, full)
        out_leaves = []
        spec["out"] = _encode(function(*call_args, **call_kwargs), out_leaves)
        return out_leaves

    exported = jax.export.export(jax.jit(program))(*dynamic)
    targets = set(re.findall(r"custom_call @([\w.]+)", exported.mlir_module()))
    spec["lapack"] = bool(targets - _NOT_LAPACK)  # any other custom call may be a LAPACK one
    return spec, exported


@contextlib.contextmanager
def _lapack_initialisation(needed: bool):
    """`Exported.call` on CPU initialises jaxlib's LAPACK kernels, which imports SciPy's BLAS
    and LAPACK wrappers (about a tenth of a warm `debrisjax simulate`, benchmarks/startup.py),
    whether or not the program calls LAPACK. For a program that does not (recorded at export time),
    the initialisation is skipped while it is called; JAX's own computations initialise LAPACK
    when they need it."""
    from jax._src.export import _export as jax_export

    original = getattr(jax_export, "_ensure_backends_initialized", None)
    if needed or original is None:  # the private hook moved: leave JAX as it is
        yield
        return
    jax_export._ensure_backends_initialized = lambda platforms: None
    try:
        yield
    finally:
        jax_export._ensure_backends_initialized = original


def call(function, *args, cache_folder=None, **kwargs):
    """`function(*args, **kwargs)` under `errors_as_nan`, with its traced program cached on disk
    in `cache_folder` (default `default_folder()`): identical results, cached or not, without
    the tracing on later runs."""
    with errors_as_nan():
        return _cached_call(function, args, kwargs, cache_folder)


def _cached_call(function, args, kwargs, cache_folder):
    folder = pathlib.Path(cache_folder) if cache_folder is not None else default_folder()
    if folder is None or not enabled():
        return function(*args, **kwargs)
    try:
        dynamic = [x for x in jax.tree_util.tree_leaves((args, kwargs)) if _is_array(x)]
        if any(isinstance(x, jax.core.Tracer) for x in dynamic):
            raise _Uncacheable("called under a trace (jit, vmap, grad): nothing to cache")
        path = folder / f"{function.__name__}-{_key(function, args, kwargs, dynamic)}.jaxexport"
    except Exception as exc:
        return _fallback(function, args, kwargs, exc)
    exported = None
    if path.exists():
        try:
            spec, exported = _load(path)
            given = [(tuple(np.shape(x)), np.dtype(x.dtype)) for x in dynamic]
            if [(tuple(a.shape), a.dtype) for a in exported.in_avals] != given:
                raise _Uncacheable("argument types changed")
        except Exception as exc:
            exported = None
            path.unlink(missing_ok=True)
            if os.environ.get(ENABLE_ENV) == "debug":
                import warnings

                warnings.warn(f"export cache: dropped {path.name}: {exc}", stacklevel=2)
    if exported is None:
        try:
            spec, exported = _export(function, args, kwargs, dynamic)
        except Exception as exc:
            return _fallback(function, args, kwargs, exc)
        try:
            _store(path, spec, exported)
        except Exception as exc:  # e.g. a read-only folder: run the program traced just now
            if os.environ.get(ENABLE_ENV) == "debug":
                import warnings

                warnings.warn(f"export cache: cannot write {path}: {exc}", stacklevel=2)
    try:
        with _lapack_initialisation(spec.get("lapack", True)):
            return _decode(spec["out"], exported.call(*dynamic))
    except Exception as exc:
        return _fallback(function, args, kwargs, exc)
