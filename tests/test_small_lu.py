"""The unrolled LU factorisation of the Rosenbrock solvers against LAPACK (numpy)."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from debrisjax.solvers._small_lu import lu_factor, lu_solve

solve = jax.jit(lambda a, b: lu_solve(lu_factor(a), b))


@pytest.mark.parametrize("n", [1, 2, 3, 6, 7])
def test_solves_like_lapack(n):
    """Random matrices with rows scaled over six decades and, in every third one, a zero
    leading entry (a factorisation without pivoting would divide by it)."""
    rng = np.random.default_rng(n)
    for trial in range(30):
        a = rng.normal(size=(n, n)) * 10.0 ** rng.uniform(-3, 3, size=(n, 1))
        if trial % 3 == 0 and n > 1:
            a[0, 0] = 0.0
        b = rng.normal(size=n)
        x = np.asarray(solve(jnp.asarray(a), jnp.asarray(b)))
        residual = np.linalg.norm(a @ x - b) / (np.linalg.norm(a) * np.linalg.norm(x))
        assert residual < 1e-15
        reference = np.linalg.solve(a, b)
        assert np.linalg.norm(x - reference) <= 1e-14 * np.linalg.cond(a) * np.linalg.norm(
            reference
        )


def test_pivots_on_the_largest_entry():
    """[[eps, 1], [1, 1]] x = [1, 2]: without row exchange the result loses every digit."""
    a = jnp.array([[1e-20, 1.0], [1.0, 1.0]])
    np.testing.assert_allclose(solve(a, jnp.array([1.0, 2.0])), [1.0, 1.0], rtol=1e-15)


def test_vmap_and_gradient():
    """Batched like one-by-one; d x / d b = A^-1 (the gradient of a linear solve)."""
    rng = np.random.default_rng(0)
    a = jnp.asarray(rng.normal(size=(5, 4, 4)))
    b = jnp.asarray(rng.normal(size=(5, 4)))
    batched = jax.vmap(solve)(a, b)
    for i in range(5):
        np.testing.assert_allclose(batched[i], np.linalg.solve(a[i], b[i]), rtol=1e-12)
    jacobian = jax.jacfwd(solve, argnums=1)(a[0], b[0])
    np.testing.assert_allclose(jacobian, np.linalg.inv(a[0]), rtol=1e-12, atol=1e-14)
