"""alpha(t), alpha'(t), V(t), gamma(t) of the small-angle solution, in closed form."""

from typing import NamedTuple

import jax.numpy as jnp
from jaxtyping import Array, ArrayLike

from ._kernels import exp_ch_shc, integral
from ._parameters import SmallAngleParameters


class SmallAngleSolution(NamedTuple):
    """Closed-form state at the times t: angle of attack `alpha` [rad], its rate `alpha_dot`
    [rad/s], speed `V` [m/s] and flight-path angle `gamma` [rad] (of the perturbation velocity,
    free-fall-coordinate model); the pitch angle is theta = alpha + gamma."""

    alpha: Array
    alpha_dot: Array
    V: Array
    gamma: Array


def small_angle_solution(params: SmallAngleParameters, t: ArrayLike) -> SmallAngleSolution:
    """The small-angle closed forms at times `t` >= 0 [s] (any shape; jit/vmap/grad-safe).

    tau = 1 + t/T, L = ln tau, V = V0/tau. alpha obeys the Euler-Cauchy equation
    tau^2 alpha_tautau + beta tau alpha_tau - (beta + mu) alpha = 0 with alpha(1) = alpha0,
    alpha_tau(1) = T alpha'0. With D = disc/4 and b = T alpha'0 - s alpha0, in all three cases

        alpha = tau^s [alpha0 Ch(D L^2) + b L Shc(D L^2)],
        Ch(x) = cosh(sqrt x),  Shc(x) = sinh(sqrt x)/sqrt x   (entire in x), i.e.

    - disc > 0: alpha = A+ tau^nu+ + A- tau^nu-, A+ = (T alpha'0 - nu- alpha0)/(nu+ - nu-),
      A- = alpha0 - A+;
    - disc < 0: alpha = tau^s [alpha0 cos(W L) + (b/W) sin(W L)], W = sqrt(-disc)/2;
    - disc = 0: alpha = tau^s [alpha0 + b L].

    alpha' = d alpha/dt = alpha_L/(T tau), alpha_L = (s alpha0 + b) tau^s Ch + (s b + D alpha0)
    tau^s L Shc. gamma = gamma0 + beta integral_1^tau alpha(u)/u du = gamma0 + beta J(L), with
    J = integral_0^L alpha(e^l) dl: in the real case J = A+ (tau^nu+ - 1)/nu+ + A- (tau^nu- - 1)/nu-
    (a root nu = 0 gives the limit A ln tau); otherwise J = [(s alpha0 - b)(tau^s Ch - 1)
    + (s b - D alpha0) tau^s L Shc]/p, p = nu+ nu- = -(beta + mu); at the double root nu = 0 the
    Taylor series in L. See `debrisjax.analytic._kernels` for the branch-safe evaluation.
    """
    t = jnp.asarray(t, float)
    P = params
    T, s, D = P.T, P.s, 0.25 * P.disc
    tau = 1.0 + t / T
    L = jnp.log(tau)
    a = P.alpha0
    b = T * P.alpha_dot0 - s * a
    e_ch, e_shc = exp_ch_shc(s * L, D * L * L)
    e_sh = L * e_shc
    alpha = a * e_ch + b * e_sh
    alpha_L = (s * a + b) * e_ch + (s * b + D * a) * e_sh
    gamma = P.gamma0 + P.beta * integral(a, b, s, D, L)
    return SmallAngleSolution(alpha, alpha_L / (T * tau), P.V0 / tau, gamma)
