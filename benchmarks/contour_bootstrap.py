"""Time of `footprint.contour_area_intervals` (percentile-bootstrap CIs of the 97 % and 99 %
containment-contour areas) against the number of impacts, for a 2-D Gaussian footprint, with the
defaults (100 resamples, 100 x 100 cells) unless told otherwise; best of `--repeats` calls.
Usage:

    python benchmarks/contour_bootstrap.py [--sizes 1000,10000,100000] [--resamples 100]
"""

import argparse
import time

import numpy as np
from _machine import write_result

from debrisjax import footprint


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--sizes", default="1000,10000,100000")
    parser.add_argument("--resamples", type=int, default=100)
    parser.add_argument("--bins", type=int, default=100)
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--name", default="contour_bootstrap")
    args = parser.parse_args()
    rows = []
    for size in (int(s) for s in args.sizes.split(",")):
        rng = np.random.default_rng(0)
        x, y = rng.normal(0.0, 1000.0, size), rng.normal(0.0, 500.0, size)
        times = []
        for _ in range(args.repeats):
            start = time.perf_counter()
            intervals = footprint.contour_area_intervals(
                x, y, (0.97, 0.99), n_bootstrap=args.resamples, bins=args.bins
            )
            times.append(time.perf_counter() - start)
        rows.append(
            {
                "impacts": size,
                "resamples": args.resamples,
                "bins": args.bins,
                "best_s": min(times),
                "intervals_m2": [list(i) for i in intervals],
            }
        )
        print(f"N = {size:>7}: {min(times):7.2f} s", flush=True)
    print(write_result(args.name, {"rows": rows}))


if __name__ == "__main__":
    main()
