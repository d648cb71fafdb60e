"""Per-trajectory outcome codes, carried as integer data so that vmapped batches never raise."""

import enum

import numpy as np


class Status(enum.IntEnum):
    """How a simulated fall ended. `IMPACT` is the only success."""

    IMPACT = 0
    """Reached the ground (Z = h_ground)."""
    MAX_TIME = 1
    """Reached `max_time` before impact."""
    MAX_STEPS = 2
    """Used `max_steps` solver steps before impact."""
    SOLVER_FAILURE = 3
    """The solver or the event root finder failed."""
    NON_PHYSICAL = 4
    """Non-physical input (e.g. mass <= 0, NaN): not integrated."""
    OUT_OF_ATMOSPHERE = 5
    """The body left the atmosphere model's altitude range (values there were clamped)."""
    BRANCH_POINT = 6
    """A fixed-root solution of the third-order form reached its branch point."""
    MAX_RESTARTS = 7
    """A model's restart budget was spent (e.g. the third-order form's physical branch met more
    branch points than `ThirdOrderModel.max_branch_points`)."""

    @property
    def label(self) -> str:
        return self.name.lower()


def status_label(code) -> str:
    """The lower-case name of a status code, e.g. 'impact'."""
    return Status(int(np.asarray(code))).label
