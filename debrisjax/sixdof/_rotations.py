"""Quaternions (scalar first, Hamilton product) and the 3-2-1 Euler angles of the 6-DOF model
(docs/model.md section 10). A quaternion q rotates body components into frame components:
v_frame = q (x) (0, v_body) (x) q*, i.e. `rotation_matrix(q) @ v_body`."""

import jax.numpy as jnp
from jaxtyping import Array, Float

Quaternion = Float[Array, "4"]
GIMBAL_LOCK = 1e-9
"""cos(pitch) below which `euler_angles` treats the attitude as gimbal-locked."""


def multiply(p: Quaternion, q: Quaternion) -> Quaternion:
    """The Hamilton product p (x) q."""
    pw, pv = p[0], p[1:]
    qw, qv = q[0], q[1:]
    return jnp.concatenate(
        [jnp.reshape(pw * qw - jnp.dot(pv, qv), (1,)), pw * qv + qw * pv + jnp.cross(pv, qv)]
    )


def axis_rotation(axis: int, angle) -> Quaternion:
    """The quaternion of a right-handed rotation by `angle` [rad] about coordinate axis
    `axis` (0 = x, 1 = y, 2 = z)."""
    half = 0.5 * jnp.asarray(angle, float)
    vector = jnp.zeros(3).at[axis].set(jnp.sin(half))
    return jnp.concatenate([jnp.reshape(jnp.cos(half), (1,)), vector])


def rotation_matrix(q: Quaternion) -> Float[Array, "3 3"]:
    """The rotation matrix of q / |q| (orthogonal even when |q| has drifted from 1)."""
    w, x, y, z = q / jnp.sqrt(jnp.dot(q, q))
    return jnp.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def from_euler(yaw, pitch, roll) -> Quaternion:
    """The body-to-reference quaternion of 3-2-1 Euler angles [rad]: yaw about z, then pitch
    about the new y, then roll about the newest x."""
    return multiply(
        multiply(axis_rotation(2, yaw), axis_rotation(1, pitch)), axis_rotation(0, roll)
    )


def euler_angles(matrix: Float[Array, "3 3"]) -> Float[Array, "3"]:
    """(yaw, pitch, roll) [rad] of a body-to-reference rotation matrix: yaw and roll in
    (-pi, pi], pitch in [-pi/2, pi/2] (from atan2, accurate near +-pi/2 too). At the gimbal
    lock (pitch within `GIMBAL_LOCK` rad of +-pi/2), where only yaw -+ roll is defined, roll
    is 0 and yaw = atan2(-M[0, 1], M[1, 1])."""
    level = jnp.hypot(matrix[0, 0], matrix[1, 0])  # cos(pitch)
    locked = level < GIMBAL_LOCK
    pitch = jnp.arctan2(-matrix[2, 0], jnp.hypot(matrix[2, 1], matrix[2, 2]))
    yaw = jnp.where(
        locked,
        jnp.arctan2(-matrix[0, 1], matrix[1, 1]),
        jnp.arctan2(jnp.where(locked, 0.0, matrix[1, 0]), jnp.where(locked, 1.0, matrix[0, 0])),
    )
    roll = jnp.where(
        locked,
        0.0,
        jnp.arctan2(jnp.where(locked, 0.0, matrix[2, 1]), jnp.where(locked, 1.0, matrix[2, 2])),
    )
    return jnp.stack([yaw, pitch, roll])


def kinematics(q: Quaternion, rates: Float[Array, "3"], gain) -> Quaternion:
    """dq/dt = 1/2 q (x) (0, omega) + gain (1 - |q|^2) q: the attitude kinematics with body
    rates omega [rad/s] and a correction [1/s] that pulls |q| back to 1 (it vanishes on the
    unit sphere, so it changes nothing of the exact solution)."""
    spin = 0.5 * multiply(q, jnp.concatenate([jnp.zeros(1), rates]))
    return spin + gain * (1.0 - jnp.dot(q, q)) * q
