"""Expected casualties Ec from the impacts, a population strip and the casualty areas.

A fragment of class c landing at x hits on average density(x) A_c people (A_c its casualty
area, density in people/m^2), so for a failure at time t_f

    Ec(t_f) = sum_c count_c A_c E[density(x_c)] ~ sum_c count_c A_c mean_i density(x_ci),

the mean over the class's samples that reached the ground (equivalently, the sum over cells of
P(impact in cell) density). Ec(t_f) is conditional on a failure at t_f; with failure
probabilities p_f per launch, the total is Ec = sum_f p_f Ec(t_f) per launch. Confidence
intervals: percentile bootstrap, resampling each class's samples at each failure time
independently (`bootstrap` times, numpy's default_rng seeded by [seed, f, class stream]); when
no sample lands on people the interval is [0, 0], so `hits` (samples in cells of density > 0)
is reported to show how well the populated cells were sampled.
"""

import numpy as np

PLANAR_NOTE = "planar model: every impact is taken on the ground track (y = 0)"


def expected_casualties(config, run) -> dict:
    """The content of casualties.json for `run` of `config` (which has a population strip)."""
    population = config.population

    def lookup(f: int, c: int):
        x = run.impact_x(f, c)
        outside = int(np.count_nonzero(population.cell_of(x) < 0))
        return population.density_at(x), {"outside_strip": outside}

    return casualty_report(config, run, lookup, {"cross_range_note": PLANAR_NOTE})


def casualty_report(config, run, lookup, notes: dict) -> dict:
    """casualties.json of the module docstring; `lookup(f, c)` gives the density [people/m^2]
    (n,) at the impacts of class c at failure time f and extra per-class counts {name: int};
    `notes` are added to the top level."""
    level = config.confidence
    quantiles = [(1.0 - level) / 2.0, (1.0 + level) / 2.0]
    times, replicates = [], []
    for f, time in enumerate(run.failure_times):
        classes, total = [], np.zeros(config.bootstrap)
        for c, fragment in enumerate(config.fragments):
            density, counts = lookup(f, c)
            weight = fragment.count * fragment.casualty_area
            rng = np.random.default_rng([run.seed, f, fragment.stream])
            boot = _bootstrap_means(density, config.bootstrap, rng) * weight
            total += boot
            landed = density.size > 0
            classes.append(
                {
                    "name": fragment.name,
                    "count": fragment.count,
                    "casualty_area_m2": fragment.casualty_area,
                    "impacts": int(density.size),
                    "hits": int(np.count_nonzero(density > 0.0)),
                    **counts,
                    "mean_density_per_m2": float(density.mean()) if landed else None,
                    "ec": float(weight * density.mean()) if landed else None,
                    "ec_interval": np.quantile(boot, quantiles).tolist() if landed else None,
                }
            )
        replicates.append(total)
        ec = [row["ec"] for row in classes]
        times.append(
            {
                "failure_time_s": float(time),
                "probability": None
                if config.probabilities is None
                else float(config.probabilities[f]),
                "ec": None if None in ec else float(sum(ec)),
                "ec_interval": None if None in ec else np.quantile(total, quantiles).tolist(),
                "classes": classes,
            }
        )
    return {
        "name": config.name,
        "population": config.population.source,
        "method": "Ec = sum over classes of count * casualty_area * mean density at the impacts",
        "confidence": level,
        "bootstrap": config.bootstrap,
        **notes,
        "failure_times": times,
        "total": _total(config, times, replicates, quantiles),
    }


def _bootstrap_means(values: np.ndarray, count: int, rng) -> np.ndarray:
    """Means (count,) of `count` resamples (with replacement) of `values` (n,); zeros if n = 0."""
    if values.size == 0:
        return np.zeros(count)
    return values[rng.integers(0, values.size, size=(count, values.size))].mean(axis=1)


def _total(config, times, replicates, quantiles) -> dict | None:
    """Ec per launch, sum_f p_f Ec(t_f) with its interval; None without probabilities."""
    if config.probabilities is None or any(t["ec"] is None for t in times):
        return None
    p = config.probabilities
    boot = np.sum(p[:, None] * np.asarray(replicates), axis=0)
    return {
        "ec": float(sum(pf * t["ec"] for pf, t in zip(p, times, strict=True))),
        "ec_interval": np.quantile(boot, quantiles).tolist(),
        "failure_probability": float(p.sum()),
    }
