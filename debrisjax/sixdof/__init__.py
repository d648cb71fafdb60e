"""The 6-DOF model: a rigid body with quaternion attitude over a rotating WGS-84 Earth with
J2 gravitation, or over a flat non-rotating Earth (docs/model.md section 10)."""

from ._aero import AbstractBodyAero as AbstractBodyAero
from ._aero import AxisymmetricAero as AxisymmetricAero
from ._aero import ConstantAero as ConstantAero
from ._body import RigidBody as RigidBody
from ._daveml import DaveMLFunction as DaveMLFunction
from ._daveml import GriddedTable as GriddedTable
from ._daveml import evaluate_daveml as evaluate_daveml
from ._daveml_aero import DaveMLAero as DaveMLAero
from ._earth import AbstractEarth as AbstractEarth
from ._earth import FlatEarth as FlatEarth
from ._earth import WGS84Earth as WGS84Earth
from ._model import SixDofState as SixDofState
from ._results import OBSERVABLES as OBSERVABLES
from ._results import SixDofFlight as SixDofFlight
from ._results import SixDofImpact as SixDofImpact
from ._results import SixDofTrajectory as SixDofTrajectory
from ._rotations import euler_angles as euler_angles
from ._rotations import from_euler as from_euler
from ._rotations import rotation_matrix as rotation_matrix
from ._setup import SixDofEnvironment as SixDofEnvironment
from ._setup import SixDofInitial as SixDofInitial
from ._simulate import check_sixdof_inputs as check_sixdof_inputs
from ._simulate import ground_offsets as ground_offsets
from ._simulate import release_range as release_range
from ._simulate import simulate_sixdof as simulate_sixdof
from ._wind import WindNED as WindNED
