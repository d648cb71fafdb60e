"""Cancellation-free, branch-safe kernels of the Euler-Cauchy closed forms.

With L = ln(tau), z = s L and x = D L^2 (D = disc/4, the squared half-distance of the roots
nu+/- = s +/- sqrt(D)), every closed form is built from the ENTIRE functions

    Ch(x) = cosh(sqrt x) = cos(sqrt(-x)),    Shc(x) = sinh(sqrt x)/sqrt x = sin(sqrt(-x))/sqrt(-x)

multiplied by exp(z): exp(z) Ch(x) = (tau^nu+ + tau^nu-)/2 and L exp(z) Shc(x) = (tau^nu+ - tau^nu-)
/(nu+ - nu-). The real (x > 0), complex (x < 0) and double-root (x ~ 0) cases are chosen with
`jnp.where`; every branch is evaluated on inputs replaced by harmless ones where it is not selected,
so that no branch yields NaN values or NaN gradients (the "double-where" rule).
"""

import math

import jax.numpy as jnp

X_SERIES = 0.1
"""|x| at or below which Ch, Shc and Ch1 use their Taylor series (8 terms: error < 1e-21)."""
PI_SERIES = 1.0
"""|z^2 - x| = |p| L^2 (p = nu+ nu-) below which, with |x| <= X_SERIES, the integral of alpha
uses its Taylor series in ln(tau) (both |nu| L < 1.4 there: 40 terms, error < 1e-30)."""
_N_SERIES = 8
_N_TAYLOR = 40


def _pick(mask, value, safe):
    """`value` where `mask`, else the harmless `safe` (feeds a branch that is not selected)."""
    return jnp.where(mask, value, safe)


def _series(x, offset: int):
    """sum_k x^k / (2k + offset)! for |x| <= X_SERIES (Horner, _N_SERIES terms)."""
    total = jnp.zeros_like(x)
    for k in reversed(range(_N_SERIES)):
        total = total * x + 1.0 / float(math.factorial(2 * k + offset))
    return total


def phi1(z):
    """phi1(z) = (exp(z) - 1)/z, with phi1(0) = 1 (series for |z| < 1e-3)."""
    small = jnp.abs(z) < 1e-3
    zs = _pick(small, 1.0, z)
    zt = _pick(small, z, 0.0)
    series = 1.0 + zt * (1 / 2 + zt * (1 / 6 + zt * (1 / 24 + zt * (1 / 120 + zt / 720))))
    return jnp.where(small, series, jnp.expm1(zs) / zs)


def exp_ch_shc(z, x):
    """(exp(z) Ch(x), exp(z) Shc(x)) for any real z and x, branch-safe.

    x > X_SERIES: (e^(z+r) +/- e^(z-r)) / (2, 2r) with r = sqrt(x) (no overflow of cosh times an
    underflowing exp); x < -X_SERIES: e^z (cos w, sin(w)/w), w = sqrt(-x); else the series.
    """
    real = x > X_SERIES
    cplx = x < -X_SERIES
    mid = ~(real | cplx)
    # real roots
    r = jnp.sqrt(_pick(real, x, 1.0))
    zr = _pick(real, z, 0.0)
    ep, em = jnp.exp(zr + r), jnp.exp(zr - r)
    ch_r, sh_r = 0.5 * (ep + em), 0.5 * (ep - em) / r
    # complex roots
    w = jnp.sqrt(_pick(cplx, -x, 1.0))
    ez = jnp.exp(_pick(cplx, z, 0.0))
    ch_c, sh_c = ez * jnp.cos(w), ez * jnp.sin(w) / w
    # near the double root
    xm = _pick(mid, x, 0.0)
    em_ = jnp.exp(_pick(mid, z, 0.0))
    ch_m, sh_m = em_ * _series(xm, 0), em_ * _series(xm, 1)
    ch = jnp.where(real, ch_r, jnp.where(cplx, ch_c, ch_m))
    sh = jnp.where(real, sh_r, jnp.where(cplx, sh_c, sh_m))
    return ch, sh


def integral(a, b, s, D, L):
    """J = integral_0^L f(l) dl of f(l) = exp(s l) [a Ch(D l^2) + b l Shc(D l^2)], branch-safe.

    f is alpha(tau = e^l) when a = alpha0 and b = T alpha'0 - s alpha0, so beta J = gamma - gamma0.
    With z = s L, x = D L^2 and pi = z^2 - x = p L^2 (p = nu+ nu- = s^2 - D):

    - x > X_SERIES (real, separated roots): J = L [a (phi1(z+) + phi1(z-))/2
      + b L (phi1(z+) - phi1(z-))/(2 sqrt x)], z+/- = z +/- sqrt x; phi1 makes nu = 0 safe;
    - x < -X_SERIES, or |pi| >= PI_SERIES (then p != 0): from f'' - 2s f' + p f = 0,
      J = (L/pi) [(z a - b L)(e^z Ch(x) - 1) + (z b L - x a) e^z Shc(x)],
      with e^z Ch - 1 = expm1(z) Ch + (Ch - 1) evaluated without cancellation;
    - otherwise (all |nu| L small, e.g. the double root nu = 0): the Taylor series
      J = L sum_m u_m / (m+1)!, u_0 = a, u_1 = z a + b L, u_{m+2} = 2 z u_{m+1} - pi u_m.
    """
    z, x = s * L, D * L * L
    pi = z * z - x
    root = x > X_SERIES
    taylor = (~root) & (x >= -X_SERIES) & (jnp.abs(pi) < PI_SERIES)
    pform = ~(root | taylor)
    # real separated roots
    sq = jnp.sqrt(_pick(root, x, 1.0))
    zr = _pick(root, z, 0.0)
    Lr = _pick(root, L, 0.0)
    f_p, f_m = phi1(zr + sq), phi1(zr - sq)
    j_root = Lr * (a * 0.5 * (f_p + f_m) + b * Lr * 0.5 * (f_p - f_m) / sq)
    # p formula (complex roots, or near-double roots with p L^2 not small)
    zp = _pick(pform, z, 0.0)
    xp = _pick(pform, x, -1.0)
    Lp = _pick(pform, L, 0.0)
    pip = zp * zp - xp
    cplx = xp < -X_SERIES
    w = jnp.sqrt(_pick(cplx, -xp, 1.0))
    xs = _pick(cplx, 0.0, xp)
    ch_m1 = jnp.where(
        cplx,
        jnp.expm1(zp) * jnp.cos(w) - 2.0 * jnp.sin(0.5 * w) ** 2,
        jnp.expm1(zp) * _series(xs, 0) + xs * _series(xs, 2),
    )
    _, e_shc = exp_ch_shc(zp, xp)
    j_p = (Lp / pip) * ((zp * a - b * Lp) * ch_m1 + (zp * b * Lp - xp * a) * e_shc)
    # Taylor series in L
    zt = _pick(taylor, z, 0.0)
    pit = _pick(taylor, pi, 0.0)
    Lt = _pick(taylor, L, 0.0)
    u0, u1 = a + 0.0 * zt, zt * a + b * Lt
    total = u0 + u1 / 2.0
    for m in range(2, _N_TAYLOR):
        u0, u1 = u1, 2.0 * zt * u1 - pit * u0
        total = total + u1 / float(math.factorial(m + 1))
    j_t = Lt * total
    return jnp.where(root, j_root, jnp.where(pform, j_p, j_t))
