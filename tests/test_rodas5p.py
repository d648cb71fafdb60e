"""The Rodas5P solver: convergence order, dense output, stiff stability, agreement, vmap, grad."""

import tomllib

import diffrax
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import debrisjax as dj
from debrisjax.io import scenario_from_dict
from debrisjax.solvers import Rodas5P

MAX_STEPS = 256  # the same in every fixed-step solve, so that a vector field compiles once


def fixed_steps(vector_field, y0, t1, steps, ts, args=0.0):
    """Rodas5P with `steps` equal steps over [0, t1], the dense output saved at `ts`."""
    return diffrax.diffeqsolve(
        diffrax.ODETerm(vector_field),
        Rodas5P(),
        jnp.asarray(0.0),  # arrays, not Python floats: traced, so no recompilation per call
        jnp.asarray(t1, float),
        jnp.asarray(t1 / steps, float),
        jnp.asarray(y0, float),
        args=jnp.asarray(args, float),
        saveat=diffrax.SaveAt(ts=jnp.asarray(ts, float)),
        max_steps=MAX_STEPS,
    ).ys


def slope(steps, errors):
    """Observed order p of error ~ h^p: the least-squares slope of log(error) on log(h)."""
    return np.polyfit(np.log(1.0 / np.asarray(steps)), np.log(errors), 1)[0]


def two_problems(t, y, args):
    """Non-stiff and decoupled: y0' = cos(t) y0 (non-autonomous, uses df/dt), y0 = exp(sin t);
    y1' = 2 y1 (1 - y1) (nonlinear, autonomous), y1 = 1 / (1 + 9 exp(-2 t))."""
    return jnp.stack([jnp.cos(t) * y[0], 2.0 * y[1] * (1.0 - y[1])])


def two_exact(t):
    return np.stack([np.exp(np.sin(t)), 1.0 / (1.0 + 9.0 * np.exp(-2.0 * t))], axis=-1)


def test_fifth_order_convergence_and_dense_output():
    t1 = 3.0
    ts = np.linspace(0.0, t1, 31)[1:]  # steps' ends and (for the steps counts below) interiors
    steps = (12, 24, 48)
    errors = np.array(
        [np.abs(fixed_steps(two_problems, [1.0, 0.1], t1, n, ts) - two_exact(ts)) for n in steps]
    )
    for component in (0, 1):
        assert 4.6 < slope(steps, errors[:, -1, component]) < 5.6, errors[:, -1]
    # between the steps, Steinebach's interpolant (H coefficients; fourth order locally) keeps
    # the global order here (measured 5.2), where a cubic Hermite through y and f measures 3.8
    interior = [i for i, t in enumerate(ts) if not np.isclose(t * 12 / t1, round(t * 12 / t1))]
    assert slope(steps, errors[:, interior].max(axis=(1, 2))) > 4.5, errors[:, interior]


def prothero_robinson(t, y, lam):
    return lam * (y - jnp.cos(t)) - jnp.sin(t)


@pytest.mark.parametrize("y0", [1.0, 2.0])  # on the smooth solution, and off it (transient)
def test_prothero_robinson_very_stiff_large_steps(y0):
    """y' = -1e6 (y - cos t) - sin t over [0, 10] with h = 10 .. 0.1 (h |lambda| up to 1e7):
    no blow-up, small errors, and the stiff-regime order of Rodas5P (about 3) beyond 2.5."""
    steps = (1, 10, 20, 50, 100)
    errors = [
        abs(float(fixed_steps(prothero_robinson, y0, 10.0, n, [10.0], -1e6)[-1]) - np.cos(10.0))
        for n in steps
    ]
    assert errors[0] < 1e-5 and errors[1] < 1e-7, errors
    assert slope(steps[1:], errors[1:]) > 2.5, errors


def test_l_stable_on_a_very_stiff_transient():
    """One huge step (h lambda = -1e8) from off the smooth solution must damp the transient
    (L-stability: R(-inf) = 0), not blow up or keep it."""
    y1 = fixed_steps(prothero_robinson, 2.0, 1.0, 1, [1.0], -1e8)[-1]
    assert abs(float(y1) - np.cos(1.0)) < 1e-6


STIFF_INITIAL = dj.InitialConditions(0.0, 1000.0, 50.0, 0.3, 1.0, 5.0)


def stiff_fragment(cd0=0.8):
    """A light fragment with strong pitch damping (eigenvalue ~ -300 1/s)."""
    aero = dj.FullCircleAero(cd0, 1.0, 1.5, -0.3, -200.0)
    return dj.Body(0.5, 0.3, 0.05, aero, inertia=0.0041)


@pytest.mark.slow  # CI's slow step: the default suite's 15-minute budget
def test_agrees_with_kvaerno5_on_a_stiff_fragment():
    body, controller = stiff_fragment(), diffrax.PIDController(rtol=1e-8, atol=1e-8)
    reference = dj.simulate(body, STIFF_INITIAL, solver="kvaerno5", stepsize_controller=controller)
    rodas = dj.simulate(body, STIFF_INITIAL, solver="rodas5p", stepsize_controller=controller)
    reference, rodas = reference.impact, rodas.impact
    assert dj.Status(int(rodas.status)) is dj.Status.IMPACT
    assert float(rodas.x) == pytest.approx(float(reference.x), rel=1e-6)
    assert float(rodas.time) == pytest.approx(float(reference.time), rel=1e-6)
    assert int(rodas.num_steps) < int(reference.num_steps)  # fifth order: fewer, larger steps


def rodas_range(cd0, initial, tolerance, adjoint=diffrax.RecursiveCheckpointAdjoint()):
    """Impact range [m] of the stiff fragment with CD0 = `cd0` released at `initial`, by
    Rodas5P at rtol = atol = `tolerance`."""
    controller = diffrax.PIDController(rtol=tolerance, atol=tolerance)
    body = stiff_fragment(cd0)
    flight = dj.simulate(
        body, initial, solver="rodas5p", stepsize_controller=controller, adjoint=adjoint
    )
    return flight.impact.x


def impact_range(cd0, adjoint=diffrax.RecursiveCheckpointAdjoint()):
    return rodas_range(cd0, STIFF_INITIAL, 1e-10, adjoint)


@pytest.mark.slow  # 51 s in CI; rodas5p's accuracy and convergence stay in the default suite
def test_forward_mode_under_vmap_against_central_differences():
    """Forward mode here (33 s to compile); reverse mode under vmap, 2-4 times dearer to
    compile, is checked in CI's slow step (test_reverse_mode_under_vmap_with_a_finished_element)."""
    cd0s, eps = np.array([0.6, 0.8]), 1e-4
    gradients = jax.vmap(jax.jacfwd(lambda c: impact_range(c, diffrax.ForwardMode())))(
        jnp.asarray(cd0s)
    )
    for cd0, gradient in zip(cd0s, gradients, strict=True):
        central = float(impact_range(cd0 + eps) - impact_range(cd0 - eps)) / (2 * eps)
        assert float(gradient) == pytest.approx(central, rel=1e-5)


@pytest.mark.slow  # 110-150 s from a cold compilation cache: CI's second step
def test_reverse_mode_under_vmap_with_a_finished_element():
    """A batch of a climbing and a descending release: the descending one skips the ascent
    segment (it reaches its t1 at once) and takes steps of h = 0 while the other climbs.
    Regression: 1/h there made its reverse-mode gradient NaN."""

    def range_of(cd0, gamma, adjoint=diffrax.RecursiveCheckpointAdjoint()):
        initial = dj.InitialConditions(0.0, 1000.0, 50.0, gamma, 1.0, 5.0)
        return rodas_range(cd0, initial, 1e-8, adjoint)

    cd0s, gammas = jnp.asarray([0.8, 0.8]), jnp.asarray([0.3, -0.3])
    reverse = jax.vmap(jax.grad(range_of))
    forward = jax.vmap(jax.jacfwd(lambda c, g: range_of(c, g, diffrax.ForwardMode())))
    gradients = np.asarray(reverse(cd0s, gammas))
    assert np.all(np.isfinite(gradients))
    np.testing.assert_allclose(gradients, np.asarray(forward(cd0s, gammas)), rtol=1e-8)
    eps = 1e-4
    for gamma, gradient in zip(gammas, gradients, strict=True):
        central = (range_of(0.8 + eps, gamma) - range_of(0.8 - eps, gamma)) / (2 * eps)
        assert gradient == pytest.approx(float(central), rel=1e-5)


def test_config_accepts_rodas5p():
    data = tomllib.loads(dj.io.default_config_path().read_text())
    data["simulation"]["solver"] = "rodas5p"
    scenario = scenario_from_dict(data, dj.io.default_config_path().parent)
    assert scenario.solver == "rodas5p"
    assert isinstance(dj._solvers.resolve_solver(scenario.solver), Rodas5P)
