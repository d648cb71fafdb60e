"""Wind in local north-east-down axes as a function of geodetic altitude (6-DOF model)."""

import equinox as eqx
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, ArrayLike, Float

from .._ranges import Checked, check_all
from .._validation import is_concrete


class WindNED(eqx.Module):
    """Air velocity relative to the Earth [m/s], north, east and down components, tabulated
    against geodetic altitude [m] (strictly increasing) and interpolated linearly; the end
    values hold beyond the table. One altitude: a constant wind (`WindNED.constant`)."""

    altitudes: Float[Array, " n"]
    north: Float[Array, " n"]
    east: Float[Array, " n"]
    down: Float[Array, " n"]

    def __init__(self, altitudes, north, east, down):
        self.altitudes = jnp.atleast_1d(jnp.asarray(altitudes, float))
        self.north, self.east, self.down = (
            jnp.broadcast_to(jnp.asarray(c, float), self.altitudes.shape)
            for c in (north, east, down)
        )

    @classmethod
    def constant(cls, north=0.0, east=0.0, down=0.0) -> "WindNED":
        """The same wind [m/s] at every altitude (tabulated at 0 and 1 m: the shape of a
        two-point profile, so that both share one compiled solve)."""
        return cls((0.0, 1.0), north, east, down)

    def __check_init__(self):
        if not is_concrete(self.altitudes):
            return
        if np.any(np.diff(np.asarray(self.altitudes)) <= 0):
            raise ValueError("wind.profile altitudes must be strictly increasing")
        check_all(self, self.checked_fields())

    def checked_fields(self) -> tuple[Checked, ...]:
        return (Checked("wind.profile.altitude", "altitudes"),) + tuple(
            Checked("wind.profile.speed", name) for name in ("north", "east", "down")
        )

    def __call__(self, altitude: ArrayLike) -> Float[Array, "3"]:
        """(north, east, down) wind [m/s] at geodetic altitude [m]."""
        return jnp.stack(
            [jnp.interp(altitude, self.altitudes, c) for c in (self.north, self.east, self.down)]
        )
