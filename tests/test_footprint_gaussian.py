"""The Monte Carlo path on a Gaussian case with a known linear answer.

In vacuum a body released horizontally at speed V from height h lands at x = x0 + V T,
T = sqrt(2 h / g): exactly linear in (x0, V). With x0 ~ N(0, 40 m) and V ~ N(200, 5 m/s) the
impact point is N(200 T, 40^2 + (5 T)^2)."""

import math

import numpy as np
from scipy import stats

from debrisjax import footprint
from debrisjax.io import read_samples, run_footprint, scenario_from_dict

H, M = 2000.0, 4000
T = math.sqrt(2 * H / 9.80665)


def test_mean_variance_and_sigma_interval_of_a_linear_gaussian_case(tmp_path):
    vacuum = scenario_from_dict(
        {
            "body": {
                "mass": 10.0, "length": 1.0, "radius": 0.1, "aero": {"model": "constant", "CD": 1.0}
            },
            "initial": {
                "altitude": H, "speed": 200.0, "flight_path_angle": 0.0, "angle_of_attack": 0.0
            },
            "atmosphere": {"model": "constant", "density": 0.0},
            "simulation": {"rtol": 1e-10, "atol": 1e-10},
            "dispersion": {
                "initial.x": {"dist": "normal", "mean": 0.0, "std": 40.0},
                "initial.speed": {"dist": "normal", "std": 5.0},
            },
        }
    )  # fmt: skip
    run_footprint(vacuum, M, tmp_path, seed=3, lanes=64, progress=False)
    table = read_samples(tmp_path).to_pydict()
    x0, v, x = (np.asarray(table[k]) for k in ("initial.x", "initial.speed", "impact_x"))
    np.testing.assert_allclose(x, x0 + v * T, rtol=1e-9)  # each sample on the linear answer
    mean, std = 200.0 * T, math.hypot(40.0, 5.0 * T)
    s = footprint.footprint_statistics(x, n_bootstrap=50)
    assert abs(s.mean[0] - mean) < 4 * std / math.sqrt(M)
    chi2 = stats.chi2(M - 1)
    low, high = std**2 * chi2.ppf([0.0005, 0.9995]) / (M - 1)
    assert low < s.covariance[0, 0] < high
    for ellipse in s.ellipses:  # 1-D: the k-sigma interval holds erf(k / sqrt 2)
        p = math.erf(ellipse.sigma / math.sqrt(2))
        lo, hi = stats.binom(M, p).ppf([0.0005, 0.9995]) / M
        assert lo <= ellipse.fraction <= hi, (ellipse.sigma, ellipse.fraction, lo, hi)
