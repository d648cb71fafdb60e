"""`Calibration`: the result of a fit, with the calibration.json dict of its summary."""

import math

import equinox as eqx
import numpy as np


def _json_float(value) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


class Calibration(eqx.Module):
    """A weighted least-squares fit of `keys` to a track (docs/calibration.md).

    Shapes, with k keys: `initial`, `value`, `std` (k,) [SI, the scenario's units; track.t0
    in s]; `covariance` (k, k) [SI] = (J^T J)^-1 of the normalised residuals; `correlation`
    (k, k). `residual_rms` {column: RMS of simulated - observed [SI]}; `chi2_per_dof` =
    sum r^2 / (m - k) of the normalised residuals r; `iterations` of the kept start;
    `converged`; `condition_number` of the column-scaled J^T J; `warnings`; `sigma`
    {column: the common sigma used [SI], or None where the track gave it per point};
    `sigma_estimated`: the columns whose sigma was estimated from the residuals (their
    chi2_per_dof is about 1 by construction); `log`: one record per iteration of every start
    (start, iteration, cost, accepted, values {key: SI}); `starts`: each start's final cost;
    `residual_table`: per observation (m,) "t" [s], "column", "observed", "simulated",
    "residual" [SI] and "normalised"; `impact_time` [s, track clock] and `status` of the
    fitted fall; `loss`, `loss_scale`.
    """

    keys: tuple[str, ...]
    initial: np.ndarray
    value: np.ndarray
    std: np.ndarray
    covariance: np.ndarray
    correlation: np.ndarray
    residual_rms: dict[str, float]
    chi2_per_dof: float
    iterations: int
    converged: bool
    condition_number: float
    warnings: tuple[str, ...]
    sigma: dict[str, float | None]
    sigma_estimated: tuple[str, ...]
    log: tuple[dict, ...]
    starts: tuple[float, ...]
    residual_table: dict[str, np.ndarray]
    impact_time: float
    status: str
    loss: str
    loss_scale: float

    def values(self) -> dict[str, float]:
        """{key: fitted value [SI]}."""
        return {key: float(v) for key, v in zip(self.keys, self.value, strict=True)}

    def as_dict(self) -> dict:
        """The JSON-serialisable summary written as calibration.json (SI units)."""
        parameters = {
            key: {"value": float(v), "std": _json_float(s), "initial": float(i)}
            for key, v, s, i in zip(self.keys, self.value, self.std, self.initial, strict=True)
        }
        return {
            "parameters": parameters,
            "correlation": np.asarray(self.correlation, float).tolist(),
            "covariance": np.asarray(self.covariance, float).tolist(),
            "residual_rms": dict(self.residual_rms),
            "chi2_per_dof": _json_float(self.chi2_per_dof),
            "iterations": int(self.iterations),
            "converged": bool(self.converged),
            "condition_number": _json_float(self.condition_number),
            "warnings": list(self.warnings),
            "sigma": dict(self.sigma),
            "sigma_estimated": list(self.sigma_estimated),
            "loss": self.loss,
            "loss_scale": float(self.loss_scale),
            "starts": [float(c) for c in self.starts],
            "impact_time": float(self.impact_time),
            "status": self.status,
        }
