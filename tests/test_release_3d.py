"""6-DOF safety release draws: breakup directions isotropic in 3-D, attitudes uniform on SO(3),
release velocities the nominal ground velocity plus the increment."""

import jax
import numpy as np
import pytest

from debrisjax.safety import Breakup, Fixed, Maxwell, sample_keys
from debrisjax.safety._release_3d import draw_release, release_velocity_ned
from debrisjax.sixdof import from_euler, rotation_matrix

N = 20000


@pytest.fixture(scope="module")
def draws():
    keys = sample_keys(7, 2, 12345, np.arange(N))
    return {k: np.asarray(v) for k, v in draw_release(Breakup(Maxwell(10.0)), keys).items()}


def _isotropic(u: np.ndarray) -> None:
    """Mean ~ 0 and second moment ~ I/3 of unit vectors u (N, 3), within 5 standard errors
    (Var u_i = 1/3, Var u_i^2 = 1/5 - 1/9, Var u_i u_j = 1/15 on the sphere)."""
    n = len(u)
    assert np.allclose(np.linalg.norm(u, axis=1), 1.0, atol=1e-12)
    assert np.all(np.abs(u.mean(axis=0)) < 5.0 * np.sqrt(1.0 / 3.0 / n))
    moment = u.T @ u / n
    diagonal, off = np.diag(moment), moment[~np.eye(3, dtype=bool)]
    assert np.all(np.abs(diagonal - 1.0 / 3.0) < 5.0 * np.sqrt(4.0 / 45.0 / n))
    assert np.all(np.abs(off) < 5.0 * np.sqrt(1.0 / 15.0 / n))


def test_breakup_direction_is_isotropic(draws):
    _isotropic(draws["direction"])
    # a uniform sphere point has a uniform z (Archimedes): its quartiles at -1/2, 0, 1/2
    quartiles = np.quantile(draws["direction"][:, 2], [0.25, 0.5, 0.75])
    assert np.all(np.abs(quartiles - [-0.5, 0.0, 0.5]) < 0.03)


def test_magnitude_is_the_planar_distribution(draws):
    assert draws["delta_v"].mean() == pytest.approx(20.0 * np.sqrt(2.0 / np.pi), rel=0.02)


def test_attitude_is_uniform_on_so3(draws):
    matrices = np.asarray(jax.vmap(rotation_matrix)(draws["quaternion"][:4000]))
    for axis in range(3):  # each body axis uniform on the sphere
        _isotropic(matrices[:, :, axis])
    # Haar measure: E[R] = 0, so E[trace R] = 1 + 2 E[cos angle] = 0
    assert abs(np.trace(matrices, axis1=1, axis2=2).mean()) < 5.0 / np.sqrt(4000)


def test_euler_angles_give_the_drawn_attitude(draws):
    euler, q = draws["euler"][:500], draws["quaternion"][:500]
    rebuilt = jax.vmap(lambda e: rotation_matrix(from_euler(*e)))(euler)
    assert np.allclose(rebuilt, jax.vmap(rotation_matrix)(q), atol=1e-9)


def test_draws_do_not_depend_on_the_other_samples():
    breakup = Breakup(Fixed(3.0))
    all_ids = draw_release(breakup, sample_keys(1, 0, 5, np.arange(10)))
    one = draw_release(breakup, sample_keys(1, 0, 5, np.array([7])))
    assert np.array_equal(np.asarray(all_ids["direction"][7]), np.asarray(one["direction"][0]))
    assert np.all(np.asarray(all_ids["delta_v"]) == 3.0)


def test_release_velocity_ned():
    speed, gamma, azimuth = 800.0, np.radians(30.0), np.radians(90.0)
    v = release_velocity_ned(speed, gamma, azimuth, [0.0, 10.0], [[1, 0, 0], [0, 0, 1]])
    nominal = [0.0, speed * np.cos(gamma), -speed * np.sin(gamma)]
    assert np.allclose(v[0], nominal, atol=1e-12)
    assert np.allclose(v[1], np.add(nominal, [0, 0, 10.0]), atol=1e-12)
