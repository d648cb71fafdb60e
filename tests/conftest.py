"""Test set-up: float64 and JAX's persistent compilation cache."""

import os
import pathlib

os.environ.setdefault("EQX_ON_ERROR", "nan")  # lets the persistent compilation cache work

import jax  # noqa: E402

jax.config.update("jax_enable_x64", True)
_CACHE = pathlib.Path(__file__).resolve().parent.parent / ".jax_cache"
jax.config.update("jax_compilation_cache_dir", str(_CACHE))
jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.5)
jax.config.update("jax_persistent_cache_min_entry_size_bytes", 0)

REFERENCE = pathlib.Path(__file__).resolve().parent / "data"  # provenance: data/README.md
