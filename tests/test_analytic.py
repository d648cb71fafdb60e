"""The small-angle closed forms (debrisjax.analytic, docs/model.md section 3c): the Euler-Cauchy
ODE, an independent Dopri8 integration of (A)-(C), the regime and period, gradients and the CLI."""

import diffrax
import jax
import jax.numpy as jnp
import numpy as np
import pytest

from debrisjax import Body, ConstantDensity, FullCircleAero, InitialConditions, LinearAero
from debrisjax.analytic import (
    DIVERGENCE,
    MONOTONIC_DECAY,
    OSCILLATION,
    SmallAngleParameters,
    classify,
    limits,
    local_period,
    oscillation_frequency,
    regime_label,
    roots,
    small_angle_solution,
)

# Powers of two: k = 2^-12 1/m, qa = 2^-10 1/m^2, beta = 3, T = 32 s, mu = 2^16 CM_alpha, so that
# disc = 16 + 4 mu is exact and CM_alpha = -2^-14 gives disc = 0 exactly.
RHO = 0.5
INITIAL = InitialConditions(
    altitude=1e4, speed=256.0, flight_path_angle=0.3, angle_of_attack=0.1, pitch_rate=0.05
)
CASES = {
    "oscillation": -(2.0**-8),  # mu = -256, W = 15.87
    "monotonic": -3.5 * 2.0**-16,  # mu = -3.5, roots -1 +/- 0.707
    "double": -(2.0**-14),  # mu = -4, disc = 0, double root -1
    "divergence": 2.0**-14,  # mu = 4, root +1.83
}
TMAX = {"oscillation": 320.0, "monotonic": 640.0, "double": 640.0, "divergence": 160.0}


def body(CM_alpha, CD0=0.5, CL_alpha=1.5):
    aero = LinearAero(CD0=CD0, CL_alpha=CL_alpha, CM_alpha=CM_alpha)
    return Body(64.0, 2.0, 0.2, aero, reference_area=0.0625, inertia=32.0)


_SOLVE = jax.jit(small_angle_solution)


def _alpha_of_tau(P, tau):
    return small_angle_solution(P, P.T * (tau - 1.0)).alpha


_D1 = jax.grad(_alpha_of_tau, argnums=1)
_D2 = jax.grad(_D1, argnums=1)
_ALPHA_DERIVATIVES = jax.jit(
    jax.vmap(lambda P, tau: (_alpha_of_tau(P, tau), _D1(P, tau), _D2(P, tau)), in_axes=(None, 0))
)


def params(case_or_CMa, **kw) -> SmallAngleParameters:
    CMa = CASES[case_or_CMa] if isinstance(case_or_CMa, str) else case_or_CMa
    return SmallAngleParameters.from_body(body(CMa, **kw), INITIAL, ConstantDensity(RHO))


def test_parameters_and_double_root_exact():
    P = params("double")
    assert float(P.k) == 2.0**-12 and float(P.qa) == 2.0**-10
    assert float(P.T) == 32.0 and float(P.beta) == 3.0 and float(P.mu) == -4.0
    assert float(P.disc) == 0.0
    assert float(P.alpha_dot0) == pytest.approx(0.05 - 2.0**-12 * 256 * 1.5 * 0.1, rel=1e-15)
    # a number and a FullCircleAero give the same small-angle parameters
    fc = FullCircleAero(CD0=0.5, CL_alpha=1.5, CW=3.0, CM_alpha=CASES["double"])
    Q = SmallAngleParameters.from_body(
        Body(64.0, 2.0, 0.2, fc, reference_area=0.0625, inertia=32.0), INITIAL, RHO
    )
    assert float(Q.disc) == 0.0 and float(Q.k) == float(P.k)


def test_from_body_errors():
    from debrisjax import USSA76

    with pytest.raises(TypeError, match="constant density"):
        SmallAngleParameters.from_body(body(-1e-3), INITIAL, USSA76())
    damped = Body(64.0, 2.0, 0.2, LinearAero(0.5, 1.5, -1e-3, CMq=-5.0))
    with pytest.raises(ValueError, match="CMq"):
        SmallAngleParameters.from_body(damped, INITIAL, RHO)
    assert SmallAngleParameters.from_body(damped, INITIAL, RHO, ignore_damping=True).k > 0


# ---------------------------------------------------------------- (a) the Euler-Cauchy ODE
@pytest.mark.parametrize("case", [*CASES, "zero_root", "double_zero_root"])
def test_closed_form_satisfies_ode(case):
    if case == "zero_root":  # beta + mu = 0: a root nu = 0 (alpha -> constant)
        P = params(-3.0 * 2.0**-16)
    elif case == "double_zero_root":  # beta = 1, mu = -1: double root nu = 0
        P = params(-(2.0**-16), CL_alpha=0.5)
        assert float(P.disc) == 0.0 and float(P.p) == 0.0
    else:
        P = params(case)
    T, beta, mu = P.T, P.beta, P.mu

    taus = jnp.concatenate([jnp.array([1.0, 1.0 + 1e-7, 1.001]), jnp.linspace(1.01, 21.0, 80)])
    a, a1, a2 = _ALPHA_DERIVATIVES(P, taus)
    terms = jnp.stack([taus**2 * a2, beta * taus * a1, (beta + mu) * a])
    residual = terms[0] + terms[1] - terms[2]
    scale = jnp.max(jnp.abs(terms), axis=0)
    worst = float(jnp.max(jnp.abs(residual) / scale))
    print(case, "max relative ODE residual", worst)
    assert worst <= 1e-10, case
    sol = _SOLVE(P, 0.0)
    assert float(sol.alpha) == pytest.approx(0.1, rel=1e-15)
    assert float(sol.alpha_dot) == pytest.approx(float(P.alpha_dot0), rel=1e-14)
    assert float(sol.V) == 256.0 and float(sol.gamma) == pytest.approx(0.3, rel=1e-15)
    assert float(_D1(P, 1.0)) == pytest.approx(float(T * P.alpha_dot0), rel=1e-13)


# ---------------------------------------------------------------- (b) independent integration
@jax.jit
def _integrate(k, qa, CD0, CLa, CMa, V0, gamma0, alpha0, omega0, ts):
    """(A)-(C) with the linear laws, state (V, gamma, theta, theta'), Dopri8 rtol=atol=1e-12."""

    def rhs(t, y, args):
        V, gamma, theta, dtheta = y
        alpha = theta - gamma
        return jnp.stack([-k * V**2 * CD0, k * V * CLa * alpha, dtheta, qa * V**2 * CMa * alpha])

    y0 = jnp.stack([V0, gamma0, gamma0 + alpha0, omega0])
    sol = diffrax.diffeqsolve(
        diffrax.ODETerm(rhs),
        diffrax.Dopri8(),
        0.0,
        ts[-1],
        None,
        y0,
        stepsize_controller=diffrax.PIDController(rtol=1e-12, atol=1e-12, dtmin=None),
        saveat=diffrax.SaveAt(ts=ts),
        max_steps=200_000,
    )
    V, gamma, theta, dtheta = sol.ys.T
    alpha = theta - gamma
    return V, gamma, alpha, dtheta - k * V * CLa * alpha


def numerical(P, ts):
    return _integrate(
        P.k,
        P.qa,
        P.CD0,
        P.CL_alpha,
        P.CM_alpha,
        P.V0,
        P.gamma0,
        P.alpha0,
        P.omega0,
        jnp.asarray(ts),
    )


def _rel(x, ref):
    return float(jnp.max(jnp.abs(x - ref)) / jnp.max(jnp.abs(ref)))


@pytest.mark.parametrize("case", list(CASES))
def test_against_numerical_integration(case):
    P = params(case)
    ts = jnp.linspace(0.0, TMAX[case], 4001)
    V, gamma, alpha, alpha_dot = numerical(P, ts)
    sol = _SOLVE(P, ts)
    errors = {
        "V": _rel(sol.V, V),
        "alpha": _rel(sol.alpha, alpha),
        "alpha_dot": _rel(sol.alpha_dot, alpha_dot),
        "gamma": _rel(sol.gamma, gamma),
    }
    print(case, errors)
    assert all(e < 1e-8 for e in errors.values()), errors
    lim = limits(P)
    assert bool(lim.converges) == (case != "divergence")
    if bool(lim.converges):  # slow tau^-0.29 decay: compare very far out (ln tau = 69)
        far = _SOLVE(P, 1e30 * P.T)
        assert abs(float(far.gamma - lim.gamma_inf)) < 1e-3 * abs(float(lim.gamma_inf))
        assert abs(float(far.alpha)) < 1e-3
    else:
        assert float(lim.gamma_inf) == np.inf


# ---------------------------------------------------------------- (c) regime and period
def test_classification():
    expected = {
        "oscillation": OSCILLATION,
        "monotonic": MONOTONIC_DECAY,
        "double": MONOTONIC_DECAY,
        "divergence": DIVERGENCE,
    }
    for case, code in expected.items():
        assert int(classify(params(case))) == code, case
    assert regime_label(OSCILLATION) == "oscillation"
    assert regime_label(DIVERGENCE) == "divergence/rotation"
    assert regime_label(MONOTONIC_DECAY) == "monotonic decay"
    # both roots positive (beta < 1, beta + mu < 0, disc > 0) is divergence too
    P = params(-0.55 * 2.0**-16, CL_alpha=0.25)  # beta = 0.5, mu = -0.55
    assert float(P.disc) > 0 and float(P.p) > 0 and float(P.s) > 0
    assert int(classify(P)) == DIVERGENCE
    r = roots(params("monotonic"))
    assert float(r.plus) == pytest.approx(-1 + 0.5**0.5) and float(r.imag) == 0.0
    r = roots(params("oscillation"))
    assert float(r.plus) == -1.0 and float(r.imag) == pytest.approx(1008**0.5 / 2)
    # vmapped classification over CM_alpha
    codes = jax.vmap(lambda c: classify(params(c)))(jnp.array(list(CASES.values())))
    assert codes.tolist() == [0, 2, 2, 1]


def test_period_from_zero_crossings():
    P = params(-0.61)  # mu = -39977, W = 99.97: many crossings
    W = float(oscillation_frequency(P))
    T = float(P.T)
    ts = np.linspace(0.0, 2.0 * T, 20001)
    _, _, alpha, alpha_dot = (np.asarray(x) for x in numerical(P, ts))
    i = np.nonzero(np.sign(alpha[1:]) != np.sign(alpha[:-1]))[0]
    # cubic Hermite interpolation between the samples, then Newton
    t0, h = ts[i], ts[i + 1] - ts[i]
    y0, y1, d0, d1 = alpha[i], alpha[i + 1], alpha_dot[i] * h, alpha_dot[i + 1] * h
    u = -y0 / (y1 - y0)
    for _ in range(8):
        h00, h10 = 2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u
        h01, h11 = -2 * u**3 + 3 * u**2, u**3 - u**2
        f = h00 * y0 + h10 * d0 + h01 * y1 + h11 * d1
        df = (6 * u**2 - 6 * u) * (y0 - y1) + (3 * u**2 - 4 * u + 1) * d0 + (3 * u**2 - 2 * u) * d1
        u = u - f / df
    crossings = t0 + u * h
    assert len(crossings) > 50
    spacing = np.diff(crossings)
    midpoint = 0.5 * (crossings[1:] + crossings[:-1])
    half_period = 0.5 * np.asarray(local_period(P, midpoint))
    assert np.allclose(half_period, np.pi * T * (1 + midpoint / T) / W, rtol=1e-14)
    err = np.max(np.abs(spacing / half_period - 1.0))
    print("period: max relative error of zero-crossing spacing", err)
    assert err < 1e-4
    assert float(local_period(params("monotonic"), 1.0)) == np.inf


# ---------------------------------------------------------------- (d) gradients
def _loss(CD0, CM_alpha, CL_alpha):
    P = SmallAngleParameters.from_body(body(CM_alpha, CD0=CD0, CL_alpha=CL_alpha), INITIAL, RHO)
    sol = small_angle_solution(P, jnp.array([0.0, 1e-3, 1.0, 10.0, 100.0, 1000.0]))
    r = roots(P)
    return jnp.sum(sol.alpha + sol.alpha_dot + sol.V + sol.gamma) + r.plus + r.minus + r.imag


def _limit(CD0, CM_alpha, CL_alpha):
    P = SmallAngleParameters.from_body(body(CM_alpha, CD0=CD0, CL_alpha=CL_alpha), INITIAL, RHO)
    lim = limits(P)
    return jnp.where(lim.converges, lim.gamma_inf, 0.0)


def _solution_sum(CD0, CM_alpha, CL_alpha):
    P = SmallAngleParameters.from_body(body(CM_alpha, CD0=CD0, CL_alpha=CL_alpha), INITIAL, RHO)
    sol = small_angle_solution(P, jnp.array([0.0, 5.0, 50.0, 500.0]))
    return jnp.sum(sol.alpha + sol.gamma + sol.alpha_dot)


_LOSS = jax.jit(_loss)
_GRAD = jax.jit(jax.grad(_loss, argnums=(0, 1)))
_LIMIT_GRAD = jax.jit(jax.grad(_limit, argnums=(0, 1)))
_VGRAD = jax.jit(jax.vmap(jax.grad(_solution_sum, argnums=(0, 1)), in_axes=(None, 0, None)))


@pytest.mark.parametrize("case", [*CASES, "zero_root", "double_zero_root"])
def test_gradients_finite(case):
    CMa, CLa = CASES.get(case, -3.0 * 2.0**-16), 1.5
    if case == "double_zero_root":
        CMa, CLa = -(2.0**-16), 0.5
    g = _GRAD(0.5, CMa, CLa)
    assert all(bool(jnp.isfinite(x)) for x in g), (case, g)
    assert all(bool(jnp.isfinite(x)) for x in _LIMIT_GRAD(0.5, CMa, CLa)), case
    # the gradients match central differences: the closed forms are smooth through disc = 0
    # and nu = 0 (the roots alone are not differentiable at disc = 0: skipped there)
    if case not in ("double", "double_zero_root"):
        for i, (x0, h) in enumerate([(0.5, 1e-6), (CMa, 1e-6 * abs(CMa))]):
            args = [0.5, CMa, CLa]
            args[i] = x0 + h
            up = _LOSS(*args)
            args[i] = x0 - h
            fd = (up - _LOSS(*args)) / (2 * h)
            assert float(g[i]) == pytest.approx(float(fd), rel=1e-5, abs=1e-6), (case, i)
    # solution gradients on both sides of, and exactly at, disc = 0 (and nu = 0)
    cms = CMa * jnp.array([1 - 1e-9, 1.0, 1 + 1e-9])
    g_cd0, g_cma = _VGRAD(0.5, cms, CLa)
    assert bool(jnp.all(jnp.isfinite(g_cd0)) & jnp.all(jnp.isfinite(g_cma)))
    assert float(jnp.max(jnp.abs(g_cma - g_cma[1]))) <= 1e-5 * float(jnp.max(jnp.abs(g_cma)))


def test_solution_is_continuous_across_disc_zero():
    ts = jnp.linspace(0.0, 640.0, 201)
    ref = _SOLVE(params("double"), ts)
    for eps in (1e-12, 1e-9, 1e-6):
        for sign in (1, -1):
            sol = _SOLVE(params(CASES["double"] * (1 + sign * eps)), ts)
            # d(alpha)/d(disc) is finite at disc = 0: the change is O(eps)
            assert _rel(sol.alpha, ref.alpha) < 50 * eps + 1e-14
            assert _rel(sol.gamma, ref.gamma) < 50 * eps + 1e-14


# ---------------------------------------------------------------- (e) the CLI
CONFIG = """
name = "analytic-test"
[body]
mass = 64
length = 2
radius = 0.2
reference_area = 0.0625
inertia = 32
[body.aero]
model = "linear"
CD0 = 0.5
CL_alpha = 1.5
CM_alpha = {CM_alpha}
[initial]
altitude = "10 km"
speed = 256
flight_path_angle = 0.3
angle_of_attack = 0.1
pitch_rate = 0.05
[atmosphere]
{atmosphere}
"""


@pytest.mark.parametrize(
    ("CM_alpha", "regime", "roots_text"),
    [
        (-(2.0**-8), "oscillation", "-1 +/- 15.8745 i"),
        (-(2.0**-14), "monotonic decay", "-1 (double)"),
        (2.0**-14, "divergence/rotation", "nu+ = 1.82843"),
    ],
)
def test_cli_prints_regime(tmp_path, capsys, CM_alpha, regime, roots_text):
    from debrisjax.cli import main

    path = tmp_path / "analytic.toml"
    path.write_text(
        CONFIG.format(CM_alpha=CM_alpha, atmosphere='model = "constant"\ndensity = 0.5')
    )
    assert main(["analytic", str(path)]) == 0
    out = capsys.readouterr().out
    assert f"regime        {regime}" in out
    assert roots_text in out
    for key in ("beta          3", "mu", "disc", "T             32 s", "W", "t -> inf"):
        assert key in out
    if regime == "oscillation":
        assert "period (t=0)  12.6657 s" in out and "gamma -> 0.317786" in out


def test_cli_errors(tmp_path, capsys):
    from debrisjax.cli import main

    path = tmp_path / "ussa.toml"
    path.write_text(CONFIG.format(CM_alpha=-0.01, atmosphere='model = "ussa76"'))
    assert main(["analytic", str(path)]) == 2
    captured = capsys.readouterr()
    assert captured.err.startswith("error: ") and "atmosphere.model" in captured.err
    assert "Traceback" not in captured.err
    # the release-altitude density is accepted on request, with a note
    assert main(["analytic", "--release-density", str(path)]) == 0
    assert "note: atmosphere.model = 'ussa76'" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text(CONFIG.format(CM_alpha='"abc"', atmosphere='model = "constant"\ndensity = 1'))
    assert main(["analytic", str(bad)]) == 2
    assert "body.aero.CM_alpha" in capsys.readouterr().err
    assert main(["analytic", str(tmp_path / "missing.toml")]) == 2
    assert "not found" in capsys.readouterr().err
