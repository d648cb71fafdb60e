"""LU factorisation with partial pivoting of a small dense matrix, unrolled into scalar
operations.

For the n x n iteration matrix of a Rosenbrock step (n = 6 for the planar fall), LAPACK's
`getrf`/`getrs` under `jax.vmap` cost one library call per fragment and per solve; written out
entry by entry (n is static), the factorisation and the solves are a few hundred elementwise
operations that XLA fuses and vectorises across the batch.

Pivoting: at column k the rows below are compared with row k one after another, and row k is
swapped with any row whose entry is larger in magnitude, so row k ends holding the largest
entry of the column (partial pivoting, as LAPACK). The swap decisions are kept and replayed on
the right-hand side.
"""

import jax.numpy as jnp
from jaxtyping import Array, Float


def lu_factor(
    matrix: Float[Array, "n n"],
) -> tuple[list[list[Float[Array, ""]]], list[list[Float[Array, ""]]]]:
    """Factorise `matrix` (n x n, n static): returns (the LU entries row by row, the swap
    decisions of each column); pass them to `lu_solve`."""
    n = matrix.shape[0]
    a = [[matrix[i, j] for j in range(n)] for i in range(n)]
    swaps = []
    for k in range(n):
        column_swaps = []
        for i in range(k + 1, n):
            swap = jnp.abs(a[i][k]) > jnp.abs(a[k][k])
            # Columns < k hold the multipliers of earlier eliminations: they move with the rows.
            a[k], a[i] = (
                [jnp.where(swap, y, x) for x, y in zip(a[k], a[i], strict=True)],
                [jnp.where(swap, x, y) for x, y in zip(a[k], a[i], strict=True)],
            )
            column_swaps.append(swap)
        swaps.append(column_swaps)
        for i in range(k + 1, n):
            multiplier = a[i][k] / a[k][k]
            a[i][k] = multiplier
            for j in range(k + 1, n):
                a[i][j] = a[i][j] - multiplier * a[k][j]
    return a, swaps


def lu_solve(factors, rhs: Float[Array, " n"]) -> Float[Array, " n"]:
    """Solve matrix @ x = rhs with the `lu_factor` of matrix."""
    a, swaps = factors
    n = len(a)
    b = [rhs[i] for i in range(n)]
    for k in range(n):
        for i, swap in zip(range(k + 1, n), swaps[k], strict=True):
            b[k], b[i] = jnp.where(swap, b[i], b[k]), jnp.where(swap, b[k], b[i])
    for i in range(n):  # unit lower triangle
        for j in range(i):
            b[i] = b[i] - a[i][j] * b[j]
    for i in reversed(range(n)):
        for j in range(i + 1, n):
            b[i] = b[i] - a[i][j] * b[j]
        b[i] = b[i] / a[i][i]
    return jnp.stack(b)
