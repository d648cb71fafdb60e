"""debrisjax.sensitivity: Jacobians against finite differences, forward vs reverse mode, the
smoothness check, elasticities, linear propagation against Monte Carlo, footprint gradients
and the `debrisjax sensitivity` command."""

import copy
import csv
import json

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import debrisjax as dj
from debrisjax import sensitivity as ds
from debrisjax.cli import main
from debrisjax.io import scenario_from_dict
from debrisjax.scenario import build_case, parameters, simulate_case

G0 = 9.80665
BASE = {
    "body": {
        "mass": 50.0,
        "length": 1.5,
        "radius": 0.1,
        "cp_cm_distance": 0.08,  # CM_alpha, reference area and inertia are derived
        "aero": {"model": "full_circle", "CD0": 0.5, "CL_alpha": 2.0, "CW": 8.0, "CMq": -5.0},
    },
    "initial": {
        "altitude": 3000.0,
        "speed": 150.0,
        "flight_path_angle": "20 deg",
        "angle_of_attack": "20 deg",
        "pitch_rate": "10 deg/s",
    },
    "wind": {"speed": 5.0},
    "simulation": {"rtol": 1e-12, "atol": 1e-12, "output_step": 0.05},
}
ALL_METRICS = tuple(ds.METRICS)
IMPACT_METRICS = tuple(name for name in ds.METRICS if not ds.METRICS[name].trajectory)


def config(**tables):
    data = copy.deepcopy(BASE)
    for table, values in tables.items():
        data.setdefault(table, {}).update(values)
    return data


@pytest.fixture(scope="module")
def planar():
    return scenario_from_dict(config())


@pytest.fixture(scope="module")
def planar_jacobian(planar):
    return ds.jacobian(planar, metrics=ALL_METRICS)


@pytest.fixture(scope="module")
def freefall():
    return scenario_from_dict(config(simulation={"model": "freefall"}))


def assert_matches_fd(s, check):
    """Every entry within 1e-5 relative of its central difference, in units normalised by the
    parameter and metric scales (elasticity-like); entries below a tenth of their metric's
    largest are compared at 1e-6 of that largest (solver round-off limits the differences of
    the smallest entries, e.g. d impact speed / d CL_alpha, or exact zeros like d range / d x0).
    """
    scale = ds.parameter_scale(s.point)[None, :] / np.maximum(np.abs(s.value), 1.0)[:, None]
    a, b = s.jacobian * scale, check.finite_difference * scale
    largest = np.max(np.abs(b), axis=1, keepdims=True)
    # a parameter at the edge of its range (ground altitude at USSA76's 0 m) has a one-sided
    # difference, with about 4 times the round-off of a central one: 1e-3 there
    relative = np.where(check.one_sided[None, :], 1e-3, 1e-5)
    bound = relative * np.maximum(np.abs(b), 0.1 * largest) + 1e-12
    worst = np.unravel_index(np.argmax(np.abs(a - b) / bound), a.shape)
    assert np.all(np.abs(a - b) <= bound), (s.metrics[worst[0]], s.parameters[worst[1]])
    assert not np.any(check.flags)


def test_planar_jacobian_matches_central_differences(planar, planar_jacobian):
    s = planar_jacobian
    assert s.mode == "forward" and s.jacobian.shape == (len(ALL_METRICS), len(parameters(planar)))
    assert int(s.status) == dj.Status.IMPACT and int(s.full_rotations) == 0
    assert_matches_fd(s, ds.check_smoothness(planar, s, rel_step=1e-4))


def test_derived_inertia_follows_the_mass(planar, planar_jacobian):
    """d range / d mass includes the change of the default inertia, checked against the
    config's own re-derivation (build_case without the inertia)."""
    range_of = jax.jit(
        lambda m: simulate_case(planar, build_case(planar, {"body.mass": m})).impact.x
    )
    h = 1e-4 * 50.0
    fd = (range_of(jnp.asarray(50.0 + h)) - range_of(jnp.asarray(50.0 - h))) / (2 * h)
    s = planar_jacobian
    derivative = s.jacobian[s.metrics.index("impact_x"), s.parameters.index("body.mass")]
    assert derivative == pytest.approx(float(fd), rel=1e-5)
    assert "body.inertia" in planar.derived


@pytest.mark.slow  # 56 s (reverse mode through the sampled trajectory): CI step 2
def test_reverse_mode_differentiates_the_sampled_max_alpha(planar):
    """The samples after impact must not turn reverse-mode cotangents into NaN."""
    params = ("body.aero.CD0", "initial.angle_of_attack")
    forward = ds.jacobian(planar, params, ("max_abs_alpha", "impact_x"), mode="forward")
    reverse = ds.jacobian(planar, params, ("max_abs_alpha", "impact_x"), mode="reverse")
    assert np.all(np.isfinite(reverse.jacobian))
    np.testing.assert_allclose(reverse.jacobian, forward.jacobian, rtol=1e-9, atol=1e-12)


@pytest.mark.slow  # 63 s (forward and reverse Jacobians of the freefall model): CI step 2
def test_freefall_jacobian_and_forward_reverse_agree(freefall):
    forward = ds.jacobian(freefall, metrics=IMPACT_METRICS, mode="forward")
    reverse = ds.jacobian(freefall, metrics=IMPACT_METRICS, mode="reverse")
    assert reverse.mode == "reverse"
    np.testing.assert_allclose(forward.value, reverse.value, rtol=1e-14)
    scale = np.max(np.abs(forward.jacobian), axis=1, keepdims=True)
    difference = np.abs(forward.jacobian - reverse.jacobian)
    assert np.all(difference <= 1e-10 * np.abs(reverse.jacobian) + 1e-13 * scale)
    assert_matches_fd(forward, ds.check_smoothness(freefall, forward, rel_step=1e-4))


def test_regime_switch_is_flagged(planar):
    """At the pitch rate where the body first makes a full turn relative to the flow before
    impact (the oscillation/rotation switch), the q0 column is flagged 'regime'."""
    q = np.radians(np.linspace(600.0, 800.0, 64))
    for _ in range(2):
        turns = ds.metric_values(planar, {"initial.pitch_rate": q})["full_rotations"]
        j = int(np.argmax(turns >= 1))
        assert turns[0] == 0 and j > 0
        q = np.linspace(q[j - 1], q[j], 64)
    switch = 0.5 * (q[0] + q[-1])
    s = ds.jacobian(planar, metrics=ALL_METRICS, values={"initial.pitch_rate": switch})
    check = ds.check_smoothness(planar, s)
    column = check.flags[:, s.parameters.index("initial.pitch_rate")]
    assert np.all(column & ds.FLAG_REGIME)
    assert "regime" in ds.flag_label(column[0]).split("+")
    # the turn is made or not within the step: the difference sees a jump of one turn
    jq = s.parameters.index("initial.pitch_rate")
    jump = check.finite_difference[s.metrics.index("turns"), jq] * 2 * check.steps[jq]
    assert jump == pytest.approx(1.0, abs=0.05)


def test_smoothness_flags_rules():
    derivative = np.array([[1.0, 2.0, 0.0, 5.0]])
    fd = np.array([[1.0 + 1e-4, 2.5, 1e-9, 5.0]])
    point = np.array([1.0, 1.0, 0.0, 1.0])
    rotations = np.array([[0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 1]])
    status = np.zeros((4, 3), int)
    status[2, 0] = dj.Status.MAX_TIME
    flags = ds.smoothness_flags(
        derivative, fd, point, np.array([1.0]), rotations, status, tolerance=1e-2, noise=1e-6
    )
    assert flags.tolist() == [[0, ds.FLAG_MISMATCH, ds.FLAG_STATUS, ds.FLAG_REGIME]]
    assert ds.flag_label(ds.FLAG_MISMATCH | ds.FLAG_REGIME) == "mismatch+regime"
    assert ds.flag_label(0) == ""
    np.testing.assert_allclose(ds.fd_steps(np.array([0.0, -20.0, 1e4]), 1e-3), [1e-3, 0.02, 10.0])
    with pytest.raises(ValueError, match="rel_step"):
        ds.fd_steps(np.ones(1), 2.0)


def test_elasticity_of_a_vacuum_parabola():
    """In vacuum the range R = V c (V s + sqrt(V^2 s^2 + 2 g h)) / g, s = sin(gamma0),
    c = cos(gamma0): its elasticity to V0 is V/R dR/dV, checked for 3 fragments at once."""
    data = config(atmosphere={"model": "constant", "density": 0.0}, wind={"speed": 0.0})
    data["simulation"] = {"rtol": 1e-12, "atol": 1e-12}
    vacuum = scenario_from_dict(data)
    speeds = np.array([100.0, 200.0, 300.0])
    names = ("initial.speed", "initial.flight_path_angle", "initial.x")
    s = ds.jacobian(
        vacuum, names, ("impact_range", "impact_speed"), values={"initial.speed": speeds}
    )
    assert s.jacobian.shape == (3, 2, 3) and s.mode == "forward"
    gamma, h = np.radians(20.0), 3000.0
    sn, cs = np.sin(gamma), np.cos(gamma)
    root = np.sqrt(speeds**2 * sn**2 + 2 * G0 * h)
    R = speeds * cs * (speeds * sn + root) / G0
    dR = cs * (speeds * sn + root) / G0 + speeds * cs * (sn + speeds * sn**2 / root) / G0
    e = ds.elasticities(s)
    np.testing.assert_allclose(s.value[:, 0], R, rtol=1e-9)
    np.testing.assert_allclose(s.jacobian[:, 0, 0], dR, rtol=1e-8)
    np.testing.assert_allclose(e[:, 0, 0], speeds / R * dR, rtol=1e-8)
    speed = np.sqrt(speeds**2 + 2 * G0 * h)
    np.testing.assert_allclose(e[:, 1, 0], speeds**2 / speed**2, rtol=1e-8)
    np.testing.assert_array_equal(e[:, :, 2], 0.0)  # x0 = 0: no relative change
    rows = ds.ranked_table(jax.tree_util.tree_map(lambda x: x[0], s))
    assert [r["parameter"] for r in rows[:3]] == [
        "initial.speed",
        "initial.flight_path_angle",
        "initial.x",
    ]
    assert rows[0]["elasticity"] == pytest.approx(e[0, 0, 0])
    with pytest.raises(ValueError, match="one fragment"):
        ds.ranked_table(s)


DISPERSED = config(
    simulation={"rtol": 1e-8, "atol": 1e-8},
    dispersion={
        "body.aero.CD0": {"dist": "normal", "std": 0.01},
        "initial.speed": {"dist": "normal", "std": "1 m/s"},
    },
)


@pytest.fixture(scope="module")
def dispersed():
    return scenario_from_dict(DISPERSED)


@pytest.mark.slow  # 42 s in CI (a 2000-fall Monte Carlo run): CI step 2
def test_linear_covariance_matches_monte_carlo(dispersed):
    linear = ds.linear_covariance(dispersed)
    assert linear.parameters == ("body.aero.CD0", "initial.speed")
    np.testing.assert_allclose(np.diag(linear.input_covariance), [1e-4, 1.0])
    mc = ds.compare_monte_carlo(dispersed, linear, samples=2000, seed=1)
    assert mc.samples == 2000
    low, high = ds.chi2_interval(1999, 0.99)
    assert np.all((np.diag(mc.ratio) > low) & (np.diag(mc.ratio) < high)), np.diag(mc.ratio)
    assert np.all(mc.within)
    off = ~np.eye(3, dtype=bool)  # covariances: within 3 sampling errors
    assert np.all(np.abs(mc.ratio[off] - 1.0) < 3.0 * mc.ratio_stderr[off])
    with pytest.raises(ValueError, match="not a Monte Carlo output"):
        ds.compare_monte_carlo(dispersed, ds.linear_covariance(dispersed, ("max_abs_alpha",)))


def test_chi2_interval():
    """Against scipy's chi-square quantiles."""
    from scipy.stats import chi2

    for dof in (100, 1999):
        expected = chi2.ppf([0.005, 0.995], dof) / dof
        np.testing.assert_allclose(ds.chi2_interval(dof, 0.99), expected, rtol=1e-3)


@pytest.mark.slow  # CI's slow step: the default suite's 15-minute budget
def test_gradient_of_mean_range_matches_common_random_numbers(dispersed):
    grad = ds.footprint_gradient(dispersed, "impact_range", "mean", samples=32, seed=3)
    assert grad.samples == 32 and set(grad.gradient) == {"body.aero.CD0", "initial.speed"}
    h = 1e-4
    values = []
    for sign in (1, -1):
        dispersion = _shift_loc(dispersed.dispersion, "body.aero.CD0", sign * h)
        values.append(ds.footprint_gradient(dispersed, dispersion=dispersion, samples=32, seed=3))
    fd = (values[0].value - values[1].value) / (2 * h)
    assert grad.gradient["body.aero.CD0"]["loc"] == pytest.approx(fd, rel=1e-5)
    assert grad.gradient["body.aero.CD0"]["loc"] < 0  # more drag, shorter range
    single = ds.jacobian(dispersed, ("body.aero.CD0",), ("impact_range",))
    # the ensemble mean's slope is close to the nominal slope for a small dispersion
    assert grad.gradient["body.aero.CD0"]["loc"] == pytest.approx(single.jacobian[0, 0], rel=0.05)


def _shift_loc(dispersion, name, delta):
    index = [group[0] for group in dispersion.groups].index(name)
    return eqx.tree_at(
        lambda d: d.distributions[index].loc, dispersion, replace_fn=lambda x: x + delta
    )


def test_choose_mode():
    assert ds.choose_mode("auto", 10, 1) == "forward"
    assert ds.choose_mode("auto", 12, 1) == "reverse"
    assert ds.choose_mode("auto", 20, 6) == "forward"
    assert ds.choose_mode("reverse", 1, 10) == "reverse"
    with pytest.raises(ValueError, match="mode = 'sideways'"):
        ds.choose_mode("sideways", 1, 1)


def test_unknown_names_are_refused(planar):
    with pytest.raises(ValueError, match="'range' is not a metric"):
        ds.jacobian(planar, metrics=("range",))
    with pytest.raises(ValueError, match="did you mean 'body.aero.CD0'"):
        ds.jacobian(planar, ("body.aero.cd0",))


def _toml(data, prefix=""):
    """A config dict as TOML (tables, numbers, strings and inline dispersion tables)."""
    lines, tables = [], []
    for key, value in data.items():
        if isinstance(value, dict) and "dist" not in value:
            tables.append((key, value))
        elif isinstance(value, dict):
            inner = ", ".join(f"{k} = {json.dumps(v)}" for k, v in value.items())
            lines.append(f'"{key}" = {{ {inner} }}')
        else:
            lines.append(f"{key} = {json.dumps(value)}")
    out = [f"[{prefix}]"] if prefix and lines else []
    out += lines
    for key, value in tables:
        out.append(_toml(value, f"{prefix}.{key}" if prefix else key))
    return "\n".join(out)


@pytest.fixture(scope="module")
def cli(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sensitivity")
    path = folder / "case.toml"
    path.write_text(_toml(DISPERSED) + "\n")
    out = folder / "out"
    argv = ["sensitivity", str(path), "--out", str(out), "--metrics", "impact_x,impact_time"]
    code = main([*argv, "--params", "body.aero.CD0,initial.speed"])
    return code, path, out


def test_cli_writes_the_table(cli, capsys):
    code, _, out = cli
    assert code == 0
    with open(out / "sensitivity.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["metric", "parameter", "value", "derivative", "elasticity", "flag"]
    assert [(r["metric"], r["parameter"]) for r in rows[:2]] == [
        ("impact_x", "initial.speed"),
        ("impact_x", "body.aero.CD0"),
    ]
    assert all(r["flag"] == "" for r in rows)
    assert float(rows[1]["derivative"]) < 0
    text = (out / "sensitivity.md").read_text()
    assert "| impact_x | initial.speed |" in text
    linear = json.loads((out / "linear_covariance.json").read_text())
    assert linear["parameters"] == ["body.aero.CD0", "initial.speed"]
    assert np.shape(linear["covariance"]) == (2, 2) and linear["monte_carlo"] is None
    assert (out / "tornado.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--metrics", "range"], "'range' is not a metric"),
        (["--params", "body.aero.cd0"], "did you mean 'body.aero.CD0'"),
        (["--fd-step", "2"], "--fd-step 2.0: must be a relative step in (0, 1)"),
        (["--monte-carlo", "10", "--metrics", "max_abs_alpha"], "not a Monte Carlo output"),
    ],
)
def test_cli_errors(cli, capsys, extra, message):
    _, path, out = cli
    assert main(["sensitivity", str(path), "--out", str(out), *extra]) == 2
    assert message in capsys.readouterr().err


def test_tornado_plot(tmp_path):
    from debrisjax.plotting import plot_tornado

    rows = [
        {"metric": "impact_range", "parameter": "body.mass", "elasticity": 0.3, "flag": ""},
        {
            "metric": "impact_range",
            "parameter": "body.aero.CD0",
            "elasticity": -0.3,
            "flag": "regime",
        },
        {"metric": "impact_time", "parameter": "body.mass", "elasticity": float("nan"), "flag": ""},
    ]
    path = plot_tornado(rows, tmp_path / "tornado.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
