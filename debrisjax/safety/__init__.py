"""Safety areas along a launch trajectory: for a list of failure times, the impact footprints
of a fragment catalog released with breakup velocity increments from the nominal vehicle
state, the downrange envelope of the safety area and the expected casualties; with the 6-DOF
model the 2-D safety area (a lon/lat polygon) and Ec on a population grid
(docs/safety_area.md). Configs are read and results written by `debrisjax.io`
(`load_safety_config`, `write_safety_results`); the figure is `debrisjax.plotting.plot_envelope`."""

from ._breakup import Breakup as Breakup
from ._breakup import Fixed as Fixed
from ._breakup import Maxwell as Maxwell
from ._breakup import release_velocity as release_velocity
from ._casualties import expected_casualties as expected_casualties
from ._casualties_2d import expected_casualties_2d as expected_casualties_2d
from ._catalog import RELEASE_KEYS as RELEASE_KEYS
from ._catalog import FragmentClass as FragmentClass
from ._config import SafetyConfig as SafetyConfig
from ._envelope import BANDS as BANDS
from ._envelope import class_footprint as class_footprint
from ._envelope import safety_summary as safety_summary
from ._envelope_2d import CONTOUR_LEVELS as CONTOUR_LEVELS
from ._envelope_2d import SafetyArea2D as SafetyArea2D
from ._envelope_2d import safety_area_2d as safety_area_2d
from ._gravity_turn import GravityTurn as GravityTurn
from ._population import POPULATION_COLUMNS as POPULATION_COLUMNS
from ._population import PopulationStrip as PopulationStrip
from ._population_grid import PopulationGrid as PopulationGrid
from ._run import SafetyRun as SafetyRun
from ._run import run_safety_area as run_safety_area
from ._run import sample_keys as sample_keys
from ._run_sixdof import SIXDOF_RELEASE_KEYS as SIXDOF_RELEASE_KEYS
from ._run_sixdof import SixDofSafetyRun as SixDofSafetyRun
from ._run_sixdof import run_sixdof_safety_area as run_sixdof_safety_area
from ._trajectory import TRAJECTORY_COLUMNS as TRAJECTORY_COLUMNS
from ._trajectory import NominalTrajectory as NominalTrajectory
