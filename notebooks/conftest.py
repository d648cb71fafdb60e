"""The notebooks run top to bottom as tests (nbmake). The paper reproductions and the
sensitivity demos (01-06) run in CI's slow step: their claims are also tests of tests/, and
together they took 8 minutes of the default suite's 2 workers; 07 (calibration from a video)
and 08 (6-DOF and the check cases) run in the default suite."""

import pytest

SLOW_NOTEBOOKS = frozenset(
    {
        "01_base_configuration.ipynb",
        "02_sensitivity_initial_conditions.ipynb",
        "03_sensitivity_body_data.ipynb",
        "04_models_compared.ipynb",
        "05_footprint_and_safety_area.ipynb",
        "06_sensitivity.ipynb",
    }
)


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Mark the notebooks of `SLOW_NOTEBOOKS` slow (before `-m 'not slow'` deselects)."""
    for item in items:
        if item.path.name in SLOW_NOTEBOOKS:
            item.add_marker(pytest.mark.slow)
