"""`SafetyConfig`: a checked safety-area set-up in SI (read from TOML by `debrisjax.io`,
docs/safety_area.md)."""

import dataclasses

import numpy as np

from ..footprint import LaunchSite
from ._catalog import FragmentClass
from ._population import PopulationStrip
from ._population_grid import PopulationGrid
from ._trajectory import NominalTrajectory


@dataclasses.dataclass(frozen=True, eq=False)
class SafetyConfig:
    """A checked safety-area set-up in SI: the `trajectory`, `failure_times` (F,) [s] with
    optional `probabilities` (F,), the `fragments` classes, an optional `population` strip,
    the default `samples` per class and failure time and `seed`, the `containment` level, and
    the `bootstrap` resample count and `confidence` level of the confidence intervals, and the
    `lanes` of the compiled solves.
    `resolved`: the config in SI (JSON-serialisable). `model`: "planar" or "sixdof"; a 6-DOF
    config has a launch `site` (`footprint.LaunchSite`), 6-DOF class scenarios and an optional
    `PopulationGrid` population."""

    name: str
    trajectory: NominalTrajectory
    failure_times: np.ndarray
    probabilities: np.ndarray | None
    fragments: tuple[FragmentClass, ...]
    population: PopulationStrip | PopulationGrid | None
    samples: int
    seed: int
    containment: float
    bootstrap: int
    confidence: float
    lanes: int
    resolved: dict
    model: str = "planar"
    site: LaunchSite | None = None
