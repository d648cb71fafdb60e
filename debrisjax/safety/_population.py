"""Population density along the ground track: a 1-D strip of cells in downrange x.

The planar model puts every impact on the ground track (cross-range y = 0), so only the density
on the track enters the expected casualties: give, per cell, the density averaged over a
cross-range width you judge representative of the (unmodelled) cross-range dispersion. Read
from CSV by `debrisjax.io.read_population_strip`.
"""

import dataclasses

import numpy as np

POPULATION_COLUMNS = {"x_min": "length", "x_max": "length", "density": "per_area"}
"""CSV column -> dimension."""


@dataclasses.dataclass(frozen=True, eq=False)
class PopulationStrip:
    """Cells [x_min, x_max) [m] with `density` [people/m^2], each (k,), k >= 1, sorted and
    not overlapping, density >= 0. `source`: the file it was read from."""

    x_min: np.ndarray
    x_max: np.ndarray
    density: np.ndarray
    source: str = ""

    def __post_init__(self):
        for name in POPULATION_COLUMNS:
            values = np.asarray(getattr(self, name), dtype=float)
            object.__setattr__(self, name, values)
            if values.ndim != 1 or values.shape != np.shape(self.x_min) or values.size < 1:
                raise ValueError(f"population.{name}: expected one value per cell (1-D, >= 1)")
            if not np.all(np.isfinite(values)):
                raise ValueError(f"population.{name}: every value must be finite")
        checks = [
            (self.x_max > self.x_min, "x_max", "must exceed x_min of its row"),
            (self.density >= 0.0, "density", "must be >= 0"),
            (np.append(self.x_min[1:] >= self.x_max[:-1], True), "x_min", "cells must be "
             "sorted by x and not overlap: must be >= x_max of the row before"),
        ]  # fmt: skip
        for ok, name, requirement in checks:
            if not np.all(ok):
                row = int(np.flatnonzero(~ok)[0]) + (name == "x_min")
                value = float(getattr(self, name)[row])
                raise ValueError(f"population.{name}[{row}] = {value!r}: {requirement}")

    def cell_of(self, x) -> np.ndarray:
        """Index of the cell holding each downrange `x` (k,) [m], -1 outside every cell."""
        x = np.asarray(x, dtype=float)
        index = np.searchsorted(self.x_min, x, side="right") - 1
        safe = np.clip(index, 0, None)
        inside = (index >= 0) & (x < self.x_max[safe])
        return np.where(inside, index, -1)

    def density_at(self, x) -> np.ndarray:
        """Density [people/m^2] at each downrange `x` (k,) [m] (0 outside every cell)."""
        index = self.cell_of(x)
        return np.where(index >= 0, self.density[np.clip(index, 0, None)], 0.0)
