"""The Rosenbrock 2(3) solver (ode23s): convergence order, stiff stability, agreement."""

import diffrax
import jax.numpy as jnp
import numpy as np
import pytest

import debrisjax as dj
from debrisjax.solvers import Ros23


def final_error(vector_field, exact, t1, steps):
    term = diffrax.ODETerm(vector_field)
    solution = diffrax.diffeqsolve(
        term, Ros23(), 0.0, t1, t1 / steps, jnp.asarray(1.0), max_steps=10 * steps
    )
    return abs(float(solution.ys[-1]) - exact)


@pytest.mark.parametrize(
    "vector_field, exact",
    [
        (lambda t, y, args: y, np.e),  # non-stiff, autonomous
        # Prothero-Robinson, stiff (lambda = -1e3) and non-autonomous (uses df/dt)
        (lambda t, y, args: -1e3 * (y - jnp.cos(t)) - jnp.sin(t), np.cos(1.0)),
    ],
)
def test_second_order_convergence(vector_field, exact):
    errors = [final_error(vector_field, exact, 1.0, n) for n in (40, 80, 160)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(orders, 2.0, atol=0.1)


def test_l_stable_on_a_very_stiff_decay():
    """One huge step of y' = -1e8 y must not blow up (L-stability: the stiff mode is damped)."""
    term = diffrax.ODETerm(lambda t, y, args: -1e8 * y)
    solution = diffrax.diffeqsolve(term, Ros23(), 0.0, 1.0, 1.0, jnp.asarray(1.0))
    assert abs(float(solution.ys[-1])) < 1e-7


def test_agrees_with_kvaerno5_on_a_stiff_fragment():
    """A light fragment with strong pitch damping (eigenvalue ~ -300 1/s)."""
    aero = dj.FullCircleAero(0.8, 1.0, 1.5, -0.3, -200.0)
    body = dj.Body(0.5, 0.3, 0.05, aero, inertia=0.0041)
    initial = dj.InitialConditions(0.0, 1000.0, 50.0, 0.3, 1.0, 5.0)
    tight, loose = (
        diffrax.PIDController(rtol=r, atol=a) for r, a in ((1e-10, 1e-10), (1e-7, 1e-9))
    )
    reference = dj.simulate(body, initial, solver="kvaerno5", stepsize_controller=tight).impact
    rosenbrock = dj.simulate(body, initial, solver="ros23", stepsize_controller=loose).impact
    assert dj.Status(int(rosenbrock.status)) is dj.Status.IMPACT
    assert float(rosenbrock.x) == pytest.approx(float(reference.x), rel=1e-4)
    assert float(rosenbrock.time) == pytest.approx(float(reference.time), rel=1e-4)


def test_auto_solver_picks_by_stiffness():
    from debrisjax._environment import Environment
    from debrisjax._solver_choice import STIFFNESS_THRESHOLD, stiffness_ratio

    stiff_body = dj.Body(
        0.5, 0.3, 0.05, dj.FullCircleAero(0.8, 1.0, 1.5, -0.3, -200.0), inertia=0.0041
    )
    stage = dj.Body(100.0, 2.0, 0.25, dj.FullCircleAero(0.5, 2.0, 10.0, -0.5, -20.0))
    initial = dj.InitialConditions(0.0, 3000.0, 50.0, 0.3, 1.0, 5.0)
    env, model = Environment(), dj.PlanarModel()
    assert stiffness_ratio(model, stiff_body, initial, env) > STIFFNESS_THRESHOLD
    assert stiffness_ratio(model, stage, initial, env) < STIFFNESS_THRESHOLD
    # Released broadside (alpha = 2 rad, past static stability): the pitch mode grows as fast
    # as it decays (eigenvalues +-), motion an explicit solver must follow anyway: not stiff.
    broadside = dj.InitialConditions(0.0, 10e3, 300.0, -0.3, 2.0, -1.0)
    assert stiffness_ratio(model, stage, broadside, env) < STIFFNESS_THRESHOLD
    auto = dj.simulate(stage, initial, solver="auto").impact
    explicit = dj.simulate(stage, initial, solver="tsit5").impact
    assert float(auto.x) == float(explicit.x)
