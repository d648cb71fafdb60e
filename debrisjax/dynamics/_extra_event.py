"""`ExtraEvent`: a model's own event besides the ground and the apogee."""

from collections.abc import Callable

import equinox as eqx
from jaxtyping import Array, PyTree

from .._status import Status


class ExtraEvent(eqx.Module):
    """An event of a model (e.g. the third-order form's branch points, docs/model.md section
    3b), returned by `AbstractModel.extra_event`.

    The solve also stops at each down-crossing of 0 of `function(t, state)` (a scalar,
    normalised to O(1)); the first `restarts` of them continue from `restart(t, state)`, the
    next ends the fall with `status`. A value below -1/2 at t = 0 ends the fall at once with
    `status`.
    """

    function: Callable[[Array, PyTree], Array]
    status: Status = eqx.field(static=True)
    restarts: int = eqx.field(static=True)
    restart: Callable[[Array, PyTree], PyTree]
