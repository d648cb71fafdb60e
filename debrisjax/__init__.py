"""debrisjax: differentiable, vectorised simulation of the tumbling fall of rocket debris.

Importing the package enables float64 (`jax_enable_x64`): the solvers' tolerances and the
ground-event root finder need it.
"""

import jax as _jax

_jax.config.update("jax_enable_x64", True)

from ._body import Body as Body  # noqa: E402
from ._body import default_pitch_inertia as default_pitch_inertia  # noqa: E402
from ._derivatives import DERIVATIVE_UNITS as DERIVATIVE_UNITS  # noqa: E402
from ._derivatives import time_derivatives as time_derivatives  # noqa: E402
from ._derivatives import trajectory_derivatives as trajectory_derivatives  # noqa: E402
from ._ensemble import simulate_batch as simulate_batch  # noqa: E402
from ._environment import Environment as Environment  # noqa: E402
from ._gravity import AbstractGravity as AbstractGravity  # noqa: E402
from ._gravity import ConstantGravity as ConstantGravity  # noqa: E402
from ._gravity import InverseSquareGravity as InverseSquareGravity  # noqa: E402
from ._initial import InitialConditions as InitialConditions  # noqa: E402
from ._results import Flight as Flight  # noqa: E402
from ._results import Impact as Impact  # noqa: E402
from ._results import Trajectory as Trajectory  # noqa: E402
from ._results import impact_summary as impact_summary  # noqa: E402
from ._results import invalid_input_key as invalid_input_key  # noqa: E402
from ._results import regime as regime  # noqa: E402
from ._simulate import check_inputs as check_inputs  # noqa: E402
from ._simulate import simulate as simulate  # noqa: E402
from ._solvers import SOLVERS as SOLVERS  # noqa: E402
from ._status import Status as Status  # noqa: E402
from ._status import status_label as status_label  # noqa: E402
from ._wind import AbstractWind as AbstractWind  # noqa: E402
from ._wind import ConstantWind as ConstantWind  # noqa: E402
from ._wind import ProfileWind as ProfileWind  # noqa: E402
from .aero import AbstractAero as AbstractAero  # noqa: E402
from .aero import ConstantDragAero as ConstantDragAero  # noqa: E402
from .aero import FullCircleAero as FullCircleAero  # noqa: E402
from .aero import LinearAero as LinearAero  # noqa: E402
from .aero import TabulatedAero as TabulatedAero  # noqa: E402
from .atmosphere import USSA76 as USSA76  # noqa: E402
from .atmosphere import AbstractAtmosphere as AbstractAtmosphere  # noqa: E402
from .atmosphere import ConstantDensity as ConstantDensity  # noqa: E402
from .atmosphere import Exponential as Exponential  # noqa: E402
from .atmosphere import ScaledAtmosphere as ScaledAtmosphere  # noqa: E402
from .dynamics import FreefallModel as FreefallModel  # noqa: E402
from .dynamics import PlanarModel as PlanarModel  # noqa: E402
from .dynamics import ThirdOrderModel as ThirdOrderModel  # noqa: E402
from .dynamics import matching_label as matching_label  # noqa: E402

__version__ = "0.1.0"
