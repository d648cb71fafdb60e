"""Periodic cubic splines (C2, period 2*pi) through tabulated coefficients: build and evaluate."""

import math

TWO_PI = 2.0 * math.pi


def periodic_spline(x, y, xp):
    """Per-interval coefficients (n, 4, m) of the periodic cubic spline through (x_i, y_i).

    `x` (n,) strictly increasing knots [rad] within one period 2*pi, `y` (n, m) values. On
    [x_i, x_{i+1}] (x_n = x_0 + 2 pi), y = c0 + c1 u + c2 u^2 + c3 u^3 with u = x - x_i. The second
    derivatives M_i solve the cyclic tridiagonal system (indices mod n, d_i = (y_{i+1} - y_i) / h_i)
        h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i - d_{i-1}),
    diagonally dominant, solved densely (n is small). `xp` is numpy or jax.numpy.
    """
    n = x.shape[0]
    h = xp.diff(xp.concatenate([x, x[:1] + TWO_PI]))
    h_prev = xp.roll(h, 1)
    d = (xp.roll(y, -1, axis=0) - y) / h[:, None]
    shift = xp.roll(xp.eye(n), 1, axis=1)  # shift[i, (i + 1) % n] = 1
    matrix = xp.diag(2.0 * (h_prev + h)) + h[:, None] * shift + h_prev[:, None] * shift.T
    M = xp.linalg.solve(matrix, 6.0 * (d - xp.roll(d, 1, axis=0)))
    M_next = xp.roll(M, -1, axis=0)
    c1 = d - h[:, None] * (2.0 * M + M_next) / 6.0
    c3 = (M_next - M) / (6.0 * h[:, None])
    return xp.stack([y, c1, 0.5 * M, c3], axis=1)


def evaluate(knots, coeffs, alpha, xp):
    """Values (..., m) of the spline (`knots` (n,) [rad], `coeffs` (n, 4, m)) at `alpha` [rad],
    reduced mod 2*pi; `alpha` of any shape. `xp` is numpy or jax.numpy."""
    offsets = knots - knots[0]
    t = xp.mod(alpha - knots[0], TWO_PI)
    i = xp.clip(xp.searchsorted(offsets, t, side="right") - 1, 0, offsets.shape[0] - 1)
    u = (t - offsets[i])[..., None]
    c = coeffs[i]
    return c[..., 0, :] + u * (c[..., 1, :] + u * (c[..., 2, :] + u * c[..., 3, :]))
