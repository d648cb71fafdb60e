"""debrisjax: differentiable, vectorised simulation of the tumbling fall of rocket debris.

Importing the package enables float64 (`jax_enable_x64`): the solvers' tolerances and the
ground-event root finder need it. The package imports nothing heavy itself: each name below is
imported on first use (PEP 562), so that `debrisjax --help` and a config check do not wait for
JAX. Until JAX is imported, float64 is asked for through its environment variable
`JAX_ENABLE_X64`, which JAX reads when it is first imported (this process and its children).
"""

import importlib as _importlib
import os as _os
import pathlib as _pathlib
import sys as _sys

if "jax" in _sys.modules:
    _sys.modules["jax"].config.update("jax_enable_x64", True)
else:
    _os.environ["JAX_ENABLE_X64"] = "True"

__version__ = "0.1.0"

_EXPORTS = {
    "._body": ("Body", "default_pitch_inertia"),
    "._derivatives": ("DERIVATIVE_UNITS", "time_derivatives", "trajectory_derivatives"),
    "._ensemble": ("simulate_batch",),
    "._environment": ("Environment",),
    "._gravity": ("AbstractGravity", "ConstantGravity", "InverseSquareGravity"),
    "._initial": ("InitialConditions",),
    "._results": (
        "Flight",
        "Impact",
        "Trajectory",
        "impact_summary",
        "invalid_input_key",
        "regime",
    ),
    "._simulate": ("check_inputs", "simulate"),
    "._solvers": ("SOLVERS",),
    "._status": ("Status", "status_label"),
    "._wind": ("AbstractWind", "ConstantWind", "ProfileWind"),
    ".aero": ("AbstractAero", "ConstantDragAero", "FullCircleAero", "LinearAero", "TabulatedAero"),
    ".atmosphere": (
        "USSA76",
        "AbstractAtmosphere",
        "ConstantDensity",
        "Exponential",
        "ScaledAtmosphere",
    ),
    ".dynamics": ("FreefallModel", "PlanarModel", "ThirdOrderModel", "matching_label"),
}
"""Public name -> the module (relative to this package) that defines it."""
_MODULE_OF = {name: module for module, names in _EXPORTS.items() for name in names}
_SUBPACKAGES = frozenset(
    p.name for p in _pathlib.Path(__file__).parent.iterdir() if (p / "__init__.py").is_file()
)
__all__ = sorted(_MODULE_OF)


def __getattr__(name: str):
    if name in _MODULE_OF:
        value = getattr(_importlib.import_module(_MODULE_OF[name], __name__), name)
        globals()[name] = value  # the next access is a plain attribute lookup
        return value
    if name in _SUBPACKAGES:
        return _importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__, *_SUBPACKAGES})
