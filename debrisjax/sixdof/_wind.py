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
    values hold beyond the table. One altitude: a constant wind (`WindNED.constant`).

    `speed_factor` (>= 0) scales and `rotation` [rad] turns the horizontal wind clockwise seen
    from above (the direction it blows from grows by `rotation`): the wind dispersions of a
    Monte Carlo run, checked as `wind.speed_factor` and `wind.rotation`."""

    altitudes: Float[Array, " n"]
    north: Float[Array, " n"]
    east: Float[Array, " n"]
    down: Float[Array, " n"]
    speed_factor: float | Array = 1.0
    rotation: float | Array = 0.0

    def __init__(self, altitudes, north, east, down, speed_factor=1.0, rotation=0.0):
        self.altitudes = jnp.atleast_1d(jnp.asarray(altitudes, float))
        self.north, self.east, self.down = (
            jnp.broadcast_to(jnp.asarray(c, float), self.altitudes.shape)
            for c in (north, east, down)
        )
        self.speed_factor, self.rotation = speed_factor, rotation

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
        return (
            Checked("wind.profile.altitude", "altitudes"),
            *(Checked("wind.profile.speed", name) for name in ("north", "east", "down")),
            Checked("wind.speed_factor", "speed_factor"),
            Checked("wind.rotation", "rotation"),
        )

    def __call__(self, altitude: ArrayLike) -> Float[Array, "3"]:
        """(north, east, down) wind [m/s] at geodetic altitude [m]."""
        north, east, down = (
            jnp.interp(altitude, self.altitudes, c) for c in (self.north, self.east, self.down)
        )
        cos, sin = jnp.cos(self.rotation), jnp.sin(self.rotation)
        scale = self.speed_factor
        return jnp.stack(
            [scale * (north * cos - east * sin), scale * (north * sin + east * cos), down]
        )
