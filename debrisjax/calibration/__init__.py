"""Calibration of a scenario's parameters to tracked trajectories: weighted least squares with
the exact Jacobian through the solver and the ground event, covariances, identifiability, and
a Bayesian posterior (docs/calibration.md)."""

from ._track import TRACK_COLUMNS as TRACK_COLUMNS
from ._track import Track as Track
