"""Calibration on synthetic drop-test tracks: recovery, coverage and wall times.

The built-in drop-test example simulated with CD0 = 0.6, CM_alpha = -0.7 (the config's 0.5 and
-0.5 are the start), sampled at 30 Hz (103 points), with Gaussian noise of 5 cm in x and z and
1 deg in theta (`debrisjax.calibration.synthetic_track`), fitted over `--seeds` noise seeds
with the noise's sigma given. Reports the recovery errors, the coverage of the 2-sigma
intervals, the ratio of the mean reported standard error to the spread over the seeds, the fit
wall time (the first fit: tracing and compilation included; the others: run only), and the
posterior (4 chains x 500 draws after 500 warmup steps) wall time with the gradient in forward
and reverse mode (first call: compilation included; second: run only), R-hat and ESS.
Usage: python benchmarks/calibration.py [--seeds N]
"""

import argparse
import time

import numpy as np
from _machine import machine_info, write_result

import debrisjax as dj  # noqa: F401, I001  (enables float64 before jax is used)
from debrisjax.calibration import DEFAULT_NOISE, fit, posterior, synthetic_track
from debrisjax.io import default_config_path, load_scenario

TRUTH = {"body.aero.CD0": 0.6, "body.aero.CM_alpha": -0.7}


def clocked(function, *args, **kwargs):
    start = time.perf_counter()
    out = function(*args, **kwargs)
    return out, time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20, help="noise seeds")
    args = parser.parse_args()
    info = machine_info()
    print(info)
    scenario = load_scenario(default_config_path().parent / "drop_test.toml")
    keys, truth = tuple(TRUTH), np.array(list(TRUTH.values()))
    fits, times = [], []
    for seed in range(args.seeds):
        track = synthetic_track(scenario, TRUTH, seed=seed)
        c, seconds = clocked(fit, scenario, track, keys, sigma=DEFAULT_NOISE)
        fits.append(c)
        times.append(seconds)
        print(f"seed {seed}: {c.values()} +- {c.std} in {seconds:.2f} s ({c.iterations} it)")
    values = np.array([c.value for c in fits])
    std = np.array([c.std for c in fits])
    per_key = lambda a: dict(zip(keys, np.asarray(a).tolist(), strict=True))  # noqa: E731
    result = {
        "points": int(track.t.size),
        "seeds": args.seeds,
        "mean_abs_error": per_key(np.mean(np.abs(values - truth), 0)),
        "max_abs_error_in_std": per_key(np.max(np.abs(values - truth) / std, 0)),
        "coverage_2_sigma": per_key(np.mean(np.abs(values - truth) < 2 * std, 0)),
        "std_over_spread": per_key(std.mean(0) / values.std(0, ddof=1)),
        "fit_first_s": times[0],
        "fit_run_s": float(np.median(times[1:])) if len(times) > 1 else None,
        "iterations": [c.iterations for c in fits],
    }
    track = synthetic_track(scenario, TRUTH, seed=0)
    for mode in ("forward", "reverse"):
        draws = dict(num_samples=500, num_chains=4, num_warmup=500, mode=mode)
        _, first = clocked(posterior, scenario, track, fits[0], seed=0, **draws)
        post, second = clocked(posterior, scenario, track, fits[0], seed=1, **draws)
        result[f"posterior_{mode}"] = {
            "first_s": first,
            "run_s": second,
            "mean": post.mean,
            "std": post.std,
            "rhat": post.rhat,
            "ess": post.ess,
            "divergences": post.divergences,
            "gauss_newton": {"value": fits[0].values(), "std": fits[0].std.tolist()},
        }
    for name, value in result.items():
        print(name, value)
    print(write_result("calibration", result))


if __name__ == "__main__":
    main()
