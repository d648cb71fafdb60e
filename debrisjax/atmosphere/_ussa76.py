"""US Standard Atmosphere 1976 (NOAA-S/T 76-1562) from 0 to 1000 km geometric altitude."""

import importlib.resources

import jax
import jax.numpy as jnp
import numpy as np
from jaxtyping import Array, ArrayLike, Float

from .._constants import EARTH_RADIUS as R0
from .._constants import G0
from .._validation import check_range
from ._abstract import AbstractAtmosphere

RSTAR = 8.31432
"""Universal gas constant as defined by USSA76 [J/(mol K)]."""
M0 = 28.9644e-3
"""Sea-level mean molar mass of air [kg/mol]."""
GAMMA = 1.4
"""Ratio of specific heats of air [-]."""
T0, P0 = 288.15, 101325.0  # sea-level temperature [K] and pressure [Pa]
Z86 = 86e3  # geometric altitude where the lower (geopotential) model ends [m]

# Lower atmosphere: molecular-scale temperature linear in geopotential height H [m'].
_H_BASE = np.array([0.0, 11.0, 20.0, 32.0, 47.0, 51.0, 71.0, 84.852]) * 1e3  # [m']
_LAPSE = np.array([-6.5, 0.0, 1.0, 2.8, 0.0, -2.8, -2.0]) * 1e-3  # [K/m']


def _chain() -> tuple[np.ndarray, np.ndarray]:
    """Base T_M [K] and p [Pa] of the seven layers, chained from (T0, p0) by the standard."""
    t, p = [T0], [P0]
    for i, lapse in enumerate(_LAPSE[:-1]):
        dh = _H_BASE[i + 1] - _H_BASE[i]
        t.append(t[i] + lapse * dh)
        if lapse == 0.0:
            p.append(p[i] * np.exp(-G0 * M0 * dh / (RSTAR * t[i])))
        else:
            p.append(p[i] * (t[i] / t[i + 1]) ** (G0 * M0 / (RSTAR * lapse)))
    return np.array(t), np.array(p)


_T_BASE, _P_BASE = _chain()

# Table 8 of the standard: M/M0 from 80 to 86 km geometric, every 0.5 km.
_MM0_Z = np.linspace(80e3, 86e3, 13)
_MM0 = np.array([
    1.000000, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870,
    0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579,
])  # fmt: skip


def _natural_spline(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Natural cubic spline through (x, y): per interval i the coefficients of (x - x_i)^0..3."""
    h = np.diff(x)
    n = len(x)
    a = np.zeros((n, n))
    rhs = np.zeros(n)
    a[0, 0] = a[-1, -1] = 1.0
    rows = np.arange(1, n - 1)
    a[rows, rows - 1], a[rows, rows], a[rows, rows + 1] = h[:-1], 2.0 * (h[:-1] + h[1:]), h[1:]
    rhs[rows] = 6.0 * np.diff(np.diff(y) / h)
    m = np.linalg.solve(a, rhs)  # second derivatives at the knots
    b = np.diff(y) / h - h * (2.0 * m[:-1] + m[1:]) / 6.0
    return np.stack([y[:-1], b, m[:-1] / 2.0, np.diff(m) / (6.0 * h)], axis=1)


def _spline(x: np.ndarray, coefficients: np.ndarray, z: Array) -> Array:
    """Evaluate a spline from `_natural_spline` on the evenly spaced knots `x` at `z` (cubic
    extrapolation outside). The interval index is arithmetic, not a search: no loop in the
    compiled step."""
    spacing = (x[-1] - x[0]) / (x.shape[0] - 1)
    if not np.allclose(np.diff(x), spacing, rtol=1e-12, atol=0.0):
        raise ValueError("_spline needs evenly spaced knots")
    i = jnp.clip(jnp.floor((z - x[0]) / spacing).astype(int), 0, x.shape[0] - 2)
    t = z - (x[0] + i.astype(z.dtype) * spacing)
    c = jnp.asarray(coefficients)[i]
    return c[..., 0] + t * (c[..., 1] + t * (c[..., 2] + t * c[..., 3]))


def _load_upper() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Knots [m] and splines of ln rho and ln p above 86 km from `data/ussa76_upper.csv`."""
    text = importlib.resources.files("debrisjax").joinpath("data/ussa76_upper.csv").read_text()
    lines = [line for line in text.splitlines() if line.strip() and not line.startswith("#")]
    if lines[0].replace(" ", "") != "z_m,ln_rho,ln_p":
        raise ValueError(f"unexpected header in ussa76_upper.csv: {lines[0]!r}")
    table = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    z, ln_rho, ln_p = table.T
    return z, _natural_spline(z, ln_rho), _natural_spline(z, ln_p)


_MM0_SPLINE = _natural_spline(_MM0_Z, _MM0)
_UPPER_Z, _UPPER_LN_RHO, _UPPER_LN_P = _load_upper()


def _clamp(z: Array, low: float, high: float) -> Array:
    """Clamp with gradient 1 at the ends themselves (unlike `jnp.clip`, which halves it)."""
    return jnp.where(z < low, low, jnp.where(z > high, high, z))


def _lower(z: Array) -> tuple[Array, Array, Array]:
    """Molecular-scale temperature T_M [K], pressure [Pa], M/M0 [-] for 0 <= z <= 86 km."""
    h = R0 * z / (R0 + z)  # geopotential height [m']
    # Layer index by comparison with the six inner bases (no search loop in the compiled step).
    bases = jnp.expand_dims(jnp.asarray(_H_BASE[1:7]), tuple(range(h.ndim)))  # same rank
    i = jnp.sum(h[..., None] >= bases, axis=-1)
    h_b, t_b = jnp.asarray(_H_BASE)[i], jnp.asarray(_T_BASE)[i]
    p_b, lapse = jnp.asarray(_P_BASE)[i], jnp.asarray(_LAPSE)[i]
    t_m = t_b + lapse * (h - h_b)
    isothermal = lapse == 0.0
    safe_lapse = jnp.where(isothermal, 1.0, lapse)  # double where: no 0/0 in the unused branch
    ln_ratio = jnp.where(
        isothermal,
        -G0 * M0 * (h - h_b) / (RSTAR * t_b),
        G0 * M0 / (RSTAR * safe_lapse) * jnp.log(t_b / t_m),
    )
    m_ratio = _spline(_MM0_Z, _MM0_SPLINE, _clamp(z, 80e3, Z86))
    return t_m, p_b * jnp.exp(ln_ratio), m_ratio


def _upper_temperature(z: Array) -> Array:
    """Kinetic temperature [K] for z >= 86 km by the standard's four formulas."""
    zk = z * 1e-3
    u = (zk - 91.0) / 19.9429
    elliptic = (zk >= 91.0) & (zk < 110.0)
    root = jnp.sqrt(jnp.where(elliptic, 1.0 - u * u, 1.0))  # double where: sqrt(<0) is unused
    r0k = R0 * 1e-3
    xi = (zk - 120.0) * (r0k + 120.0) / (r0k + zk)
    t = jnp.where(zk < 120.0, 240.0 + 12.0 * (zk - 110.0), 1000.0 - 640.0 * jnp.exp(-0.01875 * xi))
    t = jnp.where(elliptic, 263.1905 - 76.3232 * root, t)
    return jnp.where(zk < 91.0, 186.8673, t)


@jax.jit  # one compiled kernel for eager calls; inlined when traced inside a caller's jit
def _state(z: Array, z_min: Array, z_max: Array) -> tuple[Array, Array, Array, Array]:
    """Kinetic T [K], the T of the speed of sound [K], p [Pa], rho [kg/m^3] at clamped `z` [m]."""
    z = _clamp(z, z_min, z_max)
    below = z <= Z86
    t_m, p_low, m_ratio = _lower(jnp.where(below, z, Z86))
    z_up = jnp.where(below, Z86, z)
    t_up = _upper_temperature(z_up)
    p_up = jnp.exp(_spline(_UPPER_Z, _UPPER_LN_P, z_up))
    rho_up = jnp.exp(_spline(_UPPER_Z, _UPPER_LN_RHO, z_up))
    t_kinetic = jnp.where(below, t_m * m_ratio, t_up)
    t_sound = jnp.where(below, t_m, t_up)
    pressure = jnp.where(below, p_low, p_up)
    density = jnp.where(below, p_low * M0 / (RSTAR * t_m), rho_up)
    return t_kinetic, t_sound, pressure, density


class USSA76(AbstractAtmosphere):
    """US Standard Atmosphere 1976 (NOAA-S/T 76-1562), 0 to 1000 km geometric altitude `z` [m].

    Below 86 km: the standard's seven layers, molecular-scale temperature T_M linear in
    geopotential height H = r0 z/(r0 + z), pressure by its barometric formulas (base pressures
    chained from p0), rho = p M0/(R* T_M), speed of sound a = sqrt(gamma R* T_M/M0).

    Above 86 km: kinetic temperature by the standard's formulas (isothermal, elliptical, linear,
    exponential). Density and pressure come from R. A. Braeunig's piecewise fits to the
    standard's tables (braeunig.us/space/atmmodel.htm), sampled every 1 km with the 86 km knot set
    to the lower model's exact value (tools/make_ussa76_upper_table.py), and interpolated by a
    natural cubic spline of ln rho and ln p: C2 above 86 km, continuous at 86 km; within ~5e-4 of
    the standard's tables. The standard does not define a speed of sound above 86 km: there it is
    sqrt(gamma R* T/M0) with the kinetic T (a jumps by ~2e-4 relative at 86 km).

    `temperature` is the KINETIC temperature T = T_M M/M0, with M/M0 = 1 below 80 km and from
    the standard's Table 8 (natural cubic spline of its 0.5 km values) between 80 and 86 km.
    Altitudes outside `[z_min, z_max]` are clamped (see `out_of_range`).
    """

    z_min: float = 0.0
    z_max: float = 1.0e6

    def checked_fields(self) -> tuple:
        return ()

    def is_uniform(self) -> bool:
        return False

    def __check_init__(self):
        top = 1.0e6
        check_range("atmosphere.z_min", self.z_min, low=0.0, high=top, low_inclusive=True, unit="m")
        check_range("atmosphere.z_max", self.z_max, low=self.z_min, high=top, unit="m")

    def _evaluate(self, z: ArrayLike) -> tuple[Array, Array, Array, Array]:
        """Kinetic T [K], the T of the speed of sound [K], p [Pa], rho [kg/m^3]."""
        return _state(jnp.asarray(z, dtype=float), self.z_min, self.z_max)

    def density(self, z: ArrayLike) -> Float[Array, "..."]:
        """Air density [kg/m^3]."""
        return self._evaluate(z)[3]

    def pressure(self, z: ArrayLike) -> Float[Array, "..."]:
        """Static pressure [Pa]."""
        return self._evaluate(z)[2]

    def temperature(self, z: ArrayLike) -> Float[Array, "..."]:
        """Kinetic temperature [K] (equal to T_M below 80 km)."""
        return self._evaluate(z)[0]

    def speed_of_sound(self, z: ArrayLike) -> Float[Array, "..."]:
        """Speed of sound [m/s]: sqrt(gamma R* T_M/M0) below 86 km, kinetic T above."""
        return jnp.sqrt(GAMMA * RSTAR * self._evaluate(z)[1] / M0)
