"""Rodas5P, the 8-stage L-stable Rosenbrock method of order 5(4) of Steinebach.

G. Steinebach, "Construction of Rosenbrock-Wanner method Rodas5P and numerical benchmarks
within the Julia Differential Equations package", BIT Numer. Math. 63, 27 (2023).

Coefficients: Julia OrdinaryDiffEq's `Rodas5PTableau`, repository SciML/OrdinaryDiffEq.jl, file
src/tableaus/rosenbrock_tableaus.jl (commit 9fa4f9f1e46d7b9cbca450f0619bad2b15af82d2); the step
is that of its `perform_step!` for Rodas5 (src/perform_step/rosenbrock_perform_step.jl) and the
dense output that of its Rodas5/Rodas5P interpolant. Same W-transformed, non-autonomous form as
Julia. With J = df/dy(t0, y0), T = df/dt(t0, y0) (both by JAX autodiff), M = I - h gamma J:

    k_i = h gamma M^-1 (f(t0 + c_i h, U_i) + h d_i T + sum_{j<i} (C_ij / h) k_j),  i = 1..8
    U_1 = y0,  U_i = y0 + sum_{j<i} a_ij k_j  (i = 2..6),  U_7 = U_6 + k_6,  U_8 = U_7 + k_7
    y1 = U_8 + k_8                                      (fifth order, L-stable)
    error = k_8                                         (difference with the embedded 4th order)

(Julia writes k_i = W^-1 (-rhs_i) with W = J - I / (h gamma): the same thing.) c_6 = c_7 = c_8 = 1
and d_6 = d_7 = d_8 = 0 (stiffly accurate: y1 is the last stage). The df/dt term is kept, so
non-autonomous ODEs keep the full order; for autonomous ones (the debris equations) T = 0.

One LU factorisation of W per step (`_small_lu`: unrolled, partial pivoting), eight solves,
seven evaluations of f plus one batch of forward-mode derivatives at (t0, y0) that yields
f(t0, y0) and df/dy together (so no first-same-as-last state is kept: a step after a jump
needs nothing special), and df/dt by one more JVP.

Dense output: Rodas5P's own "stiff-aware" fourth-order interpolant (degree 4 in theta; Julia's
`h21..h48` = H),

    y(t0 + theta h) = (1 - theta) y0 + theta (y1 + (1 - theta) (K1 + theta (K2 + theta K3))),
    K_r = sum_i H_ri k_i,

not a Hermite cubic.
"""

from collections.abc import Callable
from typing import ClassVar

import diffrax
import jax
import jax.numpy as jnp
import jax.tree_util as jtu
import numpy as np
from jax.flatten_util import ravel_pytree

from ._small_lu import lu_factor, lu_solve

_GAMMA = 0.21193756319429014

# a_ij (stages 2..6; the rows of stages 7 and 8 are those of U_6 + k_6 and U_7 + k_7).
_A = (
    (),
    (3.0,),
    (2.849394379747939, 0.45842242204463923),
    (-6.954028509809101, 2.489845061869568, -10.358996098473584),
    (2.8029986275628964, 0.5072464736228206, -0.3988312541770524, -0.04721187230404641),
    (
        -7.502846399306121,
        2.561846144803919,
        -11.627539656261098,
        -0.18268767659942256,
        0.030198172008377946,
    ),
)

# C_ij, stages 2..8.
_C = (
    (),
    (-14.155112264123755,),
    (-17.97296035885952, -2.859693295451294),
    (147.12150275711716, -1.41221402718213, 71.68940251302358),
    (165.43517024871676, -0.4592823456491126, 42.90938336958603, -5.961986721573306),
    (
        24.854864614690072,
        -3.0009227002832186,
        47.4931110020768,
        5.5814197821558125,
        -0.6610691825249471,
    ),
    (
        30.91273214028599,
        -3.1208243349937974,
        77.79954646070892,
        34.28646028294783,
        -19.097331116725623,
        -28.087943162872662,
    ),
    (
        37.80277123390563,
        -3.2571969029072276,
        112.26918849496327,
        66.9347231244047,
        -40.06618937091002,
        -54.66780262877968,
        -9.48861652309627,
    ),
)

_CT = (0.0, 0.6358126895828704, 0.4095798393397535, 0.9769306725060716, 0.4288403609558664)
_D = (
    0.21193756319429014,
    -0.42387512638858027,
    -0.3384627126235924,
    1.8046452872882734,
    2.325825639765069,
)

# Dense output, K_r = sum_i H[r, i] k_i (Julia's h2i, h3i, h4i).
_H = np.array(
    [
        [
            25.948786856663858,
            -2.5579724845846235,
            10.433815404888879,
            -2.3679251022685204,
            0.524948541321073,
            1.1241088310450404,
            0.4272876194431874,
            -0.17202221070155493,
        ],
        [
            -9.91568850695171,
            -0.9689944594115154,
            3.0438037242978453,
            -24.495224566215796,
            20.176138334709044,
            15.98066361424651,
            -6.789040303419874,
            -6.710236069923372,
        ],
        [
            11.419903575922262,
            2.8879645146136994,
            72.92137995996029,
            80.12511834622643,
            -52.072871366152654,
            -59.78993625266729,
            -0.15582684282751913,
            4.883087185713722,
        ],
    ]
)


class Rodas5PInterpolation(diffrax.AbstractLocalInterpolation):
    """Rodas5P's dense output on one step: y0 + sum_p coeff_p theta^p, degree 4 in theta."""

    t0: float
    t1: float
    coeffs: object  # PyTree of arrays of shape (5, *leaf), highest power first

    def __init__(self, *, t0, t1, y0, y1, k):
        def _calculate(_y0, _y1, _k):
            # (1-th) y0 + th y1 + th (1-th) (K1 + th K2 + th^2 K3), expanded in powers of th
            k1, k2, k3 = _k[0], _k[1], _k[2]
            return jnp.stack([-k3, k3 - k2, k2 - k1, _y1 - _y0 + k1, _y0])

        self.t0 = t0
        self.t1 = t1
        self.coeffs = jtu.tree_map(_calculate, y0, y1, k)

    def evaluate(self, t0, t1=None, left: bool = True):
        del left
        if t1 is not None:
            return jtu.tree_map(lambda a, b: a - b, self.evaluate(t1), self.evaluate(t0))
        span = self.t1 - self.t0  # a zero-length step evaluates to y0, as diffrax's own do
        theta = jnp.where(span == 0, 0.0, (t0 - self.t0) / jnp.where(span == 0, 1.0, span))

        def _eval(_coeffs):
            with jax.numpy_dtype_promotion("standard"):
                return jnp.polyval(_coeffs, theta)

        return jtu.tree_map(_eval, self.coeffs)


class Rodas5P(diffrax.AbstractAdaptiveSolver):
    """Rodas5P (Steinebach 2023): linearly implicit, L-stable and stiffly accurate, order 5 with
    an embedded fourth-order error estimate and a fourth-order dense output, for stiff ODEs at
    moderate to tight tolerances. The Jacobian comes from JAX, so no nonlinear iteration is
    ever needed. ODEs only (one `ODETerm`)."""

    term_structure: ClassVar = diffrax.AbstractTerm
    interpolation_cls: ClassVar[Callable[..., diffrax.AbstractLocalInterpolation]] = (
        Rodas5PInterpolation
    )

    def order(self, terms):
        return 5

    def init(self, terms, t0, t1, y0, args):
        return None

    def step(self, terms, t0, t1, y0, args, solver_state, made_jump):
        del solver_state, made_jump  # f(t0, y0) is recomputed with the Jacobian every step
        h = t1 - t0
        # Under vmap, an element that has reached its t1 keeps taking steps of h = 0 while the
        # others go on (and those steps are discarded). 1/h = inf there would make reverse-mode
        # cotangents inf * 0 = NaN, so 1/h is taken as 0: every k_i is 0 anyway (h gamma = 0).
        finished = h == 0
        inverse_h = jnp.where(finished, 0.0, 1.0 / jnp.where(finished, 1.0, h))
        flat_y0, unravel = ravel_pytree(y0)

        def f(t, flat_y):
            return ravel_pytree(terms.vf(t, unravel(flat_y), args))[0]

        # f and df/dy in one batch of forward-mode derivatives at (t0, y0), tangents e_j (the
        # primal f(t0, y0) is not batched, so it is computed once); df/dt by its own JVP, so
        # for an autonomous f (the debris equations) it is a symbolic zero and costs nothing.
        identity = jnp.eye(flat_y0.size, dtype=flat_y0.dtype)
        f0, columns = jax.vmap(
            lambda dy: jax.jvp(lambda y: f(t0, y), (flat_y0,), (dy,)), out_axes=(None, 0)
        )(identity)
        jacobian = columns.T
        _, time_derivative = jax.jvp(lambda t: f(t, flat_y0), (t0,), (jnp.ones_like(t0),))
        hg = h * _GAMMA
        factors = lu_factor(identity - hg * jacobian)

        def stage(f_value, i, ks):
            rhs = f_value
            if i < len(_D):
                rhs = rhs + (h * _D[i]) * time_derivative
            for c, k in zip(_C[i], ks, strict=True):
                rhs = rhs + (c * inverse_h) * k
            return hg * lu_solve(factors, rhs)

        ks = [stage(f0, 0, [])]
        for i in range(1, 6):  # stages 2..6
            u = flat_y0
            for a, k in zip(_A[i], ks, strict=True):
                u = u + a * k
            t = t1 if i == 5 else t0 + _CT[i] * h
            ks.append(stage(f(t, u), i, ks))
        for i in (6, 7):  # stages 7, 8: U_{i+1} = U_i + k_i
            u = u + ks[-1]
            ks.append(stage(f(t1, u), i, ks))
        flat_y1 = u + ks[-1]
        error = ks[-1]

        dense = jnp.tensordot(jnp.asarray(_H, flat_y0.dtype), jnp.stack(ks), axes=1)
        y1 = unravel(flat_y1)
        k_tree = jax.vmap(unravel)(dense)  # each leaf (3, *leaf shape)
        dense_info = dict(y0=y0, y1=y1, k=k_tree)
        return y1, unravel(error), dense_info, None, diffrax.RESULTS.successful

    def func(self, terms, t0, y0, args):
        return terms.vf(t0, y0, args)
