"""Figures, animation and the exact time derivatives of alpha and gamma they show; the domain
packages leave matplotlib to `debrisjax.plotting`."""

import os
import subprocess
import sys

import diffrax
import numpy as np
import pytest
from PIL import Image

import debrisjax as dj
from debrisjax._derivatives import time_derivatives, trajectory_derivatives
from debrisjax.cli import main
from debrisjax.io import load_scenario
from debrisjax.plotting import animate_flight, plot_flight

PNG = b"\x89PNG\r\n\x1a\n"
SCENARIO = load_scenario(None)


@pytest.fixture(scope="module")
def animated(tmp_path_factory):
    """`debrisjax simulate --animate` of the built-in example."""
    out = tmp_path_factory.mktemp("animated")
    return main(["simulate", "--out", str(out), "--animate"]), out


def test_simulate_writes_figures_and_gif(animated):
    code, out = animated
    assert code == 0
    for name in ("trajectory.png", "time_histories.png"):
        assert (out / name).read_bytes()[:8] == PNG
    with Image.open(out / "flight.gif") as gif:
        assert gif.format == "GIF" and gif.n_frames == 200  # 700+ samples, subsampled


def test_plot_api(tmp_path):
    flight = SCENARIO.simulate()
    derivatives = trajectory_derivatives(
        SCENARIO.dynamics(), SCENARIO.body, SCENARIO.environment(), flight.trajectory
    )
    paths = plot_flight(flight.trajectory, tmp_path / "figs", derivatives)
    assert all(path.read_bytes()[:8] == PNG for path in paths)
    (gif,) = animate_flight(flight.trajectory, 2.0, tmp_path, stem="short", max_frames=12)
    with Image.open(gif) as image:
        assert image.n_frames == 12


def test_domain_packages_do_not_import_matplotlib():
    """Nor the plotting layer (the import direction is plotting -> footprint, safety)."""
    code = (
        "import sys, debrisjax.footprint, debrisjax.safety; "
        "assert not {'matplotlib', 'debrisjax.plotting'} & set(sys.modules)"
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}  # the same debrisjax as here
    subprocess.run([sys.executable, "-c", code], check=True, env=env)


@pytest.fixture(scope="module")
def dense():
    """A descending release sampled every millisecond for 3 s, at tight tolerances."""
    initial = dj.InitialConditions(
        altitude=10_000.0, speed=300.0, flight_path_angle=-0.5, angle_of_attack=0.5, pitch_rate=1.0
    )
    times = np.arange(3000) * 1e-3
    flight = dj.simulate(
        SCENARIO.body,
        initial,
        saveat=times,
        max_time=3.0,
        stepsize_controller=diffrax.PIDController(rtol=1e-12, atol=1e-12),
    )
    env = SCENARIO.environment()
    return flight.trajectory, trajectory_derivatives(
        SCENARIO.dynamics(), SCENARIO.body, env, flight.trajectory
    )


def test_derivatives_match_finite_differences(dense):
    trajectory, d = dense
    h = 1e-3

    def central(y):  # fourth-order central difference
        y = np.asarray(y)[:3000]
        return (-y[4:] + 8 * y[3:-1] - 8 * y[1:-3] + y[:-4]) / (12 * h)

    pairs = [
        ("alpha_dot", trajectory.alpha),
        ("alpha_ddot", d["alpha_dot"]),
        ("alpha_dddot", d["alpha_ddot"]),
        ("gamma_dot", trajectory.gamma),
    ]
    for name, lower in pairs:
        exact = np.asarray(d[name])[2:2998]
        error = np.max(np.abs(exact - central(lower))) / np.max(np.abs(exact))
        assert error < 1e-5, name


def test_vacuum_gamma_dot():
    env = dj.Environment(atmosphere=dj.ConstantDensity(0.0))
    model, g = dj.PlanarModel(), 9.80665
    for gamma, speed in [(0.3, 200.0), (-1.2, 50.0), (2.5, 10.0)]:
        initial = dj.InitialConditions(speed=speed, flight_path_angle=gamma, angle_of_attack=0.2)
        state = model.initial_state(SCENARIO.body, initial, env)
        d = time_derivatives(model, SCENARIO.body, env, 1.0, state)
        assert float(d["gamma_dot"]) == pytest.approx(-g * np.cos(gamma) / speed, rel=1e-12)
        assert float(d["alpha_dot"]) == pytest.approx(g * np.cos(gamma) / speed, rel=1e-12)
