"""The 6-DOF model against independent oracles: the planar model (a planar case over a flat,
non-rotating Earth), the classical Coriolis deflection of a vacuum drop, central differences
of its gradients; vmap, statuses and refused inputs."""

import diffrax
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import debrisjax as dj
from debrisjax.sixdof import (
    AxisymmetricAero,
    ConstantAero,
    FlatEarth,
    RigidBody,
    SixDofEnvironment,
    SixDofInitial,
    WGS84Earth,
    simulate_sixdof,
)

TIGHT = dict(rtol=1e-12, atol=1e-12)


def _planar_pair(speed=60.0, gamma=0.3, alpha=0.4, pitch_rate=1.5):
    """A tumbling finned body released at 3 km: the planar set-up and its 6-DOF twin (x
    north, z up = -down, pitch = theta, pitch rate q about body y)."""
    aero = dj.FullCircleAero(CD0=0.5, CL_alpha=2.0, CW=1.2, CM_alpha=-0.8, CMq=-3.0)
    body = dj.Body(mass=40.0, length=1.5, radius=0.15, aero=aero)
    initial = dj.InitialConditions(
        altitude=3000.0,
        speed=speed,
        flight_path_angle=gamma,
        angle_of_attack=alpha,
        pitch_rate=pitch_rate,
    )
    rigid = RigidBody(
        body.mass,
        (0.3 * body.inertia, body.inertia, body.inertia),
        AxisymmetricAero(aero),
        reference_area=body.reference_area,
        span=body.length,
        chord=body.length,
    )
    velocity = (speed * np.cos(gamma), 0.0, -speed * np.sin(gamma))
    twin = SixDofInitial(
        0.0, 0.0, 3000.0, velocity, (0.0, gamma + alpha, 0.0), (0.0, pitch_rate, 0.0)
    )
    return body, initial, rigid, twin


def test_planar_case_over_a_flat_earth_reproduces_the_planar_model():
    body, initial, rigid, twin = _planar_pair()
    planar = dj.simulate(
        body,
        initial,
        stepsize_controller=diffrax.PIDController(**TIGHT),
        saveat=np.linspace(0, 8, 9),
    )
    flat = SixDofEnvironment(earth=FlatEarth())
    sixdof = simulate_sixdof(rigid, twin, flat, **TIGHT, saveat=np.linspace(0, 8, 9))
    p, s = planar.impact, sixdof.impact
    assert int(s.status) == int(p.status) == 0
    assert float(s.time) == pytest.approx(float(p.time), rel=1e-8)
    assert float(s.downrange) == pytest.approx(float(p.x), rel=1e-8)
    assert abs(float(s.crossrange)) < 1e-9
    assert float(s.speed) == pytest.approx(float(p.speed), rel=1e-8)
    columns = sixdof.trajectory.columns
    np.testing.assert_allclose(columns["altitude"], planar.trajectory.z[:-1], rtol=1e-8)
    np.testing.assert_allclose(
        columns["velocity_north"], planar.trajectory.u[:-1], rtol=1e-8, atol=1e-8
    )
    np.testing.assert_allclose(
        columns["pitch_rate"], planar.trajectory.q[:-1], rtol=1e-8, atol=1e-8
    )
    rows = sixdof.trajectory.rows()  # the samples, then the impact
    assert rows["t"].size == 10 and rows["t"][-1] == float(s.time)
    assert abs(rows["altitude"][-1]) < 1e-6 and rows["downrange"][-1] == float(s.downrange)
    # no cross-plane motion at all
    assert np.max(np.abs(columns["velocity_east"])) < 1e-10
    assert np.max(np.abs(columns["roll_rate"])) + np.max(np.abs(columns["yaw_rate"])) < 1e-10


@pytest.mark.parametrize("latitude_deg", [0.0, 45.0, -60.0])
def test_vacuum_drop_is_deflected_east_as_the_classical_coriolis_formula(latitude_deg):
    """A body dropped from rest (relative to the Earth) in vacuum lands east of its release
    point by d = omega g t^3 cos(latitude) / 3 (first order in omega; uniform g)."""
    latitude = np.radians(latitude_deg)
    body = RigidBody(10.0, (1.0, 1.0, 1.0), ConstantAero(), reference_area=0.1, span=1.0, chord=1.0)
    initial = SixDofInitial(latitude, 0.3, 2000.0, (0.0, 0.0, 0.0))
    flight = simulate_sixdof(body, initial, SixDofEnvironment(), **TIGHT)
    t = float(flight.impact.time)
    g = 2 * 2000.0 / t**2  # the mean acceleration of this very fall
    expected = WGS84Earth().rotation_rate * g * t**3 * np.cos(latitude) / 3.0
    assert float(flight.impact.crossrange) == pytest.approx(expected, rel=2e-3)
    assert expected > 0.5


def _cannonball(drag):
    return RigidBody(
        5.0, (0.05, 0.05, 0.05), ConstantAero(CD=drag), reference_area=0.02, span=0.2, chord=0.2
    )


_LAUNCH = SixDofInitial(
    np.radians(28.5), np.radians(-80.6), 100.0, (150.0, 80.0, -200.0), heading=np.radians(28.0)
)


def test_gradient_of_the_impact_point_matches_central_differences():
    def downrange(drag):
        return simulate_sixdof(_cannonball(drag), _LAUNCH, rtol=1e-11, atol=1e-11).impact.downrange

    gradient = float(jax.grad(downrange)(0.3))
    step = 1e-4
    central = (float(downrange(0.3 + step)) - float(downrange(0.3 - step))) / (2 * step)
    assert gradient == pytest.approx(central, rel=1e-5)


@pytest.mark.slow
def test_forward_mode_jacobian_equals_the_reverse_gradient():
    def downrange(drag, adjoint):
        flight = simulate_sixdof(
            _cannonball(drag), _LAUNCH, rtol=1e-11, atol=1e-11, adjoint=adjoint
        )
        return flight.impact.downrange

    reverse = jax.grad(lambda d: downrange(d, diffrax.RecursiveCheckpointAdjoint()))(0.3)
    forward = jax.jacfwd(lambda d: downrange(d, diffrax.ForwardMode()))(0.3)
    assert float(forward) == pytest.approx(float(reverse), rel=1e-7)


def test_vmap_over_bodies_and_releases_equals_one_at_a_time():
    drags = jnp.array([0.1, 0.3, 0.5])
    altitudes = jnp.array([100.0, 300.0, 50.0])

    def run(drag, altitude):
        initial = SixDofInitial(_LAUNCH.latitude, _LAUNCH.longitude, altitude, _LAUNCH.velocity_ned)
        return simulate_sixdof(_cannonball(drag), initial).impact

    batch = jax.vmap(run)(drags, altitudes)
    for i in range(3):
        one = run(drags[i], altitudes[i])
        assert float(batch.time[i]) == pytest.approx(
            float(one.time), rel=1e-9
        )  # root finder: 1e-9 s
        assert float(batch.latitude[i]) == pytest.approx(float(one.latitude), rel=1e-12)


def test_traced_invalid_inputs_are_statuses_and_concrete_ones_raise():
    def status(mass):
        body = RigidBody(
            mass, (0.05, 0.05, 0.05), ConstantAero(CD=0.3), reference_area=0.02, span=0.2, chord=0.2
        )
        return simulate_sixdof(body, _LAUNCH).impact

    impacts = jax.vmap(status)(jnp.array([5.0, -1.0]))
    assert impacts.status.tolist() == [dj.Status.IMPACT, dj.Status.NON_PHYSICAL]
    assert np.isfinite(float(impacts.time[0])) and np.isnan(float(impacts.time[1]))
    assert dj.invalid_input_key(int(impacts.invalid_input[1])) == "body.mass"
    with pytest.raises(ValueError, match="body.mass = -1.0 kg is not valid"):
        status(-1.0)
    with pytest.raises(ValueError, match="body.inertia .* is not valid: must be positive definite"):
        RigidBody(1.0, (1.0, 1.0, 3.0), ConstantAero(), reference_area=0.1, span=1.0, chord=1.0)
    with pytest.raises(ValueError, match="site.latitude = 2.0 rad is not valid"):
        SixDofInitial(2.0, 0.0, 10.0, (0.0, 0.0, 0.0))


def test_a_fall_longer_than_max_time_ends_with_that_status():
    flight = simulate_sixdof(_cannonball(0.3), _LAUNCH, max_time=2.0)
    assert int(flight.impact.status) == dj.Status.MAX_TIME
    assert float(flight.impact.time) == pytest.approx(2.0)


def test_leaving_the_atmosphere_model_ends_the_fall_with_that_status():
    """A cannonball fired straight up at 600 m/s (it would climb 2.3 km) through a
    constant-density layer 2 km deep."""
    air = dj.ConstantDensity(1.2, z_max=2000.0)
    initial = SixDofInitial(0.5, 0.1, 10.0, (0.0, 0.0, -600.0))
    flight = simulate_sixdof(_cannonball(0.3), initial, SixDofEnvironment(atmosphere=air))
    assert int(flight.impact.status) == dj.Status.OUT_OF_ATMOSPHERE
    assert float(flight.impact.altitude) == pytest.approx(2000.0, abs=1e-6)
