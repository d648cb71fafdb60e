"""Scenarios and their parameters: the checked set-up of a fall (`Scenario`, read from TOML by
`debrisjax.io`), its continuous parameters by config key path, and the pure, vmappable map from
parameter values to a `Case` and its simulated fall (`build_case`, `simulate_case`): the common
ground of Monte Carlo, sensitivities and safety areas (docs/model.md section 7)."""

from ._keys import AERO_CLASSES as AERO_CLASSES
from ._keys import AERO_KEYS as AERO_KEYS
from ._keys import ATMOSPHERE_KEYS as ATMOSPHERE_KEYS
from ._keys import GRAVITY_MODELS as GRAVITY_MODELS
from ._keys import INITIAL_KEYS as INITIAL_KEYS
from ._keys import build_atmosphere as build_atmosphere
from ._parameters import Case as Case
from ._parameters import build_case as build_case
from ._parameters import check_parameter_keys as check_parameter_keys
from ._parameters import fixed_solver as fixed_solver
from ._parameters import parameters as parameters
from ._parameters import simulate_case as simulate_case
from ._parameters import simulate_keywords as simulate_keywords
from ._parameters import stepsize_controller as stepsize_controller
from ._scenario import BRANCHES as BRANCHES
from ._scenario import MODELS as MODELS
from ._scenario import Scenario as Scenario
from ._scenario import build_model as build_model
from ._sixdof import SIXDOF_MODEL as SIXDOF_MODEL
from ._sixdof import SixDofScenario as SixDofScenario
from ._sixdof_parameters import SIXDOF_PARAMETER_UNITS as SIXDOF_PARAMETER_UNITS
from ._sixdof_parameters import SixDofCase as SixDofCase
from ._sixdof_parameters import build_sixdof_case as build_sixdof_case
from ._sixdof_parameters import sixdof_parameters as sixdof_parameters
