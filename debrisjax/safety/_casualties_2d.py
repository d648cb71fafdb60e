"""Expected casualties on a 2-D population grid (`PopulationGrid`): as the planar strip
(`expected_casualties`, the same estimator, bootstrap and casualties.json layout) with the
density looked up at each impact's latitude and longitude:

    Ec(t_f) = sum_c count_c A_c mean_i density(lat_ci, lon_ci),   Ec = sum_f p_f Ec(t_f).

Per class, `outside_grid` counts the impacts in no cell of the grid (density 0 there).
"""

import numpy as np

from ._casualties import casualty_report


def expected_casualties_2d(config, run) -> dict:
    """casualties.json for a 6-DOF `run` (`SixDofSafetyRun`) of `config` with a
    `PopulationGrid` population."""
    population = config.population

    def lookup(f: int, c: int):
        latitude, longitude = run.impact_geodetic(f, c)
        outside = int(np.count_nonzero(population.cell_of(latitude, longitude) < 0))
        return population.density_at(latitude, longitude), {"outside_grid": outside}

    return casualty_report(config, run, lookup, {"model": "sixdof"})
