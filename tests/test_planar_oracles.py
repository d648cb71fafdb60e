"""The planar model against analytic solutions and conservation laws."""

import diffrax
import jax.numpy as jnp
import numpy as np
import pytest

import debrisjax as dj

G0 = 9.80665
VACUUM = dj.ConstantDensity(0.0)


def brick(aero=None, **kwargs):
    aero = aero if aero is not None else dj.FullCircleAero(0.5, 2.0, 10.0, -1.0, -20.0)
    return dj.Body(mass=100.0, length=2.0, radius=0.25, aero=aero, **kwargs)


def test_vacuum_parabola_and_constant_pitch_rate():
    initial = dj.InitialConditions(50.0, 2000.0, 120.0, 0.6, 0.3, 0.7)
    flight = dj.simulate(
        brick(),
        initial,
        dj.Environment(atmosphere=VACUUM),
        saveat=0.5,
        stepsize_controller=diffrax.PIDController(rtol=1e-10, atol=1e-10),
    )
    c = flight.trajectory.columns()
    u0, w0 = 120.0 * np.cos(0.6), 120.0 * np.sin(0.6)
    t = c["t"]
    np.testing.assert_allclose(c["x"], 50.0 + u0 * t, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(c["z"], 2000.0 + w0 * t - 0.5 * G0 * t**2, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(c["q"], 0.7, rtol=1e-12)
    np.testing.assert_allclose(c["theta"], 0.9 + 0.7 * t, rtol=1e-9, atol=1e-9)
    impact_time = (w0 + np.sqrt(w0**2 + 2 * G0 * 2000.0)) / G0
    impact = flight.impact
    assert float(impact.time) == pytest.approx(impact_time, rel=1e-10)
    assert float(impact.x) == pytest.approx(50.0 + u0 * impact_time, rel=1e-10)
    assert float(impact.apogee) == pytest.approx(2000.0 + w0**2 / (2 * G0), rel=1e-12)
    assert float(impact.apogee_time) == pytest.approx(w0 / G0, rel=1e-10)
    speed = np.hypot(u0, w0 - G0 * impact_time)
    assert float(impact.speed) == pytest.approx(speed, rel=1e-10)
    assert float(impact.kinetic_energy) == pytest.approx(0.5 * 100.0 * speed**2, rel=1e-10)
    inertia = dj.default_pitch_inertia(100.0, 2.0, 0.25)
    assert float(impact.rotational_energy) == pytest.approx(0.5 * inertia * 0.49, rel=1e-12)
    assert dj.Status(int(impact.status)) is dj.Status.IMPACT


def test_vertical_drop_with_constant_drag_follows_tanh():
    rho, cd, mass, area = 1.2, 0.8, 100.0, np.pi * 0.25**2
    body = brick(dj.ConstantDragAero(cd))
    v_t = np.sqrt(2 * mass * G0 / (rho * area * cd))
    initial = dj.InitialConditions(0.0, 3000.0, 0.0, -np.pi / 2, 0.0, 0.0)
    flight = dj.simulate(
        body,
        initial,
        dj.Environment(atmosphere=dj.ConstantDensity(rho)),
        saveat=0.25,
        stepsize_controller=diffrax.PIDController(rtol=1e-12, atol=1e-12),
    )
    c = flight.trajectory.columns()
    expected = v_t * np.tanh(G0 * c["t"] / v_t)
    np.testing.assert_allclose(-c["w"], expected, rtol=1e-8, atol=1e-10)
    fall = v_t**2 / G0 * np.log(np.cosh(G0 * c["t"] / v_t))
    np.testing.assert_allclose(3000.0 - c["z"], fall, rtol=1e-8, atol=1e-8)


def test_inverse_square_gravity_conserves_energy_in_vacuum():
    gravity = dj.InverseSquareGravity()
    initial = dj.InitialConditions(0.0, 400e3, 2000.0, 1.0, 0.0, 0.0)
    flight = dj.simulate(
        brick(),
        initial,
        dj.Environment(atmosphere=VACUUM, gravity=gravity),
        saveat=10.0,
        stepsize_controller=diffrax.PIDController(rtol=1e-11, atol=1e-11),
    )
    c = flight.trajectory.columns()
    radius = 6356766.0
    energy = 0.5 * (c["u"] ** 2 + c["w"] ** 2) - G0 * radius**2 / (radius + c["z"])
    np.testing.assert_allclose(energy, energy[0], rtol=1e-10)


def test_constant_wind_is_a_galilean_shift():
    """In a uniform wind W the air-relative motion is the still-air motion, drifted by W t."""
    body = brick()
    initial = dj.InitialConditions(0.0, 5000.0, 150.0, 0.2, 0.4, 0.3)
    kwargs = dict(saveat=1.0, stepsize_controller=diffrax.PIDController(rtol=1e-10, atol=1e-10))
    still = dj.simulate(body, initial, dj.Environment(dj.USSA76()), **kwargs)
    windy = dj.simulate(
        body, initial, dj.Environment(dj.USSA76(), dj.ConstantWind(-25.0)), **kwargs
    )
    a, b = still.trajectory.columns(), windy.trajectory.columns()
    np.testing.assert_allclose(b["x"], a["x"] - 25.0 * a["t"], atol=1e-6)
    for key in ("z", "airspeed", "alpha", "gamma", "theta"):
        np.testing.assert_allclose(b[key], a[key], rtol=1e-7, atol=1e-7)
    assert float(windy.impact.airspeed) == pytest.approx(float(still.impact.airspeed), rel=1e-8)


def test_rotation_counting_in_vacuum():
    """In vacuum theta = theta0 + q0 t and gamma changes by the parabola's turning angle."""
    initial = dj.InitialConditions(0.0, 1000.0, 50.0, 0.5, 0.0, 3.0)
    impact = dj.simulate(brick(), initial, dj.Environment(atmosphere=VACUUM)).impact
    w_final = 50.0 * np.sin(0.5) - G0 * float(impact.time)
    gamma_final = np.arctan2(w_final, 50.0 * np.cos(0.5))
    alpha_change = 3.0 * float(impact.time) - (gamma_final - 0.5)
    assert float(impact.alpha_change) == pytest.approx(alpha_change, rel=1e-10)
    assert int(impact.full_rotations) == int(np.floor(alpha_change / (2 * np.pi)))
    assert dj.regime(impact) == "rotation"


def test_wind_axis_form_agrees():
    """The Cartesian state equals the wind-axis system (V, gamma, theta, q) of docs/model.md 2."""
    body = brick()
    atmosphere = dj.USSA76()
    rho_of = atmosphere.density

    def wind_axis(t, y, args):
        x, z, v, gamma, theta, q = y
        c_l, c_d, c_m = body.aero.coefficients(theta - gamma)
        rho = rho_of(z)
        half = 0.5 * rho * v**2 * body.reference_area
        drag, lift = half * c_d, half * c_l
        moment = half * body.length * (c_m + body.aero.CMq * q * body.length / (2 * v))
        return (
            v * jnp.cos(gamma),
            v * jnp.sin(gamma),
            -drag / body.mass - G0 * jnp.sin(gamma),
            (lift - body.mass * G0 * jnp.cos(gamma)) / (body.mass * v),
            q,
            moment / body.inertia,
        )

    initial = dj.InitialConditions(0.0, 8000.0, 250.0, 0.4, 0.6, -0.2)
    times = np.linspace(0.0, 40.0, 81)
    y0 = (0.0, 8000.0, 250.0, 0.4, 1.0, -0.2)
    reference = diffrax.diffeqsolve(
        diffrax.ODETerm(wind_axis),
        diffrax.Dopri8(),
        0.0,
        40.0,
        None,
        y0,
        stepsize_controller=diffrax.PIDController(rtol=1e-12, atol=1e-12),
        saveat=diffrax.SaveAt(ts=times),
        max_steps=100_000,
    ).ys
    c = dj.simulate(
        body,
        initial,
        dj.Environment(atmosphere=atmosphere),
        saveat=times,
        stepsize_controller=diffrax.PIDController(rtol=1e-12, atol=1e-12),
    ).trajectory.columns()
    n = len(times)
    for key, column in zip(("x", "z", "airspeed", "gamma", "theta", "q"), reference, strict=True):
        np.testing.assert_allclose(c[key][:n], np.asarray(column), rtol=1e-9, atol=1e-8)
