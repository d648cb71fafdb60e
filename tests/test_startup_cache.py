"""The on-disk cache of traced programs (`debrisjax._export_cache`, jax.export) used by
`debrisjax simulate`: identical outputs with and without it, keys that follow every input
that changes the program, and a safe fallback on any failure."""

import importlib.util
import os
import pathlib
import subprocess
import sys

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from debrisjax import _export_cache

SERIALISES = importlib.util.find_spec("flatbuffers") is not None
needs_flatbuffers = pytest.mark.skipif(
    not SERIALISES, reason="jax.export serialisation needs the flatbuffers package"
)


class Scale(eqx.Module):
    factor: float  # a Python float: a constant of the program
    offset: jax.Array  # an array: an argument of the program


def _affine(model: Scale, x, *, power: int = 1):
    return {"y": model.factor * jnp.sin(x) ** power + model.offset, "n": x.shape[0]}


def _same(a, b) -> bool:
    leaves_a, leaves_b = jax.tree_util.tree_leaves(a), jax.tree_util.tree_leaves(b)
    if jax.tree_util.tree_structure(a) != jax.tree_util.tree_structure(b):
        return False
    pairs = zip(leaves_a, leaves_b, strict=True)
    return all(np.array_equal(np.asarray(u), np.asarray(v)) for u, v in pairs)


def _files(folder: pathlib.Path) -> list[str]:
    return sorted(p.name for p in folder.glob("*.jaxexport")) if folder.exists() else []


@needs_flatbuffers
def test_hit_returns_the_uncached_result_and_writes_one_file(tmp_path):
    model, x = Scale(2.0, jnp.asarray(0.5)), jnp.linspace(0.0, 1.0, 7)
    expected = _affine(model, x, power=2)
    first = _export_cache.call(_affine, model, x, power=2, cache_folder=tmp_path)
    assert len(_files(tmp_path)) == 1
    second = _export_cache.call(_affine, model, x, power=2, cache_folder=tmp_path)
    assert _same(first, expected) and _same(second, expected)
    assert len(_files(tmp_path)) == 1
    # new array values reuse the program; the result follows them
    other = Scale(2.0, jnp.asarray(-3.0))
    assert _same(_export_cache.call(_affine, other, x, power=2, cache_folder=tmp_path),
                 _affine(other, x, power=2))  # fmt: skip
    assert len(_files(tmp_path)) == 1


def _solve(a, b):
    return jnp.linalg.solve(a, b)  # LAPACK's getrf/getrs on CPU


@needs_flatbuffers
def test_lapack_is_initialised_only_for_programs_that_call_it(tmp_path, monkeypatch):
    """The export records whether the program calls LAPACK; calling one that does not skips
    jaxlib's LAPACK initialisation, one that does still gets it (and solves correctly)."""
    from jax._src.export import _export as jax_export

    initialised = []
    original = jax_export._ensure_backends_initialized
    monkeypatch.setattr(
        jax_export,
        "_ensure_backends_initialized",
        lambda platforms: initialised.append(platforms) or original(platforms),
    )
    a = jnp.asarray([[4.0, 1.0], [2.0, 3.0]])
    b = jnp.asarray([1.0, 2.0])
    model, x = Scale(2.0, jnp.asarray(0.5)), jnp.linspace(0.0, 1.0, 7)
    affine = _affine(model, x)
    for loaded in (False, True):  # exported (tracing may initialise LAPACK), then loaded
        initialised.clear()
        assert _same(_export_cache.call(_affine, model, x, cache_folder=tmp_path), affine)
        assert initialised == [] or not loaded
        solved = _export_cache.call(_solve, a, b, cache_folder=tmp_path)
        np.testing.assert_allclose(solved, np.linalg.solve(a, b), rtol=1e-14)
        assert initialised != []
    specs = {p.name.split("-")[0]: _export_cache._load(p)[0]["lapack"] for p in tmp_path.iterdir()}
    assert specs == {"_affine": False, "_solve": True}


@needs_flatbuffers
def test_static_values_shapes_and_keywords_key_the_program(tmp_path):
    x = jnp.linspace(0.0, 1.0, 7)
    calls = [
        (Scale(2.0, jnp.asarray(0.5)), x, 1),
        (Scale(2.0000000000000004, jnp.asarray(0.5)), x, 1),  # one ulp: another constant
        (Scale(2.0, jnp.asarray(0.5)), jnp.linspace(0.0, 1.0, 8), 1),  # another shape
        (Scale(2.0, jnp.asarray(0.5)), x, 3),  # another static keyword
    ]
    for k, (model, xs, power) in enumerate(calls, start=1):
        got = _export_cache.call(_affine, model, xs, power=power, cache_folder=tmp_path)
        assert _same(got, _affine(model, xs, power=power))
        assert len(_files(tmp_path)) == k


@needs_flatbuffers
def test_a_damaged_file_is_replaced(tmp_path):
    model, x = Scale(2.0, jnp.asarray(0.5)), jnp.linspace(0.0, 1.0, 7)
    _export_cache.call(_affine, model, x, cache_folder=tmp_path)
    (path,) = tmp_path.glob("*.jaxexport")
    path.write_bytes(_export_cache._MAGIC + b" garbage")
    assert _same(_export_cache.call(_affine, model, x, cache_folder=tmp_path), _affine(model, x))
    assert path.read_bytes().startswith(_export_cache._MAGIC) and path.stat().st_size > 100


def test_fallbacks_write_nothing(tmp_path, monkeypatch):
    model, x = Scale(2.0, jnp.asarray(0.5)), jnp.linspace(0.0, 1.0, 7)
    # under a trace (jit): the plain call
    jitted = jax.jit(lambda x: _export_cache.call(_affine, model, x, cache_folder=tmp_path)["y"])
    np.testing.assert_array_equal(jitted(x), _affine(model, x)["y"])
    # an argument the key cannot describe (a function)
    got = _export_cache.call(lambda f, x: f(x), jnp.sin, x, cache_folder=tmp_path)
    np.testing.assert_array_equal(got, jnp.sin(x))
    # turned off
    monkeypatch.setenv(_export_cache.ENABLE_ENV, "0")
    assert _same(_export_cache.call(_affine, model, x, cache_folder=tmp_path), _affine(model, x))
    assert _files(tmp_path) == []


def _simulate_cli(
    out: pathlib.Path, cache: pathlib.Path, export: str
) -> subprocess.CompletedProcess:
    env = dict(os.environ, DEBRISJAX_CACHE_DIR=str(cache), DEBRISJAX_EXPORT_CACHE=export)
    return subprocess.run(
        [sys.executable, "-m", "debrisjax.cli", "simulate", "--out", str(out)],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )


@pytest.mark.slow  # 123 s on a loaded 2-core machine; the unit tests of the cache stay
def test_simulate_outputs_are_identical_with_and_without_the_cache(tmp_path):
    """`debrisjax simulate` on the default example: without the cache, on a cold cache (the
    programs are exported) and on a warm one (they are loaded): every file byte-identical."""
    cache = tmp_path / "cache"
    runs = {
        "off": _simulate_cli(tmp_path / "off", cache, "0"),
        "cold": _simulate_cli(tmp_path / "cold", cache, "debug"),
        "warm": _simulate_cli(tmp_path / "warm", cache, "debug"),
    }
    exported = _files(cache / "debrisjax-export")
    if SERIALISES:
        assert [name.split("-")[0] for name in exported] == ["simulate", "trajectory_derivatives"]
        assert "export cache" not in runs["warm"].stderr, runs["warm"].stderr
    names = sorted(p.name for p in (tmp_path / "off").iterdir())
    assert {"summary.json", "trajectory.csv", "trajectory.png"} <= set(names)
    for name in names:
        reference = (tmp_path / "off" / name).read_bytes()
        for label in ("cold", "warm"):
            assert (tmp_path / label / name).read_bytes() == reference, (label, name)
    assert runs["warm"].stdout.replace("warm", "off") == runs["off"].stdout
