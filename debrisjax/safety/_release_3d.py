"""Release states of 6-DOF safety runs: the breakup increment isotropic in 3-D and a uniformly
random attitude, added to the nominal vehicle state at the failure time.

From a sample's key (as `Breakup.sample`: sub-streams of the CRC-32 of their names):
- magnitude: `Breakup.magnitude` (the planar magnitude distribution, same stream);
- direction: a 3-D standard normal over its norm, uniform on the unit sphere (Muller 1959,
  Comm. ACM 2(4)), in local north-east-down axes;
- attitude: a 4-D standard normal over its norm, a unit quaternion uniform on S^3, so the
  rotation is uniform (Haar) on SO(3) (Shoemake 1992, Graphics Gems III), as 3-2-1 Euler angles.
The release velocity is the nominal ground velocity (speed V, flight-path angle gamma above the
horizontal, along azimuth alpha clockwise from north) plus the increment:
v_NED = V (cos gamma cos alpha, cos gamma sin alpha, -sin gamma) + delta_v u.
"""

import zlib

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, Float, PRNGKeyArray

from ..sixdof import euler_angles, rotation_matrix
from ._breakup import DIRECTION_STREAM, MAGNITUDE_STREAM, Breakup

ATTITUDE_STREAM = zlib.crc32(b"breakup.attitude") & 0x7FFFFFFF
"""Sub-stream of a sample's key for its attitude."""


def unit_vector(key: PRNGKeyArray, dimension: int) -> Float[Array, " dimension"]:
    """A point uniform on the unit sphere S^(dimension - 1): a standard normal over its norm."""
    v = jax.random.normal(key, (dimension,))
    return v / jnp.sqrt(jnp.sum(v**2))


def release_draws(breakup: Breakup, key: PRNGKeyArray) -> dict[str, Float[Array, "..."]]:
    """One fragment's draws: delta_v [m/s] (), its direction (3,) unit NED, the attitude
    quaternion (4,) (scalar first) and its 3-2-1 Euler angles (yaw, pitch, roll) (3,) [rad]."""
    dv = breakup.magnitude.sample(jax.random.fold_in(key, MAGNITUDE_STREAM))[0]
    direction = unit_vector(jax.random.fold_in(key, DIRECTION_STREAM), 3)
    quaternion = unit_vector(jax.random.fold_in(key, ATTITUDE_STREAM), 4)
    euler = euler_angles(rotation_matrix(quaternion))
    return {"delta_v": dv, "direction": direction, "quaternion": quaternion, "euler": euler}


@eqx.filter_jit
def draw_release(breakup: Breakup, keys) -> dict[str, Array]:
    """`release_draws` of each key (k,): every field with a leading axis k."""
    return jax.vmap(lambda key: release_draws(breakup, key))(keys)


def release_velocity_ned(speed, flight_path_angle, azimuth, delta_v, direction) -> np.ndarray:
    """Earth-relative release velocities (k, 3) NED [m/s]: the module docstring's sum, from the
    nominal `speed` [m/s], `flight_path_angle` and `azimuth` [rad] (scalars) and the draws
    `delta_v` (k,) [m/s] and `direction` (k, 3)."""
    horizontal = speed * np.cos(flight_path_angle)
    nominal = np.array(
        [
            horizontal * np.cos(azimuth),
            horizontal * np.sin(azimuth),
            -speed * np.sin(flight_path_angle),
        ]
    )
    return nominal[None, :] + np.asarray(delta_v)[:, None] * np.asarray(direction)
