"""ThirdOrderModel (docs/model.md section 3b) against FreefallModel."""

import diffrax
import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.optimize import brentq

import debrisjax as dj

CD0, CL_ALPHA, CW, CM_ALPHA, CMQ = 0.5, 2.0, 10.0, -1.0, -20.0
BODY = dj.Body(100.0, 2.0, 0.25, dj.FullCircleAero(CD0, CL_ALPHA, CW, CM_ALPHA, CMQ))
RHO = 0.5
ATMOSPHERE = dj.ConstantDensity(jnp.asarray(RHO))
ENV = dj.Environment(ATMOSPHERE)
V0, ALPHA0, OMEGA0 = 200.0, 0.2, -3.0
INITIAL = dj.InitialConditions(0.0, 3000.0, V0, 0.3, ALPHA0, OMEGA0)
# Dense before the first branch point (t = 0.0218 s), then every 0.05 s.
TIMES = jnp.concatenate([jnp.linspace(0.0, 0.021, 22), jnp.linspace(0.05, 30.0, 600)])
TIGHT = dict(stepsize_controller=diffrax.PIDController(rtol=1e-12, atol=1e-12), max_time=60.0)
K = RHO * BODY.reference_area / (2 * BODY.mass)
QA = RHO * BODY.reference_area * BODY.length / (2 * BODY.inertia)


def p_q(alpha, alpha_dot):
    """P and Q of docs/model.md section 3b, with C_L' of the full-circle law written out."""
    c_l, c_d, c_m = BODY.aero.coefficients(alpha)
    dc_l = CL_ALPHA * jnp.cos(2 * alpha)
    half_l = BODY.length / 2
    p = QA * c_m + K**2 * c_l * c_d + half_l * QA * CMQ * K * c_l
    q = K * dc_l * alpha_dot - half_l * QA * CMQ * alpha_dot
    return p, q


def freefall_alpha_dot(state):
    alpha = state.theta - state.gamma
    return state.q - K * state.speed * BODY.aero.coefficients(alpha)[0]


def branch_times(initial, t_max=30.0):
    """Zeros of 2 P V - Q along a FreefallModel solve from `initial` (the oracle): dense
    output of a tight diffrax solve, brackets on a fine grid, then brentq."""
    model = dj.FreefallModel()
    sol = diffrax.diffeqsolve(
        diffrax.ODETerm(lambda t, s, a: model.vector_field(t, s, BODY, ENV)),
        diffrax.Tsit5(),
        0.0,
        t_max,
        None,
        model.initial_state(BODY, initial, ENV),
        stepsize_controller=diffrax.PIDController(rtol=1e-13, atol=1e-13),
        saveat=diffrax.SaveAt(dense=True),
        max_steps=200000,
    )

    @jax.jit
    def f(t):
        state = sol.evaluate(t)
        p, q = p_q(state.theta - state.gamma, freefall_alpha_dot(state))
        return 2 * p * state.speed - q

    grid = np.linspace(0.0, t_max, 30001)
    values = np.asarray(jax.vmap(f)(jnp.asarray(grid)))
    brackets = np.nonzero(np.sign(values[1:]) != np.sign(values[:-1]))[0]
    return np.array(
        [brentq(lambda t: float(f(t)), grid[i], grid[i + 1], xtol=1e-14) for i in brackets]
    )


@pytest.fixture(scope="module")
def freefall():
    return dj.simulate(
        BODY,
        INITIAL,
        dj.Environment(atmosphere=ATMOSPHERE),
        model=dj.FreefallModel(),
        saveat=TIMES,
        **TIGHT,
    )


def relative_error(numerical, exact):
    return np.max(np.abs(numerical - exact)) / np.max(np.abs(exact))


@pytest.mark.slow  # CI's slow step: the default suite's 15-minute budget
def test_physical_branch_follows_freefall(freefall):
    flight = dj.simulate(
        BODY,
        INITIAL,
        dj.Environment(atmosphere=ATMOSPHERE),
        model=dj.ThirdOrderModel(),
        saveat=TIMES,
        **TIGHT,
    )
    assert dj.Status(int(flight.impact.status)) is dj.Status.IMPACT
    assert dj.matching_label(BODY, INITIAL, ENV) == "minus"
    third, free = flight.trajectory, freefall.trajectory
    n = int(np.sum(np.asarray(third.valid))) - 1
    assert n == int(np.sum(np.asarray(free.valid))) - 1
    t = np.asarray(TIMES)[:n]
    first = branch_times(INITIAL)[0]
    before, after = t < first, t >= first
    alpha_3, alpha_f = np.asarray(third.alpha)[:n], np.asarray(free.alpha)[:n]
    z_3, z_f = np.asarray(third.z)[:n], np.asarray(free.z)[:n]
    assert not np.any(np.isnan(np.asarray(third.state.alpha)))
    assert before.sum() > 20
    # Measured (tsit5, rtol = atol = 1e-12), relative max errors: before the first branch
    # point alpha 1.0e-12, Z 8e-16; after it (68 branch points in this fall) alpha 5.3e-6,
    # Z 1.7e-4, X 5.0e-4, true airspeed 2.2e-4 (sqrt(rtol) per branch point, accumulated;
    # at rtol = 1e-10: 9e-5, 5.5e-4, 1.6e-3, 1.5e-3); impact time 2.1e-3 s later.
    assert relative_error(alpha_3[before], alpha_f[before]) < 1e-8
    assert relative_error(z_3[before], z_f[before]) < 1e-8
    assert relative_error(alpha_3[after], alpha_f[after]) < 2e-5
    assert relative_error(z_3[after], z_f[after]) < 5e-4
    impact_3, impact_f = flight.impact, freefall.impact
    assert float(impact_3.time) == pytest.approx(float(impact_f.time), rel=5e-4)
    assert float(impact_3.x) == pytest.approx(float(impact_f.x), rel=2e-3)
    assert float(impact_3.speed) == pytest.approx(float(impact_f.speed), rel=2e-3)


@pytest.mark.parametrize("branch", ["minus", "plus"])
def test_fixed_labels_end_at_branch_point(branch):
    flight = dj.simulate(
        BODY,
        INITIAL,
        dj.Environment(atmosphere=ATMOSPHERE),
        model=dj.ThirdOrderModel(branch),
        **TIGHT,
    )
    assert dj.Status(int(flight.impact.status)) is dj.Status.BRANCH_POINT
    impact = flight.impact
    assert all(np.isfinite(float(getattr(impact, f))) for f in ("time", "x", "speed", "validity"))
    if branch == dj.matching_label(BODY, INITIAL, ENV):
        initial = INITIAL
    else:
        # The other label starts on the other root V1 = Q0/P0 - V0 (104.9 m/s here) with the
        # same alpha, alpha': a FreefallModel fall from V1 and omega1 = alpha'0 + k V1 C_L.
        c_l = float(BODY.aero.coefficients(ALPHA0)[0])
        alpha_dot0 = OMEGA0 - K * V0 * c_l
        p0, q0 = (float(x) for x in p_q(ALPHA0, alpha_dot0))
        v1 = q0 / p0 - V0
        assert 100.0 < v1 < 110.0
        initial = dj.InitialConditions(0.0, 3000.0, v1, 0.3, ALPHA0, alpha_dot0 + K * v1 * c_l)
    # Measured: the branch-point time matches the oracle's zero of 2 P V - Q to 1.9e-7 s on
    # the matching label ("minus", t = 0.0218 s) and 3.0e-6 s on the other ("plus", t = 0.627 s).
    assert float(impact.time) == pytest.approx(branch_times(initial, 3.0)[0], abs=1e-5)
    if initial is INITIAL:
        assert float(impact.time) == pytest.approx(branch_times(initial, 3.0)[0], abs=1e-6)


def test_environment_checks():
    with pytest.raises(ValueError, match="ConstantDensity"):
        dj.simulate(BODY, INITIAL, model=dj.ThirdOrderModel())
    with pytest.raises(ValueError, match="uniform gravity"):
        dj.simulate(
            BODY,
            INITIAL,
            dj.Environment(atmosphere=ATMOSPHERE, gravity=dj.InverseSquareGravity()),
            model=dj.ThirdOrderModel(),
        )
    with pytest.raises(ValueError, match="branch"):
        dj.ThirdOrderModel("both")


def test_cli_reports_the_matching_label_and_branch_point(tmp_path):
    """`debrisjax simulate` of a fixed-label run: status branch_point, its time, and the label
    whose root is V0 at t = 0."""
    import json

    from debrisjax.cli import main

    config = tmp_path / "third_order.toml"
    config.write_text(
        """
[body]
preset = "sounding_rocket_stage"
[body.aero]
model = "linear"
CD0 = 0.4
CL_alpha = 2.0
CM_alpha = -0.1
[initial]
altitude = "10 km"
speed = "300 m/s"
flight_path_angle = "30 deg"
angle_of_attack = "5 deg"
[atmosphere]
model = "constant"
density = "0.4 kg/m^3"
[simulation]
model = "freefall_third_order"
branch = "minus"
max_time = "20 s"
output_step = "1 s"
"""
    )
    assert main(["simulate", str(config), "--out", str(tmp_path), "--no-plots"]) == 1
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["status"] == "branch_point"
    assert summary["branch"] == "minus"
    assert summary["label_matching_v0"] in ("plus", "minus")
    assert summary["branch_point_time_s"] == summary["impact_time_s"] > 0
