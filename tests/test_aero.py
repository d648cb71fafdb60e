"""Tests of the aerodynamic models against independent oracles (closed forms, scipy, limits)."""

import math
import pathlib

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline

from debrisjax.aero import (
    AbstractAero,
    ConstantDragAero,
    FullCircleAero,
    LinearAero,
    TabulatedAero,
)

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "debrisjax" / "examples"
NICE = FullCircleAero(CD0=0.3, CL_alpha=2.0, CW=10.0, CM_alpha=-0.7, CMq=-5.0)
ALPHA = np.linspace(-7.0, 7.0, 1401)


def _components(model, i):
    return lambda a: model.coefficients(a)[i]


def test_public_api():
    for cls in (FullCircleAero, LinearAero, TabulatedAero, ConstantDragAero):
        assert issubclass(cls, AbstractAero)
    assert all(np.asarray(c).dtype == np.float64 for c in NICE.coefficients(0.3))


# ---------------------------------------------------------------- FullCircleAero


@settings(max_examples=60, deadline=None)
@given(
    alpha=st.floats(-50.0, 50.0),
    turns=st.integers(-3, 3),
    CD0=st.floats(0.0, 2.0),
    CL_alpha=st.floats(0.0, 10.0),
    CW=st.floats(0.0, 20.0),
    CM_alpha=st.floats(-5.0, 5.0),
)
def test_full_circle_periodic(alpha, turns, CD0, CL_alpha, CW, CM_alpha):
    model = FullCircleAero(CD0, CL_alpha, CW, CM_alpha)
    here = model.coefficients(alpha)
    there = model.coefficients(alpha + 2 * math.pi * turns)
    np.testing.assert_allclose(here, there, rtol=0, atol=1e-11)


def test_full_circle_closed_form():
    s, c = np.sin(ALPHA), np.cos(ALPHA)
    C_L, C_D, C_M = NICE.coefficients(ALPHA)
    np.testing.assert_allclose(C_L, 2.0 * s * c, atol=1e-14)
    np.testing.assert_allclose(C_D, 0.3 + 2.0 * s**2 + 10.0 * np.abs(s) ** 3, atol=1e-13)
    np.testing.assert_allclose(C_M, -0.7 * s, atol=1e-14)


def test_full_circle_small_angle_limits():
    # C_L/a = CL_alpha (1 - 2 a^2/3), C_D = CD0 + CL_alpha a^2 + O(a^3),
    # C_M/a = CM_alpha (1 - a^2/6)
    a = np.array([1e-2, 5e-3, 2.5e-3, 1.25e-3])
    C_L, C_D, C_M = (np.asarray(v) for v in NICE.coefficients(a))
    np.testing.assert_allclose((C_L / a - 2.0) / a**2, -2.0 * 2 / 3, rtol=1e-3)
    np.testing.assert_allclose((C_D - 0.3) / a**2, 2.0, rtol=0.06)  # + CW |a|, 10 a / 2 <= 5 %
    np.testing.assert_allclose((C_M / a + 0.7) / a**2, 0.7 / 6, rtol=1e-3)
    assert np.all(np.diff(np.abs(C_D - 0.3)) < 0)


def test_full_circle_zero_lift_and_broadside_drag():
    quarter = np.deg2rad([0.0, 90.0, 180.0, 270.0, 360.0])
    np.testing.assert_allclose(NICE.coefficients(quarter)[0], 0.0, atol=1e-14)
    grid = np.deg2rad(np.linspace(0.0, 180.0, 1801))
    C_D = np.asarray(NICE.coefficients(grid)[1])
    assert np.all(C_D > 0.0)
    assert grid[np.argmax(C_D)] == pytest.approx(math.pi / 2)
    assert C_D.max() == pytest.approx(0.3 + 2.0 + 10.0)


@pytest.mark.parametrize("alpha_deg", [0.0, 90.0, 180.0, 270.0, -180.0, 37.0])
def test_full_circle_derivatives_finite(alpha_deg):
    a = math.radians(alpha_deg)
    for i in range(3):
        f = _components(NICE, i)
        assert np.isfinite(jax.grad(f)(a))
        assert np.isfinite(jax.hessian(f)(a))
    # at 0 the wake term s^2 |s| has zero first and second derivative: C_D'' = 2 CL_alpha
    assert jax.hessian(_components(NICE, 1))(0.0) == pytest.approx(4.0)


def test_from_cp_cm_distance_stability():
    model = FullCircleAero.from_cp_cm_distance(0.3, 2.0, 10.0, cp_cm_distance=0.5, length=4.0)
    assert float(model.CM_alpha) == pytest.approx(-2.0 * 0.5 / 4.0)
    dCM = jax.grad(_components(model, 2))
    assert dCM(0.0) < 0.0
    assert dCM(math.pi) > 0.0
    with pytest.raises(ValueError, match="body.length"):
        FullCircleAero.from_cp_cm_distance(0.3, 2.0, 10.0, cp_cm_distance=0.5, length=0.0)


def test_vmap_jit_and_grad_over_models():
    models = [FullCircleAero(0.1 * k, 2.0 + k, 5.0, -0.5 * k, -1.0) for k in range(4)]
    stacked = jax.tree_util.tree_map(lambda *x: jnp.stack(x), *models)
    alpha = 0.4
    batched = jax.jit(jax.vmap(lambda m: jnp.stack(m.coefficients(alpha))))(stacked)
    expected = np.stack([np.stack(m.coefficients(alpha)) for m in models])
    np.testing.assert_allclose(batched, expected, rtol=1e-14)

    def drag(CD0):
        return FullCircleAero(CD0, 2.0, 5.0, -0.5).coefficients(alpha)[1]

    assert jax.grad(drag)(0.2) == pytest.approx(1.0)
    assert jax.jit(jax.grad(drag))(0.2) == pytest.approx(1.0)
    grads = jax.grad(lambda m: m.coefficients(alpha)[1])(models[1])
    assert float(grads.CL_alpha) == pytest.approx(math.sin(alpha) ** 2)
    assert float(grads.CW) == pytest.approx(abs(math.sin(alpha)) ** 3)


def test_coefficients_at_sin_cos_equal_coefficients_at_alpha():
    """The planar equations pass (sin alpha, cos alpha): the full-circle law's own formulas
    and the default (atan2, then `coefficients`) of the other laws equal `coefficients` at
    alpha in (-pi, pi]."""
    alpha = np.linspace(-math.pi, math.pi, 721)[1:]
    models = [
        NICE,
        LinearAero(CD0=0.4, CL_alpha=3.0, CM_alpha=-1.5),
        ConstantDragAero(1.1),
        TabulatedAero.from_csv(EXAMPLE / "flat_plate_aero.csv"),
    ]
    for model in models:
        direct = model.coefficients_at(jnp.sin(alpha), jnp.cos(alpha))
        np.testing.assert_allclose(direct, model.coefficients(alpha), rtol=1e-13, atol=1e-14)


# ---------------------------------------------------------------- LinearAero, ConstantDragAero


def test_linear_exact():
    model = LinearAero(CD0=0.4, CL_alpha=3.0, CM_alpha=-1.5, CMq=-2.0)
    a = np.array([-0.2, 0.0, 0.1, 7.0])  # not periodic: 7 rad stays 7 rad
    C_L, C_D, C_M = model.coefficients(a)
    np.testing.assert_array_equal(C_L, 3.0 * a)
    np.testing.assert_array_equal(C_D, np.full(4, 0.4))
    np.testing.assert_array_equal(C_M, -1.5 * a)
    assert float(model.CMq) == -2.0
    assert jax.grad(_components(model, 0))(0.3) == pytest.approx(3.0)


def test_constant_drag():
    model = ConstantDragAero(1.1)
    C_L, C_D, C_M = model.coefficients(np.linspace(-4.0, 4.0, 9))
    np.testing.assert_array_equal(C_L, 0.0)
    np.testing.assert_array_equal(C_D, 1.1)
    np.testing.assert_array_equal(C_M, 0.0)
    assert float(model.CMq) == 0.0
    assert jax.grad(lambda cd: ConstantDragAero(cd).coefficients(0.3)[1])(1.1) == 1.0
    with pytest.raises(ValueError, match=r"body\.aero\.CD = -0\.1 is not valid: .* \[0, 1000\]"):
        ConstantDragAero(-0.1)
    assert float(ConstantDragAero(0.0).coefficients(0.3)[1]) == 0.0  # a vacuum fall, as CD0 = 0


@pytest.mark.parametrize(
    ("make", "pattern"),
    [
        (lambda: FullCircleAero(-0.1, 2.0, 1.0, -0.5), r"body\.aero\.CD0 = -0\.1"),
        (lambda: FullCircleAero(0.1, 2.0, 1.0, -0.5, CMq=0.5), r"body\.aero\.CMq = 0\.5"),
        (lambda: FullCircleAero(0.1, -2.0, 1.0, -0.5), r"body\.aero\.CL_alpha = -2\.0"),
        (lambda: FullCircleAero(0.1, 2.0, -1.0, -0.5), r"body\.aero\.CW = -1\.0"),
        (lambda: FullCircleAero(0.1, 2.0, 1.0, math.nan), r"body\.aero\.CM_alpha = nan"),
        (lambda: FullCircleAero(math.nan, 2.0, 1.0, 0.0), r"body\.aero\.CD0 = nan"),
        (lambda: LinearAero(-0.1, 2.0, -0.5), r"body\.aero\.CD0 = -0\.1"),
        (lambda: LinearAero(0.1, 2.0, -0.5, CMq=1.0), r"body\.aero\.CMq = 1\.0"),
        (lambda: ConstantDragAero(math.nan), r"body\.aero\.CD = nan"),
        (lambda: TabulatedAero(*_table(8, 0), CMq=0.1), r"body\.aero\.CMq = 0\.1"),
    ],
)
def test_validation_errors(make, pattern):
    with pytest.raises(ValueError, match=pattern):
        make()


def test_validation_skipped_for_tracers():
    # inside jit the values are tracers: no error raised, the law is evaluated as written
    out = jax.jit(lambda c: FullCircleAero(c, 2.0, 1.0, 0.0).coefficients(0.0)[1])(-1.0)
    assert out == -1.0


# ---------------------------------------------------------------- TabulatedAero


def _table(n, seed, start=None):
    """A random non-uniform table covering the full circle (its gap across 360 deg no wider
    than its largest spacing): alpha_deg, CL, CD (> 0, far enough from 0 that the spline stays
    positive between sparse rows), CM."""
    rng = np.random.default_rng(seed)
    low = 0.0 if start is None else start + 2.5
    while True:
        alpha = np.sort(rng.choice(np.arange(low, 360.0, 2.5), size=n, replace=False))
        if start is not None:
            alpha[0] = start
        if alpha[0] + 360.0 - alpha[-1] <= np.max(np.diff(alpha)):
            break
    return alpha, rng.normal(size=n), 10.0 + rng.random(n), rng.normal(size=n)


def _oracle(alpha_deg, *columns):
    x = np.deg2rad(alpha_deg)
    xe = np.append(x, x[0] + 2 * math.pi)
    return [
        CubicSpline(xe, np.append(y, y[0]), bc_type="periodic", extrapolate="periodic")
        for y in columns
    ]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_tabulated_matches_scipy(seed):
    table = _table(23, seed, start=None if seed else 0.0)
    model = TabulatedAero(*table)
    splines = _oracle(*table)
    a = np.linspace(-10.0, 10.0, 4001)
    for i, spline in enumerate(splines):
        np.testing.assert_allclose(model.coefficients(a)[i], spline(a), rtol=0, atol=1e-12)
        d1 = jax.vmap(jax.grad(_components(model, i)))(a)
        d2 = jax.vmap(jax.hessian(_components(model, i)))(a)
        scale = np.max(np.abs(spline(a, 2)))
        np.testing.assert_allclose(d1, spline(a, 1), rtol=0, atol=1e-10 * scale)
        np.testing.assert_allclose(d2, spline(a, 2), rtol=0, atol=1e-10 * scale)


@pytest.mark.parametrize("start", [0.0, 17.5])
def test_tabulated_c2_across_wrap(start):
    model = TabulatedAero(*_table(12, 5, start=start))
    eps = 1e-9
    for i in range(3):
        f = _components(model, i)
        for a in (math.radians(start), 0.0, 2 * math.pi):  # first knot and the 0/360 seam
            for g in (f, jax.grad(f), jax.hessian(f)):
                left, right = float(g(a - eps)), float(g(a + eps))
                assert abs(left - right) < 1e-5 * (1.0 + abs(left))
        np.testing.assert_allclose(f(0.0), f(2 * math.pi), rtol=0, atol=1e-14)
        np.testing.assert_allclose(f(-2 * math.pi), f(0.0), rtol=0, atol=1e-14)


def _smooth(a):
    return np.exp(np.sin(a)), 1.0 + np.cos(a - 0.3) ** 2, np.sin(2 * a) / (2.0 + np.cos(a))


def test_tabulated_order_four():
    fine = np.linspace(0.0, 2 * math.pi, 20001)
    errors = []
    for step in (10.0, 5.0):
        alpha_deg = np.arange(0.0, 360.0, step)
        model = TabulatedAero(alpha_deg, *_smooth(np.deg2rad(alpha_deg)))
        got = np.stack(model.coefficients(fine))
        errors.append(np.max(np.abs(got - np.stack(_smooth(fine))), axis=1))
    ratio = errors[0] / errors[1]
    assert np.all(errors[1] < 1e-5)
    assert np.all((ratio > 13.0) & (ratio < 19.0)), ratio


def test_tabulated_grad_matches_finite_differences():
    model = TabulatedAero(*_table(15, 3))
    a = np.random.default_rng(4).uniform(-7.0, 7.0, 25)
    h = 1e-6
    for i in range(3):
        f = _components(model, i)
        fd = (np.asarray(f(a + h)) - np.asarray(f(a - h))) / (2 * h)
        np.testing.assert_allclose(jax.vmap(jax.grad(f))(a), fd, rtol=1e-6, atol=1e-6)


def test_tabulated_traced_table_vmap_and_grad():
    table = _table(10, 6)
    a = np.linspace(-1.0, 8.0, 7)
    expected = np.stack(TabulatedAero(*table).coefficients(a))
    traced = jax.jit(lambda *t: jnp.stack(TabulatedAero(*t).coefficients(a)))(*table)
    np.testing.assert_allclose(traced, expected, rtol=0, atol=1e-12)
    # C_D is linear in the CD column and a spline reproduces constants: weights sum to 1
    weights = jax.grad(
        lambda cd: TabulatedAero(table[0], table[1], cd, table[3]).coefficients(0.7)[1]
    )(table[2])
    assert float(jnp.sum(weights)) == pytest.approx(1.0, abs=1e-12)
    models = [TabulatedAero(*_table(10, s)) for s in (7, 8, 9)]
    stacked = jax.tree_util.tree_map(lambda *x: jnp.stack(x), *models)
    batched = jax.vmap(lambda m: jnp.stack(m.coefficients(a)))(stacked)
    np.testing.assert_allclose(batched, [np.stack(m.coefficients(a)) for m in models], atol=1e-13)


def test_tabulated_constructor_errors():
    alpha, CL, CD, CM = _table(8, 0)
    with pytest.raises(ValueError, match="1-D arrays of one length"):
        TabulatedAero(alpha, CL[:-1], CD, CM)
    with pytest.raises(ValueError, match=r"entry 2: alpha_deg = .* strictly increasing"):
        TabulatedAero(alpha[[0, 1, 1, 3, 4, 5, 6, 7]], CL, CD, CM)
    with pytest.raises(ValueError, match=r"entry 3: CD = -1 is negative"):
        TabulatedAero(alpha, CL, np.where(np.arange(8) == 3, -1.0, CD), CM)
    with pytest.raises(ValueError, match="3 angles on the circle .*at least 4"):
        TabulatedAero([0.0, 120.0, 240.0], CL[:3], CD[:3], CM[:3])


def _write(tmp_path, text, name="table.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_csv_round_trip(tmp_path):
    alpha, CL, CD, CM = _table(13, 11)
    rows = "\n".join(
        ", ".join(repr(float(v)) for v in (l, a, m, d)) + ", x"
        for a, l, d, m in zip(alpha, CL, CD, CM, strict=True)
    )
    header = "# a comment\n\nCL, alpha_deg, CM, CD, note\n  # indented comment\n"
    path = _write(tmp_path, header + rows + "\n")
    a = np.linspace(-3.0, 9.0, 301)
    np.testing.assert_array_equal(
        np.stack(TabulatedAero.from_csv(path, CMq=-1.0).coefficients(a)),
        np.stack(TabulatedAero(alpha, CL, CD, CM).coefficients(a)),
    )
    assert float(TabulatedAero.from_csv(str(path), CMq=-1.0).CMq) == -1.0


def test_example_flat_plate_table():
    model = TabulatedAero.from_csv(EXAMPLE / "flat_plate_aero.csv")
    assert model.knots.shape == (36,)
    a = np.deg2rad(np.arange(0.0, 360.0, 10.0))
    C_N = 1.2 * np.sin(a)
    expected = (C_N * np.cos(a), 0.02 + C_N * np.sin(a), 0.25 * C_N * np.cos(a))
    np.testing.assert_allclose(np.stack(model.coefficients(a)), np.stack(expected), atol=1e-11)
    dense = np.linspace(0.0, 2 * math.pi, 3601)
    assert np.all(np.asarray(model.coefficients(dense)[1]) > 0.0)


_HEADER = "alpha_deg,CL,CD,CM\n"
_GOOD = ["0,0,0.1,0", "90,0.5,1.0,0.1", "180,0,0.1,0", "270,-0.5,1.0,-0.1"]


@pytest.mark.parametrize(
    ("text", "pattern"),
    [
        ("alpha_deg,CL,CD\n" + "\n".join(r[: r.rfind(",")] for r in _GOOD), r"column\(s\) CM"),
        (_HEADER + "0,0,1,0\n120,0,1,0\n240,0,1,0", r"3 angles on the circle.*at least 4"),
        (
            _HEADER + "\n".join([_GOOD[0], _GOOD[2], _GOOD[1], _GOOD[3]]),
            r"row 3 \(line 4\): alpha_deg = 90 .*strictly increasing",
        ),
        (_HEADER + "\n".join([*_GOOD, "360,0,0.2,0"]), r"row 5 .*360 is the 0 deg row again"),
        (_HEADER + "\n".join([*_GOOD, "370,0,0.1,0"]), r"row 5 .*alpha_deg = 370 .*\[0, 360\]"),
        (_HEADER + "\n".join(["-10,0,0.1,0", *_GOOD[1:]]), r"row 1 .*alpha_deg = -10 .*outside"),
        (_HEADER + "\n".join([_GOOD[0], "90,nan,1.0,0.1", *_GOOD[2:]]), r"row 2 .*CL = nan"),
        (_HEADER + "\n".join([*_GOOD[:3], "270,-0.5,-0.1,-0.1"]), r"row 4 .*CD = -0\.1 .*negative"),
        (
            _HEADER + "\n".join([_GOOD[0], "90,abc,1.0,0.1", *_GOOD[2:]]),
            r"row 2 \(line 3\): CL \(fi",
        ),
        (_HEADER + "\n".join([_GOOD[0], "90,0.5,1.0", *_GOOD[2:]]), r"row 2 \(line 3\) has 3 fi"),
        ("# only a comment\n", "no header row"),
    ],
)
def test_csv_errors(tmp_path, text, pattern):
    path = _write(tmp_path, text, name="bad_table.csv")
    with pytest.raises(ValueError, match=pattern) as info:
        TabulatedAero.from_csv(path)
    assert "bad_table.csv" in str(info.value)
