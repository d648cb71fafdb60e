"""The standard normal restricted to [a, b], accurate in both tails (docs/model.md section 7).

Probabilities are carried as logarithms of the side of the mean that keeps their precision:
log Phi(x) below the mean, log Q(x) = log Phi(-x) above it, from the scaled complementary
error function erfcx. An interval wholly on one side of the mean is mirrored onto the upper
side, where its mass is Q(lo) (1 - Q(hi) / Q(lo)) and its moments come from the excess
X - lo over the near bound (a continued fraction), so bounds 37 sigma from the mean keep full
precision; a narrow interval's moments come from quadrature. Every function is elementwise,
traceable and differentiable in a and b.
"""

import math

import jax
import jax.numpy as jnp
import numpy as np
from jax.scipy.special import erf, erfc, erfcx, ndtri

_SQRT2 = math.sqrt(2.0)
_MILLS_SCALE = math.sqrt(0.5 * math.pi)  # Phi(x) / phi(x) = _MILLS_SCALE erfcx(-x / sqrt 2)
_LOG_NORMAL_MIN = -700.0  # exp of a log-probability above this is a normal float64
_CF_START = 3.0  # continued fraction from here up (60 terms: 1e-17 relative at 3 sigma)
_CF_TERMS = 60
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(16)
_NARROW = 2.0  # log phi varies by less than this over a narrow interval (16 nodes: 1e-15)


@jax.custom_jvp
def log_ndtr(x):
    """log Phi(x), accurate to round-off for every x (jax's own is off by 4e-9 near -20)."""
    lower = jnp.log(0.5 * erfcx(-x / _SQRT2)) - 0.5 * x**2
    return jnp.where(x < 0, lower, jnp.log1p(-0.5 * erfc(x / _SQRT2)))


@log_ndtr.defjvp
def _log_ndtr_jvp(primals, tangents):
    (x,), (dx,) = primals, tangents
    hazard = 1.0 / (_MILLS_SCALE * erfcx(-x / _SQRT2))  # phi(x) / Phi(x)
    return log_ndtr(x), dx * jnp.where(x == -jnp.inf, 0.0, hazard)


@jax.custom_jvp
def log_ndtri(log_p):
    """x with log Phi(x) = log_p, for log_p <= log(1/2) (x <= 0), also where Phi(x) underflows:
    ndtri, or the asymptotic x^2 = -2 log_p - log(-4 pi log_p) below log_p = -700, then
    three Newton steps on log Phi."""
    near = log_p > _LOG_NORMAL_MIN
    x_near = ndtri(jnp.exp(jnp.where(near, log_p, -1.0)))
    far = -2.0 * jnp.where(near, _LOG_NORMAL_MIN, log_p)
    x = jnp.where(near, x_near, -jnp.sqrt(far - jnp.log(2.0 * math.pi * far)))
    for _ in range(3):
        x = x - (log_ndtr(x) - log_p) * _MILLS_SCALE * erfcx(-x / _SQRT2)
    return x


@log_ndtri.defjvp
def _log_ndtri_jvp(primals, tangents):
    (log_p,), (dlog_p,) = primals, tangents
    x = log_ndtri(log_p)
    return x, dlog_p * _MILLS_SCALE * erfcx(-x / _SQRT2)


def _mirrored(a, b):
    """(flip, lo, hi, one_sided): [lo, hi] = [-b, -a] where b <= 0 (flip), else [a, b];
    one_sided where the interval then lies wholly at or above the mean (lo >= 0)."""
    flip = b <= 0
    lo, hi = jnp.where(flip, -b, a), jnp.where(flip, -a, b)
    return flip, lo, hi, lo >= 0


def _upper_tail_ratio(lo, hi):
    """(log Q(hi) / Q(lo), hi or a finite stand-in for hi = inf): the ratio is -inf there."""
    finite = jnp.isfinite(hi)
    hi_finite = jnp.where(finite, hi, lo + 1.0)
    log_ratio = log_ndtr(-hi_finite) - log_ndtr(-lo)
    return jnp.where(finite, log_ratio, -jnp.inf), hi_finite


def log_mass(a, b):
    """log(Phi(b) - Phi(a)), a < b (either may be infinite)."""
    _, lo, hi, one_sided = _mirrored(a, b)
    lo_t = jnp.where(one_sided, lo, 0.0)
    log_ratio, _ = _upper_tail_ratio(lo_t, hi)
    tail = log_ndtr(-lo_t) + jnp.log(-jnp.expm1(log_ratio))
    lo_s, hi_s = jnp.where(one_sided, -1.0, lo), jnp.where(one_sided, 1.0, hi)
    straddle = jnp.log(0.5 * (erf(hi_s / _SQRT2) - erf(lo_s / _SQRT2)))
    return jnp.where(one_sided, tail, straddle)


def quantile(a, b, u):
    """The u-quantile (0 < u < 1) of the standard normal restricted to [a, b].

    From log Phi(x) = log(Phi(a) + u Z) or log Q(x) = log(Q(b) + (1 - u) Z), whichever is the
    smaller, so that the inverse runs on the side of the mean where it keeps its precision."""
    log_z = log_mass(a, b)
    log_below = jnp.logaddexp(log_ndtr(a), jnp.log(u) + log_z)
    log_above = jnp.logaddexp(log_ndtr(-b), jnp.log1p(-u) + log_z)
    x = log_ndtri(jnp.minimum(log_below, log_above))
    return jnp.clip(jnp.where(log_below < log_above, x, -x), a, b)


def _excess_moments(a):
    """(E[X - a], E[(X - a)^2]) of X ~ N(0, 1) given X > a, for a >= 0.

    With lambda = phi(a) / Q(a) = a + t_1 and the continued fraction t_k = k / (a + t_{k+1}):
    E[X - a] = t_1 and E[(X - a)^2] = 1 - a t_1 = t_1 t_2, free of cancellation; below
    a = 3 (where it converges slowly) from lambda itself."""
    a_cf = jnp.maximum(a, _CF_START)

    def term(i, t):  # (t_{k+1}, t_{k+2}) -> (t_k, t_{k+1}), k = _CF_TERMS - i
        return (_CF_TERMS - i) / (a_cf + t[0]), t[0]

    t1, t2 = jax.lax.fori_loop(0, _CF_TERMS, term, (jnp.zeros_like(a_cf), jnp.zeros_like(a_cf)))
    a_near = jnp.minimum(a, _CF_START)
    m1 = math.sqrt(2.0 / math.pi) / erfcx(a_near / _SQRT2) - a_near
    cf = a >= _CF_START
    return jnp.where(cf, t1, m1), jnp.where(cf, t1 * t2, 1.0 - a_near * m1)


def _one_sided_moments(lo, hi):
    """(mean, variance) on [lo, hi], 0 <= lo < hi: the law on [lo, inf) less its part on
    [hi, inf) (weight rho = Q(hi) / Q(lo)), in the excess s = X - lo."""
    log_ratio, hi_finite = _upper_tail_ratio(lo, hi)
    rho, keep = jnp.exp(log_ratio), -jnp.expm1(log_ratio)
    m1_lo, m2_lo = _excess_moments(lo)
    m1_hi, m2_hi = _excess_moments(hi_finite)
    w = hi_finite - lo
    s1 = (m1_lo - rho * (m1_hi + w)) / keep
    s2 = (m2_lo - rho * (m2_hi + 2.0 * w * m1_hi + w**2)) / keep
    return lo + s1, s2 - s1**2


def _straddle_moments(lo, hi):
    """(mean, variance) on [lo, hi], lo < 0 < hi, by the textbook formulas: on an interval
    across the mean that is not narrow, Z is not small and nothing cancels."""
    z = 0.5 * (erf(hi / _SQRT2) - erf(lo / _SQRT2))

    def pdf_terms(x):  # (phi(x), x phi(x)), 0 at x = +-inf
        finite = jnp.isfinite(x)
        x_finite = jnp.where(finite, x, 0.0)
        pdf = jnp.exp(-0.5 * x_finite**2) / math.sqrt(2.0 * math.pi)
        return jnp.where(finite, pdf, 0.0), jnp.where(finite, x_finite * pdf, 0.0)

    (p_lo, xp_lo), (p_hi, xp_hi) = pdf_terms(lo), pdf_terms(hi)
    shift = (p_lo - p_hi) / z
    return shift, 1.0 + (xp_lo - xp_hi) / z - shift**2


def _narrow_moments(mid, half):
    """(mean, variance) on [mid - half, mid + half] by Gauss-Legendre in x = mid + half t,
    weight exp(-mid half t - half^2 t^2 / 2), both moments about their own centre."""
    t = jnp.asarray(_GL_NODES)
    weight = _GL_WEIGHTS * jnp.exp(-mid * half * t - 0.5 * half**2 * t**2)
    t_mean = jnp.sum(weight * t) / jnp.sum(weight)
    t_var = jnp.sum(weight * (t - t_mean) ** 2) / jnp.sum(weight)
    return mid + half * t_mean, half**2 * t_var


def moments(a, b):
    """(mean, variance) of the standard normal restricted to [a, b], a < b.

    A narrow interval (log phi varying by less than `_NARROW` over it, where the closed forms
    below cancel) by quadrature; else one side of the mean from the excess over its near
    bound, across the mean by the textbook formulas."""
    flip, lo, hi, one_sided = _mirrored(a, b)
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    narrow = jnp.isfinite(half) & (jnp.abs(mid) * half + 0.5 * half**2 < _NARROW)
    mean_0, var_0 = _narrow_moments(jnp.where(narrow, mid, 0.0), jnp.where(narrow, half, 1.0))
    one_sided = one_sided & ~narrow
    mean_1, var_1 = _one_sided_moments(jnp.where(one_sided, lo, 0.0), jnp.where(one_sided, hi, 1.0))
    straddle = ~(narrow | one_sided)
    mean_2, var_2 = _straddle_moments(jnp.where(straddle, lo, -1.0), jnp.where(straddle, hi, 1.0))
    mean = jnp.where(narrow, mean_0, jnp.where(one_sided, mean_1, mean_2))
    var = jnp.where(narrow, var_0, jnp.where(one_sided, var_1, var_2))
    return jnp.where(flip, -mean, mean), var
