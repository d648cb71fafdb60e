"""Write `debrisjax/data/ussa76_upper.csv`: ln(rho) and ln(p) of USSA76 from 86 to 1000 km.

Source: R. A. Braeunig's piecewise fits to the US Standard Atmosphere 1976 tables
(braeunig.us/space/atmmodel.htm, the same fits as pyatmos's coesa76),
ln(rho or p) = A z^4 + B z^3 + C z^2 + D z + E with z in km, in segments based at
86, 91, 100, 110, 120, 150, 200, 300, 500 and 750 km (the last up to 1000 km).

The fits jump slightly (|d ln| < 7e-4) at the segment bases. This script samples them every 1 km
(at an interior base: the mean of the two neighbouring fits) and replaces the 86 km knot by the
exact value of the standard's lower-atmosphere formulas, so that a cubic spline through the knots
is smooth and continuous with the lower model at 86 km. Run from the repository root:
``python tools/make_ussa76_upper_table.py``. numpy only.
"""

import pathlib

import numpy as np

OUT = pathlib.Path(__file__).resolve().parent.parent / "debrisjax" / "data" / "ussa76_upper.csv"

# USSA76 defining constants (NOAA-S/T 76-1562).
R0, G0, RSTAR, M0 = 6356766.0, 9.80665, 8.31432, 28.9644e-3
H_BASE = np.array([0.0, 11.0, 20.0, 32.0, 47.0, 51.0, 71.0, 84.852]) * 1e3  # geopotential [m']
LAPSE = np.array([-6.5, 0.0, 1.0, 2.8, 0.0, -2.8, -2.0]) * 1e-3  # [K/m']

BASES_KM = np.array([86.0, 91.0, 100.0, 110.0, 120.0, 150.0, 200.0, 300.0, 500.0, 750.0])
RHO_FIT = np.array([
    [0.0, -3.322622e-06, 9.111460e-04, -2.609971e-01, 5.944694e00],
    [0.0, 2.873405e-05, -8.492037e-03, 6.541179e-01, -2.362010e01],
    [-1.240774e-05, 5.162063e-03, -8.048342e-01, 5.555996e01, -1.443338e03],
    [0.0, -8.854164e-05, 3.373254e-02, -4.390837e00, 1.765294e02],
    [3.661771e-07, -2.154344e-04, 4.809214e-02, -4.884744e00, 1.723597e02],
    [1.906032e-08, -1.527799e-05, 4.724294e-03, -6.992340e-01, 2.050921e01],
    [1.199282e-09, -1.451051e-06, 6.910474e-04, -1.736220e-01, -5.321644e00],
    [1.140564e-10, -2.130756e-07, 1.570762e-04, -7.029296e-02, -1.289844e01],
    [8.105631e-12, -2.358417e-09, -2.635110e-06, -1.562608e-02, -2.002246e01],
    [-3.701195e-12, -8.608611e-09, 5.118829e-05, -6.600998e-02, -6.137674e00],
])  # fmt: skip
P_FIT = np.array([
    [0.0, 2.159582e-06, -4.836957e-04, -1.425192e-01, 1.347530e01],
    [0.0, 3.304895e-05, -9.062730e-03, 6.516698e-01, -1.103037e01],
    [0.0, 6.693926e-05, -1.945388e-02, 1.719080e00, -4.775030e01],
    [0.0, -6.539316e-05, 2.485568e-02, -3.223620e00, 1.359355e02],
    [2.283506e-07, -1.343221e-04, 2.999016e-02, -3.055446e00, 1.135764e02],
    [1.209434e-08, -9.692458e-06, 3.002041e-03, -4.523015e-01, 1.919151e01],
    [8.113942e-10, -9.822568e-07, 4.687616e-04, -1.231710e-01, 3.067409e00],
    [9.814674e-11, -1.654439e-07, 1.148115e-04, -5.431334e-02, -2.011365e00],
    [-7.835161e-11, 1.964589e-07, -1.657213e-04, 4.305869e-02, -1.477132e01],
    [2.813255e-11, -1.120689e-07, 1.695568e-04, -1.188941e-01, 1.456718e01],
])  # fmt: skip


def lower_at_86km() -> tuple[float, float]:
    """ln(rho) and ln(p) at 86 km geometric from the standard's barometric formulas (chained)."""
    h_top = R0 * 86e3 / (R0 + 86e3)  # geopotential of 86 km geometric [m']
    tops = np.append(H_BASE[1:-1], h_top)
    t, p = 288.15, 101325.0
    for h_b, h_t, lapse in zip(H_BASE[:-1], tops, LAPSE, strict=True):
        t_top = t + lapse * (h_t - h_b)
        if lapse == 0.0:
            p = p * np.exp(-G0 * M0 * (h_t - h_b) / (RSTAR * t))
        else:
            p = p * (t / t_top) ** (G0 * M0 / (RSTAR * lapse))
        t = t_top
    return float(np.log(p * M0 / (RSTAR * t))), float(np.log(p))


def fit(coefficients: np.ndarray, z_km: np.ndarray) -> np.ndarray:
    """Braeunig's fit at `z_km`; at an interior segment base the mean of both neighbours."""
    seg = np.clip(np.searchsorted(BASES_KM, z_km, side="right") - 1, 0, len(BASES_KM) - 1)
    value = np.array([np.polyval(coefficients[k], z) for k, z in zip(seg, z_km, strict=True)])
    at_base = np.isin(z_km, BASES_KM[1:])
    left = np.array([np.polyval(coefficients[k - 1], z) for k, z in zip(seg, z_km, strict=True)])
    return np.where(at_base, 0.5 * (value + left), value)


def main() -> None:
    z_km = np.arange(86.0, 1000.0 + 0.5, 1.0)
    ln_rho, ln_p = fit(RHO_FIT, z_km), fit(P_FIT, z_km)
    ln_rho[0], ln_p[0] = lower_at_86km()
    header = "".join(
        line + "\n"
        for line in (
            "# USSA76 (NOAA-S/T 76-1562) above 86 km geometric: ln of density [kg/m^3] and"
            " pressure [Pa].",
            "# Made by tools/make_ussa76_upper_table.py from R. A. Braeunig's piecewise fits to"
            " the standard's tables",
            "# (braeunig.us/space/atmmodel.htm), sampled every 1 km (mean of the two fits at"
            " segment bases);",
            "# the 86 km knot is the standard's exact lower-atmosphere value (barometric formulas"
            " chained from p0).",
            "z_m,ln_rho,ln_p",
        )
    )
    rows = "".join(
        f"{z * 1e3:.1f},{r:.17g},{p:.17g}\n" for z, r, p in zip(z_km, ln_rho, ln_p, strict=True)
    )
    OUT.write_text(header + rows)


if __name__ == "__main__":
    main()
