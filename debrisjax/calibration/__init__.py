"""Calibration of a scenario's parameters to tracked trajectories: weighted least squares with
the exact Jacobian through the solver and the ground event, covariances, identifiability, and
a Bayesian posterior (docs/calibration.md)."""

from ._calibration import Calibration as Calibration
from ._covariance import CONDITION_WARNING as CONDITION_WARNING
from ._covariance import CORRELATION_WARNING as CORRELATION_WARNING
from ._fit import fit as fit
from ._losses import LOSSES as LOSSES
from ._posterior import Posterior as Posterior
from ._posterior import posterior as posterior
from ._priors import PRIOR_KINDS as PRIOR_KINDS
from ._residuals import T0 as T0
from ._synthetic import DEFAULT_NOISE as DEFAULT_NOISE
from ._synthetic import synthetic_track as synthetic_track
from ._track import TRACK_COLUMNS as TRACK_COLUMNS
from ._track import Track as Track
