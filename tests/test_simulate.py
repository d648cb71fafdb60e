"""simulate(): the ground event, solvers, statuses, vmap and gradients."""

import diffrax
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import debrisjax as dj

INITIAL = dj.InitialConditions(0.0, 6000.0, 200.0, 0.3, 0.2, 0.0)


def make_body(CD0=0.5, CM_alpha=-1.0, mass=100.0):
    return dj.Body(mass, 2.0, 0.25, dj.FullCircleAero(CD0, 2.0, 10.0, CM_alpha, -20.0))


def impact_x(CD0, CM_alpha, adjoint=diffrax.RecursiveCheckpointAdjoint()):
    flight = dj.simulate(
        make_body(CD0, CM_alpha),
        INITIAL,
        stepsize_controller=diffrax.PIDController(rtol=1e-12, atol=1e-12),
        adjoint=adjoint,
    )
    return flight.impact.x


def test_impact_altitude_located_and_independent_of_output_step():
    body = make_body()
    impacts = []
    for step in (0.05, 0.7, 3.0):
        flight = dj.simulate(
            body,
            INITIAL,
            saveat=step,
            stepsize_controller=diffrax.PIDController(rtol=1e-9, atol=1e-9),
        )
        z_final = flight.trajectory.columns()["z"][-1]
        assert abs(z_final) < 1e-6
        impacts.append((float(flight.impact.time), float(flight.impact.x)))
    bare = dj.simulate(
        body, INITIAL, stepsize_controller=diffrax.PIDController(rtol=1e-9, atol=1e-9)
    ).impact
    impacts.append((float(bare.time), float(bare.x)))
    np.testing.assert_allclose(impacts, [impacts[0]] * len(impacts), rtol=1e-13)


def test_ground_elevation():
    flight = dj.simulate(make_body(), INITIAL, dj.Environment(ground_altitude=1500.0), saveat=1.0)
    assert abs(flight.trajectory.columns()["z"][-1] - 1500.0) < 1e-6


@pytest.mark.parametrize("solver", ["dopri8", "kvaerno5"])
def test_solvers_agree_to_tolerance_order(solver):
    reference = dj.simulate(
        make_body(),
        INITIAL,
        solver="tsit5",
        stepsize_controller=diffrax.PIDController(rtol=1e-10, atol=1e-10),
    ).impact
    other = dj.simulate(
        make_body(),
        INITIAL,
        solver=solver,
        stepsize_controller=diffrax.PIDController(rtol=1e-8, atol=1e-8),
    ).impact
    assert dj.Status(int(other.status)) is dj.Status.IMPACT
    assert float(other.x) == pytest.approx(float(reference.x), rel=1e-6)
    assert float(other.time) == pytest.approx(float(reference.time), rel=1e-6)


def test_gradients_match_central_differences():
    grad = jax.grad(impact_x, argnums=(0, 1))(0.5, -1.0)
    forward = jax.jacfwd(impact_x, argnums=(0, 1))(0.5, -1.0, diffrax.ForwardMode())
    for index, (h, args) in enumerate(
        [(1e-4, lambda d: (0.5 + d, -1.0)), (1e-4, lambda d: (0.5, -1.0 + d))]
    ):
        fd = (float(impact_x(*args(h))) - float(impact_x(*args(-h)))) / (2 * h)
        assert float(grad[index]) == pytest.approx(fd, rel=1e-5)
        assert float(forward[index]) == pytest.approx(float(grad[index]), rel=1e-8)


def test_vmap_equals_one_by_one():
    cd0s = jnp.array([0.3, 0.5, 0.9])
    pitch_rates = jnp.array([0.0, 0.5, 2.0])

    def run(cd0, q0):
        initial = dj.InitialConditions(0.0, 6000.0, 200.0, 0.3, 0.2, q0)
        return dj.simulate(make_body(cd0), initial, saveat=2.0).impact

    batched = jax.vmap(run)(cd0s, pitch_rates)
    for i in range(3):
        single = run(cd0s[i], pitch_rates[i])
        for field in ("time", "x", "speed", "apogee", "alpha_change", "status"):
            np.testing.assert_allclose(
                getattr(batched, field)[i], getattr(single, field), rtol=1e-10
            )  # XLA fuses batched code differently


def test_statuses_are_data_under_vmap():
    masses = jnp.array([100.0, -1.0, 100.0])
    max_times = jnp.array([1000.0, 1000.0, 5.0])

    def run(mass, max_time):
        return dj.simulate(make_body(mass=mass), INITIAL, max_time=max_time).impact.status

    statuses = [dj.Status(int(s)) for s in jax.vmap(run)(masses, max_times)]
    assert statuses == [dj.Status.IMPACT, dj.Status.NON_PHYSICAL, dj.Status.MAX_TIME]
    few_steps = dj.simulate(make_body(), INITIAL, max_steps=5).impact.status
    assert dj.Status(int(few_steps)) is dj.Status.MAX_STEPS


def test_edge_errors_name_the_field():
    with pytest.raises(ValueError, match="body.mass"):
        make_body(mass=-1.0)
    with pytest.raises(ValueError, match="initial.altitude"):
        dj.simulate(make_body(), dj.InitialConditions(altitude=2e6))
    with pytest.raises(ValueError, match="initial.altitude"):
        dj.simulate(make_body(), INITIAL, dj.Environment(ground_altitude=7000.0))
    with pytest.raises(ValueError, match="simulation.solver"):
        dj.simulate(make_body(), INITIAL, solver="euler-ish")
    with pytest.raises(ValueError, match="simulation.rtol"):
        dj.simulate(
            make_body(), INITIAL, stepsize_controller=diffrax.PIDController(rtol=-1.0, atol=1e-8)
        )


def test_mixed_batch_climbing_and_descending():
    """Elements with and without an ascent phase, or without impact, share one vmapped solve."""
    gammas = jnp.array([0.4, -0.4, 0.0, 0.4])
    max_times = jnp.array([1000.0, 1000.0, 1000.0, 3.0])

    def run(gamma, max_time):
        initial = dj.InitialConditions(0.0, 6000.0, 200.0, gamma, 0.2, 0.0)
        return dj.simulate(make_body(), initial, max_time=max_time, saveat=jnp.arange(0, 90.0))

    batched = jax.vmap(run)(gammas, max_times)
    assert [int(s) for s in batched.impact.status] == [0, 0, 0, int(dj.Status.MAX_TIME)]
    for i in range(4):
        single = run(gammas[i], max_times[i])
        np.testing.assert_allclose(batched.impact.x[i], single.impact.x, rtol=1e-10)
        np.testing.assert_allclose(batched.impact.apogee[i], single.impact.apogee, rtol=1e-10)
        valid = np.asarray(single.trajectory.valid)
        np.testing.assert_allclose(
            np.asarray(batched.trajectory.z[i])[valid],
            np.asarray(single.trajectory.z)[valid],
            rtol=1e-10,
            atol=1e-8,
        )


def test_samples_of_a_fall_stopped_while_climbing():
    """max_time reached during the ascent: the samples are the ascent's, not the end state."""
    flight = dj.simulate(make_body(), INITIAL, max_time=3.0, saveat=1.0)
    assert dj.Status(int(flight.impact.status)) is dj.Status.MAX_TIME
    columns = flight.trajectory.columns()
    np.testing.assert_allclose(columns["t"], [0.0, 1.0, 2.0, 3.0])  # 3 samples, then the end
    assert np.all(np.diff(columns["z"]) > 0)  # still climbing
