"""Test set-up: float64, JAX's persistent compilation cache and Hypothesis profiles."""

import os
import pathlib

import jax
import pytest
from hypothesis import settings

jax.config.update("jax_enable_x64", True)
# Strict promotion: a silent float32 <-> float64 or int <-> float mix, or an implicit
# broadcast between arrays of different ranks, is an error in the tests.
jax.config.update("jax_numpy_dtype_promotion", "strict")
jax.config.update("jax_numpy_rank_promotion", "raise")
_CACHE = pathlib.Path(__file__).resolve().parent.parent / ".jax_cache"
jax.config.update("jax_compilation_cache_dir", str(_CACHE))
jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.5)
jax.config.update("jax_persistent_cache_min_entry_size_bytes", 0)

REFERENCE = pathlib.Path(__file__).resolve().parent / "data"  # provenance: data/README.md

# The suite's property tests draw the same examples on every run (a CI result that a rerun
# cannot reproduce helps nobody). HYPOTHESIS_PROFILE=explore draws fresh random examples on each
# run, to look for new failures; add each one found as an @example.
settings.register_profile("default", derandomize=True, print_blob=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

SLOW_NOTEBOOKS = frozenset(
    {
        "01_base_configuration.ipynb",
        "02_sensitivity_initial_conditions.ipynb",
        "03_sensitivity_body_data.ipynb",
        "04_models_compared.ipynb",
        "05_footprint_and_safety_area.ipynb",
        "06_sensitivity.ipynb",
        "07_calibration_from_video.ipynb",
        "08_sixdof_and_checkcases.ipynb",
    }
)
"""Notebooks (run by nbmake) of CI's slow step: the paper reproductions, the sensitivity
demos, the calibration from a video and the 6-DOF check cases, whose claims are also tests
here (01-06: 8 minutes of the default suite's 2 workers; 07 and 08: 130 s and 100 s); 09 (2-D
footprints and safety areas, the newest) runs in the default suite.
The hook is here, not in notebooks/conftest.py: a second module named `conftest` would shadow
this one for `from conftest import REFERENCE`."""


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Mark the notebooks of `SLOW_NOTEBOOKS` slow (before `-m 'not slow'` deselects)."""
    for item in items:
        if item.path.name in SLOW_NOTEBOOKS:
            item.add_marker(pytest.mark.slow)
