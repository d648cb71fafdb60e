"""The Rosenbrock 2(3) pair of Shampine & Reichelt, the method of MATLAB's ode23s.

L. F. Shampine, M. W. Reichelt, "The MATLAB ODE Suite", SIAM J. Sci. Comput. 18(1):1-22, 1997,
section 3.1. With d = 1/(2 + sqrt 2), e32 = 6 + sqrt 2, J = df/dy(t0, y0), T = df/dt(t0, y0)
(both by JAX autodiff) and W = I - h d J:

    F0 = f(t0, y0)
    k1 = W^-1 (F0 + h d T)
    F1 = f(t0 + h/2, y0 + h k1 / 2)
    k2 = W^-1 (F1 - k1) + k1
    y1 = y0 + h k2                                   (second order, L-stable)
    F2 = f(t0 + h, y1)
    k3 = W^-1 (F2 - e32 (k2 - F1) - 2 (k1 - F0) + h d T)
    error = h (k1 - 2 k2 + k3) / 6                   (difference with the third-order result)

One LU factorisation of W per step (`_small_lu`: unrolled, partial pivoting), three solves,
three evaluations of f (F2 is reused as the next step's F0, FSAL). Dense output: the cubic
Hermite interpolant through (y0, h F0) and (y1, h F2).
"""

import math
from collections.abc import Callable
from typing import ClassVar

import diffrax
import jax
import jax.numpy as jnp
from jax.flatten_util import ravel_pytree

from ._small_lu import lu_factor, lu_solve

_D = 1.0 / (2.0 + math.sqrt(2.0))
_E32 = 6.0 + math.sqrt(2.0)


class Ros23(diffrax.AbstractAdaptiveSolver):
    """Rosenbrock 2(3) (ode23s): linearly implicit, L-stable, order 2 with a third-order
    error estimate, for stiff ODEs at modest tolerances. The Jacobian comes from JAX, so no
    nonlinear iteration is ever needed. ODEs only (one `ODETerm`)."""

    term_structure: ClassVar = diffrax.AbstractTerm
    interpolation_cls: ClassVar[Callable[..., diffrax.AbstractLocalInterpolation]] = (
        diffrax.ThirdOrderHermitePolynomialInterpolation
    )

    def order(self, terms):
        return 2

    def init(self, terms, t0, t1, y0, args):
        return terms.vf(t0, y0, args)

    def step(self, terms, t0, t1, y0, args, solver_state, made_jump):
        h = t1 - t0
        flat_y0, unravel = ravel_pytree(y0)

        def f(t, flat_y):
            return ravel_pytree(terms.vf(t, unravel(flat_y), args))[0]

        f0 = jnp.where(made_jump, f(t0, flat_y0), ravel_pytree(solver_state)[0])
        jacobian = jax.jacfwd(f, argnums=1)(t0, flat_y0)
        _, time_derivative = jax.jvp(lambda t: f(t, flat_y0), (t0,), (jnp.ones_like(t0),))
        identity = jnp.eye(flat_y0.size, dtype=flat_y0.dtype)
        factors = lu_factor(identity - (h * _D) * jacobian)
        solve = lambda rhs: lu_solve(factors, rhs)  # noqa: E731

        k1 = solve(f0 + h * _D * time_derivative)
        f1 = f(t0 + 0.5 * h, flat_y0 + 0.5 * h * k1)
        k2 = solve(f1 - k1) + k1
        flat_y1 = flat_y0 + h * k2
        f2 = f(t1, flat_y1)
        k3 = solve(f2 - _E32 * (k2 - f1) - 2.0 * (k1 - f0) + h * _D * time_derivative)
        error = (h / 6.0) * (k1 - 2.0 * k2 + k3)

        y1 = unravel(flat_y1)
        dense_info = dict(y0=y0, y1=y1, k0=unravel(h * f0), k1=unravel(h * f2))
        return y1, unravel(error), dense_info, unravel(f2), diffrax.RESULTS.successful

    def func(self, terms, t0, y0, args):
        return terms.vf(t0, y0, args)
