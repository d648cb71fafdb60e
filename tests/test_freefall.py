"""FreefallModel (docs/model.md section 3) against the small-angle closed form (section 3c), against
the planar model while g t << V, and its environment checks."""

import diffrax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import quad

import debrisjax as dj

MASS, LENGTH, RADIUS, RHO = 50.0, 2.0, 0.2, 0.4
AREA = np.pi * RADIUS**2
INERTIA = MASS * (3 * RADIUS**2 + LENGTH**2) / 12
K = RHO * AREA / (2 * MASS)
QA = RHO * AREA * LENGTH / (2 * INERTIA)
CD0, CL_ALPHA = 0.5, 1.5
V0, GAMMA0, ALPHA0, OMEGA0 = 150.0, 0.1, 0.02, 0.05
TIMES = jnp.linspace(0.0, 14.0, 141)
TIGHT = dict(stepsize_controller=diffrax.PIDController(rtol=1e-12, atol=1e-12))


def arr(x):
    return jnp.asarray(x, float)  # traced, not static: one compilation for every case


def linear_body(cm_alpha):
    aero = dj.LinearAero(CD0, CL_ALPHA, cm_alpha, 0.0)
    return dj.Body(arr(MASS), arr(LENGTH), arr(RADIUS), aero)


INITIAL = dj.InitialConditions(
    arr(0.0), arr(2000.0), arr(V0), arr(GAMMA0), arr(ALPHA0), arr(OMEGA0)
)
ATMOSPHERE = dj.ConstantDensity(arr(RHO))


def closed_form(cm_alpha, t):
    """V, alpha, gamma of docs/model.md section 3c, written out independently of the package."""
    T = 1.0 / (K * CD0 * V0)
    tau = 1.0 + t / T
    beta = CL_ALPHA / CD0
    mu = QA * cm_alpha / (K**2 * CD0**2)
    s = (1.0 - beta) / 2.0
    disc = (1.0 + beta) ** 2 + 4.0 * mu
    alpha_dot0 = OMEGA0 - K * V0 * CL_ALPHA * ALPHA0
    if abs(disc) < 1e-12:
        kind = "double"

        def alpha_of(u):
            return u**s * (ALPHA0 + (T * alpha_dot0 - s * ALPHA0) * np.log(u))
    elif disc > 0:
        kind = "real"
        nu_p, nu_m = s + np.sqrt(disc) / 2, s - np.sqrt(disc) / 2
        a_p = (T * alpha_dot0 - nu_m * ALPHA0) / (nu_p - nu_m)
        a_m = ALPHA0 - a_p

        def alpha_of(u):
            return a_p * u**nu_p + a_m * u**nu_m
    else:
        kind = "oscillatory"
        w = np.sqrt(-disc) / 2
        b = (T * alpha_dot0 - s * ALPHA0) / w

        def alpha_of(u):
            return u**s * (ALPHA0 * np.cos(w * np.log(u)) + b * np.sin(w * np.log(u)))

    gamma = [
        GAMMA0 + beta * quad(lambda u: alpha_of(u) / u, 1.0, x, epsabs=1e-14, epsrel=1e-13)[0]
        for x in tau
    ]
    return kind, V0 / tau, alpha_of(tau), np.array(gamma)


def relative_error(numerical, exact):
    return np.max(np.abs(numerical - exact)) / np.max(np.abs(exact))


# CM_alpha for each Euler-Cauchy case: disc = (1 + beta)^2 + 4 qa CM_alpha / (k CD0)^2.
DOUBLE = -((1 + CL_ALPHA / CD0) ** 2) * (K * CD0) ** 2 / (4 * QA)


@pytest.mark.parametrize(
    "cm_alpha, expected", [(-0.8, "oscillatory"), (0.3 * DOUBLE, "real"), (DOUBLE, "double")]
)
def test_matches_small_angle_closed_form(cm_alpha, expected):
    flight = dj.simulate(
        linear_body(cm_alpha),
        INITIAL,
        dj.Environment(atmosphere=ATMOSPHERE),
        model=dj.FreefallModel(),
        saveat=TIMES,
        max_time=40.0,
        **TIGHT,
    )
    assert dj.Status(int(flight.impact.status)) is dj.Status.IMPACT
    traj = flight.trajectory
    keep = np.asarray(traj.valid)[:-1]
    assert keep.sum() > 100
    t = np.asarray(traj.t)[:-1][keep]
    kind, v, alpha, gamma = closed_form(cm_alpha, t)
    assert kind == expected
    state = traj.state
    speed = np.asarray(state.speed)[:-1][keep]
    model_gamma = np.asarray(state.gamma)[:-1][keep]
    model_alpha = np.asarray(state.theta)[:-1][keep] - model_gamma
    # Measured (tsit5, rtol = atol = 1e-12): all three below ~1e-10.
    assert relative_error(speed, v) < 1e-8
    assert relative_error(model_alpha, alpha) < 1e-8
    assert relative_error(model_gamma, gamma) < 1e-8
    np.testing.assert_allclose(np.asarray(traj.alpha)[:-1][keep], model_alpha, atol=1e-12)


SHORT = jnp.linspace(0.0, 1.0, 11)


def test_agrees_with_planar_while_gt_small_and_reports_true_airspeed():
    body = dj.Body(
        arr(MASS), arr(LENGTH), arr(RADIUS), dj.FullCircleAero(0.5, 2.0, 10.0, -1.0, -20.0)
    )
    initial = dj.InitialConditions(arr(0.0), arr(2000.0), arr(300.0), arr(0.1), arr(0.2), arr(0.0))
    kwargs = dict(environment=dj.Environment(ATMOSPHERE), saveat=SHORT, max_time=40.0, **TIGHT)
    free = dj.simulate(body, initial, model=dj.FreefallModel(), **kwargs)
    planar = dj.simulate(body, initial, model=dj.PlanarModel(), **kwargs)
    f, p = free.trajectory, planar.trajectory
    t = np.asarray(SHORT)
    # Measured gaps (g t / V = 0.0033 at 0.1 s, 0.035 at 1 s): position 5.7e-4 m at 0.1 s,
    # 0.21 m at 1 s (of 300 m flown: the models' alpha'(0) differ by g cos(gamma0)/V0);
    # true airspeed U vs planar airspeed, relative: 1.2e-5 at 0.1 s, 1.7e-4 at 1 s.
    gap_xz = np.hypot(np.asarray(f.x - p.x), np.asarray(f.z - p.z))[:-1]
    assert gap_xz[1] < 1e-3 and gap_xz[10] < 0.3
    assert np.all(np.diff(gap_xz) > 0)
    gap_u = np.abs(np.asarray(f.airspeed - p.airspeed))[:-1] / np.asarray(p.airspeed)[:-1]
    assert gap_u[1] < 2e-5 and np.max(gap_u) < 3e-4
    # u, w are the true ground velocity (V cos gamma, V sin gamma - g t) and airspeed is U.
    state = f.state
    u = np.asarray(state.speed * jnp.cos(state.gamma))[:-1]
    w = np.asarray(state.speed * jnp.sin(state.gamma))[:-1] - 9.80665 * t
    np.testing.assert_allclose(np.asarray(f.u)[:-1], u, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(np.asarray(f.w)[:-1], w, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(np.asarray(f.airspeed)[:-1], np.hypot(u, w), rtol=1e-14)

    impact = free.impact
    assert dj.Status(int(impact.status)) is dj.Status.IMPACT
    v_end = float(f.state.speed[-1])
    speed = float(
        np.hypot(
            v_end * np.cos(f.state.gamma[-1]),
            v_end * np.sin(f.state.gamma[-1]) - 9.80665 * float(impact.time),
        )
    )
    assert float(impact.speed) == pytest.approx(speed, rel=1e-12)
    assert float(impact.airspeed) == pytest.approx(speed, rel=1e-12)
    assert float(impact.validity) == pytest.approx(9.80665 * float(impact.time) / v_end, rel=1e-12)
    assert float(planar.impact.validity) == 0.0
    with pytest.warns(UserWarning, match="validity indicator"):
        summary = dj.impact_summary(impact)
    assert summary["validity_indicator"] == pytest.approx(float(impact.validity))
    assert summary["impact_airspeed_mps"] == pytest.approx(speed, rel=1e-12)
    assert dj.impact_summary(planar.impact)["validity_indicator"] == 0.0


def test_refuses_wind_shear_and_inverse_square_gravity():
    body = linear_body(-0.8)
    with pytest.raises(ValueError, match="uniform gravity"):
        dj.simulate(
            body,
            INITIAL,
            dj.Environment(gravity=dj.InverseSquareGravity()),
            model=dj.FreefallModel(),
        )
    shear = dj.ProfileWind(jnp.array([0.0, 5000.0]), jnp.array([0.0, 10.0]))
    with pytest.raises(ValueError, match="no wind"):
        dj.simulate(body, INITIAL, dj.Environment(wind=shear), model=dj.FreefallModel())
