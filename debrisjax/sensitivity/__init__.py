"""Sensitivities of impact metrics: Jacobians by automatic differentiation through the solver
and the ground-impact event, elasticities, a finite-difference smoothness check, linear
uncertainty propagation and gradients of footprint statistics (docs/sensitivity.md)."""

from ._elasticity import elasticities as elasticities
from ._elasticity import ranked_table as ranked_table
from ._footprint import STATISTICS as STATISTICS
from ._footprint import FootprintGradient as FootprintGradient
from ._footprint import footprint_gradient as footprint_gradient
from ._functions import FORWARD_COST as FORWARD_COST
from ._functions import MODES as MODES
from ._functions import REVERSE_COST as REVERSE_COST
from ._functions import choose_mode as choose_mode
from ._jacobian import Sensitivity as Sensitivity
from ._jacobian import jacobian as jacobian
from ._jacobian import metric_values as metric_values
from ._metrics import DEFAULT_METRICS as DEFAULT_METRICS
from ._metrics import METRICS as METRICS
from ._metrics import Metric as Metric
from ._metrics import check_metrics as check_metrics
from ._propagation import MONTE_CARLO_COLUMNS as MONTE_CARLO_COLUMNS
from ._propagation import PROPAGATED_METRICS as PROPAGATED_METRICS
from ._propagation import LinearPropagation as LinearPropagation
from ._propagation import MonteCarloComparison as MonteCarloComparison
from ._propagation import chi2_interval as chi2_interval
from ._propagation import compare_monte_carlo as compare_monte_carlo
from ._propagation import linear_covariance as linear_covariance
from ._smoothness import DEFAULT_REL_STEP as DEFAULT_REL_STEP
from ._smoothness import DEFAULT_TOLERANCE as DEFAULT_TOLERANCE
from ._smoothness import FLAG_MISMATCH as FLAG_MISMATCH
from ._smoothness import FLAG_REGIME as FLAG_REGIME
from ._smoothness import FLAG_STATUS as FLAG_STATUS
from ._smoothness import SmoothnessCheck as SmoothnessCheck
from ._smoothness import check_smoothness as check_smoothness
from ._smoothness import fd_steps as fd_steps
from ._smoothness import flag_label as flag_label
from ._smoothness import parameter_scale as parameter_scale
from ._smoothness import smoothness_flags as smoothness_flags
