"""Atmosphere models: USSA76 against reference values, continuity, gradients, range policy."""

import csv
import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from conftest import REFERENCE

from debrisjax.atmosphere import USSA76, AbstractAtmosphere, ConstantDensity, Exponential

R0, G0, RSTAR, M0 = 6356766.0, 9.80665, 8.31432, 28.9644e-3
H_BOUNDARIES = np.array([11.0, 20.0, 32.0, 47.0, 51.0, 71.0, 84.852]) * 1e3  # [m']
Z_LAYERS = R0 * H_BOUNDARIES / (R0 - H_BOUNDARIES)  # the same boundaries, geometric [m]
Z_OTHER = np.array([80e3, 91e3, 110e3, 120e3])  # M/M0 table start; upper temperature formulas
ATM = USSA76()


def _reference() -> dict[str, np.ndarray]:
    with open(REFERENCE / "ussa76_crosscheck.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) if r[k] else np.nan for r in rows]) for k in rows[0]}


def _rel(model, reference):
    """Relative errors where the reference is present."""
    ok = np.isfinite(reference)
    return np.abs(np.asarray(model)[ok] / reference[ok] - 1.0)


def test_is_an_atmosphere():
    assert isinstance(ATM, AbstractAtmosphere)
    assert (ATM.z_min, ATM.z_max) == (0.0, 1.0e6)


def test_against_chain_below_86km():
    ref = _reference()
    z = ref["z_geometric_km"] * 1e3
    low = z <= 86e3
    # T_chain is the molecular-scale temperature: equal to the kinetic one up to 80 km.
    t_rows = z <= 80e3
    assert np.max(_rel(ATM.temperature(z[t_rows]), ref["T_chain_K"][t_rows])) < 1e-8
    assert np.max(_rel(ATM.pressure(z[low]), ref["p_chain_Pa"][low])) < 1e-8
    assert np.max(_rel(ATM.density(z[low]), ref["rho_chain_kgm3"][low])) < 1e-8
    # At 86 km the kinetic temperature is T_M * 0.999579 (Table 8).
    t86 = ref["T_chain_K"][z == 86e3] * 0.999579
    np.testing.assert_allclose(ATM.temperature(86e3), t86[0], rtol=1e-8)


def test_against_standard_tables():
    ref = _reference()
    z = ref["z_geometric_km"] * 1e3
    low, high = z <= 86e3, z > 86e3
    assert np.max(_rel(ATM.temperature(z), ref["T_table"])) < 1e-4
    assert np.max(_rel(ATM.pressure(z), ref["p_table"])) < 1e-4
    assert np.max(_rel(ATM.density(z[low]), ref["rho_table"][low])) < 1e-4
    # Above 86 km the density comes from fits to the tables: required 1 %, measured ~4.4e-4.
    assert np.max(_rel(ATM.density(z[high]), ref["rho_table"][high])) < 1e-3


def _jumps(z: float) -> np.ndarray:
    """Relative jumps of T, p, rho, a between the neighbouring floats below and above `z`."""
    below, above = np.nextafter(z, -np.inf), np.nextafter(z, np.inf)
    methods = (ATM.temperature, ATM.pressure, ATM.density, ATM.speed_of_sound)
    return np.array([abs(float(f(above)) / float(f(below)) - 1.0) for f in methods])


@pytest.mark.parametrize("z", list(Z_LAYERS) + [80e3, 91e3, 120e3])
def test_continuous_at_boundaries(z):
    assert np.all(_jumps(z) < 1e-9)


def test_continuity_at_86km_and_110km():
    t, p, rho, a = _jumps(86e3)
    assert p < 1e-12 and rho < 1e-12  # the 86 km knot is the lower model's value
    assert t < 6e-7  # 186.8672 (T_M M/M0) against the standard's 186.8673 K above
    assert a < 2.2e-4  # T_M below, kinetic T above: sqrt(0.999579) - 1 = -2.1e-4
    t, p, rho, a = _jumps(110e3)
    assert t < 1.2e-6 and a < 6e-7  # the standard's rounded elliptical constants: 240.00027 K
    assert p < 1e-12 and rho < 1e-12


def _derivative_fd(f, z: float, h: float) -> float:
    if z == 0.0:  # one-sided, second order: the model is clamped below 0
        return (-3.0 * f(0.0) + 4.0 * f(h) - f(2.0 * h)) / (2.0 * h)
    return (f(z + h) - f(z - h)) / (2.0 * h)


GRAD_POINTS = [0.0, 5e3, 500e3, 999e3] + [
    z + d for z in list(Z_LAYERS) + list(Z_OTHER) + [86e3] for d in (-1.0, 1.0)
]


@pytest.mark.parametrize("z", GRAD_POINTS)
def test_density_gradient_matches_finite_differences(z):
    def f(x):
        return float(ATM.density(jnp.float64(x)))

    grad = float(jax.grad(ATM.density)(jnp.float64(z)))
    assert math.isfinite(grad) and grad < 0.0
    fd = _derivative_fd(f, z, h=1e-3 if z < 86e3 else 1e-1)
    assert abs(grad / fd - 1.0) < 1e-6


def test_gradients_finite_everywhere_and_at_boundaries():
    boundaries = np.concatenate([[0.0, 86e3, 1e6], Z_LAYERS, Z_OTHER])
    grid = np.concatenate([boundaries, np.linspace(0.0, 1e6, 20001), [-5.0, 2e6]])
    for method in (ATM.density, ATM.pressure, ATM.temperature, ATM.speed_of_sound):
        grads = jax.jit(jax.vmap(jax.grad(method)))(jnp.asarray(grid))
        assert np.all(np.isfinite(grads))
    clamped = jax.vmap(jax.grad(ATM.density))(jnp.array([-5.0, 2e6]))
    np.testing.assert_array_equal(clamped, 0.0)


def test_out_of_range_flags_and_clamps():
    z = jnp.array([-1.0, 0.0, 5e5, 1e6, 1.0000001e6, jnp.nan])
    np.testing.assert_array_equal(ATM.out_of_range(z), [True, False, False, False, True, True])
    assert float(ATM.density(-1.0)) == float(ATM.density(0.0))
    assert float(ATM.density(2e6)) == float(ATM.density(1e6))
    with pytest.raises(ValueError, match=r"\[0, 1e\+06\] m"):
        ATM.check_altitude(jnp.array([1e3, -1.0]))
    with pytest.raises(ValueError, match=r"\[0, 1e\+06\] m"):
        ATM.check_altitude(1.0000001e6)
    ATM.check_altitude(jnp.array([0.0, 1e6]))


def test_jit_and_vmap_on_arrays():
    z = jnp.linspace(-1e3, 1.1e6, 101)
    for method in ("density", "pressure", "temperature", "speed_of_sound"):
        eager = getattr(ATM, method)(z)
        assert eager.shape == z.shape and eager.dtype == jnp.float64
        jitted = jax.jit(lambda atm, x, m=method: getattr(atm, m)(x))(ATM, z)
        mapped = jax.vmap(getattr(ATM, method))(z)
        np.testing.assert_allclose(jitted, eager, rtol=1e-14)
        np.testing.assert_allclose(mapped, eager, rtol=1e-14)
    assert ATM.density(jnp.ones((3, 4))).shape == (3, 4)


def test_ussa76_range_validation():
    with pytest.raises(ValueError, match="atmosphere.z_min"):
        USSA76(z_min=-1.0)
    with pytest.raises(ValueError, match="atmosphere.z_max"):
        USSA76(z_max=2e6)


def test_constant_density():
    atm = ConstantDensity(1.2)
    z = jnp.array([-500.0, 0.0, 1e4])
    np.testing.assert_array_equal(atm.density(z), 1.2)
    np.testing.assert_array_equal(atm.temperature(z), 288.15)
    np.testing.assert_allclose(atm.pressure(z), 1.2 * RSTAR * 288.15 / M0, rtol=1e-15)
    np.testing.assert_allclose(atm.speed_of_sound(z), math.sqrt(1.4 * RSTAR * 288.15 / M0))
    np.testing.assert_allclose(ConstantDensity(1.0, temperature=250.0).temperature(0.0), 250.0)
    np.testing.assert_array_equal(atm.out_of_range(jnp.array([-1e4 - 1, -1e4, 1e6 + 1])),
                                  [True, False, True])  # fmt: skip
    assert float(jax.jit(lambda r: ConstantDensity(r).density(0.0))(0.5)) == 0.5


def test_exponential():
    atm = Exponential(1.2, 8500.0)
    np.testing.assert_allclose(atm.density(8500.0), 1.2 / math.e, rtol=1e-15)
    np.testing.assert_allclose(atm.density(0.0), 1.2, rtol=1e-15)
    t = G0 * M0 * 8500.0 / RSTAR
    np.testing.assert_allclose(atm.temperature(jnp.array([0.0, 5e4])), t, rtol=1e-15)
    np.testing.assert_allclose(atm.pressure(0.0), 1.2 * RSTAR * t / M0, rtol=1e-14)
    np.testing.assert_allclose(atm.speed_of_sound(0.0), math.sqrt(1.4 * G0 * 8500.0), rtol=1e-14)
    assert float(atm.density(-1e4)) > 1.2 and bool(atm.out_of_range(-1e4 - 1))
    grad = jax.grad(lambda r0: Exponential(r0, 8500.0).density(8500.0))(1.2)
    np.testing.assert_allclose(grad, 1.0 / math.e, rtol=1e-15)


@pytest.mark.parametrize(
    ("make", "field", "value"),
    [
        (lambda: ConstantDensity(-1.0), "atmosphere.density", "-1.0"),
        (lambda: ConstantDensity(1.2, temperature=0.0), "atmosphere.temperature", "0.0"),
        (lambda: Exponential(-1.0, 8500.0), "atmosphere.density", "-1.0"),
        (lambda: Exponential(1.2, -5.0), "atmosphere.scale_height", "-5.0"),
        (lambda: Exponential(1.2, math.nan), "atmosphere.scale_height", "nan"),
    ],
)
def test_simple_validation_errors(make, field, value):
    with pytest.raises(ValueError, match=f"{field} = {value}"):
        make()
